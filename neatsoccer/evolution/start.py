"""Starting a role's population from another run's checkpoint instead of a random one.

This is incremental evolution: a run's players carried into a harder task, for instance the
phase-1 players (no defender, the 4 m field) into phase 2 (the defender, the 5.5 m field). The
population keeps its genomes, species and innovation counters; what the new run resets is
what belongs to the old task: the genomes' fitness, and each species' fitness history and
stagnation clock, which restart at the new run's generation 0.

A start is a checkpoint manifest (``checkpoints/gen-NNNNN.json``), a run directory (its newest
checkpoint), or a genome file: then generation 0 is that one genome and mutated copies of it
(:meth:`~neatsoccer.evolution.population.RolePopulation.seed_from`), so a shipped champion
can seed a new task without the run that made it. The new run saves the population it read
or made into its own directory (``start/ROLE/``), so it resumes, and can be reproduced,
without the source.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from neatsoccer.control.genome_file import FORMAT as GENOME_FORMAT
from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.errors import SpecError
from neatsoccer.evolution.population import RolePopulation
from neatsoccer.evolution.storage import (
    CheckpointError,
    checkpoint_paths,
    list_checkpoints,
    load_checkpoint,
    save_checkpoint,
)

START_FOLDER = "start"


class StartError(ValueError):
    """A start checkpoint cannot seed this role; the message says why."""


def start_manifest(path: Path) -> Path:
    """The checkpoint manifest a start path names: the file itself, or a run directory's
    newest checkpoint."""
    path = Path(path)
    if path.is_dir():
        folder = path / "checkpoints"
        generations = list_checkpoints(folder)
        if not generations:
            raise StartError("a run directory with no checkpoint (checkpoints/gen-*.json)")
        return checkpoint_paths(folder, generations[-1])[1]
    if not path.is_file():
        raise StartError("no such checkpoint manifest or run directory")
    return path


def is_genome_file(path: Path) -> bool:
    """Whether ``path`` is a genome file (JSON whose ``format`` is a genome's), not a
    checkpoint manifest."""
    path = Path(path)
    if path.suffix != ".json" or not path.is_file():
        return False
    try:
        return json.loads(path.read_text()).get("format") == GENOME_FORMAT
    except (json.JSONDecodeError, UnicodeDecodeError, AttributeError):
        return False


def load_start(path: Path, role: str, encoder: str, kick: bool, recurrent: bool,
               num_inputs: int, num_outputs: int,
               extends: Callable[[str], bool] | None = None,
               ini: Path | None = None, drive: str = "wheels") -> dict[str, Any]:
    """The ``role`` population state in the checkpoint at ``path``, checked against the role
    that adopts it: its encoder, kick output, drive and recurrence (where the source run's config
    says them), and the genomes' inputs and outputs. A genome file at ``path`` gives the
    population its mutated copies make under the role's NEAT INI ``ini``.

    A source evolved with another encoder is refused, unless ``extends`` says this role's
    encoder extends that one (its inputs begin with the other's, as ``blobs_edges_motion``'s
    with ``blobs_edges``'s): then the genomes read the inputs they always did, and the new
    ones start unlinked, for mutation to link."""
    if is_genome_file(path):
        state, source = _genome_start(Path(path), role, ini)
    else:
        state, source = _checkpoint_start(Path(path), role)
    for key, default, want in (("encoder", "paper7", encoder), ("kick", True, kick),
                               ("recurrent", False, recurrent), ("drive", "wheels", drive)):
        found = source.get(key, default) if source is not None else want
        if key == "encoder" and found != want and extends is not None and extends(found):
            continue
        if found != want:
            raise StartError(f"its run's {role}s have {key} = {found!r}, "
                             f"this experiment's have {want!r}")
    for genome in state["genomes"].values():
        inputs = {i for i, _ in genome.connections if i < 0}
        if inputs and min(inputs) < -num_inputs:
            raise StartError(f"genome {genome.key} reads input {-min(inputs)}, this role has "
                             f"{num_inputs} inputs")
        if any(k not in genome.nodes for k in range(num_outputs)):
            raise StartError(f"genome {genome.key} lacks some of this role's {num_outputs} "
                             "output nodes")
    return state


def _checkpoint_start(path: Path, role: str) -> tuple[dict[str, Any], dict[str, Any] | None]:
    """The role's population state in a checkpoint (or a run directory's newest), and the
    role's table in its run's config where it can be read."""
    manifest = start_manifest(path)
    try:
        saved = load_checkpoint(manifest)
    except CheckpointError as exc:
        raise StartError(str(exc)) from None
    populations = saved.get("run", {}).get("populations", {})
    if role not in populations:
        raise StartError(f"the checkpoint has no {role} population (it has: "
                         f"{', '.join(sorted(populations)) or 'none'})")
    return populations[role], _source_role(manifest, role)


def _genome_start(path: Path, role: str, ini: Path | None
                  ) -> tuple[dict[str, Any], dict[str, Any]]:
    """A generation 0 made from the genome file at ``path`` under the NEAT INI ``ini``, and
    what the file says of its encoder, kick output and recurrence."""
    if ini is None:
        raise StartError("a genome file seeds a population only given the role's NEAT INI")
    try:
        record = load_genome_file(path)
    except SpecError as exc:
        raise StartError(str(exc)) from None
    if record.role != role:
        raise StartError(f"the genome file is a {record.role}'s, not a {role}'s")
    if not record.genes:
        raise StartError("the genome file holds no genes (genome), only a network")
    population = RolePopulation(role, ini)
    population.seed_from(record.genes)
    source = {"encoder": record.encoder, "kick": record.outputs.kick,
              "recurrent": record.network.recurrent, "drive": record.outputs.drive}
    return population.state(), source


def _source_role(manifest: Path, role: str) -> dict[str, Any] | None:
    """The role's table in the checkpoint's run config (None if the checkpoint is not in a run
    directory's ``checkpoints`` folder or the config cannot be read)."""
    config = manifest.parent.parent / "experiment.json"
    if manifest.parent.name != "checkpoints" or not config.is_file():
        return None
    try:
        found = json.loads(config.read_text())["roles"][role]
    except (json.JSONDecodeError, KeyError, TypeError):
        return None
    return found if isinstance(found, dict) else None


def save_start(state: dict[str, Any], run_dir: Path, role: str) -> str:
    """Save the start population ``state`` (as loaded: a source that moves on since, such as
    a running run's newest checkpoint, does not change it) as a checkpoint in
    ``run_dir/start/ROLE/``; the manifest's path, relative to the run directory."""
    generation = int(state["generation"])
    manifest = save_checkpoint(run_dir / START_FOLDER / role, generation,
                               {"generation": generation, "run": {"populations": {role: state}}},
                               keep=1)
    return str(manifest.relative_to(run_dir))
