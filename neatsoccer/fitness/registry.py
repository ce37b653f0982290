"""Choosing fitness modules: built-in names, ``package.module:function`` plug-ins, and the
per-role ``[fitness]`` tables of an experiment config.

The experiment TOML names a module and optionally overrides weights and settings per role::

    [fitness.player]
    module = "player_composite"          # or "goal_only", "shaped", "mypkg.fitness:my_fn"
    weights = { ball_in_gripper = 0.0 }  # term -> weight
    settings = { min_progress = 0.005 }  # threshold / radius / epsilon -> value

    [fitness.defender]
    module = "shaped"
    weights = { events = 0.4, goal_side = 0.3, behind_ball = 0.1, ball_handling = 0.2 }

:func:`fitness_for_roles` turns the ``fitness`` table into one ready :class:`Fitness` per role,
every name and value checked, so the config loader has only to call it.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from neatsoccer.errors import SpecError, missing
from neatsoccer.fitness.composite import defender_composite, player_composite
from neatsoccer.fitness.goals import goal_only
from neatsoccer.fitness.module import (
    FitnessError,
    FitnessModule,
    FitnessResult,
    aggregate,
    as_module,
    did_you_mean,
)
from neatsoccer.fitness.shaped import shaped
from neatsoccer.fitness.trace import Trace

BUILTIN_MODULES: dict[str, FitnessModule] = {
    m.name: m for m in (player_composite, defender_composite, goal_only, shaped)
}

DEFAULT_MODULES: dict[str, str] = {"player": "player_composite", "defender": "defender_composite"}
"""The module a role gets when the experiment config names none: the study's Fig. 3."""

FITNESS_ROLES: tuple[str, ...] = ("player", "defender", "goalie")
TABLE_KEYS: tuple[str, ...] = ("module", "weights", "settings")


def module_names() -> list[str]:
    """The built-in module names."""
    return list(BUILTIN_MODULES)


def _valid_modules() -> str:
    return ("valid modules: " + ", ".join(BUILTIN_MODULES)
            + ", or 'package.module:function' for your own")


def get_module(name: str, source: str | Path | None = None, key: str = "module"
               ) -> FitnessModule:
    """A built-in module by name, or a user's as ``package.module:function`` (a function, a
    class to instantiate without arguments, or a FitnessModule). Anything that cannot be found,
    imported or called is a SpecError naming ``source``, ``key`` and the value, listing the
    valid modules."""
    if not isinstance(name, str) or not name.strip():
        raise SpecError(source, key, name, "must be a module name; " + _valid_modules())
    name = name.strip()
    if name in BUILTIN_MODULES:
        return BUILTIN_MODULES[name]
    if ":" not in name:
        raise SpecError(source, key, name, "unknown fitness module; " + _valid_modules()
                        + did_you_mean(name, BUILTIN_MODULES))
    module_path, _, attribute = name.partition(":")
    if not module_path or not attribute or ":" in attribute:
        raise SpecError(source, key, name,
                        "a module of your own is named 'package.module:function'")
    try:
        python_module = importlib.import_module(module_path)
    except ImportError as exc:
        raise SpecError(source, key, name,
                        f"cannot import {module_path!r} ({exc}); is it installed or on "
                        "PYTHONPATH? " + _valid_modules()) from None
    except Exception as exc:  # a broken user module: show what it raised, not a traceback
        raise SpecError(source, key, name,
                        f"importing {module_path!r} raised {type(exc).__name__}: {exc}") from None
    obj: Any = python_module
    for part in attribute.split("."):
        if not hasattr(obj, part):
            found = [n for n in dir(python_module) if not n.startswith("_")
                     and callable(getattr(python_module, n))]
            raise SpecError(source, key, name,
                            f"{module_path!r} has no {attribute!r}; its callables: "
                            f"{', '.join(found) or '(none)'}" + did_you_mean(attribute, found))
        obj = getattr(obj, part)
    try:
        return as_module(obj, name)
    except (TypeError, ValueError) as exc:
        raise SpecError(source, key, name,
                        f"not a fitness module ({exc}): it must be callable as "
                        "(trace, robot, params) -> FitnessResult") from None


@dataclass(frozen=True)
class Fitness:
    """A fitness module with its weights and settings resolved and checked: what the evolution
    loop calls on each trial's Trace."""

    module: FitnessModule
    params: Mapping[str, float]

    @property
    def name(self) -> str:
        return self.module.name

    def evaluate(self, trace: Trace, robot: str) -> FitnessResult:
        """One trial's fitness for ``robot`` (a robot name in the trace). A module that returns
        something other than a FitnessResult, or a non-finite number, is a FitnessError naming
        the module, the world and the scenario seed."""
        result = self.module.function(trace, robot, self.params)
        where = (f"fitness module {self.name!r} on robot {robot!r} (world {trace.world_id}, "
                 f"scenario seed {trace.scenario_seed})")
        if not isinstance(result, FitnessResult):
            raise FitnessError(f"{where} returned {type(result).__name__}, expected a "
                               "FitnessResult(primary, terms)")
        if not result.is_finite():
            bad = [k for k, v in result.terms.items() if not math.isfinite(v)]
            raise FitnessError(f"{where} returned a non-finite value: primary = "
                               f"{result.primary}" + (f", terms {bad}" if bad else ""))
        return result

    def evaluate_trials(self, traces: Sequence[Trace], robot: str) -> FitnessResult:
        """The sum over trials (see :func:`~neatsoccer.fitness.module.aggregate`)."""
        return aggregate([self.evaluate(trace, robot) for trace in traces])

    def to_config(self) -> dict[str, Any]:
        """The resolved table, every default written out: what a run directory records, and
        what :func:`fitness_from_config` reads back to the same Fitness."""
        return {
            "module": self.name,
            "weights": {k: self.params[k] for k in self.module.weights},
            "settings": {k: self.params[k] for k in self.module.settings},
        }


def make_fitness(
    module: str | FitnessModule,
    weights: Mapping[str, Any] | None = None,
    settings: Mapping[str, Any] | None = None,
    source: str | Path | None = None,
    key: str = "fitness",
) -> Fitness:
    """A ready Fitness: ``module`` (a name, ``package.module:function``, or a FitnessModule)
    with ``weights`` and ``settings`` overriding its defaults. Errors are SpecErrors naming
    ``source`` and keys under ``key`` (the module's table, e.g. ``fitness.player``)."""
    chosen = module if isinstance(module, FitnessModule) else \
        get_module(module, source, f"{key}.module")
    for what, table in (("weights", weights), ("settings", settings)):
        if table is not None and not isinstance(table, Mapping):
            raise SpecError(source, f"{key}.{what}", table,
                            "must be a table of name = number")
    params = chosen.resolve(weights=weights, settings=settings, source=source, key=key)
    return Fitness(module=chosen, params=params)


def fitness_from_config(table: Mapping[str, Any], source: str | Path | None = None,
                        key: str = "fitness") -> Fitness:
    """One role's table ``{module = ..., weights = {...}, settings = {...}}`` -> a Fitness.
    Unknown keys in the table are a SpecError listing the valid ones."""
    if not isinstance(table, Mapping):
        raise SpecError(source, key, table,
                        "must be a table with keys " + ", ".join(TABLE_KEYS))
    for name in table:
        if name not in TABLE_KEYS:
            raise SpecError(source, f"{key}.{name}", table[name],
                            "unknown key; valid keys: " + ", ".join(TABLE_KEYS)
                            + did_you_mean(str(name), TABLE_KEYS))
    if "module" not in table:
        raise SpecError(source, f"{key}.module", missing(),
                        "missing: name the fitness module; " + _valid_modules())
    return make_fitness(table["module"], table.get("weights"), table.get("settings"),
                        source, key)


def fitness_for_roles(
    table: Mapping[str, Any] | None,
    roles: Sequence[str] = ("player", "defender"),
    source: str | Path | None = None,
    key: str = "fitness",
) -> dict[str, Fitness]:
    """The experiment's ``[fitness]`` table -> one Fitness per evolved role in ``roles``.

    A role without a table gets its default module (:data:`DEFAULT_MODULES`) with the default
    weights. A table for an unknown role is a SpecError listing the roles; a table for a role
    this experiment does not evolve is one too, since it would be silently unused."""
    table = {} if table is None else table
    if not isinstance(table, Mapping):
        raise SpecError(source, key, table, "must be a table of role -> fitness table")
    for role in table:
        if role not in FITNESS_ROLES:
            raise SpecError(source, f"{key}.{role}", table[role],
                            "unknown role; valid roles: " + ", ".join(FITNESS_ROLES)
                            + did_you_mean(str(role), FITNESS_ROLES))
        if role not in roles:
            raise SpecError(source, f"{key}.{role}", table[role],
                            f"this experiment evolves only {', '.join(roles)}; the {role} is "
                            "not evolved, so its fitness would be unused")
    chosen = {}
    for role in roles:
        role_key = f"{key}.{role}"
        if role in table:
            chosen[role] = fitness_from_config(table[role], source, role_key)
        elif role in DEFAULT_MODULES:
            chosen[role] = make_fitness(DEFAULT_MODULES[role], source=source, key=role_key)
        else:
            raise SpecError(source, role_key, missing(),
                            f"missing: there is no default fitness for the {role}; add a "
                            f"[{role_key}] table; " + _valid_modules())
    return chosen
