"""What a fitness module is: a pure function of a Trace that returns named terms and a primary.

A fitness module is a :class:`FitnessModule`: a name, a function
``(trace, robot, params) -> FitnessResult``, the default **weights** of its terms and the default
**settings** (thresholds, radii, epsilons) it reads, and an optional ``check`` that rejects
impossible combinations when the experiment config loads. ``params`` is one mapping holding
every weight and setting, defaults filled in, so a module never has to guess a missing value.

Every built-in module returns terms that are already weighted, and its primary value is their
sum; the evolution loop logs every term. A user's module may do otherwise, as long as it returns
a :class:`FitnessResult` with finite numbers.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from neatsoccer.errors import NeatsoccerError, SpecError
from neatsoccer.fitness.trace import Trace


class FitnessError(NeatsoccerError):
    """A fitness module cannot evaluate a trace (missing blobs, a bad return value, NaN)."""


@dataclass(frozen=True)
class FitnessResult:
    """One robot's fitness on one trial (or summed over trials by :func:`aggregate`).

    ``primary`` is what selection uses; ``terms`` are the named parts, logged per generation.
    For the built-in modules ``primary == sum(terms.values())``.
    """

    primary: float
    terms: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "primary", float(self.primary) + 0.0)
        # "+ 0.0" turns -0.0 (a zero count times a negated weight) into 0.0 for the logs.
        terms = {str(k): float(v) + 0.0 for k, v in dict(self.terms).items()}
        object.__setattr__(self, "terms", MappingProxyType(terms))

    def is_finite(self) -> bool:
        return math.isfinite(self.primary) and all(math.isfinite(v) for v in self.terms.values())

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready form: ``{"primary": ..., "terms": {...}}``."""
        return {"primary": self.primary, "terms": dict(self.terms)}


def weighted(terms: Mapping[str, float]) -> FitnessResult:
    """A result whose primary is the sum of its (already weighted) terms."""
    return FitnessResult(primary=math.fsum(terms.values()), terms=terms)


def aggregate(results: Sequence[FitnessResult]) -> FitnessResult:
    """Sum a robot's results over its trials: the study summed its per-tick scores over ticks
    and trials, so a genome's fitness is the total, not the mean. Terms missing from one trial
    count 0 there. Raises ValueError on an empty sequence (a genome with no trials)."""
    if not results:
        raise ValueError("aggregate() needs at least one trial's FitnessResult")
    names: list[str] = []
    for result in results:
        names.extend(k for k in result.terms if k not in names)
    terms = {k: math.fsum(r.terms.get(k, 0.0) for r in results) for k in names}
    return FitnessResult(primary=math.fsum(r.primary for r in results), terms=terms)


ModuleFunction = Callable[[Trace, str, Mapping[str, float]], FitnessResult]
CheckFunction = Callable[[Mapping[str, float], "ConfigLocation"], None]


@dataclass(frozen=True)
class ConfigLocation:
    """Where a module's parameters came from, so that a check names the file and dotted key."""

    source: str | Path | None
    key: str
    """The module's table, e.g. ``fitness.player``."""
    weight_names: frozenset[str] = frozenset()
    setting_names: frozenset[str] = frozenset()

    def key_of(self, name: str) -> str:
        """The dotted key of a weight (``<key>.weights.<name>``) or setting, or ``<key>.<name>``."""
        if name in self.weight_names:
            return _join(self.key, _join("weights", name))
        if name in self.setting_names:
            return _join(self.key, _join("settings", name))
        return _join(self.key, name)

    def error(self, name: str, value: Any, expected: str) -> SpecError:
        """A SpecError naming the file, the dotted key of ``name`` and ``value``."""
        return SpecError(self.source, self.key_of(name), value, expected)


@dataclass(frozen=True)
class FitnessModule:
    """A fitness module with its defaults. Call it as ``module(trace, robot)`` for the defaults
    or ``module(trace, robot, {"name": value, ...})`` to override weights or settings."""

    name: str
    function: ModuleFunction
    weights: Mapping[str, float] = field(default_factory=dict)
    """Term name -> default weight."""
    settings: Mapping[str, float] = field(default_factory=dict)
    """Setting name -> default value (units in the module's docs)."""
    check: CheckFunction | None = None
    """``check(params, where)`` raises ``where.error(name, value, expected)`` (a SpecError)
    for an impossible value or combination; ``where`` is a :class:`ConfigLocation`."""
    description: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "weights", MappingProxyType(_numbers(self.weights)))
        object.__setattr__(self, "settings", MappingProxyType(_numbers(self.settings)))
        both = sorted(set(self.weights) & set(self.settings))
        if both:
            raise ValueError(f"fitness module {self.name!r}: {both} are both weights and settings")

    @property
    def defaults(self) -> dict[str, float]:
        """Every weight and setting with its default."""
        return {**self.weights, **self.settings}

    def __call__(self, trace: Trace, robot: str,
                 params: Mapping[str, float] | None = None) -> FitnessResult:
        merged = self.resolve(overrides=params or {})
        return self.function(trace, robot, merged)

    def resolve(
        self,
        weights: Mapping[str, Any] | None = None,
        settings: Mapping[str, Any] | None = None,
        overrides: Mapping[str, Any] | None = None,
        source: str | Path | None = None,
        key: str = "",
    ) -> Mapping[str, float]:
        """Defaults overridden by ``weights``, ``settings`` and ``overrides`` (either kind),
        checked: unknown names, non-numbers and what ``check`` rejects raise SpecError naming
        ``source`` and the dotted ``key`` of the table they came from."""
        params = self.defaults
        for table, kinds, kind_key in (
            (weights, ("weight",), "weights"),
            (settings, ("setting",), "settings"),
            (overrides, ("weight", "setting"), ""),
        ):
            for name, value in (table or {}).items():
                dotted = _join(key, _join(kind_key, str(name)))
                self._check_name(str(name), kinds, value, source, dotted)
                params[str(name)] = _number(value, source, dotted)
        frozen = MappingProxyType(params)
        if self.check is not None:
            self.check(frozen, ConfigLocation(source, key, frozenset(self.weights),
                                              frozenset(self.settings)))
        return frozen

    def _check_name(self, name: str, kinds: tuple[str, ...], value: Any,
                    source: str | Path | None, key: str) -> None:
        if "weight" in kinds and name in self.weights:
            return
        if "setting" in kinds and name in self.settings:
            return
        if kinds == ("setting",) and name in self.weights:
            raise SpecError(source, key, value,
                            f"{name!r} is a term weight of fitness module {self.name!r}; "
                            "put it under weights")
        if kinds == ("weight",) and name in self.settings:
            raise SpecError(source, key, value,
                            f"{name!r} is a setting of fitness module {self.name!r}, not a "
                            "term; put it under settings")
        valid = []
        if "weight" in kinds:
            valid.append("valid terms: " + (", ".join(self.weights) or "(none)"))
        if "setting" in kinds:
            valid.append("valid settings: " + (", ".join(self.settings) or "(none)"))
        what = "term" if kinds == ("weight",) else "setting" if kinds == ("setting",) else \
            "term or setting"
        raise SpecError(source, key, value,
                        f"unknown {what} of fitness module {self.name!r}; "
                        + "; ".join(valid) + did_you_mean(name, self.defaults))


def as_module(obj: Any, name: str) -> FitnessModule:
    """Make a FitnessModule of a user's object: a FitnessModule as it is; a class, instantiated
    without arguments; any callable ``(trace, robot, params)``. Optional attributes ``weights``,
    ``settings`` (dicts of name -> default), ``check`` and ``description`` are read from it."""
    if isinstance(obj, FitnessModule):
        return obj
    if isinstance(obj, type):
        obj = obj()
    if not callable(obj):
        raise TypeError(f"{name} is a {type(obj).__name__}, not callable")
    doc = (getattr(obj, "__doc__", None) or "").strip().splitlines()
    return FitnessModule(
        name=name,
        function=obj,
        weights=dict(getattr(obj, "weights", None) or {}),
        settings=dict(getattr(obj, "settings", None) or {}),
        check=getattr(obj, "check", None),
        description=str(getattr(obj, "description", "") or (doc[0] if doc else "")),
    )


def did_you_mean(name: str, valid: Iterable[str]) -> str:
    close = difflib.get_close_matches(name, list(valid), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _join(prefix: str, key: str) -> str:
    if not prefix:
        return key
    return f"{prefix}.{key}" if key else prefix


def _numbers(table: Mapping[str, Any]) -> dict[str, float]:
    out = {}
    for name, value in dict(table).items():
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise TypeError(f"default {name} = {value!r} is not a number")
        out[str(name)] = float(value)
    return out


def _number(value: Any, source: str | Path | None, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise SpecError(source, key, value, "must be a number")
    if not math.isfinite(value):
        raise SpecError(source, key, value, "must be a finite number")
    return float(value)
