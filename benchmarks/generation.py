"""Seconds per generation of the reference workload, per backend, worker count and camera mode.

The reference workload is the study's: phase 2 (player, defender, active goalie), population 30
per role, 3 trials of 250 control ticks per genome. Each configuration runs ``--generations``
generations in a fresh run directory; the JSON gives the mean seconds per generation, the split
into simulation, camera, controllers (networks and the scripted goalie), fitness and NEAT's
reproduction (summed over workers), ticks per second per core, and the pymunk-only floor for the
same ticks measured in the same run as the yardstick. Each camera mode runs once per kernel
setting (``numpy``, and ``numba`` when it imports; see :mod:`neatsoccer.kernels`: the world's
tick, the controllers and the camera compiled or not), so the compiled code's gain is a ratio
within one run.
Run:
``python benchmarks/generation.py [--generations 3] [--modes analytic image]``; the first
generation is a warm-up (pool start, numba cache) and left out when there are more.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from neatsoccer.evolution.experiment import load_experiment, with_overrides
from neatsoccer.evolution.loop import Coevolution
from neatsoccer.kernels import ENVIRONMENT_VARIABLE, numba_imports
from neatsoccer.world.loading import load_world
from neatsoccer.world.world import World

ROOT = Path(__file__).resolve().parents[1]


def pymunk_floor_us(world_id: str, ticks: int = 2000) -> float:
    """Microseconds per control tick of Chipmunk's own step (5 substeps) on the phase-2
    bodies."""
    import time

    from neatsoccer.world import chipmunk as cp

    spec = load_world(world_id)
    world = World.from_rng(spec, np.random.default_rng(0))
    for robot in world.robots.values():
        robot.control.velocity = (0.3, 0.1)
    step, space = cp.space_step, cp.handle(world.space)
    dt, n = spec.physics.physics_dt, spec.physics.substeps
    started = time.perf_counter()
    for _ in range(ticks * n):
        step(space, dt)
    return (time.perf_counter() - started) * 1e6 / ticks


def measure(experiment, backend: str, workers: int, generations: int) -> dict:
    experiment = with_overrides(experiment, generations=generations, backend=backend,
                                workers=workers)
    with tempfile.TemporaryDirectory() as folder:
        run = Coevolution.start(experiment, Path(folder) / "run")
        run.run()
        lines = run.state.stats
    # The first generation also pays for starting the worker pool and loading (or compiling)
    # the numba kernels; with more than one generation it is left out of the figures.
    lines = lines[1:] if len(lines) > 1 else lines
    wall = [line["wall_time_s"] for line in lines]
    ticks = [line["ticks"] for line in lines]
    split: dict[str, float] = {}
    for line in lines:
        for key, seconds in line["timings_s"].items():
            split[key] = split.get(key, 0.0) + seconds / len(lines)
    cores = 1 if backend == "serial" else workers
    per_generation = sum(wall) / len(wall)
    return {
        "backend": backend, "workers": cores, "camera": experiment.config.camera.mode,
        "kernels": "numba" if os.environ.get(ENVIRONMENT_VARIABLE) == "1" else "numpy",
        "seconds_per_generation": round(per_generation, 3),
        "core_seconds_per_generation": round(per_generation * cores, 3),
        "ticks_per_generation": round(sum(ticks) / len(ticks)),
        "ticks_per_second_per_core": round(sum(ticks) / sum(wall) / cores),
        "split_seconds": {k: round(v, 3) for k, v in split.items()},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiment", default=str(ROOT / "configs" / "study.toml"),
                        help="the reference workload: the study's phase 2")
    parser.add_argument("--generations", type=int, default=3)
    parser.add_argument("--modes", nargs="+", default=["analytic", "image"])
    parser.add_argument("--workers", nargs="+", type=int, default=[os.cpu_count() or 1])
    parser.add_argument("--backends", nargs="+", default=["serial", "process"])
    parser.add_argument("--kernels", nargs="+", choices=["numpy", "numba"],
                        default=["numpy", "numba"] if numba_imports() else ["numpy"],
                        help="kernels (world tick, controllers and camera) to run each mode "
                        "on")
    args = parser.parse_args()
    if "numba" in args.kernels and not numba_imports():
        parser.error("--kernels numba: numba does not import (pip install 'neatsoccer[fast]')")
    base = load_experiment(args.experiment)
    floor = pymunk_floor_us(base.world.id)
    results = []
    settings = [(mode, kernels) for mode in args.modes for kernels in args.kernels]
    for mode, kernels in settings:
        # Worker processes inherit the environment, so this picks every world's and camera's
        # kernels.
        os.environ[ENVIRONMENT_VARIABLE] = "1" if kernels == "numba" else "0"
        experiment = with_overrides(base, camera_mode=mode)
        experiment = dataclasses.replace(experiment, config=dataclasses.replace(
            experiment.config, checkpoint=dataclasses.replace(experiment.config.checkpoint,
                                                              every=1000)))
        for backend in args.backends:
            for workers in ([1] if backend == "serial" else args.workers):
                result = measure(experiment, backend, workers, args.generations)
                result["pymunk_floor_seconds"] = round(
                    floor * result["ticks_per_generation"] / 1e6, 3)
                result["over_floor"] = round(result["core_seconds_per_generation"]
                                             / result["pymunk_floor_seconds"], 1)
                results.append(result)
                print(json.dumps(result), flush=True)
    print(json.dumps({"benchmark": "generation", "experiment": base.config.name,
                      "population": "30 per role (INI)", "trials": base.config.trials,
                      "ticks": base.config.ticks, "pymunk_floor_us_per_tick": round(floor, 2),
                      "study_seconds_per_generation": 3600, "results": results}, indent=1))


if __name__ == "__main__":
    main()
