"""Steering for scripted controllers: drive a differential-drive robot to a point."""

from __future__ import annotations

import math

from neatsoccer.world.state import Action, RobotState


def wrap_angle(angle: float) -> float:
    """An angle in radians folded into [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def to_local(robot: RobotState, x: float, y: float) -> tuple[float, float]:
    """A world point (metres) in the robot's frame: +x ahead, +y to its left."""
    dx, dy = x - robot.x, y - robot.y
    cos, sin = math.cos(robot.heading), math.sin(robot.heading)
    return dx * cos + dy * sin, -dx * sin + dy * cos


def _clip(value: float, limit: float = 1.0) -> float:
    return max(-limit, min(limit, value))


def drive_to(robot: RobotState, x: float, y: float, *, allow_reverse: bool = True,
             tolerance: float = 0.05, slow_radius: float = 0.4, turn_gain: float = 2.0,
             kick: bool = False) -> Action:
    """Wheel commands that bring the robot's centre to (x, y) metres.

    The robot turns toward the target (or, with ``allow_reverse``, toward the nearer of its
    front and back), drives at full speed when aligned and far, and slows within
    ``slow_radius`` metres. Within ``tolerance`` metres it stops.
    """
    lx, ly = to_local(robot, x, y)
    distance = math.hypot(lx, ly)
    if distance < tolerance:
        return Action(0.0, 0.0, kick)
    bearing = math.atan2(ly, lx)
    direction = 1.0
    if allow_reverse and abs(bearing) > math.pi / 2:
        direction = -1.0
        bearing = wrap_angle(bearing - math.pi)
    turn = _clip(turn_gain * bearing)
    speed = direction * min(1.0, distance / slow_radius) * max(0.0, math.cos(bearing))
    left, right = speed - turn, speed + turn
    scale = max(1.0, abs(left), abs(right))
    return Action(left / scale, right / scale, kick)


def turn_to(robot: RobotState, heading: float, *, tolerance: float = 0.05,
            turn_gain: float = 2.0) -> Action:
    """Turn on the spot toward an absolute heading (radians)."""
    error = wrap_angle(heading - robot.heading)
    if abs(error) < tolerance:
        return Action()
    turn = _clip(turn_gain * error)
    return Action(-turn, turn)
