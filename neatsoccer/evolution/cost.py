"""What an evolution run took: wall seconds and simulated control ticks, read from what its run
directory records (the statistics lines and the final selection's record)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evolution.final_record import FINAL_FILE, FinalSelection
from neatsoccer.evolution.stats import read_statistics


@dataclass(frozen=True)
class EvolutionCost:
    """A run's cost so far: its generations, then its final selection (if it made one)."""

    generations: int
    generations_wall_time_s: float
    """Seconds the generations took, champion re-judging included."""
    generations_ticks: int | None
    """Control ticks the generations played, re-judging included (None: a line lacks them)."""
    final_wall_time_s: float | None
    """Seconds of the final selection (None: the run made none)."""
    final_ticks: int | None
    """Control ticks of the final selection (None: none, or a record from before they were
    counted)."""

    @property
    def wall_time_s(self) -> float:
        """Seconds in all."""
        return self.generations_wall_time_s + (self.final_wall_time_s or 0.0)

    @property
    def ticks(self) -> int | None:
        """Control ticks in all, or None when a part that was played did not record them."""
        if self.generations_ticks is None:
            return None
        if self.final_wall_time_s is not None and self.final_ticks is None:
            return None
        return self.generations_ticks + (self.final_ticks or 0)


def evolution_cost(run_dir: str | Path) -> EvolutionCost:
    """The wall seconds and control ticks ``run_dir``'s run records for its generations and
    its final selection."""
    lines = read_statistics(run_dir)
    if not lines:
        raise NeatsoccerError(f"{run_dir}: the statistics file is empty")
    ticks = [line.ticks for line in lines]
    final_file = Path(run_dir) / FINAL_FILE
    final = FinalSelection.from_json(json.loads(final_file.read_text())) \
        if final_file.is_file() else None
    return EvolutionCost(
        len(lines), sum(line.wall_time_s for line in lines),
        None if None in ticks else sum(t for t in ticks if t is not None),
        final.wall_time_s if final else None, final.ticks if final else None)
