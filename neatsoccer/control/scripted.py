"""Simple scripted field players, for baselines and opponents."""

from __future__ import annotations

import math

import numpy as np

from neatsoccer.control.protocol import Observation
from neatsoccer.control.steering import push_ball
from neatsoccer.world.geometry import segment_distance
from neatsoccer.world.state import Action, RobotState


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


class Striker:
    """Aims at the wider gap the goalie leaves in the mouth, gets behind the ball on that line
    and pushes it there. It kicks once lined up, if the ball is within ``kick_range`` metres of
    the target, or within ``clear_range`` metres with the goalie off the shot's line.

    A stronger scripted baseline than :class:`Chaser` (which aims at the middle of the mouth,
    where a goalie stands), and a yardstick for evolved players: what a simple rule that sees
    everything scores in a world (a lower bound on what the world allows, not a ceiling).
    ``margin``: metres kept between the ball and a post at the target. ``aim``: where in the gap
    it aims, from 0 (the goalie's side) to 1 (the post); 0.5 is the gap's middle. ``switch``:
    metres by which the other gap must be wider before it changes sides, so that a goalie
    level with the ball does not make it flip from side to side. "Clear" means clear of the
    goalie; it does not look at other robots. It reads the global view.
    """

    def __init__(self, margin: float = 0.05, kick_range: float = 1.2,
                 clear_range: float = 2.5, aim: float = 0.5, switch: float = 0.1) -> None:
        if not 0.0 <= aim <= 1.0:
            raise ValueError(f"aim = {aim}: must be between 0 and 1")
        for name, value in (("margin", margin), ("kick_range", kick_range),
                            ("clear_range", clear_range), ("switch", switch)):
            if not value >= 0.0:
                raise ValueError(f"{name} = {value}: must be >= 0")
        self.margin = margin
        self.kick_range = kick_range
        self.clear_range = clear_range
        self.aim = aim
        self.switch = switch
        self.side = 0.0
        """+1 aiming above the goalie, -1 below, 0 not yet chosen this trial."""

    def reset(self, rng: np.random.Generator) -> None:
        self.side = 0.0

    @staticmethod
    def keeper(observation: Observation) -> RobotState | None:
        """The goalie defending the goal this robot attacks, if there is one."""
        me = observation.me
        return next((r for r in observation.view.robots.values()
                     if r.role == "goalie" and r.defends == me.attacks), None)

    def target_y(self, observation: Observation) -> float:
        """Where on the goal line it aims: ``aim`` of the way across the wider gap beside the
        goalie, from the goalie's side toward the post (the middle of the mouth if there is no
        goalie)."""
        return self._target_y(observation, self.keeper(observation))

    def _target_y(self, observation: Observation, keeper: RobotState | None) -> float:
        view = observation.view
        goal = view.geometry.goal(observation.me.attacks)
        edge = goal.mouth_half_width - view.ball.radius - self.margin
        if keeper is None or edge <= 0:
            return 0.0
        half = max(keeper.length, keeper.width) / 2
        above = max(-edge, min(edge, keeper.y + half))  # the goalie's edges, within the mouth
        below = max(-edge, min(edge, keeper.y - half))
        wider_above = (edge - above) - (below + edge)  # > 0: the gap above is the wider
        if self.side == 0.0 or wider_above * self.side < -self.switch:
            self.side = 1.0 if wider_above > 0 else -1.0
        if self.side > 0:
            return above + self.aim * (edge - above)
        return below - self.aim * (below + edge)

    def act(self, observation: Observation) -> Action:
        me, ball = observation.me, observation.view.ball
        keeper = self.keeper(observation)
        gx = observation.view.geometry.goal(me.attacks).line_x
        gy = self._target_y(observation, keeper)
        ux, uy = gx - ball.x, gy - ball.y
        distance = math.hypot(ux, uy) or 1.0
        kick = me.kick_ready and (
            distance < self.kick_range
            or (distance < self.clear_range
                and _line_clear(ball.x, ball.y, gx, gy, keeper, ball.radius)))
        return push_ball(me, ball.x, ball.y, ball.radius, (ux / distance, uy / distance),
                         kick=kick)

    def __repr__(self) -> str:
        names = ("margin", "kick_range", "clear_range", "aim", "switch")
        values = (self.margin, self.kick_range, self.clear_range, self.aim, self.switch)
        changed = [f"{name}={value}" for name, value, default
                   in zip(names, values, Striker.__init__.__defaults__ or (), strict=True)
                   if value != default]
        return f"striker({', '.join(changed)})" if changed else "striker"


def _line_clear(x0: float, y0: float, x1: float, y1: float, robot: RobotState | None,
                radius: float) -> bool:
    """Whether a disc of this radius rolling from (x0, y0) to (x1, y1) passes clear of the
    robot (taken as a disc of half its larger side)."""
    if robot is None:
        return True
    return (segment_distance(x0, y0, x1, y1, robot.x, robot.y)
            > max(robot.length, robot.width) / 2 + radius)
