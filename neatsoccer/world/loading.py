"""World files: TOML on disk, one per versioned world id, loaded strictly into a WorldSpec."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from neatsoccer.data import find_named, named_files
from neatsoccer.errors import SpecError, missing
from neatsoccer.strict_toml import load_dataclass, read_toml
from neatsoccer.world.spec import WorldSpec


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
    """The file for a world id (``phase2_wall_v1``) or a path to a world file. Ids are looked
    up in the search path (see :mod:`neatsoccer.data`): ``$NEATSOCCER_PATH``'s ``worlds/``
    folders, the current directory's ``worlds/``, then the shipped worlds."""
    candidate = Path(world)
    if candidate.suffix == ".toml" or candidate.exists():
        if not candidate.is_file():
            raise SpecError(candidate, "", missing(), "no such world file")
        return candidate
    path = find_named("worlds", str(world))
    if path is not None:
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
    """Every world file in the search path (the first folder wins on a repeated id)."""
    entries = []
    for world_id, path in named_files("worlds").items():
        try:
            description = load_world_file(path).description
        except SpecError as exc:
            description = f"INVALID: {exc}"
        entries.append(WorldEntry(world_id, path, description))
    return entries
