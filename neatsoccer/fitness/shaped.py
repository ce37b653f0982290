"""Shaped fitness after seed 001 (Mataric's shaped reinforcement, extended to soccer):
a heterogeneous event reward ``R_E`` plus progress estimators ``R_i``, combined as

    fitness = u * R_E + sum_i w_i * R_i,   with u, w_i >= 0 and u + sum_i w_i = 1,

where ``u`` is the weight ``events`` and the ``w_i`` are ``goal_side``, ``behind_ball`` and
``ball_handling``. The sum-to-one rule is checked when the config loads (a SpecError otherwise).
The seed asks for u, w_i > 0; a weight of 0 is allowed here, to switch a part off.

**Event reward** ``R_E``: the sum of each event's reward (a setting) over the trial. Each event
kind is its own term, already multiplied by ``u``:

- ``goal_scored`` / ``goal_conceded``: each goal in the goal the robot attacks / defends, whoever
  scored it (team credit, the seed's ``E_gs``); rewards ``goal_scored_reward`` (>= 0) and
  ``goal_conceded_reward`` (<= 0).
- ``possession_gained`` / ``possession_lost``: **possession** at a state belongs to the robot
  whose gripper breakbeam is broken, else to the robot nearest the ball if its centre is within
  ``possession_radius`` metres of the ball's, else to nobody; and it *carries over* the states
  when nobody is near (a kicked ball still "belongs" to its kicker). Gained: the robot becomes
  the holder and was not the previous one (the first to reach the ball gains it too). Lost: an
  opponent (a robot attacking the other goal) becomes the holder after the robot. Regaining a
  ball one pushed ahead therefore earns nothing: someone else must have had it in between.
- ``ball_out``: a walled field has no touch line, so "out of play" is the ball **pinned**: its
  centre within ``wall_margin`` metres of a side wall or of an end wall beside the goal mouth
  (corners included) for ``out_ticks`` consecutive states. One event per such stretch, charged
  to the robot that held the ball (with carry-over) when the stretch began. Reward
  ``ball_out_reward`` (<= 0), the seed's ``ob``.

**Progress estimators**, each a per-tick value in [-1, 1] averaged over the trial's ticks, so
that a whole trial of progress weighs about as much as one event (the seed sums over ticks;
dividing by ``T`` keeps the two commensurate and independent of the trial's length):

- ``goal_side`` (positional correctness, defensive): how squarely the robot stands between the
  ball and the goal it defends, ``-cos`` of the angle goal-robot-ball at state ``t + 1``: +1 on
  the line from its goal to the ball, -1 behind the ball or behind its own goal. 0 in a world
  without that goal.
- ``behind_ball`` (positional correctness, offensive): how squarely the ball lies between the
  robot and the goal it attacks, ``-cos`` of the angle target-ball-robot: +1 with the robot
  right behind the ball, lined up to push it at the goal; -1 with the robot between ball and
  goal.
- ``ball_handling`` (ball-handling efficiency): on ticks that start with the robot in (current,
  not carried-over) possession, +1 if the ball ends the tick nearer the target goal by more than
  ``min_progress`` metres, -1 if farther by more than that, else 0; 0 on other ticks.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from neatsoccer.fitness.module import ConfigLocation, FitnessModule, FitnessResult, weighted
from neatsoccer.fitness.signals import (
    ball_goal_distance,
    ball_holder,
    betweenness,
    decreased,
    defends,
    increased,
    last_holder,
    opponents,
    require_robot,
    runs_reaching,
    wall_pinned,
)
from neatsoccer.fitness.trace import Trace

SHAPED_WEIGHTS: dict[str, float] = {
    "events": 0.5,
    "goal_side": 0.15,
    "behind_ball": 0.15,
    "ball_handling": 0.2,
}
"""``events`` is u; the others are the w_i. They must sum to 1."""

SHAPED_SETTINGS: dict[str, float] = {
    "goal_scored_reward": 1.0,
    "goal_conceded_reward": -1.0,
    "possession_gained_reward": 0.2,
    "possession_lost_reward": -0.2,
    "ball_out_reward": -0.1,
    "possession_radius": 0.4,
    # Metres, robot centre to ball centre: half a robot (0.22) + the ball (0.1) + 8 cm.
    "wall_margin": 0.15,
    # Metres from the wall to the ball's centre: the ball (0.1) + 5 cm.
    "out_ticks": 10.0,
    # Control ticks: 1 s at the study's 0.1 s tick.
    "min_progress": 0.002,
    # Metres per tick.
}

EVENT_TERMS: tuple[str, ...] = (
    "goal_scored", "goal_conceded", "possession_gained", "possession_lost", "ball_out")
ESTIMATOR_TERMS: tuple[str, ...] = ("goal_side", "behind_ball", "ball_handling")
SUM_TOLERANCE = 1e-6


def event_counts(trace: Trace, robot: str, params: Mapping[str, float]) -> dict[str, int]:
    """How many times each event of ``R_E`` happened to ``robot`` in this trial."""
    me = trace.index(robot)
    rivals = {trace.index(r) for r in opponents(trace, robot)}
    holder = last_holder(ball_holder(trace, params["possession_radius"]))
    before, after = holder[:-1], holder[1:]
    gained = int(np.sum((after == me) & (before != me)))
    lost = int(np.sum((before == me) & np.isin(after, list(rivals))))
    out_ticks = int(params["out_ticks"])
    pinned = wall_pinned(trace, params["wall_margin"])
    # States 1..T: a ball resting against a wall at the start is nobody's doing.
    ends = [i + 1 for i in runs_reaching(pinned[1:], out_ticks)]
    ball_out = sum(1 for end in ends if holder[end - out_ticks + 1] == me)
    return {
        "goal_scored": trace.goals_for(robot),
        "goal_conceded": len(trace.goals_in(defends(trace, robot))),
        "possession_gained": gained,
        "possession_lost": lost,
        "ball_out": ball_out,
    }


def progress_estimates(trace: Trace, robot: str, params: Mapping[str, float]
                       ) -> dict[str, float]:
    """Each progress estimator ``R_i``: its per-tick value averaged over the trial's ticks."""
    ticks = trace.ticks
    if ticks == 0:
        return dict.fromkeys(ESTIMATOR_TERMS, 0.0)
    pose = trace.pose(robot)[1:, :2]
    ball = trace.ball[1:, :2]
    goals = trace.geometry.goals
    estimates = dict.fromkeys(ESTIMATOR_TERMS, 0.0)
    own = goals.get(defends(trace, robot))
    if own is not None:
        goal = np.tile(np.asarray(own.centre, dtype=float), (ticks, 1))
        estimates["goal_side"] = float(np.mean(betweenness(goal, pose, ball)))
    target = goals.get(trace.attacks[robot])
    if target is not None:
        goal = np.tile(np.asarray(target.centre, dtype=float), (ticks, 1))
        estimates["behind_ball"] = float(np.mean(betweenness(goal, ball, pose)))
        holding = ball_holder(trace, params["possession_radius"])[:-1] == trace.index(robot)
        distance = ball_goal_distance(trace, target.side)
        step = params["min_progress"]
        value = decreased(distance, step).astype(float) - increased(distance, step)
        estimates["ball_handling"] = float(np.mean(np.where(holding, value, 0.0)))
    return estimates


def _shaped(trace: Trace, robot: str, params: Mapping[str, float]) -> FitnessResult:
    require_robot(trace, robot, "shaped")
    u = params["events"]
    counts = event_counts(trace, robot, params)
    terms = {name: u * params[f"{name}_reward"] * counts[name] for name in EVENT_TERMS}
    for name, value in progress_estimates(trace, robot, params).items():
        terms[name] = params[name] * value
    return weighted(terms)


_SIGNS = {
    "goal_scored_reward": (1, "a goal scored must not be punished"),
    "possession_gained_reward": (1, "gaining the ball must not be punished"),
    "goal_conceded_reward": (-1, "a goal conceded must not be rewarded"),
    "possession_lost_reward": (-1, "losing the ball must not be rewarded"),
    "ball_out_reward": (-1, "putting the ball out of play must not be rewarded"),
}


def _check(params: Mapping[str, float], where: ConfigLocation) -> None:
    for name in SHAPED_WEIGHTS:
        if params[name] < 0:
            raise where.error(name, params[name], "must be >= 0")
    total = math.fsum(params[name] for name in SHAPED_WEIGHTS)
    if abs(total - 1.0) > SUM_TOLERANCE:
        shown = {name: params[name] for name in SHAPED_WEIGHTS}
        raise where.error(
            "weights", shown,
            f"u + sum(w) must be 1 (seed 001): events (u) + goal_side + behind_ball + "
            f"ball_handling sum to {total:.6g}; weights you leave out keep their defaults "
            f"{SHAPED_WEIGHTS}")
    for name, (sign, why) in _SIGNS.items():
        if params[name] * sign < 0:
            raise where.error(name, params[name],
                              f"must be {'>=' if sign > 0 else '<='} 0: {why}")
    if params["possession_radius"] <= 0:
        raise where.error("possession_radius", params["possession_radius"],
                          "must be > 0 metres")
    if params["wall_margin"] < 0:
        raise where.error("wall_margin", params["wall_margin"], "must be >= 0 metres")
    out_ticks = params["out_ticks"]
    if out_ticks < 1 or out_ticks != int(out_ticks):
        raise where.error("out_ticks", out_ticks, "must be a whole number of ticks >= 1")
    if params["min_progress"] < 0:
        raise where.error("min_progress", params["min_progress"], "must be >= 0 metres")


shaped = FitnessModule(
    name="shaped",
    function=_shaped,
    weights=SHAPED_WEIGHTS,
    settings=SHAPED_SETTINGS,
    check=_check,
    description="seed 001: u * event reward + sum of w_i * progress estimators, u + sum(w) = 1",
)
