"""Finding an experiment file: by path, or by name in the search path."""

from __future__ import annotations

from pathlib import Path

from neatsoccer.data import find_named, named_files
from neatsoccer.errors import SpecError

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
