"""The study's composite fitness functions (seed 004, Fig. 3): ``player_composite`` and
``defender_composite``.

Each line of Fig. 3 becomes one term, evaluated every control tick and summed over the trial's
ticks (and, by :func:`~neatsoccer.fitness.module.aggregate`, over its trials). A term's value is
its weight times the number of ticks on which its condition held. The figure's
``baseScore = 1.0`` is folded into the weights, whose defaults are the figure's multipliers.

Per tick ``t`` (``T`` ticks, see :mod:`neatsoccer.fitness.signals` for the time axis):

============================  ====================================================  ==== ====
term                          condition at tick ``t``                               play def
============================  ====================================================  ==== ====
``ball_middle``               ball blob seen with ``|x| <= middle_half_width``       2    2
``ball_left``                 ball blob seen with ``x < -middle_half_width``         1    1
``ball_right``                ball blob seen with ``x > middle_half_width``          1    1
``ball_in_gripper``           breakbeam broken at state ``t``                        3    4
``closer_to_ball``            robot-ball distance fell by > ``min_progress``         3    3
``ball_closer_to_goal``       ball-to-target-goal distance fell by > min_progress    6    6
``goal_area_large``           target goal's blob area > large threshold              4    -
``goal_area_small``           otherwise, area > small threshold                      2    -
``goal_in_sight``             target goal's blob seen (area >= goal_sight_threshold) -    6
``closer_to_goal``            robot-to-target-goal distance fell by > min_progress   -    3
``goals_scored``              per goal in the target goal (not per tick)             0    0
``goals_conceded``            minus one per goal in the robot's own goal             0    0
``ball_farther_from_goal``    minus one when ball-to-target-goal distance rose by    0    0
                              > min_progress, before the trial's first goal
``clear_shots``               per kick that sent the ball at the target mouth, its   0    -
                              line clear of every opponent by ``shot_clearance``
``wild_kicks``                minus one per kick that hit the ball and did not send  0    -
                              it at the target mouth
``first_to_ball``             one if the robot reached the ball before any other     0    -
                              robot (not per tick)
============================  ====================================================  ==== ====

The last six terms are not in Fig. 3 and are off by default. The goal terms reward the goal
itself (the study scored only behaviour on the way to one). ``ball_farther_from_goal`` closes a
loophole of Fig. 3: ``ball_closer_to_goal`` pays for every tick the ball moves toward the goal
and charges nothing for ticks it moves away, so a robot that rocks the ball to and fro in front
of the goal earns it without ever scoring. With equal weights the two together pay for the net
progress only, up to the trial's first goal: the new term stops there (after it the ball rolls
about in the net, whose back is farther from the mouth than the line is), while Fig. 3's term
goes on counting as the figure has it. ``clear_shots`` (player only) pays for the shot rather
than its outcome (:func:`~neatsoccer.fitness.signals.clear_shots`): a goalie that keeps in line
with the ball is beaten by kicking early past its side, which a goal term rewards only when it
comes off. ``wild_kicks`` (player only) charges for the other kicks, wide, sideways or back
(:func:`~neatsoccer.fitness.signals.wild_kicks`): an evolved player's missed trials mostly end
with such a kick (``benchmarks/shots.py``). ``first_to_ball`` (player only) pays for reaching
the ball before any other robot (:func:`~neatsoccer.fitness.signals.first_to_ball`): players
that beat the tracking goalie lose the ball to the defender on the wider phase-2 field, most
without ever touching it (``benchmarks/shots.py --defender``).

The *target goal* is the goal the robot attacks (``trace.attacks``): blue for the player,
purple for the defender. Camera terms read the robot's own blobs (``trace.blobs[robot]``); a
trace without them is a FitnessError. A robot without a gripper never breaks its breakbeam, so
``ball_in_gripper`` never fires: the figure's "excluded if gripper doesn't exist".

Quirks of Fig. 3 (seeds/README.md) and how they are resolved:

1. **Assignment instead of sum.** Every line reads ``score = baseScore * k``, which would keep
   only the last line that fired. The evident intent is ``score += baseScore * k`` per tick, so
   every term that fires adds its weight, and the trial's fitness is the sum over ticks.
2. **Unreachable branch.** ``if goal area > 10 ... else if goal area > 100`` can never reach
   the second branch. The larger threshold is tested first: ``goal_area_large`` fires above
   ``goal_area_large_threshold``, else ``goal_area_small`` above ``goal_area_small_threshold``;
   at most one fires per tick. A config whose small threshold is not below its large one is
   rejected when it loads. The thresholds were Pyrobot pixel counts; they are area fractions
   here, converted with the assumed 60 x 40 = 2400 pixel Pyrobot camera
   (:data:`~neatsoccer.fitness.signals.PYROBOT_IMAGE_PIXELS`): 10/2400 and 100/2400.
3. **Unbounded ratio.** The study's camera inputs carry "the ratio of the field's width to the
   ball-to-robot distance", which grows without bound near the ball. Fig. 3 itself scores the
   ball's position in the image flatly, and so do these modules by default. The bounded form,
   ``field_width / max(distance, proximity_floor)`` (:func:`~neatsoccer.fitness.signals.
   ball_proximity`), is offered as an option: with ``ball_view_proximity = p`` in [0, 1] each
   ball-in-camera term is scaled per tick by ``(1 - p) + p * min(1, proximity_floor /
   distance)``, i.e. the ratio divided by its cap, so a seen ball is worth more the nearer it is
   and never more than its weight.
4. **Selection on noise.** Not a formula quirk: 3 trials per genome make a "60% scoring" claim
   mostly noise. Nothing here averages it away; judge champions on many held-out trials.

Two readings the figure leaves open: "robot is closer to the ball" (player) and "ball is closer
to robot" (defender) are both the robot-ball distance falling, whoever moved; and the
defender's "robot is closer to the goal" is its *target* goal, the one every other line of
Fig. 3b refers to.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from neatsoccer.fitness.module import ConfigLocation, FitnessError, FitnessModule, FitnessResult
from neatsoccer.fitness.module import weighted as weighted_result
from neatsoccer.fitness.signals import (
    PYROBOT_IMAGE_PIXELS,
    ball_goal_distance,
    ball_regions,
    camera_rows,
    clear_shots,
    decreased,
    first_to_ball,
    increased,
    normalised_proximity,
    require_robot,
    robot_goal_distance,
    seen_area,
    wild_kicks,
)
from neatsoccer.fitness.trace import Trace

PLAYER_WEIGHTS: dict[str, float] = {
    "ball_middle": 2.0,
    "ball_left": 1.0,
    "ball_right": 1.0,
    "ball_in_gripper": 3.0,
    "closer_to_ball": 3.0,
    "ball_closer_to_goal": 6.0,
    "goal_area_large": 4.0,
    "goal_area_small": 2.0,
    "goals_scored": 0.0,
    "goals_conceded": 0.0,
    "ball_farther_from_goal": 0.0,
    "clear_shots": 0.0,
    "wild_kicks": 0.0,
    "first_to_ball": 0.0,
}
"""Fig. 3a's multipliers, per tick; then six terms that Fig. 3 does not have (0 by default):
``goals_scored`` per goal in the goal the robot attacks, ``goals_conceded`` (a penalty) per goal
in the one it defends, ``ball_farther_from_goal`` (a penalty) per tick the ball moved away from
the goal the robot attacks, ``clear_shots`` per kick at the mouth clear of the opponents, and
``wild_kicks`` (a penalty) per kick that hit the ball but not at the mouth, and
``first_to_ball`` once if the robot reached the ball before any other robot."""

DEFENDER_WEIGHTS: dict[str, float] = {
    "ball_middle": 2.0,
    "ball_left": 1.0,
    "ball_right": 1.0,
    "closer_to_ball": 3.0,
    "ball_closer_to_goal": 6.0,
    "ball_in_gripper": 4.0,
    "goal_in_sight": 6.0,
    "closer_to_goal": 3.0,
    "goals_scored": 0.0,
    "goals_conceded": 0.0,
    "ball_farther_from_goal": 0.0,
}
"""Fig. 3b's multipliers, per tick; then the first three extra terms, as for the player."""

COMMON_SETTINGS: dict[str, float] = {
    "middle_half_width": 1.0 / 3.0,
    # Image thirds: the study's four camera inputs were left, middle, right or none.
    "min_progress": 0.002,
    # Metres per tick; a robot at 0.7 m/s covers 0.07 m a tick.
    "ball_view_proximity": 0.0,
    "proximity_floor": 0.3,
    # Metres: about a robot's half-length plus the ball's radius.
}

PLAYER_SETTINGS: dict[str, float] = {
    **COMMON_SETTINGS,
    "goal_area_small_threshold": 10.0 / PYROBOT_IMAGE_PIXELS,
    "goal_area_large_threshold": 100.0 / PYROBOT_IMAGE_PIXELS,
    "shot_clearance": 0.32,
    # Metres: a robot's half-length plus the ball's radius.
}
"""Settings: ``middle_half_width`` (blob x, image half-widths), ``min_progress`` (metres per
tick), ``ball_view_proximity`` (0..1), ``proximity_floor`` (metres), goal-area thresholds
(fractions of the image), ``shot_clearance`` (metres between a clear shot's line and an
opponent's centre)."""

DEFENDER_SETTINGS: dict[str, float] = {
    **COMMON_SETTINGS,
    "goal_sight_threshold": 0.0,
}
"""As the player's, with ``goal_sight_threshold`` (fraction of the image) instead of the
goal-area thresholds: the goal is in sight when its blob is seen with at least this area."""


def _player(trace: Trace, robot: str, params: Mapping[str, float]) -> FitnessResult:
    counts = _common_counts(trace, robot, params, "player_composite")
    area = seen_area(_goal_rows(trace, robot, "player_composite"))
    large = area > params["goal_area_large_threshold"]
    small = ~large & (area > params["goal_area_small_threshold"])
    counts["goal_area_large"] = float(large.sum())
    counts["goal_area_small"] = float(small.sum())
    counts["clear_shots"] = float(clear_shots(trace, robot, params["shot_clearance"]))
    counts["wild_kicks"] = -float(wild_kicks(trace, robot))
    counts["first_to_ball"] = 1.0 if first_to_ball(trace) == robot else 0.0
    return _weigh(counts, params, PLAYER_WEIGHTS)


def _defender(trace: Trace, robot: str, params: Mapping[str, float]) -> FitnessResult:
    counts = _common_counts(trace, robot, params, "defender_composite")
    rows = _goal_rows(trace, robot, "defender_composite")
    in_sight = (rows[:, 0] > 0.5) & (rows[:, 5] >= params["goal_sight_threshold"])
    counts["goal_in_sight"] = float(in_sight.sum())
    target = trace.attacks[robot]
    counts["closer_to_goal"] = float(
        decreased(robot_goal_distance(trace, robot, target), params["min_progress"]).sum())
    return _weigh(counts, params, DEFENDER_WEIGHTS)


def _common_counts(trace: Trace, robot: str, params: Mapping[str, float],
                   module: str) -> dict[str, float]:
    require_robot(trace, robot, module)
    ticks = trace.ticks
    ball_rows = camera_rows(trace, robot, trace.ball_colour, module, "the ball")
    middle, left, right = ball_regions(ball_rows, params["middle_half_width"])
    distance = trace.ball_distance(robot)
    p = params["ball_view_proximity"]
    scale = (1.0 - p) + p * normalised_proximity(distance[:ticks], params["proximity_floor"])
    min_progress = params["min_progress"]
    beam = trace.breakbeam[:ticks, trace.index(robot)].astype(bool)
    ball_goal = ball_goal_distance(trace, _target_side(trace, robot, module))
    retreats = increased(ball_goal, min_progress)[:_in_play(trace)]
    return {
        "ball_middle": float(np.sum(scale * middle)),
        "ball_left": float(np.sum(scale * left)),
        "ball_right": float(np.sum(scale * right)),
        "ball_in_gripper": float(beam.sum()),
        "closer_to_ball": float(decreased(distance, min_progress).sum()),
        "ball_closer_to_goal": float(decreased(ball_goal, min_progress).sum()),
        "ball_farther_from_goal": -float(retreats.sum()),
        "goals_scored": float(trace.goals_for(robot)),
        "goals_conceded": -float(trace.goals_against(robot)),
    }


def _in_play(trace: Trace) -> int:
    """Ticks before the trial's first goal (in either goal): after it the ball only rolls
    about in the net, which is no retreat from the goal."""
    ticks = [e.tick for e in trace.events if e.kind == "goal"]
    return min(ticks) if ticks else trace.ticks


def _target_side(trace: Trace, robot: str, module: str) -> str:
    side = trace.attacks[robot]
    if side not in trace.geometry.goals:
        raise FitnessError(f"fitness module {module!r}: robot {robot!r} attacks the {side} goal, "
                           f"but world {trace.world_id} has goals only on "
                           f"{sorted(trace.geometry.goals)}")
    return side


def _goal_rows(trace: Trace, robot: str, module: str) -> np.ndarray:
    goal = trace.geometry.goal(_target_side(trace, robot, module))
    return camera_rows(trace, robot, goal.colour, module, f"the {goal.side} goal it attacks")


def _weigh(counts: Mapping[str, float], params: Mapping[str, float],
           weights: Mapping[str, float]) -> FitnessResult:
    return weighted_result({name: params[name] * counts[name] for name in weights})


def _check_common(params: Mapping[str, float], where: ConfigLocation) -> None:
    if not 0.0 < params["middle_half_width"] < 1.0:
        raise where.error("middle_half_width", params["middle_half_width"],
                          "must be between 0 and 1 (blob x runs from -1 to 1)")
    if params["min_progress"] < 0:
        raise where.error("min_progress", params["min_progress"], "must be >= 0 metres")
    if not 0.0 <= params["ball_view_proximity"] <= 1.0:
        raise where.error("ball_view_proximity", params["ball_view_proximity"],
                          "must be between 0 (flat, as Fig. 3) and 1 (scaled by proximity)")
    if params["proximity_floor"] <= 0:
        raise where.error("proximity_floor", params["proximity_floor"], "must be > 0 metres")
    for name in ("goals_scored", "goals_conceded", "ball_farther_from_goal"):
        if params[name] < 0:
            raise where.error(name, params[name], "must be >= 0 (goals_conceded and "
                                                  "ball_farther_from_goal are subtracted)")


def _check_player(params: Mapping[str, float], where: ConfigLocation) -> None:
    _check_common(params, where)
    for name in ("clear_shots", "shot_clearance", "first_to_ball"):
        if params[name] < 0:
            raise where.error(name, params[name], "must be >= 0")
    if params["wild_kicks"] < 0:
        raise where.error("wild_kicks", params["wild_kicks"], "must be >= 0 (it is subtracted)")
    small, large = params["goal_area_small_threshold"], params["goal_area_large_threshold"]
    if not 0.0 <= small < 1.0:
        raise where.error("goal_area_small_threshold", small,
                          "must be a fraction of the image, >= 0 and < 1")
    if not small < large <= 1.0:
        raise where.error(
            "goal_area_large_threshold", large,
            f"must be above goal_area_small_threshold ({small:.6g}) and at most 1: the larger "
            "threshold is tested first, so a small one at or above it could never fire")


def _check_defender(params: Mapping[str, float], where: ConfigLocation) -> None:
    _check_common(params, where)
    if not 0.0 <= params["goal_sight_threshold"] < 1.0:
        raise where.error("goal_sight_threshold", params["goal_sight_threshold"],
                          "must be a fraction of the image, >= 0 and < 1")


player_composite = FitnessModule(
    name="player_composite",
    function=_player,
    weights=PLAYER_WEIGHTS,
    settings=PLAYER_SETTINGS,
    check=_check_player,
    description="seed 004 Fig. 3a: ball in view, in the gripper, approached, moved toward the "
                "goal; goal area seen",
)

defender_composite = FitnessModule(
    name="defender_composite",
    function=_defender,
    weights=DEFENDER_WEIGHTS,
    settings=DEFENDER_SETTINGS,
    check=_check_defender,
    description="seed 004 Fig. 3b: ball in view, approached, in the gripper, moved toward the "
                "goal; goal in sight; robot nearer its target goal",
)
