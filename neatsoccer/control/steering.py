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


def push_ball(robot: RobotState, ball_x: float, ball_y: float, ball_radius: float,
              direction: tuple[float, float], clearance: float = 0.06,
              kick: bool = False) -> Action:
    """Get behind the ball and drive through it along ``direction`` (a unit vector).

    Behind means on the far side from where the ball should go, ``clearance`` metres between
    the robot's bumper and the ball. Once lined up there it drives forward through the ball
    (and kicks, if asked, as it reaches it).
    """
    ux, uy = direction
    behind = robot.length / 2 + ball_radius + clearance
    rx, ry = robot.x - ball_x, robot.y - ball_y
    back = -(rx * ux + ry * uy)  # how far the robot is behind the ball along the direction
    lateral = abs(-rx * uy + ry * ux)
    if back > 0.5 * behind and lateral < robot.width / 2:
        return drive_to(robot, ball_x + ux * 0.6, ball_y + uy * 0.6, allow_reverse=False,
                        slow_radius=0.05, kick=kick and back < behind + 0.05)
    return drive_to(robot, ball_x - ux * behind, ball_y - uy * behind, tolerance=0.02,
                    slow_radius=0.2)
