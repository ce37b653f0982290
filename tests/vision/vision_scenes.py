"""Hand-built scenes for the camera tests: a WorldView needs no pymunk."""

from __future__ import annotations

import math

from neatsoccer.world.state import BallState, RobotState, WorldView

ROBOT_LENGTH = 0.44
ROBOT_WIDTH = 0.38
BALL_RADIUS = 0.1


def robot(name: str, colour: str, x: float, y: float, heading: float = 0.0) -> RobotState:
    return RobotState(name=name, role=name if name in ("player", "defender", "goalie")
                      else "player", colour=colour, x=x, y=y, heading=heading, vx=0.0, vy=0.0,
                      angular_velocity=0.0, length=ROBOT_LENGTH, width=ROBOT_WIDTH,
                      attacks="left", breakbeam=False, stalled=False, touching_ball=False,
                      kick_ready=True)


def ball(x: float, y: float, colour: str = "red") -> BallState:
    return BallState(x=x, y=y, vx=0.0, vy=0.0, radius=BALL_RADIUS, colour=colour,
                     last_touch=None)


def view(geometry, robots: list[RobotState], ball_state: BallState, tick: int = 0) -> WorldView:
    return WorldView(tick=tick, time=tick * 0.1, ball=ball_state,
                     robots={r.name: r for r in robots}, geometry=geometry)


def camera_front(x: float, heading: float = 0.0) -> float:
    """The x of a robot whose camera (its front face) is at x, for heading 0."""
    return x - ROBOT_LENGTH / 2 * math.cos(heading)
