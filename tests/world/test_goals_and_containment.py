"""Goals at both ends, the ball never escaping, and determinism across processes."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from neatsoccer.world.check import ball_outside_field, check_world, random_actions, trajectory
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.state import Action
from neatsoccer.world.world import World


@pytest.mark.parametrize("side, sign", [("left", -1.0), ("right", 1.0)])
def test_kicked_ball_scores_in_either_goal(phase2, side, sign):
    goal_line = sign * phase2.field.length / 2
    heading = 0.0 if sign > 0 else math.pi
    x = goal_line - sign * 1.5
    reach = phase2.robot("player").length / 2 + phase2.ball.radius + 0.03
    scenario = Scenario(ball=(x + sign * reach, 0.0), robots={
        "player": (x, 0.0, heading), "goalie": (0.0, 2.0, 0.0), "defender": (0.0, -2.0, 0.0)})
    world = World(phase2, scenario)
    events = list(world.step({"player": Action(kick=True)}))
    for _ in range(40):
        events += world.step({})
    goals = [e for e in events if e.kind == "goal"]
    assert len(goals) == 1
    assert goals[0].goal == side and goals[0].robot == "player"
    assert abs(world.view().ball.x) > phase2.field.length / 2  # in the recess


def test_ball_short_of_the_line_is_no_goal(phase2):
    scenario = Scenario(ball=(-phase2.field.length / 2 + 0.12, 0.0), robots={
        "player": (1.0, 0.0, 0.0), "goalie": (0.0, 2.0, 0.0), "defender": (0.0, -2.0, 0.0)})
    world = World(phase2, scenario)
    events = [e for _ in range(10) for e in world.step({})]
    assert not [e for e in events if e.kind == "goal"]


def test_ball_stays_inside_through_100k_ticks_of_full_power_kicks(phase2):
    """Every tick the ball gets a kick three times the kicker's in a random direction, on top of
    random play; over 10^5 control ticks it never leaves the walls and goal recesses."""
    impulse = max(r.kicker.impulse for r in phase2.robots) * 3
    total = 0
    for index in range(20):
        rng = np.random.default_rng([7, index])
        world = World.from_rng(phase2, rng)
        for _ in range(5000):
            angle = rng.uniform(-math.pi, math.pi)
            world.kick_ball(impulse * math.cos(angle), impulse * math.sin(angle))
            world.step(random_actions(world, rng))
            total += 1
            assert not ball_outside_field(world), (index, world.tick, world.ball.position)
    assert total == 100_000


def test_check_world_passes_on_shipped_worlds(phase2, phase1):
    for spec in (phase1, phase2):
        result = check_world(spec, scenarios=5, ticks=100)
        assert result.ok, result.problems


def test_same_seed_same_trajectory_in_a_fresh_process(phase2):
    here = trajectory(phase2, seed=11, ticks=120)
    code = ("import json,sys; from neatsoccer.world.loading import load_world; "
            "from neatsoccer.world.check import trajectory; "
            "print(json.dumps(trajectory(load_world('phase2_v1'), 11, 120).tolist()))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    there = np.asarray(json.loads(out.stdout))
    assert there.shape == here.shape
    assert np.array_equal(there, here)  # bit for bit (JSON round-trips doubles exactly)
    assert not np.array_equal(trajectory(phase2, seed=12, ticks=120), here)
