"""Exporting a run's final champions as genome files with their provenance."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from neatsoccer.control.genome_file import load_genome_file, save_genome_file


def export_champions(run: Any, folder: str | Path, command: str = "",
                     wall_time_s: float | None = None) -> list[Path]:
    """Copy each role's latest champion to ``folder`` as ``<experiment>-seed<S>-<role>.json``,
    adding how it was made (command, seed, generations, and the seconds the generations took,
    summed from the statistics) to its provenance."""
    folder = Path(folder)
    paths = []
    for role in run.config.evolved:
        record = load_genome_file(run.run_dir / "champions" / f"{role}.json")
        provenance = {**record.provenance, "command": command,
                      "generations": run.state.generation, "seed": run.config.seed}
        if wall_time_s is not None:
            provenance["wall_time_s"] = round(wall_time_s, 1)
        record = dataclasses.replace(record, provenance=provenance)
        name = f"{run.config.name}-seed{run.config.seed}-{role}.json"
        paths.append(save_genome_file(record, folder / name))
    return paths
