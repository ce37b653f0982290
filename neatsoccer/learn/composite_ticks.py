"""An incremental twin of ``player_composite`` and ``defender_composite`` for per-tick rewards.

:class:`~neatsoccer.learn.rewards.TickRewards` rewards a tick with the change in a module's
value on the trial so far, which rescores the whole trial every tick. The two composite modules
(:mod:`neatsoccer.fitness.composite`) count ticks on which conditions held, so their value can
be kept up tick by tick instead: :class:`CompositeCounts` keeps each term's count as the module
defines it, reading only the tick just played, and gives the module's value from those counts
with the module's own arithmetic (``math.fsum`` of weight times count). The counts are whole
numbers, so the value is the module's bit for bit (tested every tick against rescoring, all
terms weighted). Kick terms (``clear_shots``, ``wild_kicks``) call the module's own signals on
the ticks with a new kick that hit the ball: a kick is judged by the state right after it, so
an old kick's verdict never changes.

Where the counts would not be whole numbers (``ball_view_proximity`` above 0 scales the camera
terms per tick) or the module would raise (no goal on the attacked side, no such blob colour),
:func:`composite_counts` gives None and the rewards rescore the trial.
"""

from __future__ import annotations

import math

import numpy as np

from neatsoccer.fitness.composite import defender_composite, player_composite
from neatsoccer.fitness.registry import Fitness
from neatsoccer.fitness.signals import clear_shots, wild_kicks
from neatsoccer.learn.live import LiveTrial

SEEN, X, AREA = 0, 1, 5
"""Columns of a blob row (``BLOB_FIELDS``)."""


def composite_counts(fitness: Fitness, trial: LiveTrial, agent: str) -> CompositeCounts | None:
    """The incremental twin of ``fitness`` for ``agent`` in ``trial``, or None where there is
    none (see the module docstring)."""
    if fitness.module not in (player_composite, defender_composite):
        return None
    if fitness.params["ball_view_proximity"] != 0.0:
        return None
    spec = trial.spec
    side = spec.robot(agent).attacks
    goal = next((g for g in spec.goals if g.side == side), None)
    if goal is None or agent not in trial.seeing:
        return None
    if spec.ball.colour not in trial.colours or goal.colour not in trial.colours:
        return None
    return CompositeCounts(fitness, trial, agent)


class CompositeCounts:
    """Keeps one agent's composite counts up with a LiveTrial: :meth:`reset` after the
    trial's reset, :meth:`update` after each of its ticks (see the module docstring)."""

    def __init__(self, fitness: Fitness, trial: LiveTrial, agent: str) -> None:
        self.fitness = fitness
        self.trial = trial
        self.agent = agent
        self.player = fitness.module is player_composite
        params = fitness.params
        self.params = params
        self.weights = tuple(fitness.module.weights)
        self._weight_values = [params[name] for name in self.weights]
        self._half = params["middle_half_width"]
        self._progress = params["min_progress"]
        # a term of weight 0 adds 0 to the sum whatever its count, so the kick terms' verdicts
        # (a Trace of the trial so far each) are asked for only where one weighs
        self._judge_kicks = self.player and (params["clear_shots"] != 0.0
                                             or params["wild_kicks"] != 0.0)
        spec = trial.spec
        me = spec.robot(agent)
        self.attacks = me.attacks
        self.defends = "left" if me.attacks == "right" else "right"
        self.index = spec.robot_names.index(agent)
        self.ball_row = trial.colours.index(spec.ball.colour)
        self.goal_row = trial.colours.index(spec.goal(me.attacks).colour)

    def reset(self) -> None:
        """Start a trial (after the LiveTrial's reset): no tick counted yet."""
        self.counts = dict.fromkeys(self.weights, 0.0)
        self.first_to_ball: str | None = None
        self.goal_seen = False
        self.events_read = 0
        centre = self.trial.world.geometry.goal(self.attacks).centre
        self.goal_x, self.goal_y = float(centre[0]), float(centre[1])
        self.last = self._distances(0)

    def _distances(self, state: int) -> tuple[float, float, float]:
        """Robot to ball, ball to the target goal, robot to the target goal at ``state``: the
        Trace's ``np.hypot`` on the same floats."""
        bx, by, _, _ = self.trial.ball_state(state)
        x, y, _, _ = self.trial.robot_state(state, self.index)
        gx, gy = self.goal_x, self.goal_y
        # one ufunc call over the three; element by element it is the Trace's hypot
        return tuple(np.hypot((bx - x, bx - gx, x - gx), (by - y, by - gy, y - gy)).tolist())

    def update(self) -> float:
        """Count the tick just played; the module's value on the trial so far."""
        trial, counts, params = self.trial, self.counts, self.params
        tick = trial.tick - 1
        rows = trial.blob_row(self.agent, tick)
        ball, goal = rows[self.ball_row].tolist(), rows[self.goal_row].tolist()
        half = self._half
        if ball[SEEN] > 0.5:
            x = ball[X]
            if abs(x) <= half:
                counts["ball_middle"] += 1.0
            elif x < -half:
                counts["ball_left"] += 1.0
            elif x > half:
                counts["ball_right"] += 1.0
        if trial.robot_state(tick, self.index)[3]:
            counts["ball_in_gripper"] += 1.0
        now = self._distances(tick + 1)
        last, self.last = self.last, now
        progress = self._progress
        if now[0] < last[0] - progress:
            counts["closer_to_ball"] += 1.0
        if now[1] < last[1] - progress:
            counts["ball_closer_to_goal"] += 1.0
        events = trial.events[self.events_read:] if len(trial.events) > self.events_read else ()
        self.events_read = len(trial.events)
        kicked = False
        for event in events:
            if event.kind == "goal":
                self.goal_seen = True
                if event.goal == self.attacks:
                    counts["goals_scored"] += 1.0
                elif event.goal == self.defends:
                    counts["goals_conceded"] -= 1.0
            elif event.kind == "kick" and event.hit and event.robot == self.agent:
                kicked = True
            if self.first_to_ball is None and (
                    event.kind == "touch" or (event.kind == "kick" and event.hit)):
                self.first_to_ball = event.robot or ""
        if now[1] > last[1] + progress and not self.goal_seen:
            counts["ball_farther_from_goal"] -= 1.0  # only before the trial's first goal
        area = goal[AREA] if goal[SEEN] > 0.5 else 0.0
        if self.player:
            if area > params["goal_area_large_threshold"]:
                counts["goal_area_large"] += 1.0
            elif area > params["goal_area_small_threshold"]:
                counts["goal_area_small"] += 1.0
            if kicked and self._judge_kicks:  # the module's own verdicts, on the trial so far
                trace = trial.trace()
                counts["clear_shots"] = float(clear_shots(trace, self.agent,
                                                          params["shot_clearance"]))
                counts["wild_kicks"] = -float(wild_kicks(trace, self.agent))
            counts["first_to_ball"] = 1.0 if self.first_to_ball == self.agent else 0.0
        else:
            if goal[SEEN] > 0.5 and goal[AREA] >= params["goal_sight_threshold"]:
                counts["goal_in_sight"] += 1.0
            if now[2] < last[2] - progress:
                counts["closer_to_goal"] += 1.0
        # the module's arithmetic: weighted terms, their fsum, -0.0 made 0.0
        return math.fsum([w * c for w, c in zip(self._weight_values, counts.values(),
                                                strict=True)]) + 0.0
