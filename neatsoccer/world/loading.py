"""World files: TOML on disk, one per versioned world id, loaded strictly into a WorldSpec."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from neatsoccer.errors import SpecError, missing
from neatsoccer.strict_toml import load_dataclass, read_toml
from neatsoccer.world.spec import WorldSpec

WORLDS_ENV = "NEATSOCCER_WORLDS"
"""Environment variable: extra folders of world files (os.pathsep-separated), searched first."""


def world_dirs() -> list[Path]:
    """Folders searched for world ids: ``$NEATSOCCER_WORLDS``, then the repository's worlds/."""
    dirs = [Path(p) for p in os.environ.get(WORLDS_ENV, "").split(os.pathsep) if p]
    dirs.append(Path(__file__).resolve().parents[2] / "worlds")
    return dirs


def load_world_file(path: str | Path) -> WorldSpec:
    """Load and validate one world file. Errors name the file, the key and the value."""
    path = Path(path)
    data = read_toml(path)
    spec = load_dataclass(WorldSpec, data, path)
    if path.suffix == ".toml" and path.stem != spec.id:
        raise SpecError(path, "id", spec.id,
                        f"must match the file name ({path.stem!r}) so that the id finds the file")
    return spec


def find_world(world: str | Path) -> Path:
    """The file for a world id (``phase2_v1``) or a path to a world file."""
    candidate = Path(world)
    if candidate.suffix == ".toml" or candidate.exists():
        if not candidate.is_file():
            raise SpecError(candidate, "", missing(), "no such world file")
        return candidate
    for folder in world_dirs():
        path = folder / f"{world}.toml"
        if path.is_file():
            return path
    known = ", ".join(w.id for w in list_worlds()) or "none"
    raise SpecError("world", "id", str(world), f"unknown world; known worlds: {known}")


def load_world(world: str | Path) -> WorldSpec:
    """A WorldSpec from a world id or a file path."""
    return load_world_file(find_world(world))


@dataclass(frozen=True)
class WorldEntry:
    id: str
    path: Path
    description: str


def list_worlds() -> list[WorldEntry]:
    """Every world file in the search folders (the first folder wins on a repeated id)."""
    seen: dict[str, WorldEntry] = {}
    for folder in world_dirs():
        if not folder.is_dir():
            continue
        for path in sorted(folder.glob("*.toml")):
            if path.stem in seen:
                continue
            try:
                description = load_world_file(path).description
            except SpecError as exc:
                description = f"INVALID: {exc}"
            seen[path.stem] = WorldEntry(path.stem, path, description)
    return sorted(seen.values(), key=lambda e: e.id)
