"""Experiment files on disk: finding one by path or by name, and reading its ``extends`` chain.

A variant lists only what it changes::

    extends = "phase2"          # a file beside this one (phase2.toml), else a name in the path
    generations = 60

    [champion]                  # tables merge key by key: the parent's other keys stay
    candidates = 5
    trials = 12
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from neatsoccer.data import find_named, named_files
from neatsoccer.errors import SpecError, missing
from neatsoccer.strict_toml import read_toml

DEFAULT_EXPERIMENT = "phase2"
"""The experiment ``neatsoccer evolve`` runs when given none (``configs/phase2.toml``)."""


def find_experiment(experiment: str | Path) -> Path:
    """The file of an experiment: a path (``my.toml``, a run's ``experiment.json``) as given,
    or a name (``phase2``) looked up in the search path (see :mod:`neatsoccer.data`):
    ``$NEATSOCCER_PATH``'s ``configs/`` folders, the current directory's ``configs/``, then the
    shipped experiments."""
    candidate = Path(experiment)
    if candidate.suffix in (".toml", ".json") or candidate.exists() or len(candidate.parts) > 1:
        return candidate
    path = find_named("configs", str(experiment))
    if path is None:
        known = ", ".join(named_files("configs")) or "none"
        raise SpecError("experiment", "name", str(experiment),
                        f"unknown experiment; give a TOML file's path or one of: {known}")
    return path


EXTENDS = "extends"
"""The key that names an experiment's parent: a TOML file relative to this one, or the name of
an experiment in the search path (``extends = "phase2"``)."""

OWN_KEYS = ("name", "description")
"""Keys a file never inherits: a variant is named after its file unless it says otherwise (so
that its runs never share the parent's ``runs/NAME-seedS``), and describes itself."""

PATH_KEYS: tuple[tuple[tuple[str, ...], str], ...] = (
    (("world",), ".toml"), (("more_worlds", "[]"), ".toml"),
    (("roles", "*", "neat_config"), ""), (("roles", "*", "start_from"), ""),
    (("opponents", "*", "controller"), ".json"),
    (("conditions", "[]", "world"), ".toml"), (("conditions", "[]", "validate_world"), ".toml"),
    (("conditions", "[]", "player"), ".json"),
    (("conditions", "[]", "defender"), ".json"),
)
"""Keys whose values may be paths relative to the file that sets them (``*``: any table key,
``[]``: every item), and the ending that makes a value a path ("": any non-empty string). An
inherited one is made absolute, so that it still names the parent's file from a variant in
another folder; a world id (no ``.toml``) or a scripted controller (no ``.json``) is not a
path."""


class Origins:
    """Which file set each dotted key of a merged experiment, to blame the right one."""

    def __init__(self, default: Path) -> None:
        self.default = default
        self.by_key: dict[str, Path] = {}

    def record(self, data: dict[str, Any], source: Path, prefix: str = "") -> None:
        for key, value in data.items():
            dotted = f"{prefix}.{key}" if prefix else key
            self.by_key[dotted] = source
            if isinstance(value, dict):
                self.record(value, source, dotted)

    def source_of(self, key: str) -> Path:
        """The file that set ``key`` (or the table holding it); the file loaded by default."""
        parts = key.replace("[", ".[").split(".")
        for end in range(len(parts), 0, -1):
            found = self.by_key.get(".".join(parts[:end]).replace(".[", "["))
            if found is not None:
                return found
        return self.default

    def blame(self, error: SpecError) -> SpecError:
        """``error`` naming the file that set its key, if that is not the one it names."""
        if error.source != str(self.default):
            return error
        source = self.source_of(error.key)
        if source == self.default:
            return error
        return SpecError(source, error.key, error.value, error.expected)


def read_experiment(path: Path) -> tuple[dict[str, Any], Origins]:
    """An experiment file's table with its ``extends`` chain merged in, and where each key came
    from. A run's ``experiment.json`` is read as it is (it is already resolved).

    Merging: the parent's table first, then the file's own on top, key by key into nested
    tables (``[camera]``, ``[roles.player]``, inline tables such as ``fitness``); any other
    value, arrays (``goalie_modes``, ``[[curriculum]]``) included, replaces the parent's whole.
    ``name`` (default: the file's stem) and ``description`` are never inherited.
    """
    if path.suffix == ".json":
        try:
            data = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise SpecError(path, "", missing(), f"cannot read the experiment ({exc})") from None
        except UnicodeDecodeError:
            raise SpecError(path, "", missing(), "cannot read the experiment (not UTF-8 "
                            "text)") from None
        origins = Origins(path)
        return data, origins
    origins = Origins(path)
    data = _read_chain(path, (), origins)
    return data, origins


def _read_chain(path: Path, chain: tuple[Path, ...], origins: Origins) -> dict[str, Any]:
    """``path``'s table merged onto its parents' (``chain``: the files that extend it)."""
    own = read_toml(path)
    parent_name = own.pop(EXTENDS, None)
    if parent_name is None:
        merged: dict[str, Any] = {}
    else:
        parent = _parent_file(path, parent_name)
        if parent.resolve() in (p.resolve() for p in (*chain, path)):
            loop = " -> ".join(p.name for p in (*chain, path, parent))
            raise SpecError(path, EXTENDS, parent_name, f"extends itself in a cycle ({loop})")
        merged = _read_chain(parent, (*chain, path), origins)
        for key in OWN_KEYS:
            merged.pop(key, None)
        _absolute_paths(merged, parent)
    origins.record(own, path)
    _merge(merged, own)
    if not chain and "name" not in merged:
        merged["name"] = path.stem
    return merged


def _parent_file(path: Path, name: Any) -> Path:
    """The file ``extends = name`` in ``path`` names: relative to ``path``, else by name."""
    if not isinstance(name, str) or not name:
        raise SpecError(path, EXTENDS, name, "must be a string: a TOML file relative to this "
                                             "one, or an experiment's name")
    relative = path.parent / name
    if relative.is_file():
        return relative
    candidate = Path(name)
    if len(candidate.parts) == 1:
        found = find_named("configs", candidate.name.removesuffix(".toml"))
        if found is not None:
            return found
    known = ", ".join(named_files("configs")) or "none"
    raise SpecError(path, EXTENDS, name, f"no such experiment: not a file beside this one "
                                         f"({relative}), nor a name in the search path ({known})")


def _merge(base: dict[str, Any], top: dict[str, Any]) -> None:
    """``top`` onto ``base`` in place: tables key by key, anything else replaced whole."""
    for key, value in top.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _merge(base[key], value)
        else:
            base[key] = value


def _absolute_paths(data: dict[str, Any], source: Path) -> None:
    """The :data:`PATH_KEYS` of ``data`` (read from ``source``) made absolute, in place."""
    for pattern, ending in PATH_KEYS:
        _absolute_at(data, pattern, ending, source)


def _absolute_at(node: Any, pattern: tuple[str, ...], ending: str, source: Path) -> None:
    head, rest = pattern[0], pattern[1:]
    if head == "[]":
        slots = list(range(len(node))) if isinstance(node, list) else []
    elif isinstance(node, dict):
        slots = list(node) if head == "*" else [head] if head in node else []
    else:
        slots = []
    for slot in slots:
        if rest:
            _absolute_at(node[slot], rest, ending, source)
            continue
        value = node[slot]
        if isinstance(value, str) and value and value.endswith(ending) \
                and not Path(value).is_absolute():
            node[slot] = str((source.parent / value).resolve())
