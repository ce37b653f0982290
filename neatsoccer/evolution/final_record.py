"""The final selection's record (a run directory's ``final.json``) as typed records.

The loop builds a :class:`FinalSelection` and writes its JSON; readers (the console, the
learning-curve benchmark) read it back through :meth:`FinalSelection.from_json`, so a misspelt
field is an AttributeError where it is read. See
:class:`~neatsoccer.evolution.experiment.FinalSelectionConfig` for what the selection does.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

FINAL_FILE = "final.json"
"""A run directory's record of its final selection."""


@dataclass
class ConditionTally:
    """A candidate's validation matches in one training condition."""

    matches: int = 0
    scored_in: int = 0
    """Matches in which the candidate's role scored."""
    conceded_in: int = 0
    """Matches with a goal against it."""

    def to_json(self) -> dict[str, int]:
        return {"matches": self.matches, "scored_in": self.scored_in,
                "conceded_in": self.conceded_in}


@dataclass
class FinalCandidate:
    """One candidate (a champion of one of the last generations) and its validation record."""

    key: int
    generation: int
    """The generation it was crowned in (0-based)."""
    matches: int = 0
    goals_for: int = 0
    goals_against: int = 0
    conditions: dict[str, ConditionTally] = field(default_factory=dict)
    """By condition label, in the order first played."""

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> FinalCandidate:
        return cls(data["key"], data["generation"], data["matches"], data["goals_for"],
                   data["goals_against"],
                   {label: ConditionTally(**c) for label, c in data["conditions"].items()})

    def to_json(self) -> dict[str, Any]:
        return {"key": self.key, "generation": self.generation, "matches": self.matches,
                "goals_for": self.goals_for, "goals_against": self.goals_against,
                "conditions": {label: c.to_json() for label, c in self.conditions.items()}}


@dataclass(frozen=True)
class FinalRole:
    """One role's selection: the candidates, the one chosen, and the opponent they met."""

    chosen: int
    """The chosen candidate's genome key."""
    generation: int
    against: Mapping[str, Any] | None
    """The other role's genome they played (role, key, generation), if it is evolved."""
    candidates: tuple[FinalCandidate, ...]

    @property
    def chosen_candidate(self) -> FinalCandidate:
        return next(c for c in self.candidates if c.key == self.chosen)

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> FinalRole:
        return cls(data["chosen"], data["generation"], data["against"],
                   tuple(FinalCandidate.from_json(c) for c in data["candidates"]))

    def to_json(self) -> dict[str, Any]:
        return {"chosen": self.chosen, "generation": self.generation,
                "against": None if self.against is None else dict(self.against),
                "candidates": [c.to_json() for c in self.candidates]}


@dataclass(frozen=True)
class FinalSelection:
    """A run's final selection: per role what was chosen, matches played, seconds taken."""

    trials_per_condition: int
    roles: Mapping[str, FinalRole]
    """Defender first (it is chosen first), then the player."""
    matches: int
    wall_time_s: float
    ticks: int | None = None
    """Control ticks played (None: a record written before they were counted)."""

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> FinalSelection:
        return cls(data["trials_per_condition"],
                   {role: FinalRole.from_json(r) for role, r in data["roles"].items()},
                   data["matches"], data["wall_time_s"], data.get("ticks"))

    def to_json(self) -> dict[str, Any]:
        found = {"trials_per_condition": self.trials_per_condition,
                 "roles": {role: r.to_json() for role, r in self.roles.items()},
                 "matches": self.matches, "wall_time_s": self.wall_time_s}
        if self.ticks is not None:
            found["ticks"] = self.ticks
        return found
