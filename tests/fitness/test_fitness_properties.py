"""Property-based tests: on any trace, every built-in module's fitness is finite and the sum of
its terms; an extra goal never lowers the player's fitness, an extra goal conceded never raises
it; aggregation is a sum."""

import dataclasses
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from neatsoccer.fitness import BUILTIN_MODULES, aggregate, goal_only, make_fitness
from neatsoccer.fitness.testing import TraceBuilder
from neatsoccer.world.state import Event

FAST = settings(max_examples=100, deadline=None)
MODULES = sorted(BUILTIN_MODULES)


@st.composite
def traces(draw, min_ticks=0, max_ticks=25):
    """A random but well-formed trace of the default three robots: anywhere on the field (or
    just beyond a goal line), any blobs, beams and goals. Hypothesis draws the structure and
    the edge cases (a robot on the ball, the ball against a wall, everything still); the bulk
    coordinates come from a generator seeded by hypothesis, which is much faster to draw."""
    ticks = draw(st.integers(min_ticks, max_ticks))
    allowed = draw(st.one_of(st.none(), st.integers(ticks, 300)))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    b = TraceBuilder(ticks=ticks, max_ticks=allowed)
    n = len(b.robots)
    if draw(st.booleans()):
        b.poses[:, :, 0] = rng.uniform(-3.0, 3.0, (ticks + 1, n))
        b.poses[:, :, 1] = rng.uniform(-2.75, 2.75, (ticks + 1, n))
        b.poses[:, :, 2] = rng.uniform(-math.pi, math.pi, (ticks + 1, n))
    if draw(st.booleans()):
        b.ball[:, 0] = rng.uniform(-3.3, 3.3, ticks + 1)
        b.ball[:, 1] = rng.uniform(-2.75, 2.75, ticks + 1)
    if draw(st.booleans()):
        b.ball[:, 1] = draw(st.sampled_from([-2.7, 2.7]))  # pinned on a side wall
    if draw(st.booleans()):
        robot = draw(st.integers(0, n - 1))
        b.poses[:, robot, :2] = b.ball[:, :2]             # a robot exactly on the ball
    b.breakbeam[:] = rng.random((ticks + 1, n)) < draw(st.sampled_from([0.0, 0.3, 1.0]))
    for rows in b.blobs.values():
        seen = rng.random(rows.shape[:2]) < draw(st.sampled_from([0.0, 0.5, 1.0]))
        rows[:, :, 0] = seen
        rows[:, :, 1] = rng.uniform(-1.0, 1.0, seen.shape) * seen
        rows[:, :, 5] = rng.random(seen.shape) ** 3 * seen
    if ticks:
        for _ in range(draw(st.integers(0, 3))):
            b.goal(draw(st.sampled_from(["left", "right"])), draw(st.integers(0, ticks - 1)),
                   draw(st.sampled_from([None, *b.robots])))
    return b.build()


def with_goal(trace, side, tick):
    events = sorted([*trace.events, Event("goal", tick, robot="player", goal=side)],
                    key=lambda e: e.tick)
    return dataclasses.replace(trace, events=tuple(events))


@FAST
@given(trace=traces())
def test_every_module_is_finite_and_the_sum_of_its_terms(trace):
    for name in MODULES:
        fitness = make_fitness(name)
        for robot in ("player", "defender"):
            result = fitness.evaluate(trace, robot)
            assert result.is_finite(), (name, robot, result)
            assert math.isclose(result.primary, math.fsum(result.terms.values()),
                                rel_tol=1e-9, abs_tol=1e-9)


@FAST
@given(data=st.data(), trace=traces(min_ticks=1))
def test_an_extra_goal_never_lowers_the_players_fitness(data, trace):
    tick = data.draw(st.integers(0, trace.ticks - 1))
    more = with_goal(trace, "left", tick)  # the player attacks the left goal
    for name in MODULES:
        before = BUILTIN_MODULES[name](trace, "player").primary
        after = BUILTIN_MODULES[name](more, "player").primary
        assert after >= before - 1e-9, (name, before, after)


@FAST
@given(data=st.data(), trace=traces(min_ticks=1))
def test_an_extra_goal_conceded_never_raises_the_players_fitness(data, trace):
    tick = data.draw(st.integers(0, trace.ticks - 1))
    more = with_goal(trace, "right", tick)
    for name in MODULES:
        before = BUILTIN_MODULES[name](trace, "player").primary
        after = BUILTIN_MODULES[name](more, "player").primary
        assert after <= before + 1e-9, (name, before, after)


@FAST
@given(data=st.data(), trace=traces(min_ticks=1),
       weights=st.fixed_dictionaries({k: st.floats(0, 100) for k in goal_only.weights}))
def test_an_extra_goal_never_lowers_goal_only_with_any_valid_weights(data, trace, weights):
    fitness = make_fitness("goal_only", weights)
    tick = data.draw(st.integers(0, trace.ticks - 1))
    before = fitness.evaluate(trace, "player").primary
    after = fitness.evaluate(with_goal(trace, "left", tick), "player").primary
    assert after >= before - 1e-9


@FAST
@given(shares=st.lists(st.floats(0.01, 1.0), min_size=4, max_size=4), trace=traces())
def test_shaped_is_finite_for_any_weights_summing_to_one(shares, trace):
    total = sum(shares)
    names = ["events", "goal_side", "behind_ball", "ball_handling"]
    weights = {k: s / total for k, s in zip(names, shares, strict=True)}
    weights["events"] = 1.0 - sum(weights[k] for k in names[1:])  # exact sum despite rounding
    result = make_fitness("shaped", weights).evaluate(trace, "defender")
    assert result.is_finite()


@FAST
@given(trials=st.lists(traces(max_ticks=8), min_size=1, max_size=4))
def test_aggregate_is_the_sum_over_trials_in_any_order(trials):
    fitness = make_fitness("player_composite")
    results = [fitness.evaluate(t, "player") for t in trials]
    total = aggregate(results)
    assert math.isclose(total.primary, math.fsum(r.primary for r in results), abs_tol=1e-9)
    backwards = aggregate(list(reversed(results)))
    assert set(backwards.terms) == set(total.terms)
    for name, value in total.terms.items():
        assert math.isclose(backwards.terms[name], value, abs_tol=1e-9)
        assert math.isclose(value, math.fsum(r.terms[name] for r in results), abs_tol=1e-9)
