"""The compiled world tick (neatsoccer.world.compiled) gives exactly what World.step gives."""

import dataclasses
import math

import numpy as np
import pytest

from neatsoccer.kernels import default_kernels, numba_imports
from neatsoccer.world import robot as robot_module
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.spec import GripperSpec, RecoverySpec
from neatsoccer.world.state import Action
from neatsoccer.world.world import World

pytestmark = pytest.mark.skipif(not numba_imports(), reason="numba is not installed")

RECOVERY = RecoverySpec(enabled=True, blocked_ticks=4, backoff_ticks=3, turn_ticks=2)
ODD = (math.nan, math.inf, -math.inf, 7.0, -3.5, 1, 0)
"""Commands a network or a script could send: NaN, infinities, out of range, ints."""


def every_robot(spec, **changes):
    return dataclasses.replace(spec, robots=tuple(dataclasses.replace(r, **changes)
                                                  for r in spec.robots))


def random_action(rng: np.random.Generator) -> Action:
    if rng.random() < 0.05:
        return Action(ODD[rng.integers(len(ODD))], ODD[rng.integers(len(ODD))], True)
    if rng.random() < 0.3:  # flat out ahead: into walls and robots, to stall there
        return Action(1.0, 1.0, bool(rng.random() < 0.3))
    # Mostly forward, so that robots reach walls, each other and the ball.
    left, right = rng.uniform(-0.4, 1.0, size=2)
    return Action(float(left), float(right), bool(rng.random() < 0.3))


def robot_state(world: World) -> list:
    return [(r.left, r.right, r.kick_cooldown, r.stalled, r.stalled_ticks, r.recovery_left,
             r.ball_contacts) for r in world.robots.values()]


def play_both(spec, seed: int, ticks: int, hold: float) -> dict[str, int]:
    """Play the same random trial on both kernels, comparing every tick; counts its events.
    Each robot keeps its command from one tick to the next with probability ``hold``."""
    rng = np.random.default_rng(seed)
    scenario = draw_scenario(spec, rng)
    reference, compiled = World(spec, scenario, "numpy"), World(spec, scenario, "numba")
    assert reference.compiled_tick is None and compiled.compiled_tick is not None
    assert compiled.view() == reference.view()
    counts: dict[str, int] = {}
    held = {name: random_action(rng) for name in spec.robot_names}
    for tick in range(ticks):
        # Held commands push a wall or another robot until the stuck reflex takes over; a
        # robot missing from the actions stands still.
        held = {name: action if rng.random() < hold else random_action(rng)
                for name, action in held.items()}
        actions = {name: action for name, action in held.items() if rng.random() < 0.95}
        if tick % 37 == 36:  # Python's writes reach the compiled tick
            for world in (reference, compiled):
                for robot in world.robots.values():
                    robot.kick_cooldown = 0
        events = reference.step(actions)
        assert compiled.step(actions) == events, f"tick {tick}"
        assert compiled.view() == reference.view(), f"tick {tick}"
        assert robot_state(compiled) == robot_state(reference), f"tick {tick}"
        assert compiled.last_touch == reference.last_touch
        for event in events:
            counts[event.kind] = counts.get(event.kind, 0) + 1
        counts["recovering"] = counts.get("recovering", 0) + sum(
            robot.recovery_left > 0 for robot in compiled.robots.values())
    return counts


@pytest.mark.parametrize("world_id", ["phase1_static_v1", "phase2_v1", "phase2_wall_v1"])
def test_compiled_tick_matches_the_python_tick(world_id):
    spec = load_world(world_id)
    totals: dict[str, int] = {}
    for seed, hold in enumerate((0.0, 0.0, 0.9, 0.9)):
        for kind, count in play_both(spec, seed, 150, hold).items():
            totals[kind] = totals.get(kind, 0) + count
    # The trials did what the comparison needs: kicks, stalls, touches and collisions.
    assert {"kick", "stall", "touch", "collision"} <= set(totals), totals


def test_compiled_tick_matches_with_recovery_and_gripper(phase1):
    gripper = GripperSpec(enabled=True)
    spec = every_robot(phase1, recovery=RECOVERY, gripper=gripper)
    totals: dict[str, int] = {}
    for seed in range(4):
        for kind, count in play_both(spec, 100 + seed, 200, 0.95).items():
            totals[kind] = totals.get(kind, 0) + count
    assert totals["recovering"] > 10, totals  # the reflex had work to do


def test_compiled_world_keeps_the_robot_module_constants():
    from neatsoccer.world import compiled

    # numba's cache checks compiled.py alone, so it keeps its own copy of this constant.
    assert compiled.STRAIGHT_RADIUS == robot_module.STRAIGHT_RADIUS
    compiled.check_calls()  # the probe of every Chipmunk call the tick makes


def test_default_kernels_pick_the_compiled_tick(phase2):
    world = World.from_rng(phase2, np.random.default_rng(0))
    assert world.kernels == default_kernels()
    assert (world.compiled_tick is not None) == (world.kernels == "numba")


def test_a_world_that_cannot_call_chipmunk_warns_and_ticks_in_python(phase2, monkeypatch):
    from neatsoccer.world import compiled

    monkeypatch.setattr(compiled, "calls_problem", lambda: "the probe disagrees")
    monkeypatch.delenv("NEATSOCCER_NUMBA", raising=False)
    with pytest.warns(RuntimeWarning, match="the probe disagrees: the world ticks in Python"):
        world = World.from_rng(phase2, np.random.default_rng(0))
    assert world.kernels == "numpy" and world.compiled_tick is None
    with pytest.raises(RuntimeError, match="the probe disagrees; set NEATSOCCER_NUMBA=0"):
        World(phase2, draw_scenario(phase2, np.random.default_rng(0)), "numba")
