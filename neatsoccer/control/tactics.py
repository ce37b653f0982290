"""Seed 001's defensive tactics as scripted defenders (Kumari, "Collaborative and adversarial
learning for simulated RoboCup soccer", chapter 3), and the state features its progress
estimators read.

- ``block`` (3.2.3, "Blocking the Lanes of Shooting"): stand on Line1, the lane from the ball
  to the goal, facing the ball, deep or shallow by how far the ball is ("Proper Positions").
- ``pressure`` (3.2.6, "Pressurize"): the first defender challenges the ball from goal side,
  standing in the ball carrier's lane of shooting and pushing the ball back out along it,
  optionally toward the nearer flank ("pressurize towards Zone 1 (Flank side)").
- ``mark`` (3.2.5, "Delay", with its Marking skill): the first defender stands on Line1 at a
  short distance from the ball, goal side of the ball carrier, with ball and carrier within
  45 degrees of its heading, and clears the ball once it comes within reach.

They read the global view, as scripted controllers do, and play any world: opponents are the
robots that attack the goal this robot defends, whatever their number or names. The paper's
passes and teammate support (Support1, Stay Compact) need teammates to pass to; these are one
defender's tactics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from neatsoccer.control.protocol import Observation
from neatsoccer.control.steering import drive_to, push_ball, turn_to, wrap_angle
from neatsoccer.world.geometry import GoalGeometry
from neatsoccer.world.state import Action, RobotState, WorldView

CONTROL_MARGIN = 0.15
"""Metres between a robot's bumper and the ball's edge within which it has the ball ("ball
control")."""

POSITION_ANGLE = math.radians(45)
"""The paper's bound on theta1 and theta2 for a first defender in position (45 degrees)."""

Lane = Literal["shot", "near", "gap", "centre"]


@dataclass(frozen=True)
class DefenceFeatures:
    """What seed 001's progress estimators (section 3.5) read, for one defending robot.

    Metres and radians. Line1 is the lane of shooting: the segment from the ball to the point
    of the goal it threatens (see :func:`lane_target`).
    """

    ball_distance: float
    """d_ball: the robot's centre to the ball's."""
    ball_angle: float
    """theta1: between the robot's heading and the direction to the ball, 0 to pi."""
    carrier: str | None
    """The opponent with the ball (the nearest within ``CONTROL_MARGIN`` of it), if any."""
    carrier_distance: float | None
    carrier_angle: float | None
    """theta2: between the robot's heading and the direction to the carrier, 0 to pi."""
    opponent_distance: float | None
    """d_io: the robot's centre to the nearest opponent's (None without opponents)."""
    lane_offset: float
    """The robot's distance from Line1."""
    goal_side: bool
    """Whether the robot is between the ball and the goal along Line1."""
    goal_distance: float
    """The robot's centre to the lane's end on the goal line."""
    ball_goal_distance: float
    """The ball's centre to the lane's end: the paper's ball progress (smaller is worse)."""

    @property
    def angle_gap(self) -> float:
        """|theta1 - theta2| (0 without a carrier)."""
        return 0.0 if self.carrier_angle is None else abs(self.ball_angle - self.carrier_angle)

    @property
    def in_position(self) -> bool:
        """theta1 and theta2 both within 45 degrees: the estimators' "A" case (theta2 counts
        as within when nobody carries the ball)."""
        return self.ball_angle <= POSITION_ANGLE and (
            self.carrier_angle is None or self.carrier_angle <= POSITION_ANGLE)


def opponents(view: WorldView, robot: str) -> list[RobotState]:
    """The robots attacking the goal ``robot`` defends, in the view's order."""
    me = view.robots[robot]
    return [r for name, r in view.robots.items() if name != robot and r.attacks != me.attacks]


def ball_carrier(view: WorldView, robot: str) -> RobotState | None:
    """The opponent of ``robot`` that has the ball: the nearest to it within
    ``CONTROL_MARGIN`` metres of bumper to ball edge, or None."""
    ball, found, best = view.ball, None, math.inf
    for other in opponents(view, robot):
        gap = math.hypot(other.x - ball.x, other.y - ball.y) - other.length / 2 - ball.radius
        if gap <= CONTROL_MARGIN and gap < best:
            found, best = other, gap
    return found


def lane_target(view: WorldView, robot: str, lane: Lane = "centre") -> tuple[float, float]:
    """Where on its goal line the lane of shooting ends, for ``robot`` defending that goal.

    ``centre`` (the default): the middle of the mouth (the paper's Line1, drawn to the goal's
    centre). ``gap``: the middle of the wider gap that a goalie of this robot's team leaves in
    the mouth (the centre when it has none), where a striker aims; on trial scenarios (not the
    reported ones) it defended worse than the centre in ``phase2_wall_v1``. ``near``: the
    point of the mouth nearest the ball (straight down the field where a goal spans its end
    wall). ``shot``: where the ball would cross the goal line if driven on along the line
    from the opponent nearest it through the ball, the lane its shot would take (clamped to
    the mouth; ``near`` when that line leads away from the goal).
    """
    me = view.robots[robot]
    goal = view.geometry.goal(me.defends)
    keeper = next((r for name, r in view.robots.items() if name != robot and r.role == "goalie"
                   and r.attacks == me.attacks), None)
    ball = view.ball
    edge = goal.mouth_half_width - ball.radius
    if lane == "shot":
        rivals = opponents(view, robot)
        if rivals:
            shooter = min(rivals, key=lambda r: math.hypot(r.x - ball.x, r.y - ball.y))
            dx, dy = ball.x - shooter.x, ball.y - shooter.y
            if (goal.line_x - ball.x) * dx > 1e-9:
                y = ball.y + (goal.line_x - ball.x) / dx * dy
                return goal.line_x, max(-edge, min(edge, y))
        lane = "near"
    if lane == "near":
        return goal.line_x, max(-edge, min(edge, ball.y))
    if lane == "centre" or keeper is None:
        return goal.centre
    half = max(keeper.length, keeper.width) / 2
    above = max(-edge, min(edge, keeper.y + half))
    below = max(-edge, min(edge, keeper.y - half))
    y = (above + edge) / 2 if edge - above >= below + edge else (below - edge) / 2
    return goal.line_x, y


def _angle_to(me: RobotState, x: float, y: float) -> float:
    return abs(wrap_angle(math.atan2(y - me.y, x - me.x) - me.heading))


def defence_features(view: WorldView, robot: str, lane: Lane = "centre") -> DefenceFeatures:
    """The progress estimators' state features for ``robot`` in ``view``."""
    return _features_to(view, robot, lane_target(view, robot, lane))


def _features_to(view: WorldView, robot: str, target: tuple[float, float]) -> DefenceFeatures:
    """:func:`defence_features` with the lane's end, ``target``, already found."""
    me, ball = view.robots[robot], view.ball
    gx, gy = target
    carrier = ball_carrier(view, robot)
    rivals = opponents(view, robot)
    lx, ly = gx - ball.x, gy - ball.y
    length = math.hypot(lx, ly) or 1.0
    along = ((me.x - ball.x) * lx + (me.y - ball.y) * ly) / length
    offset = abs((me.x - ball.x) * ly - (me.y - ball.y) * lx) / length
    return DefenceFeatures(
        ball_distance=math.hypot(ball.x - me.x, ball.y - me.y),
        ball_angle=_angle_to(me, ball.x, ball.y),
        carrier=None if carrier is None else carrier.name,
        carrier_distance=None if carrier is None else math.hypot(carrier.x - me.x,
                                                                 carrier.y - me.y),
        carrier_angle=None if carrier is None else _angle_to(me, carrier.x, carrier.y),
        opponent_distance=min((math.hypot(r.x - me.x, r.y - me.y) for r in rivals),
                              default=None),
        lane_offset=offset,
        goal_side=0.0 < along < length,
        goal_distance=math.hypot(gx - me.x, gy - me.y),
        ball_goal_distance=math.hypot(lx, ly),
    )


def blocking_progress(before: DefenceFeatures, after: DefenceFeatures) -> float:
    """R_BL1 (section 3.5.1), the positional correctness of a robot blocking the lane, with
    every constant 1 and its cases summed: +1 in position (theta1, theta2 <= 45 degrees) else
    -1; +1 if |theta1 - theta2| shrank, -1 if it grew; +1 if the distance to the goal shrank,
    -1 if it grew."""
    score = 1.0 if after.in_position else -1.0
    score += float(np.sign(before.angle_gap - after.angle_gap))
    score += float(np.sign(before.goal_distance - after.goal_distance))
    return score


def _clear(me: RobotState, view: WorldView, goal: GoalGeometry) -> Action:
    """Push the ball away from the goal this robot defends."""
    ball = view.ball
    gx, gy = goal.centre
    ux, uy = ball.x - gx, ball.y - gy
    norm = math.hypot(ux, uy) or 1.0
    return push_ball(me, ball.x, ball.y, ball.radius, (ux / norm, uy / norm))


def _stand_on_lane(me: RobotState, view: WorldView, lane: tuple[float, float],
                   from_goal: float) -> Action:
    """Drive to the point of Line1 ``from_goal`` metres from its goal end, then face the
    ball."""
    ball = view.ball
    gx, gy = lane
    ux, uy = ball.x - gx, ball.y - gy
    length = math.hypot(ux, uy) or 1.0
    x, y = gx + ux / length * from_goal, gy + uy / length * from_goal
    if math.hypot(x - me.x, y - me.y) > 0.08:
        return drive_to(me, x, y, tolerance=0.04)
    return turn_to(me, math.atan2(ball.y - me.y, ball.x - me.x))


class Block:
    """Block the lane of shooting (seed 001, 3.2.3): stand on Line1 facing the ball, at
    ``depths`` metres from the goal line (far, middle, near) as the ball is more than
    ``far``, more than ``near`` or less metres from it (the "Proper Positions" rules: on the
    penalty area's edge, between it and the goal area, inside the goal area), never past the
    ball; clear the ball once it comes within ``reach`` metres of the bumper, goal side of it.
    ``lane``: see :func:`lane_target`."""

    def __init__(self, far: float = 3.0, near: float = 1.5,
                 depths: tuple[float, float, float] = (1.8, 1.2, 0.7), reach: float = 0.5,
                 lane: Lane = "centre") -> None:
        self.far, self.near, self.depths, self.reach, self.lane = far, near, depths, reach, lane

    def reset(self, rng: np.random.Generator) -> None:
        pass

    def act(self, observation: Observation) -> Action:
        view, me = observation.view, observation.me
        features, target, clearing = _features_or_clear(observation, self.lane, self.reach)
        if clearing is not None:
            return clearing
        distance = features.ball_goal_distance
        depth = self.depths[0] if distance > self.far else \
            self.depths[1] if distance > self.near else self.depths[2]
        depth = max(0.3, min(depth, distance - me.length / 2 - view.ball.radius - 0.05))
        return _stand_on_lane(me, view, target, depth)

    def __repr__(self) -> str:
        return "block"


class Pressure:
    """Pressurize (seed 001, 3.2.6): the first defender challenges the ball ("a direct run
    towards the ball", Appendix 1), getting goal side of it on the lane of shooting and
    pushing it back out along that lane, away from the point of its goal the lane ends at
    (:func:`lane_target`), turned ``flank_deg`` degrees toward the nearer side wall (pressure
    "towards Zone 1 (Flank side)"). The default lane, ``shot``, is the line the ball carrier
    would drive the ball on, so the challenge meets the carrier head on, standing in its shot;
    on tuning scenarios (seed 7000's first 480, not the reported ones) the striker scored on
    10 against it and on 31 against ``chase`` (on the first 120: 2 against it, 5 with the
    goal's centre as the lane's end, the former default). The default flank, 0, is pressure
    without a direction, which the paper allows ("may or may not have specific direction"):
    on trial scenarios a flank bias let the striker score more often."""

    def __init__(self, flank_deg: float = 0.0, lane: Lane = "shot") -> None:
        self.flank = math.radians(flank_deg)
        self.lane = lane

    def reset(self, rng: np.random.Generator) -> None:
        pass

    def act(self, observation: Observation) -> Action:
        view, me, ball = observation.view, observation.me, observation.view.ball
        gx, gy = lane_target(view, observation.robot, self.lane)
        away = math.atan2(ball.y - gy, ball.x - gx)
        # Turn toward the flank the ball is on: up the field's +y side if it is there.
        toward = 1.0 if ball.y >= 0 else -1.0
        flank = math.atan2(toward, 0.0)
        heading = away + max(-self.flank, min(self.flank, wrap_angle(flank - away)))
        return push_ball(me, ball.x, ball.y, ball.radius, (math.cos(heading), math.sin(heading)))

    def __repr__(self) -> str:
        return "pressure"


class Mark:
    """Delay by marking (seed 001, 3.2.5): stand on Line1 ``distance`` metres from the ball,
    goal side of it and of its carrier, facing the ball (so theta1 and theta2 stay within 45
    degrees: the "Proper Position"), and clear the ball once it comes within ``reach`` metres
    of the bumper. With the defaults (0.5 m from the ball's centre, 0.18 m from bumper to ball,
    inside the 0.4 m reach) it tackles as soon as it reaches its place on the lane: a delay
    that commits. ``Mark(distance=1.0, reach=0.25)`` waits there instead; on trial scenarios
    (not the reported ones) waiting let the striker score more often. ``lane``: see
    :func:`lane_target`."""

    def __init__(self, distance: float = 0.5, reach: float = 0.4,
                 lane: Lane = "centre") -> None:
        self.distance, self.reach, self.lane = distance, reach, lane

    def reset(self, rng: np.random.Generator) -> None:
        pass

    def act(self, observation: Observation) -> Action:
        view, me = observation.view, observation.me
        features, target, clearing = _features_or_clear(observation, self.lane, self.reach)
        if clearing is not None:
            return clearing
        depth = max(0.3, features.ball_goal_distance - self.distance)
        return _stand_on_lane(me, view, target, depth)

    def __repr__(self) -> str:
        return "mark"


def _features_or_clear(observation: Observation, lane: Lane, reach: float
                       ) -> tuple[DefenceFeatures, tuple[float, float], Action | None]:
    """The lane tactics' first step: the defender's features, the lane's end, and the
    clearing kick it makes instead of standing on its lane when it is goal-side of the ball
    and within ``reach``."""
    view, me = observation.view, observation.me
    target = lane_target(view, observation.robot, lane)
    features = _features_to(view, observation.robot, target)
    if features.goal_side and _near_ball(me, view, features, reach):
        return features, target, _clear(me, view, view.geometry.goal(me.defends))
    return features, target, None


def _near_ball(me: RobotState, view: WorldView, features: DefenceFeatures,
               reach: float) -> bool:
    return features.ball_distance - me.length / 2 - view.ball.radius < reach


TACTICS = {"block": Block, "pressure": Pressure, "mark": Mark}
"""The tactics by the names the command line knows them by."""
