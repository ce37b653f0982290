"""Exporting genome files with their provenance: a run's final champions, or a whole
population from one of its checkpoints."""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from neatsoccer.control.genome_file import (
    GenomeRecord,
    load_genome_file,
    package_versions,
    save_genome_file,
)
from neatsoccer.errors import NeatsoccerError
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.evolution.loop import RUN_CONFIG, Coevolution, RunState
from neatsoccer.evolution.storage import CheckpointError, checkpoint_paths, load_checkpoint

VOLATILE_PROVENANCE = ("created", "wall_time_s", *package_versions())
"""Provenance keys that say when, how fast and with which package versions a genome file was
written, not what it holds: a re-export that differs from the file only in these leaves it as
it is, so that re-running an experiment that reproduces its champions changes no file."""


@dataclass(frozen=True)
class ExportedFile:
    """One exported genome file."""

    path: Path
    written: bool
    """False: the file already held the same champion (all but :data:`VOLATILE_PROVENANCE`)
    and was left untouched."""


def export_champions(run: Any, folder: str | Path, command: str = "",
                     wall_time_s: float | None = None) -> list[ExportedFile]:
    """Copy each role's latest champion to ``folder`` as ``<experiment>-seed<S>-<role>.json``,
    adding how it was made (command, seed, generations, and the seconds the generations took,
    summed from the statistics) to its provenance. A file there that holds the same champion
    is kept as it is (see :data:`VOLATILE_PROVENANCE`)."""
    folder = Path(folder)
    exported = []
    for role in run.config.evolved:
        record = load_genome_file(run.run_dir / "champions" / f"{role}.json")
        provenance = {**record.provenance, "command": command,
                      "generations": run.state.generation, "seed": run.config.seed}
        if wall_time_s is not None:
            provenance["wall_time_s"] = round(wall_time_s, 1)
        record = dataclasses.replace(record, provenance=provenance)
        path = folder / f"{run.config.name}-seed{run.config.seed}-{role}.json"
        if holds_the_same_genome(path, record):
            exported.append(ExportedFile(path, written=False))
        else:
            exported.append(ExportedFile(save_genome_file(record, path), written=True))
    return exported


def holds_the_same_genome(path: Path, record: GenomeRecord) -> bool:
    """Whether the genome file at ``path`` holds ``record`` but for its time stamps, wall time
    and package versions (False if there is no readable file)."""
    try:
        saved = json.loads(path.read_text())
    except (OSError, ValueError):
        return False
    return _stable(saved) == _stable(json.loads(json.dumps(record.to_json())))


def _stable(data: Any) -> Any:
    """A genome file's contents without :data:`VOLATILE_PROVENANCE`."""
    if not isinstance(data, dict) or not isinstance(data.get("provenance"), dict):
        return data
    provenance = {k: v for k, v in data["provenance"].items() if k not in VOLATILE_PROVENANCE}
    return {**data, "provenance": provenance}


def export_population(run_dir: str | Path, generation: int, role: str,
                      folder: str | Path) -> list[Path]:
    """Every genome of a run's ``role`` population as it entered ``generation`` (the checkpoint
    ``checkpoints/gen-NNNNN``), as genome files ``ROLE-genNNNN-keyK.json`` in ``folder``, so
    that any of them, not only the crowned champion, can be evaluated, replayed or picked.
    Their fitness is the one they carried in (None for genomes new that generation)."""
    run_dir, folder = Path(run_dir), Path(folder)
    experiment = load_experiment(run_dir / RUN_CONFIG)
    if role not in experiment.config.evolved:
        raise NeatsoccerError(f"{run_dir}: its run evolves no {role} (it evolves "
                              f"{', '.join(experiment.config.evolved)})")
    manifest = checkpoint_paths(run_dir / "checkpoints", generation)[1]
    try:
        saved = load_checkpoint(manifest)
    except CheckpointError as error:
        raise NeatsoccerError(f"{manifest}: {error}") from None
    run = Coevolution(experiment, run_dir, RunState(**saved["run"]))
    genomes = run.populations[role].genomes
    return [save_genome_file(
        run.genome_record(role, genomes[entrant.key], entrant,
                          {"primary": genomes[entrant.key].fitness},
                          {"checkpoint": manifest.name}),
        folder / f"{role}-gen{generation:04d}-key{entrant.key}.json")
        for entrant in run._entrants(role)]
