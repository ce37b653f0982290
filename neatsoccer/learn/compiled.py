"""The environments' per-tick work in numba-compiled calls: each agent's composite counts
(:func:`count_tick`) and its ``blobs`` observation (:func:`observe_blobs`), or both in one
call (:func:`agent_tick`).

Selected by :mod:`neatsoccer.kernels`; this module imports numba.
:class:`~neatsoccer.learn.composite_ticks.CompiledCounts` keeps an agent's counts in an array
laid out by :data:`TERMS` and calls :func:`count_tick` after each tick: the camera terms, the
gripper, the three distances' progress (and the ball's retreat before the trial's first goal)
and the module's value from the counts. The events (goals, who reached the ball first, the
kick verdicts) stay in Python, as in the reference
(:class:`~neatsoccer.learn.composite_ticks.CompositeCounts`), which every count here follows.

What keeps the bits the same: the reference's comparisons on the same floats; the distances
from the C library's ``hypot``, which ``np.hypot`` calls too (numba's ``math.hypot`` is that
function, not CPython's own); and the value as ``math.fsum`` gives it: :func:`fsum` is
CPython's algorithm, operation for operation, over the weighted terms in the module's order.
Where a term is not finite (a weight of ``inf``) the kernel gives NaN and the Python path sums
(and raises) as the module does. A test compares both paths tick by tick.

:func:`observe_blobs` is the ``blobs`` and ``blobs_edges`` encoders' kernel that a network
controller's compiled policy runs (:mod:`neatsoccer.control.compiled`), then the float32 array
a learner gets: the inputs of :func:`~neatsoccer.learn.fast_blobs.rows_encoder`, bit for bit
(tested every tick).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from neatsoccer.control.compiled import _blobs
from neatsoccer.kernels import fresh_caches

fresh_caches()  # before any kernel here loads its cache (see neatsoccer.kernels)

TERMS = ("ball_middle", "ball_left", "ball_right", "ball_in_gripper", "closer_to_ball",
         "ball_closer_to_goal", "goal_area_large", "goal_area_small", "goal_in_sight",
         "closer_to_goal", "goals_scored", "goals_conceded", "ball_farther_from_goal",
         "clear_shots", "wild_kicks", "first_to_ball")
"""The slots of a counts array: every term of ``player_composite`` and ``defender_composite``
(a module's value sums its own, in its own order)."""
(BALL_MIDDLE, BALL_LEFT, BALL_RIGHT, BALL_IN_GRIPPER, CLOSER_TO_BALL, BALL_CLOSER_TO_GOAL,
 GOAL_AREA_LARGE, GOAL_AREA_SMALL, GOAL_IN_SIGHT, CLOSER_TO_GOAL, GOALS_SCORED, GOALS_CONCEDED,
 BALL_FARTHER_FROM_GOAL, CLEAR_SHOTS, WILD_KICKS, FIRST_TO_BALL) = range(len(TERMS))

STATE = ("to_ball", "ball_to_goal", "to_goal", "goal_x", "goal_y", "goal_seen", "breakbeam")
"""What a tally keeps after its counts: the three distances (m) after the last tick counted,
the target goal's centre (m), 1 once the trial has had a goal, and the breakbeam (1 broken)
at the state before the next tick."""
TO_BALL, BALL_TO_GOAL, TO_GOAL, GOAL_X, GOAL_Y, GOAL_SEEN, BREAKBEAM = range(
    len(TERMS), len(TERMS) + len(STATE))

SETTINGS = ("middle_half_width", "min_progress", "goal_area_large_threshold",
            "goal_area_small_threshold", "goal_sight_threshold")
"""Then the module's settings (a module lacks some: those are 0 and not read); then its
weights, in its terms' order."""
HALF, PROGRESS, LARGE, SMALL, SIGHT = range(TO_BALL + len(STATE),
                                            TO_BALL + len(STATE) + len(SETTINGS))
WEIGHTS = SIGHT + 1
"""Where a tally's weights begin."""

PLAYER, BALL_ROW, GOAL_ROW, TERM_COUNT, ORDER = range(5)
"""The slots of a layout: 1 for ``player_composite``'s terms (0 ``defender_composite``'s),
the camera rows of the ball and the target goal, the module's number of terms, then their
slots in its order (and for :func:`agent_tick`, the encoder's plan)."""

SEEN, X, AREA = 0, 1, 5
"""Columns of a blob row (``BLOB_FIELDS``)."""


@numba.njit(cache=True)
def fsum(values):
    """``math.fsum(values)`` for finite values whose sum does not overflow: CPython's
    algorithm (its partials, then the half-even correction); NaN where a partial is not
    finite (Python then sums, and raises where CPython does)."""
    partials = np.empty(values.shape[0])
    n = 0
    for k in range(values.shape[0]):
        x = values[k]
        i = 0
        for j in range(n):
            y = partials[j]
            if abs(x) < abs(y):
                x, y = y, x
            hi = x + y
            yr = hi - x
            lo = y - yr
            if lo != 0.0:
                partials[i] = lo
                i += 1
            x = hi
        n = i
        if x != 0.0:
            if not math.isfinite(x):
                return math.nan
            partials[n] = x
            n += 1
    hi = 0.0
    lo = 0.0
    if n > 0:
        n -= 1
        hi = partials[n]
        while n > 0:
            x = hi
            n -= 1
            y = partials[n]
            hi = x + y
            yr = hi - x
            lo = y - yr
            if lo != 0.0:
                break
        if n > 0 and ((lo < 0.0 and partials[n - 1] < 0.0) or
                      (lo > 0.0 and partials[n - 1] > 0.0)):
            y = lo * 2.0
            x = hi + y
            yr = x - hi
            if y == yr:
                hi = x
    return hi


@numba.njit(cache=True)
def count_tick(tally, layout, rows, breakbeam, x, y, ball_x, ball_y):
    """Count the tick just played into ``tally`` (its counts, slots :data:`TERMS`, then
    :data:`STATE`, :data:`SETTINGS` and the weights) and give the module's value on the trial
    so far. ``layout``: see :data:`PLAYER`. ``rows``: (C, 6) what the agent's camera saw when
    the tick was chosen; ``breakbeam``, ``x``, ``y``: the agent's breakbeam and position (m)
    after the tick, ``ball_x``, ``ball_y`` the ball's."""
    half = tally[HALF]
    progress = tally[PROGRESS]
    ball_row, goal_row = layout[BALL_ROW], layout[GOAL_ROW]
    if rows[ball_row, SEEN] > 0.5:
        seen_x = rows[ball_row, X]
        if abs(seen_x) <= half:
            tally[BALL_MIDDLE] += 1.0
        elif seen_x < -half:
            tally[BALL_LEFT] += 1.0
        elif seen_x > half:
            tally[BALL_RIGHT] += 1.0
    if tally[BREAKBEAM] != 0.0:  # the state the tick was chosen at
        tally[BALL_IN_GRIPPER] += 1.0
    tally[BREAKBEAM] = 1.0 if breakbeam else 0.0
    goal_x, goal_y = tally[GOAL_X], tally[GOAL_Y]
    to_ball = math.hypot(ball_x - x, ball_y - y)
    ball_to_goal = math.hypot(ball_x - goal_x, ball_y - goal_y)
    to_goal = math.hypot(x - goal_x, y - goal_y)
    if to_ball < tally[TO_BALL] - progress:
        tally[CLOSER_TO_BALL] += 1.0
    if ball_to_goal < tally[BALL_TO_GOAL] - progress:
        tally[BALL_CLOSER_TO_GOAL] += 1.0
    if ball_to_goal > tally[BALL_TO_GOAL] + progress and tally[GOAL_SEEN] == 0.0:
        tally[BALL_FARTHER_FROM_GOAL] -= 1.0  # only before the trial's first goal
    goal_seen = rows[goal_row, SEEN] > 0.5
    if layout[PLAYER]:
        area = rows[goal_row, AREA] if goal_seen else 0.0
        if area > tally[LARGE]:
            tally[GOAL_AREA_LARGE] += 1.0
        elif area > tally[SMALL]:
            tally[GOAL_AREA_SMALL] += 1.0
    else:
        if goal_seen and rows[goal_row, AREA] >= tally[SIGHT]:
            tally[GOAL_IN_SIGHT] += 1.0
        if to_goal < tally[TO_GOAL] - progress:
            tally[CLOSER_TO_GOAL] += 1.0
    tally[TO_BALL], tally[BALL_TO_GOAL], tally[TO_GOAL] = to_ball, ball_to_goal, to_goal
    terms = layout[TERM_COUNT]
    products = np.empty(terms)
    for k in range(terms):
        products[k] = tally[WEIGHTS + k] * tally[layout[ORDER + k]]
    return fsum(products) + 0.0


@numba.njit(cache=True)
def observe_blobs(rows, plan, breakbeam, stalled, values, observation):
    """A ``blobs`` encoder's inputs from a camera's (C, 6) ``rows`` into the float32 array
    ``observation``. ``plan``: (2, T) per target its row (-1 where the camera lacks its
    colour), then 1 where it has edge inputs; ``values``: float64 room for the inputs.
    (Filling an array made in Python costs less than returning a new one.)"""
    _blobs(rows, plan[0], plan[1], breakbeam, stalled, values)
    for k in range(observation.shape[0]):
        observation[k] = values[k]


@numba.njit(cache=True)
def agent_tick(tally, layout, rows, breakbeam, stalled, x, y, ball_x, ball_y, look,
               observation):
    """:func:`count_tick` and :func:`observe_blobs` in one call, for an agent whose rewards
    and observation are both compiled: counts the tick chosen on ``rows`` and gives the
    module's value; encodes the next tick's ``look`` into ``observation``. ``layout``: the
    counts' layout (:data:`PLAYER`), then the encoder's (2, T) plan, flattened; ``stalled``:
    the agent's stall flag after the tick."""
    start = ORDER + layout[TERM_COUNT]
    targets = (layout.shape[0] - start) // 2
    values = np.empty(observation.shape[0])
    _blobs(look, layout[start:start + targets], layout[start + targets:], breakbeam, stalled,
           values)
    for k in range(values.shape[0]):
        observation[k] = values[k]
    return count_tick(tally, layout, rows, breakbeam, x, y, ball_x, ball_y)
