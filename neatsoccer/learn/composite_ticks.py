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
    trial's reset, :meth:`update` after each of its ticks (see the module docstring).

    Each term has a slot: its count and its weighted count (weight times count, the product
    the module sums) are kept in two lists in the module's term order, a product recomputed
    only when its count changes, so a tick's value is one ``math.fsum`` over the same products
    the module adds, and no sum at all on a tick that changed no count."""

    def __init__(self, fitness: Fitness, trial: LiveTrial, agent: str) -> None:
        self.fitness = fitness
        self.trial = trial
        self.agent = agent
        self.player = fitness.module is player_composite
        params = fitness.params
        self.params = params
        self.weights = tuple(fitness.module.weights)
        self._weight_values = [params[name] for name in self.weights]
        slot = {name: i for i, name in enumerate(self.weights)}.get
        # the slot of each term (None: not a term of this module)
        (self._middle, self._left, self._right, self._gripper, self._closer,
         self._ball_closer, self._scored, self._conceded, self._farther, self._large,
         self._small, self._clear, self._wild, self._first, self._sight,
         self._to_goal) = map(slot, (
             "ball_middle", "ball_left", "ball_right", "ball_in_gripper", "closer_to_ball",
             "ball_closer_to_goal", "goals_scored", "goals_conceded", "ball_farther_from_goal",
             "goal_area_large", "goal_area_small", "clear_shots", "wild_kicks",
             "first_to_ball", "goal_in_sight", "closer_to_goal"))
        self._half = params["middle_half_width"]
        self._progress = params["min_progress"]
        self._large_area = params.get("goal_area_large_threshold")
        self._small_area = params.get("goal_area_small_threshold")
        self._sight_area = params.get("goal_sight_threshold")
        self._clearance = params.get("shot_clearance")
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

    @property
    def counts(self) -> dict[str, float]:
        """Term -> its count on the trial so far (goals conceded, far balls and wild kicks
        counted negative, as the module counts them)."""
        return dict(zip(self.weights, self._counts, strict=True))

    def reset(self) -> None:
        """Start a trial (after the LiveTrial's reset): no tick counted yet."""
        self._counts = [0.0] * len(self.weights)
        self._products = [w * 0.0 for w in self._weight_values]
        self._value = self._sum()
        self.first_to_ball: str | None = None
        self.goal_seen = False
        self.events_read = 0
        centre = self.trial.world.geometry.goal(self.attacks).centre
        self.goal_x, self.goal_y = float(centre[0]), float(centre[1])
        self.last = self._distances(0)

    def _sum(self) -> float:
        # the module's arithmetic: weighted terms, their fsum, -0.0 made 0.0
        return math.fsum(self._products) + 0.0

    def _set(self, slot: int, count: float) -> None:
        self._counts[slot] = count
        self._products[slot] = self._weight_values[slot] * count

    def offsets(self, state: int, dx: list[float], dy: list[float]) -> None:
        """Append to ``dx`` and ``dy`` the offsets whose lengths :meth:`update` reads at
        ``state``: robot to ball, ball to the target goal, robot to the target goal."""
        bx, by, _, _ = self.trial.ball_state(state)
        x, y, _, _ = self.trial.robot_state(state, self.index)
        gx, gy = self.goal_x, self.goal_y
        dx += (bx - x, bx - gx, x - gx)
        dy += (by - y, by - gy, y - gy)

    def _distances(self, state: int) -> list[float]:
        """The three lengths of :meth:`offsets` at ``state``: the Trace's ``np.hypot`` on the
        same floats (element by element, one ufunc call is the Trace's hypot)."""
        dx: list[float] = []
        dy: list[float] = []
        self.offsets(state, dx, dy)
        return np.hypot(dx, dy).tolist()

    def update(self, distances: list[float] | None = None) -> float:
        """Count the tick just played; the module's value on the trial so far. ``distances``:
        the three lengths of :meth:`offsets` after the tick, where the caller computed them
        (with other agents', in one call); None computes them."""
        trial, counts, products, weights = self.trial, self._counts, self._products, \
            self._weight_values
        changed: list[int] = []
        tick = trial.tick - 1
        rows = trial.blob_row(self.agent, tick)
        ball, goal = rows[self.ball_row].tolist(), rows[self.goal_row].tolist()
        if ball[SEEN] > 0.5:
            x, half = ball[X], self._half
            if abs(x) <= half:
                changed.append(self._middle)
            elif x < -half:
                changed.append(self._left)
            elif x > half:
                changed.append(self._right)
        if trial.robot_state(tick, self.index)[3]:
            changed.append(self._gripper)
        now = self._distances(tick + 1) if distances is None else distances
        last, self.last = self.last, now
        progress = self._progress
        if now[0] < last[0] - progress:
            changed.append(self._closer)
        if now[1] < last[1] - progress:
            changed.append(self._ball_closer)
        for slot in changed:  # each a count up by one
            counts[slot] += 1.0
            products[slot] = weights[slot] * counts[slot]
        kicked = False
        if len(trial.events) > self.events_read:
            events = trial.events[self.events_read:]
            self.events_read = len(trial.events)
            for event in events:
                if event.kind == "goal":
                    self.goal_seen = True
                    if event.goal == self.attacks:
                        self._set(self._scored, counts[self._scored] + 1.0)
                        changed.append(self._scored)
                    elif event.goal == self.defends:
                        self._set(self._conceded, counts[self._conceded] - 1.0)
                        changed.append(self._conceded)
                elif event.kind == "kick" and event.hit and event.robot == self.agent:
                    kicked = True
                if self.first_to_ball is None and (
                        event.kind == "touch" or (event.kind == "kick" and event.hit)):
                    self.first_to_ball = event.robot or ""
                    if self.player and self.first_to_ball == self.agent:
                        self._set(self._first, 1.0)
                        changed.append(self._first)
        if now[1] > last[1] + progress and not self.goal_seen:
            # only before the trial's first goal
            self._set(self._farther, counts[self._farther] - 1.0)
            changed.append(self._farther)
        area = goal[AREA] if goal[SEEN] > 0.5 else 0.0
        if self.player:
            if area > self._large_area:
                self._set(self._large, counts[self._large] + 1.0)
                changed.append(self._large)
            elif area > self._small_area:
                self._set(self._small, counts[self._small] + 1.0)
                changed.append(self._small)
            if kicked and self._judge_kicks:  # the module's own verdicts, on the trial so far
                trace = trial.trace()
                self._set(self._clear, float(clear_shots(trace, self.agent, self._clearance)))
                self._set(self._wild, -float(wild_kicks(trace, self.agent)))
                changed.append(self._clear)
        else:
            if goal[SEEN] > 0.5 and goal[AREA] >= self._sight_area:
                self._set(self._sight, counts[self._sight] + 1.0)
                changed.append(self._sight)
            if now[2] < last[2] - progress:
                self._set(self._to_goal, counts[self._to_goal] + 1.0)
                changed.append(self._to_goal)
        if changed:
            self._value = self._sum()
        return self._value
