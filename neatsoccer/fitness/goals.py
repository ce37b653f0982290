"""Goals: the per-trial goal record of a robot, and the ``goal_only`` fitness module.

A goal "for" a robot is any goal in the goal it attacks, whoever put the ball there (an own
goal by an opponent counts, as it does on the scoreboard); a goal "against" is any goal in the
goal it defends. The goal event's ``tick`` is the control tick in which the ball crossed the
line (0-based), so the ball is over it in state ``tick + 1``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from neatsoccer.fitness.module import ConfigLocation, FitnessModule, FitnessResult, weighted
from neatsoccer.fitness.signals import defends, require_robot
from neatsoccer.fitness.trace import Trace


@dataclass(frozen=True)
class GoalRecord:
    """A robot's goals in one trial, or totals over trials (see :func:`total_goals`)."""

    goals_for: int
    goals_against: int
    first_goal_tick: int | None
    """Control tick of the first goal for the robot; None if it scored none. Over several
    trials: the earliest."""
    ticks: int
    """Control ticks played (summed over trials)."""
    trials: int = 1

    def to_dict(self) -> dict[str, int | None]:
        return {"goals_for": self.goals_for, "goals_against": self.goals_against,
                "first_goal_tick": self.first_goal_tick, "ticks": self.ticks,
                "trials": self.trials}


def goal_record(trace: Trace, robot: str) -> GoalRecord:
    """The goals for and against ``robot`` in one trial, and when it first scored."""
    require_robot(trace, robot, "goal_record")
    return GoalRecord(
        goals_for=trace.goals_for(robot),
        goals_against=trace.goals_against(robot),
        first_goal_tick=trace.first_goal_tick(trace.attacks[robot]),
        ticks=trace.ticks,
    )


def total_goals(records: Sequence[GoalRecord]) -> GoalRecord:
    """Sum goal records over trials (the earliest first goal)."""
    if not records:
        raise ValueError("total_goals() needs at least one GoalRecord")
    firsts = [r.first_goal_tick for r in records if r.first_goal_tick is not None]
    return GoalRecord(
        goals_for=sum(r.goals_for for r in records),
        goals_against=sum(r.goals_against for r in records),
        first_goal_tick=min(firsts) if firsts else None,
        ticks=sum(r.ticks for r in records),
        trials=sum(r.trials for r in records),
    )


GOAL_ONLY_WEIGHTS: dict[str, float] = {
    "goals_scored": 1.0,
    "goals_conceded": 1.0,
    "early_goal": 0.5,
}
"""``goals_scored``: per goal for. ``goals_conceded``: per goal against (the term is negative).
``early_goal``: the bonus for scoring at once; below one goal's worth, so that no earliness
outweighs a second goal."""


def early_fraction(first_goal_tick: int | None, allowed_ticks: int) -> float:
    """The fraction of the trial left after the first goal: ``(allowed - (tick + 1)) / allowed``,
    in [0, 1); 0 without a goal. ``allowed_ticks`` is the trial's length (``Trace.max_ticks``),
    not the ticks played, since a trial may stop at the goal."""
    if first_goal_tick is None or allowed_ticks <= 0:
        return 0.0
    left = allowed_ticks - (first_goal_tick + 1)
    return min(1.0, max(0.0, left / allowed_ticks))


def _goal_only(trace: Trace, robot: str, params: Mapping[str, float]) -> FitnessResult:
    require_robot(trace, robot, "goal_only")
    scored = trace.goals_for(robot)
    conceded = len(trace.goals_in(defends(trace, robot)))
    early = early_fraction(trace.first_goal_tick(trace.attacks[robot]), trace.allowed_ticks)
    return weighted({
        "goals_scored": params["goals_scored"] * scored,
        "goals_conceded": -params["goals_conceded"] * conceded,
        "early_goal": params["early_goal"] * early,
    })


def _check(params: Mapping[str, float], where: ConfigLocation) -> None:
    for name in GOAL_ONLY_WEIGHTS:
        if params[name] < 0 or math.isnan(params[name]):
            raise where.error(name, params[name],
                              "must be >= 0 (goals_conceded is subtracted; a negative weight "
                              "would reward the opposite)")


goal_only = FitnessModule(
    name="goal_only",
    function=_goal_only,
    weights=GOAL_ONLY_WEIGHTS,
    check=_check,
    description="goals scored minus goals conceded, plus a bonus for scoring early",
)
