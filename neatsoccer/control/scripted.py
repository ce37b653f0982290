"""Simple scripted field players, for baselines and opponents."""

from __future__ import annotations

import math

import numpy as np

from neatsoccer.control.protocol import Observation
from neatsoccer.control.steering import push_ball
from neatsoccer.world.state import Action


class Chaser:
    """Goes for the ball and pushes it toward the goal it attacks, kicking when lined up.

    A fixed, reproducible reference opponent (it reads the global view): as a defender it
    attacks the purple goal, so it contests the ball the way the study's defender was meant to.
    """

    def __init__(self, kick: bool = True) -> None:
        self.kick = kick

    def reset(self, rng: np.random.Generator) -> None:
        pass

    def act(self, observation: Observation) -> Action:
        me, ball = observation.me, observation.view.ball
        gx, gy = observation.view.geometry.goal(me.attacks).centre
        ux, uy = gx - ball.x, gy - ball.y
        norm = math.hypot(ux, uy) or 1.0
        return push_ball(me, ball.x, ball.y, ball.radius, (ux / norm, uy / norm),
                         kick=self.kick and me.kick_ready)

    def __repr__(self) -> str:
        return "chase"
