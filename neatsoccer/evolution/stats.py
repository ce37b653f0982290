"""Per-generation statistics: one JSON object per generation, written as JSON lines, and
read back as typed records (:class:`GenerationStats`)."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from neatsoccer.errors import NeatsoccerError

STATS_FILE = "statistics.jsonl"
"""A run directory's statistics file: one line per generation."""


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


# -- the lines as typed records, for their readers ----------------------------------------------
#
# The loop writes each generation's line as JSON; the readers (the console, the plots, the
# CLI) read it through these records, so that a misspelt key is an AttributeError at the
# reader, not a KeyError in a dict three rooms away. Keys a record does not name (added by a
# newer loop, or optional ones) are kept in ``extra``, so to_json(from_json(line)) == line.


def _split(data: Mapping[str, Any], named: tuple[str, ...]) -> dict[str, Any]:
    return {k: v for k, v in data.items() if k not in named}


@dataclass(frozen=True)
class Spread:
    """best, mean, standard deviation (population) and worst of a population's values."""

    best: float
    mean: float
    std: float
    worst: float

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Spread:
        return cls(data["best"], data["mean"], data["std"], data["worst"])

    def to_json(self) -> dict[str, float]:
        return {"best": self.best, "mean": self.mean, "std": self.std, "worst": self.worst}


@dataclass(frozen=True)
class Rejudged:
    """A crowned champion's record over its extra (re-judging) matches."""

    goals_for: int
    matches: int
    extra: Mapping[str, Any] = field(default_factory=dict)
    """The rest of the record (goals against, fitness, the candidates...)."""

    _NAMED = ("goals_for", "matches")

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Rejudged:
        return cls(data["goals_for"], data["matches"], _split(data, cls._NAMED))

    def to_json(self) -> dict[str, Any]:
        return {"goals_for": self.goals_for, "matches": self.matches, **self.extra}


@dataclass(frozen=True)
class ChampionStats:
    """A role's champion of the generation: its genome key, fitness, and goals in its
    matches."""

    key: int
    fitness: float
    goals: int
    matches: int
    rejudged: Rejudged | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)

    _NAMED = ("key", "fitness", "goals", "matches", "rejudged")

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> ChampionStats:
        rejudged = data.get("rejudged")
        return cls(data["key"], data["fitness"], data["goals"], data["matches"],
                   None if rejudged is None else Rejudged.from_json(rejudged),
                   _split(data, cls._NAMED))

    def to_json(self) -> dict[str, Any]:
        found: dict[str, Any] = {"key": self.key, "fitness": self.fitness, "goals": self.goals,
                                 "matches": self.matches}
        if self.rejudged is not None:
            found["rejudged"] = self.rejudged.to_json()
        return {**found, **self.extra}


@dataclass(frozen=True)
class RoleStats:
    """One role's part of a generation's line (see :func:`role_statistics`)."""

    fitness: Spread
    """The primary fitness over the population."""
    terms: Mapping[str, Spread]
    """Every fitness term over the population, by name."""
    species: int
    champion: ChampionStats
    scoring_rate: float
    """Of the role's matches, the fraction with a goal for it."""
    extra: Mapping[str, Any] = field(default_factory=dict)

    _NAMED = ("fitness", "terms", "species", "champion", "scoring_rate")

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> RoleStats:
        return cls(Spread.from_json(data["fitness"]),
                   {name: Spread.from_json(s) for name, s in data["terms"].items()},
                   data["species"], ChampionStats.from_json(data["champion"]),
                   data["scoring_rate"], _split(data, cls._NAMED))

    def to_json(self) -> dict[str, Any]:
        return {"fitness": self.fitness.to_json(),
                "terms": {name: s.to_json() for name, s in self.terms.items()},
                "species": self.species, "champion": self.champion.to_json(),
                "scoring_rate": self.scoring_rate, **self.extra}


@dataclass(frozen=True)
class GenerationStats:
    """One generation's statistics line (one JSON object of ``statistics.jsonl``)."""

    generation: int
    """0-based."""
    goalie: str
    """The scripted goalie's mode(s) this generation."""
    roles: Mapping[str, RoleStats]
    wall_time_s: float
    """Seconds the generation took (not deterministic; see :func:`deterministic_part`)."""
    evaluations: int | None = None
    """Matches played."""
    ticks: int | None = None
    """Control ticks played."""
    timings_s: Mapping[str, float] | None = None
    """Seconds by part of the generation."""
    stopped_early: bool | None = None
    """Whether the run stopped on a plateau after this generation (None: the line does not
    say, as a line that did not stop does not)."""
    extra: Mapping[str, Any] = field(default_factory=dict)
    """Keys this record does not name, as the line has them."""

    _NAMED = ("generation", "goalie", "roles", "wall_time_s", "evaluations", "ticks",
              "timings_s", "stopped_early")

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> GenerationStats:
        return cls(data["generation"], data["goalie"],
                   {role: RoleStats.from_json(r) for role, r in data["roles"].items()},
                   data["wall_time_s"], data.get("evaluations"), data.get("ticks"),
                   data.get("timings_s"), data.get("stopped_early"),
                   _split(data, cls._NAMED))

    def to_json(self) -> dict[str, Any]:
        found: dict[str, Any] = {"generation": self.generation, "goalie": self.goalie}
        for name in ("evaluations", "ticks"):
            if getattr(self, name) is not None:
                found[name] = getattr(self, name)
        found["roles"] = {role: r.to_json() for role, r in self.roles.items()}
        if self.timings_s is not None:
            found["timings_s"] = dict(self.timings_s)
        found["wall_time_s"] = self.wall_time_s
        if self.stopped_early is not None:
            found["stopped_early"] = self.stopped_early
        return {**found, **self.extra}


def read_statistics(run_dir: str | Path) -> list[GenerationStats]:
    """A run's statistics lines, as records, in order."""
    path = Path(run_dir) / STATS_FILE
    try:
        lines = path.read_text().splitlines()
    except FileNotFoundError:
        raise NeatsoccerError(f"{run_dir}: no statistics.jsonl (not a run directory, or no "
                              "generation finished yet)") from None
    try:
        return [GenerationStats.from_json(json.loads(line)) for line in lines if line.strip()]
    except json.JSONDecodeError as exc:
        raise NeatsoccerError(f"{path}: not JSON lines ({exc})") from None
    except (KeyError, TypeError, AttributeError) as exc:
        raise NeatsoccerError(f"{path}: not a statistics file (a line lacks {exc})") from None
