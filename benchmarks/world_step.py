"""Microseconds per control tick of the phase-2 world, against the pymunk-only floor.

Prints JSON. ``world_tick_us`` is ``World.step`` with scripted wheel commands (drive updates,
kicker, stall detection, collision callbacks, event records), once per kernel setting
(``numpy``: the Python tick; ``numba``, when it imports: the compiled one, see
:mod:`neatsoccer.kernels`) in ``world_tick_us_by_kernels``; ``pymunk_floor_us`` is Chipmunk's
own step (``cpSpaceStep``, what ``space.step`` calls) at the same substeps on the same bodies,
so the ratio is what our Python layer costs above the physics itself. Also reported:
building a fresh world (done once per trial). Run: ``python benchmarks/world_step.py``.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import time

import numpy as np
import pymunk

from neatsoccer.kernels import KERNELS, default_kernels, numba_imports
from neatsoccer.world import chipmunk as cp
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.state import Action
from neatsoccer.world.world import World


def scripted_actions(names: list[str], ticks: int) -> list[dict[str, Action]]:
    """Deterministic, varied wheel commands: each robot weaves and kicks now and then."""
    plan = []
    for t in range(ticks):
        step = {}
        for i, name in enumerate(names):
            phase = 0.07 * t + 1.3 * i
            step[name] = Action(math.cos(phase), math.cos(phase + 0.8), kick=(t + i) % 9 == 0)
        plan.append(step)
    return plan


def time_world(spec, seeds, plan, kernels: str) -> tuple[float, float]:
    build, tick = [], []
    for seed in seeds:
        t0 = time.perf_counter()
        world = World(spec, draw_scenario(spec, np.random.default_rng(seed)), kernels)
        t1 = time.perf_counter()
        for actions in plan:
            world.step(actions)
        t2 = time.perf_counter()
        build.append((t1 - t0) * 1e6)
        tick.append((t2 - t1) * 1e6 / len(plan))
    return statistics.median(build), statistics.median(tick)


def time_floor(spec, seeds, ticks) -> float:
    substeps, dt = spec.physics.substeps, spec.physics.physics_dt
    per_tick = []
    for seed in seeds:
        world = World.from_rng(spec, np.random.default_rng(seed))
        for robot in world.robots.values():  # move, so contacts happen as in the world run
            robot.control.velocity = (0.3, 0.1)
        step, space = cp.space_step, cp.handle(world.space)
        t0 = time.perf_counter()
        for _ in range(ticks * substeps):
            step(space, dt)
        per_tick.append((time.perf_counter() - t0) * 1e6 / ticks)
    return statistics.median(per_tick)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="phase2_v1")
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--ticks", type=int, default=250)
    args = parser.parse_args()
    spec = load_world(args.world)
    seeds = list(range(args.trials))
    plan = scripted_actions(list(spec.robot_names), args.ticks)
    kernels = KERNELS if numba_imports() else ("numpy",)
    for setting in kernels:
        time_world(spec, seeds[:2], plan, setting)  # warm up (numba: load the cache)
    floor = time_floor(spec, seeds, args.ticks)
    timed = {setting: time_world(spec, seeds, plan, setting) for setting in kernels}
    build, tick = timed[default_kernels()]
    print(json.dumps({
        "benchmark": "world_step",
        "world": spec.id,
        "robots": len(spec.robots),
        "substeps_per_tick": spec.physics.substeps,
        "ticks_per_trial": args.ticks,
        "trials": args.trials,
        "pymunk_floor_us": round(floor, 2),
        "kernels": default_kernels(),
        "world_tick_us": round(tick, 2),
        "world_tick_over_floor": round(tick / floor, 2),
        "world_tick_us_by_kernels": {k: round(t, 2) for k, (_, t) in timed.items()},
        "world_build_us": round(build, 1),
        "python": platform.python_version(),
        "pymunk": pymunk.version,
    }, indent=2))


if __name__ == "__main__":
    main()
