"""The shipped data, and the search path that finds a user's own beside it.

The package ships its world files in ``neatsoccer/data/worlds`` and its experiments (with their
NEAT INIs) in ``neatsoccer/data/configs``; they are read with :mod:`importlib.resources`, so an
installed package finds them from any directory.

A world id (``phase2_wall_v1``) or an experiment name (``phase2``) is looked up, first match
wins, in:

1. each folder on ``$NEATSOCCER_PATH`` (separated by ``os.pathsep``, ``:`` on Linux and macOS),
   in its ``worlds/`` (world files) and ``configs/`` (experiments) subfolders;
2. the current directory's ``worlds/`` and ``configs/``;
3. the shipped data.

A folder laid out like the checkout (``worlds/``, ``configs/``) is therefore a project folder
as it stands. A file can always be named by its path instead.
"""

from __future__ import annotations

import importlib.resources
import os
from pathlib import Path

from neatsoccer.errors import NeatsoccerError

PATH_ENV = "NEATSOCCER_PATH"
"""Environment variable: project folders searched (before the current directory and the shipped
data) for ``worlds/<id>.toml`` and ``configs/<name>.toml``."""

KINDS = ("worlds", "configs")


def shipped_folder(kind: str) -> Path:
    """The shipped folder of ``kind`` (``worlds`` or ``configs``) on disk."""
    if kind not in KINDS:
        raise ValueError(f"kind {kind!r}: must be one of {', '.join(KINDS)}")
    folder = importlib.resources.files(__name__) / kind
    if not isinstance(folder, Path):  # a zipped install: the loaders need real files
        raise NeatsoccerError(f"neatsoccer's shipped {kind} are not on disk ({folder}); "
                              "install the package unzipped")
    return folder


def search_roots() -> list[Path]:
    """The project folders searched before the shipped data: ``$NEATSOCCER_PATH``, then the
    current directory."""
    roots = [Path(p).expanduser() for p in os.environ.get(PATH_ENV, "").split(os.pathsep) if p]
    roots.append(Path.cwd())
    return roots


def search_folders(kind: str) -> list[Path]:
    """The folders searched for ``kind`` (``worlds`` or ``configs``), first match wins: each
    project folder's ``kind/`` subfolder, then the shipped one. A folder reached twice (the
    checkout's ``worlds`` is a link to the shipped folder) is listed once."""
    folders, seen = [], set()
    for folder in [root / kind for root in search_roots()] + [shipped_folder(kind)]:
        key = folder.resolve() if folder.exists() else folder
        if key not in seen:
            seen.add(key)
            folders.append(folder)
    return folders


def find_named(kind: str, name: str) -> Path | None:
    """The first ``<name>.toml`` in the search folders of ``kind``, or None."""
    for folder in search_folders(kind):
        path = folder / f"{name}.toml"
        if path.is_file():
            return path
    return None


def named_files(kind: str) -> dict[str, Path]:
    """Every ``*.toml`` in the search folders of ``kind``, by name (the first folder wins)."""
    found: dict[str, Path] = {}
    for folder in search_folders(kind):
        if folder.is_dir():
            for path in sorted(folder.glob("*.toml")):
                found.setdefault(path.stem, path)
    return dict(sorted(found.items()))
