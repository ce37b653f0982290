"""Potential fields and the Braitenberg wheel mapping: seed 000's motion mechanism.

Seed 000 ("Braitenberg soccer", section III and its Fig. 1) moves every robot by a force field:
attractive fields on the points it should reach (the ball, a goal, a teammate), repulsive fields
on other robots and on the border lines, and a circular field around the ball "that makes it
possible for the robot to end up facing towards a point when it meets the ball". The robot does
not plan: each control tick it reads the field's vector at its own position and turns it into
wheel commands, as a Braitenberg vehicle turns its two sensors' readings into motor speeds.

The paper gives the fields' kinds and their combinations, not their formulas or gains (it
cites Kaplan's fields for them); the shapes below are the simplest that behave as it says, and
each gain is a documented default of :class:`FieldGains`. Vectors are (x, y) in world
coordinates; a field's magnitude is unitless, 1 being "full speed".

- :func:`spring`: an attraction growing linearly with distance (``gain`` per metre). Two springs
  sum to one spring toward their weighted mean, so a robot pulled toward two points comes to rest
  between them (the paper's defence and support, "ending up at where the vector sum of those
  directions point").
- :func:`pull`: an attraction of constant magnitude ``gain`` (a cone), for the approach to the
  ball, where direction matters and the robot should not slow down.
- :func:`repulsion`: a push away from a point, ``gain`` at contact falling linearly to 0 at
  ``radius`` metres, nothing beyond: a bounded field, so that no obstacle can throw the robot.
- :func:`wall_repulsion`: the same from the nearest point of each wall segment.
- :func:`orbit`: the circular field around the ball: a tangential push that carries the robot
  round the ball, the short way, toward the side opposite the aim point.

:func:`braitenberg_wheels` is the mapping from a field vector to wheel commands.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from neatsoccer.world.geometry import WallSegment
from neatsoccer.world.state import RobotState

Vector = tuple[float, float]
"""A field vector or a point, metres or unitless, in world coordinates."""

ZERO: Vector = (0.0, 0.0)


def add(*vectors: Vector) -> Vector:
    """The sum of field vectors (the superposition of their fields)."""
    return (math.fsum(v[0] for v in vectors), math.fsum(v[1] for v in vectors))


def scale(vector: Vector, factor: float) -> Vector:
    return (vector[0] * factor, vector[1] * factor)


def norm(vector: Vector) -> float:
    return math.hypot(vector[0], vector[1])


def unit(vector: Vector) -> Vector:
    """The vector scaled to length 1 (the zero vector stays zero)."""
    length = norm(vector)
    return (vector[0] / length, vector[1] / length) if length > 0 else ZERO


def spring(position: Vector, target: Vector, gain: float) -> Vector:
    """Attraction toward ``target``: ``gain`` (per metre) times the offset to it."""
    return (gain * (target[0] - position[0]), gain * (target[1] - position[1]))


def pull(position: Vector, target: Vector, gain: float = 1.0) -> Vector:
    """Attraction toward ``target`` of constant magnitude ``gain`` (zero at the target)."""
    return scale(unit((target[0] - position[0], target[1] - position[1])), gain)


def repulsion(position: Vector, source: Vector, gain: float, radius: float) -> Vector:
    """Push away from ``source``: magnitude ``gain * (1 - d / radius)`` at distance ``d``
    metres below ``radius``, nothing beyond. At ``d`` = 0 there is no direction: nothing."""
    dx, dy = position[0] - source[0], position[1] - source[1]
    distance = math.hypot(dx, dy)
    if distance >= radius or distance == 0.0:
        return ZERO
    strength = gain * (1.0 - distance / radius) / distance
    return (dx * strength, dy * strength)


def nearest_on_segment(wall: WallSegment, point: Vector) -> Vector:
    """The point of a wall's centre line nearest to ``point``."""
    dx, dy = wall.x1 - wall.x0, wall.y1 - wall.y0
    along = ((point[0] - wall.x0) * dx + (point[1] - wall.y0) * dy) / ((dx * dx + dy * dy)
                                                                     or 1.0)
    along = max(0.0, min(1.0, along))
    return (wall.x0 + along * dx, wall.y0 + along * dy)


def wall_repulsion(position: Vector, walls: Iterable[WallSegment], gain: float,
                   radius: float) -> Vector:
    """Push away from the walls: :func:`repulsion` from the nearest point of each wall's inner
    face, ``radius`` metres reaching into the field from that face."""
    pushes = []
    for wall in walls:
        centre = nearest_on_segment(wall, position)
        # measured from the centre line, with the reach extended by half the wall
        pushes.append(repulsion(position, centre, gain, radius + wall.thickness / 2))
    return add(*pushes)


def orbit(position: Vector, centre: Vector, aim: Vector, gain: float, radius: float) -> Vector:
    """The circular field around ``centre`` (the ball): a push along the circle through the
    robot, turning the short way toward the side of ``centre`` opposite ``aim`` (a unit
    vector: where the ball should go), ``gain`` at the ball falling linearly to 0 at ``radius``
    metres. Directly behind the ball (on the far side from the aim) it vanishes; directly in
    front it picks the counter-clockwise way."""
    rx, ry = position[0] - centre[0], position[1] - centre[1]
    distance = math.hypot(rx, ry)
    if distance >= radius or distance == 0.0:
        return ZERO
    # cross > 0: the robot lies counter-clockwise of the behind direction (-aim), so it turns
    # clockwise to reach it, and the other way round
    cross = (-aim[0]) * ry - (-aim[1]) * rx
    behind = -(rx * aim[0] + ry * aim[1]) / distance  # cos of the angle off "behind"
    if cross == 0.0 and behind > 0.0:
        return ZERO
    turn = -1.0 if cross > 0.0 else 1.0  # +1: counter-clockwise
    strength = gain * (1.0 - distance / radius) * math.sqrt(max(0.0, 1.0 - behind)) / distance
    return (-ry * turn * strength, rx * turn * strength)


@dataclass(frozen=True)
class FieldGains:
    """The gains and reaches of seed 000's fields as neatsoccer plays them. The paper gives
    none; these defaults were first guesses, watched in trials of the phase-2 wall world
    (6 x 5.5 m, 0.44 m robots at 0.7 m/s), then the approach, the shot and the defence were
    set against `chase` in 2 vs 2 on tuning games only (held-out scenario seed 77; see
    docs/baselines.md, "Seed 000's Q(lambda) learner in 2 vs 2"). Metres for radii and
    distances, per metre for spring gains, radians for angles; field magnitudes are unitless
    (1: full speed)."""

    spring_gain: float = 1.0
    """Per metre, of each of a behaviour's two springs: equal gains put the rest point
    halfway between the two points (defence: the ball and the home goal)."""
    full_speed_field: float = 0.5
    """Field magnitude at and above which the robot drives at full speed; below it the
    wheels slow in proportion, so a robot on a spring slows as it arrives."""
    turn_gain: float = 1.0
    """Weight of the turning term against the forward term of :func:`braitenberg_wheels`
    (1: two sensors at +-45 degrees, crossed to the wheels)."""
    robot_gain: float = 0.6
    """Repulsion of another robot at contact."""
    robot_radius: float = 0.7
    """Metres, centre to centre, within which another robot repels."""
    wall_gain: float = 0.6
    """Repulsion of a wall at its face."""
    wall_radius: float = 0.3
    """Metres from a wall's face within which it repels."""
    orbit_gain: float = 1.5
    """The circular field's push at the ball."""
    orbit_radius: float = 1.0
    """Metres from the ball within which the circular field acts."""
    ball_gain: float = 1.0
    """Repulsion of the ball at contact while the robot is not behind it (it goes round the
    ball rather than pushing it the wrong way)."""
    ball_clearance: float = 0.06
    """Metres between the robot's bumper and the ball at which the ball stops repelling."""
    lined_up: float = 0.2
    """Metres off the line through the ball toward the aim point within which a robot behind
    the ball drives through it."""
    approach: float = 0.4
    """Metres off that line beyond which it only goes round (between the two it blends)."""
    kick_angle: float = 0.25
    """Radians: the robot kicks once the point it aims at is within this angle of its
    heading and the ball is at its kicker (the paper's "orientation threshold")."""
    support_depth: float = 1.2
    """Metres into the field from the attacked goal line of the point a supporter is drawn to."""
    support_radius: float = 1.6
    """Metres within which the ball repels a supporter."""
    support_ball_gain: float = 1.5
    """The ball's repulsion of a supporter at contact."""
    defend_depth: float = 0.5
    """Metres into the field from the home goal line of the point a defender is drawn to."""
    defend_ball_share: float = 0.8
    """The ball's spring's share of a defender's two springs (their gains sum to twice
    ``spring_gain``): it rests this fraction of the way from the home point to the ball."""
    keep_pull_behind: bool = True
    """Whether a robot on the ball's far side from its aim keeps the pull to the point behind
    the ball near the ball (weighted by the cosine of its angle off the "behind" direction);
    False fades the pull within ``orbit_radius`` wherever the robot is."""
    shot_margin: float | None = 0.3
    """Metres inside each post: an attack kicks once its heading line crosses the goal mouth
    this far inside the posts, ahead of the robot, with the ball at its kicker (None: only
    once the goal's middle is within ``kick_angle``, as a pass does its teammate)."""
    defend_goal_side: bool = True
    """Whether a defender on the wrong side of the ball (between it and the opponent goal)
    goes round the ball to its own goal's side, as an attacker goes round to the far side,
    instead of springing through the ball toward its own goal."""

    def __post_init__(self) -> None:
        for name in ("spring_gain", "full_speed_field", "robot_radius", "wall_radius",
                     "orbit_radius", "support_radius"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} = {getattr(self, name)}: must be > 0")
        for name in ("turn_gain", "robot_gain", "wall_gain", "orbit_gain", "ball_gain",
                     "ball_clearance", "kick_angle", "support_depth", "support_ball_gain",
                     "defend_depth"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"{name} = {getattr(self, name)}: must be >= 0")
        if self.shot_margin is not None and not self.shot_margin >= 0.0:
            raise ValueError(f"shot_margin = {self.shot_margin}: must be >= 0 (or None)")
        if not 0.0 <= self.lined_up < self.approach:
            raise ValueError(f"lined_up = {self.lined_up}, approach = {self.approach}: need "
                             "0 <= lined_up < approach")


def braitenberg_wheels(robot: RobotState, field: Vector, full_speed_field: float = 0.5,
                       turn_gain: float = 1.0) -> tuple[float, float]:
    """Left and right wheel commands in [-1, 1] for a field vector at the robot.

    The Braitenberg mapping: two virtual sensors at +-45 degrees from the heading read the
    field's direction, each crossed to the opposite wheel (vehicle 3's "aggression": it turns
    toward what attracts it and drives at it). With ``theta`` the field's bearing from the
    heading (left positive) and ``drive = min(1, |field| / full_speed_field)``:

        left  = drive * (max(0, cos theta) - turn_gain * w)
        right = drive * (max(0, cos theta) + turn_gain * w)

    where ``w = sin theta`` while the field points ahead (|theta| <= 90 degrees) and
    ``sign(theta)`` behind, so that a robot facing away turns on the spot instead of backing
    (its kicker is at the front), then scaled down together if either exceeds 1. With
    ``turn_gain`` 1 the two commands are sqrt(2) times the crossed sensor readings
    ``cos(theta -+ 45 degrees)``. A vanishing field stops the robot.
    """
    cos, sin = math.cos(robot.heading), math.sin(robot.heading)
    ahead = field[0] * cos + field[1] * sin
    left_of = -field[0] * sin + field[1] * cos
    strength = math.hypot(ahead, left_of)
    if strength == 0.0:
        return 0.0, 0.0
    drive = min(1.0, strength / full_speed_field)
    forward = max(0.0, ahead / strength)
    if ahead >= 0.0:
        turn = left_of / strength
    else:
        turn = 1.0 if left_of >= 0.0 else -1.0
    left = drive * (forward - turn_gain * turn)
    right = drive * (forward + turn_gain * turn)
    largest = max(1.0, abs(left), abs(right))
    return left / largest, right / largest
