"""Per-generation statistics: one JSON object per generation, written as JSON lines."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any


def spread(values: Sequence[float]) -> dict[str, float]:
    """best, mean, standard deviation (population) and worst of a list of numbers."""
    if not values:
        return {"best": 0.0, "mean": 0.0, "std": 0.0, "worst": 0.0}
    mean = math.fsum(values) / len(values)
    variance = math.fsum((v - mean) ** 2 for v in values) / len(values)
    return {"best": max(values), "mean": mean, "std": math.sqrt(variance), "worst": min(values)}


def role_statistics(fitness: dict[int, float], terms: dict[int, dict[str, float]],
                    species: int, champion: int, champion_goals: int, champion_matches: int,
                    scoring_matches: int, matches: int) -> dict[str, Any]:
    """One role's line: primary fitness and every term, species, the champion and its goals."""
    names: list[str] = []
    for genome_terms in terms.values():
        names.extend(n for n in genome_terms if n not in names)
    return {
        "fitness": spread(list(fitness.values())),
        "terms": {name: spread([t.get(name, 0.0) for t in terms.values()]) for name in names},
        "species": species,
        "champion": {"key": champion, "fitness": fitness[champion], "goals": champion_goals,
                     "matches": champion_matches},
        "scoring_rate": scoring_matches / matches if matches else 0.0,
    }


def deterministic_part(line: dict[str, Any]) -> dict[str, Any]:
    """A statistics line without its wall-clock figures (for comparing runs)."""
    return {k: v for k, v in line.items() if k not in ("wall_time_s", "timings_s")}
