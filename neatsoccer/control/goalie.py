"""The study's hand-coded goalie, in its three modes.

- ``static``: stays where the world file placed it (a random spot in front of its goal, random
  heading) and never moves.
- ``track``: moves along a line in front of its goal, following the ball's y across the field,
  within the goal mouth.
- ``active``: tracks along the line while the ball is outside its goal box; once the ball enters
  the box it hunts the ball and pushes it out, away from the goal; when the ball passes the box
  edge it returns to the line.

It reads the global view (it is hand-coded), and it drives with the same wheels as every robot:
its top speed is its world file's ``max_wheel_speed`` (the player's, in the shipped worlds).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from neatsoccer.control.protocol import Observation
from neatsoccer.control.steering import drive_to, push_ball
from neatsoccer.world.state import Action

GoalieMode = Literal["static", "track", "active"]
GOALIE_MODES: tuple[str, ...] = ("static", "track", "active")


class Goalie:
    """A scripted goalie.

    ``line_offset``: metres in front of the goal line of its tracking line. ``hunt_clearance``:
    metres between ball and robot edges when it gets behind the ball to push it out.
    """

    def __init__(self, mode: GoalieMode = "active", line_offset: float = 0.35,
                 hunt_clearance: float = 0.06) -> None:
        if mode not in GOALIE_MODES:
            raise ValueError(f"goalie mode {mode!r}: must be one of {', '.join(GOALIE_MODES)}")
        self.mode = mode
        self.line_offset = line_offset
        self.hunt_clearance = hunt_clearance
        self.hunting = False

    def reset(self, rng: np.random.Generator) -> None:
        self.hunting = False

    def act(self, observation: Observation) -> Action:
        if self.mode == "static":
            return Action()
        me = observation.me
        view = observation.view
        goal = view.geometry.goal(me.defends)
        ball = view.ball
        self.hunting = self.mode == "active" and goal.in_box(ball.x, ball.y)
        if self.hunting:
            return self._hunt(observation)
        line_x = goal.line_x + goal.inward * self.line_offset
        # It drives along the line facing +-y, so its half-length is its extent across the mouth.
        reach = max(0.0, goal.mouth_half_width - me.length / 2)
        target_y = max(-reach, min(reach, ball.y))
        return drive_to(me, line_x, target_y, tolerance=0.03)

    def _hunt(self, observation: Observation) -> Action:
        """Get between the ball and the goal, then drive through the ball, out of the box."""
        me, ball = observation.me, observation.view.ball
        gx, gy = observation.view.geometry.goal(me.defends).centre
        ux, uy = ball.x - gx, ball.y - gy
        norm = math.hypot(ux, uy) or 1.0
        return push_ball(me, ball.x, ball.y, ball.radius, (ux / norm, uy / norm),
                         clearance=self.hunt_clearance)

    def __repr__(self) -> str:
        return f"goalie:{self.mode}"
