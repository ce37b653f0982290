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

With numba (:mod:`neatsoccer.kernels`), :class:`CompiledCounts` does each tick's counting and
sum in one compiled call (:mod:`neatsoccer.learn.compiled`), the events and the kick verdicts
in Python as here: the same values bit for bit (tested tick by tick against this class, which
stays the reference and the path without numba). Where every agent also observes through a
compiled ``blobs`` encoder, :class:`AgentTicks` makes that call give the agent's observation
too, so an environment step costs one compiled call per agent.

Where the counts would not be whole numbers (``ball_view_proximity`` above 0 scales the camera
terms per tick) or the module would raise (no goal on the attacked side, no such blob colour),
:func:`composite_counts` gives None and the rewards rescore the trial.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from neatsoccer.fitness.composite import defender_composite, player_composite
from neatsoccer.fitness.registry import Fitness
from neatsoccer.fitness.signals import clear_shots, wild_kicks
from neatsoccer.kernels import Kernels, default_kernels, note_fallback
from neatsoccer.learn.fast_blobs import CompiledRowsEncoder
from neatsoccer.learn.live import LiveTrial

SEEN, X, AREA = 0, 1, 5
"""Columns of a blob row (``BLOB_FIELDS``)."""


def composite_counts(fitness: Fitness, trial: LiveTrial, agent: str,
                     kernels: Kernels | None = None) -> CompositeCounts | None:
    """The incremental twin of ``fitness`` for ``agent`` in ``trial``, or None where there is
    none (see the module docstring). ``kernels``: ``numba`` counts with the compiled kernel
    (:class:`CompiledCounts`), ``numpy`` in Python; default
    :func:`~neatsoccer.kernels.default_kernels`."""
    if fitness.module not in (player_composite, defender_composite):
        return None
    kernels = kernels or default_kernels()
    if fitness.params["ball_view_proximity"] != 0.0:
        if kernels == "numba":
            note_fallback("rewards", "ball_view_proximity above 0: the module rescores the "
                                     "trial every tick")
        return None
    spec = trial.spec
    side = spec.robot(agent).attacks
    goal = next((g for g in spec.goals if g.side == side), None)
    if goal is None or agent not in trial.seeing:
        return None
    if spec.ball.colour not in trial.colours or goal.colour not in trial.colours:
        return None
    if kernels == "numba":
        return CompiledCounts(fitness, trial, agent)
    return CompositeCounts(fitness, trial, agent)


_UNCOUNTED = frozenset(("stall", "collision"))
"""The event kinds no composite term counts (the most frequent: most ticks with events have
only these)."""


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
        self._start()
        self.counts = dict.fromkeys(self.weights, 0.0)

    def _start(self) -> None:
        """What both paths keep of a trial: who reached the ball first, whether it has had a
        goal, the events read, the target goal's centre and the start's distances."""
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
        scored, conceded, kicked = self._read_events()
        counts["goals_scored"] += scored
        counts["goals_conceded"] -= conceded
        if now[1] > last[1] + progress and not self.goal_seen:
            counts["ball_farther_from_goal"] -= 1.0  # only before the trial's first goal
        area = goal[AREA] if goal[SEEN] > 0.5 else 0.0
        if self.player:
            if area > params["goal_area_large_threshold"]:
                counts["goal_area_large"] += 1.0
            elif area > params["goal_area_small_threshold"]:
                counts["goal_area_small"] += 1.0
            if kicked and self._judge_kicks:
                counts["clear_shots"], counts["wild_kicks"] = self._kick_verdicts()
            counts["first_to_ball"] = 1.0 if self.first_to_ball == self.agent else 0.0
        else:
            if goal[SEEN] > 0.5 and goal[AREA] >= params["goal_sight_threshold"]:
                counts["goal_in_sight"] += 1.0
            if now[2] < last[2] - progress:
                counts["closer_to_goal"] += 1.0
        return self._sum(counts.values())

    def _read_events(self) -> tuple[float, float, bool]:
        """The events since the last call: goals scored and conceded, and whether the agent
        kicked the ball; notes the trial's first goal and who reached the ball first."""
        events = self.trial.events
        if len(events) == self.events_read:
            return 0.0, 0.0, False
        new, self.events_read = events[self.events_read:], len(events)
        scored = conceded = 0.0
        kicked = False
        for event in new:
            kind = event.kind
            if kind in _UNCOUNTED:
                continue
            if kind == "goal":
                self.goal_seen = True
                if event.goal == self.attacks:
                    scored += 1.0
                elif event.goal == self.defends:
                    conceded += 1.0
            elif kind == "kick" and event.hit and event.robot == self.agent:
                kicked = True
            if self.first_to_ball is None and (
                    kind == "touch" or (kind == "kick" and event.hit)):
                self.first_to_ball = event.robot or ""
        return scored, conceded, kicked

    def _kick_verdicts(self) -> tuple[float, float]:
        """The counts of ``clear_shots`` and ``wild_kicks``: the module's own verdicts, on the
        trial so far (a kick is judged by the state right after it)."""
        trace, params = self.trial.trace(), self.params
        return (float(clear_shots(trace, self.agent, params["shot_clearance"])),
                -float(wild_kicks(trace, self.agent)))

    def _sum(self, counts: Iterable[float]) -> float:
        """The module's arithmetic on counts in its terms' order: weighted terms, their fsum,
        -0.0 made 0.0."""
        return math.fsum([w * c for w, c in zip(self._weight_values, counts,
                                                strict=True)]) + 0.0


class CompiledCounts(CompositeCounts):
    """:class:`CompositeCounts` with each tick's counting and value in one compiled call
    (:func:`neatsoccer.learn.compiled.count_tick`); the events and the kick verdicts stay in
    Python. The same values bit for bit (tested tick by tick)."""

    def __init__(self, fitness: Fitness, trial: LiveTrial, agent: str) -> None:
        super().__init__(fitness, trial, agent)
        from neatsoccer.learn import compiled

        self._compiled = compiled
        self._count = compiled.count_tick
        slot = {name: i for i, name in enumerate(compiled.TERMS)}
        self._order = [slot[name] for name in self.weights]
        self._layout = np.array([1 if self.player else 0, self.ball_row, self.goal_row,
                                 len(self._order), *self._order], dtype=np.int64)
        self._slots = (slot["goals_scored"], slot["goals_conceded"], slot["clear_shots"],
                       slot["wild_kicks"], slot["first_to_ball"])

    def reset(self) -> None:
        """Start a trial (after the LiveTrial's reset): no tick counted yet."""
        self._start()
        compiled = self._compiled
        me = self.trial.view.robots[self.agent]
        state = [*self.last, self.goal_x, self.goal_y, 0.0, 1.0 if me.breakbeam else 0.0]
        settings = [float(self.params.get(name, 0.0)) for name in compiled.SETTINGS]
        self._tally = np.array([*[0.0] * len(compiled.TERMS), *state, *settings,
                                *self._weight_values], dtype=float)

    def update(self) -> float:
        """Count the tick just played; the module's value on the trial so far."""
        trial = self.trial
        if len(trial.events) != self.events_read:
            self._count_events()
        view = trial.view  # the state after the tick: the floats the record holds
        me, ball = view.robots[self.agent], view.ball
        value = self._count(self._tally, self._layout,
                            trial.blob_row(self.agent, trial.tick - 1), me.breakbeam,
                            me.x, me.y, ball.x, ball.y)
        if value != value:  # a term not finite: the module's own sum, and its errors
            value = self._sum(self._tally[self._order].tolist())
        return value

    def _tally_layout(self, encoder: CompiledRowsEncoder) -> np.ndarray:
        """The layout (:data:`neatsoccer.learn.compiled.PLAYER`), then ``encoder``'s plan:
        what :func:`~neatsoccer.learn.compiled.agent_tick` reads."""
        return np.concatenate([self._layout, encoder.plan.ravel()])

    def _count_events(self) -> None:
        """The events' counts into the tally, where they changed (most ticks' events are
        stalls and collisions, which change none)."""
        first, goal_seen = self.first_to_ball, self.goal_seen
        scored, conceded, kicked = self._read_events()
        goals_scored, goals_conceded, shots, wild, first_slot = self._slots
        tally = self._tally
        if scored or conceded:
            tally[goals_scored] += scored
            tally[goals_conceded] -= conceded
        if self.goal_seen != goal_seen:
            tally[self._compiled.GOAL_SEEN] = 1.0
        if self.player:
            if kicked and self._judge_kicks:
                tally[shots], tally[wild] = self._kick_verdicts()
            if self.first_to_ball != first:
                tally[first_slot] = 1.0 if self.first_to_ball == self.agent else 0.0


class AgentTicks:
    """Each agent's reward and observation in one compiled call a tick
    (:func:`neatsoccer.learn.compiled.agent_tick`), for agents that all have compiled counts
    and a compiled ``blobs`` encoder: :meth:`step` gives what
    :meth:`TickRewards.step <neatsoccer.learn.rewards.TickRewards.step>` and the encoders
    give, the same floats (tested)."""

    def __init__(self, agents: tuple[tuple[CompiledCounts, CompiledRowsEncoder], ...],
                 trial: LiveTrial) -> None:
        from neatsoccer.learn.compiled import agent_tick

        self.trial = trial
        self._agent_tick = agent_tick
        self._agents = tuple((twin.agent, twin, twin._tally_layout(encoder), encoder.size)
                             for twin, encoder in agents)

    def step(self, value: dict[str, float]) -> tuple[dict[str, np.ndarray], dict[str, float]]:
        """The observations and the rewards of the tick the trial just played; ``value``
        (agent -> its module's value so far) is kept up."""
        trial = self.trial
        view = trial.view  # the state after the tick: the floats the record holds
        robots, ball = view.robots, view.ball
        tick = trial.tick - 1
        events = trial.events
        read = self._agents[0][1].events_read  # every twin has read as far
        if len(events) != read:
            # only goals, kicks that hit, and touches until someone reached the ball count
            first_known = self._agents[0][1].first_to_ball is not None
            counted = False
            for event in events[read:]:
                kind = event.kind
                if kind in _UNCOUNTED or (kind == "touch" and first_known) or (
                        kind == "kick" and not event.hit):
                    continue
                counted = True
                break
            for _, twin, _, _ in self._agents:
                if counted:
                    twin._count_events()
                else:
                    twin.events_read = len(events)
        observations, rewards = {}, {}
        agent_tick, empty, blob_row, blobs = self._agent_tick, np.empty, trial.blob_row, \
            trial.blobs
        for agent, twin, layout, size in self._agents:
            me = robots[agent]
            observations[agent] = observation = empty(size, dtype=np.float32)
            now = agent_tick(twin._tally, layout, blob_row(agent, tick), me.breakbeam,
                             me.stalled, me.x, me.y, ball.x, ball.y, blobs(agent).rows,
                             observation)
            if now != now:  # a term not finite: the module's own sum, and its errors
                now = twin._sum(twin._tally[twin._order].tolist())
            rewards[agent] = now - value[agent]
            value[agent] = now
        return observations, rewards
