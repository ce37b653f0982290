"""The compiled goalie (neatsoccer.control.compiled.goalie) drives as Goalie.act does, bit for
bit, in every mode: on the line, hunting, lined up behind the ball, and at its goal's centre."""

import numpy as np
import pytest

from neatsoccer.control.goalie import Goalie
from neatsoccer.kernels import numba_imports
from neatsoccer.sim.trial import observation
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.world import World

pytestmark = pytest.mark.skipif(not numba_imports(), reason="numba is not installed")


def compiled_act(goalie: Goalie, view) -> tuple[float, float, bool]:
    from neatsoccer.ccall import python_api
    from neatsoccer.control import compiled

    me, ball = view.robots["goalie"], view.ball
    goal = view.geometry.goal(me.defends)
    return compiled.goalie(
        compiled.goalie_functions(), python_api(),
        np.zeros(2, dtype=np.int64), compiled.GOALIE_MODES[goalie.mode], goalie.line_offset,
        goalie.hunt_clearance, me.x, me.y, me.heading, me.length, me.width, ball.x, ball.y,
        ball.radius, goal.line_x, goal.inward, goal.mouth_half_width, goal.box_depth,
        goal.box_half_width)


@pytest.mark.parametrize("world_id", ["phase1_active_v1", "phase2_v1", "phase2_wall_v1"])
def test_compiled_goalie_drives_as_goalie_act(world_id):
    spec = load_world(world_id)
    rng = np.random.default_rng(7)
    goal = None
    counts = {"hunting": 0, "line": 0, "still": 0}
    for trial in range(300):
        view = World.from_rng(spec, rng).view()
        goal = view.geometry.goal(view.robots["goalie"].defends)
        # Balls in and around the goal box (the hunt), far off (the line), and at the goal's
        # centre (where the hunt's direction has no length).
        if trial % 3 == 0:
            ball = (goal.line_x + goal.inward * rng.uniform(-0.1, goal.box_depth + 0.2),
                    rng.uniform(-goal.box_half_width - 0.2, goal.box_half_width + 0.2))
        elif trial % 3 == 1:
            ball = (rng.uniform(-2.5, 2.5), rng.uniform(-2.0, 2.0))
        else:
            ball = (goal.line_x, 0.0) if trial % 2 else (
                goal.line_x + goal.inward * 0.3, rng.uniform(-0.1, 0.1))
        robots = dict(World.from_rng(spec, rng).scenario.robots)
        if trial % 4 == 0:  # the goalie behind the ball, lined up to push it out
            robots["goalie"] = (ball[0] - goal.inward * 0.35, ball[1], float(
                rng.uniform(-np.pi, np.pi)))
        view = World(spec, Scenario(ball=ball, robots=robots)).view()
        for mode in ("static", "track", "active"):
            goalie = Goalie(mode)
            goalie.reset(rng)
            action = goalie.act(observation(view, "goalie"))
            left, right, hunting = compiled_act(goalie, view)
            assert (left, right) == (action.left, action.right), (mode, trial)
            assert hunting == goalie.hunting
            if mode == "active":
                key = "hunting" if hunting else "still" if (left, right) == (0.0, 0.0) else "line"
                counts[key] += 1
    assert counts["hunting"] > 30 and counts["line"] > 30, counts


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf"), 1e300])
def test_compiled_goalie_acts_as_goalie_act_on_non_finite_poses(value):
    """A ball or goalie pose that is NaN, infinite or huge (no trial has made one): the same
    wheel commands, NaN for NaN, bit for bit."""
    import struct

    spec = load_world("phase2_v1")
    rng = np.random.default_rng(3)
    view = World.from_rng(spec, rng).view()
    me = view.robots["goalie"]
    changes = [("ball", {"x": value}), ("ball", {"y": value}),
               ("goalie", {"x": value}), ("goalie", {"y": value})]
    if not np.isinf(value):  # World.view wraps an infinite angle to NaN: never an inf heading
        changes.append(("goalie", {"heading": value}))
    for what, fields in changes:
        if what == "ball":
            odd = view._replace(ball=view.ball._replace(**fields))
        else:
            odd = view._replace(robots={**view.robots, "goalie": me._replace(**fields)})
        for mode in ("static", "track", "active"):
            goalie = Goalie(mode)
            goalie.reset(rng)
            action = goalie.act(observation(odd, "goalie"))
            left, right, hunting = compiled_act(goalie, odd)
            bits = [struct.pack("<d", v) for v in (left, right, action.left, action.right)]
            assert bits[:2] == bits[2:], (mode, what, fields, (left, right), action)
            assert hunting == goalie.hunting
