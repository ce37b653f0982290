"""What the PettingZoo face costs per control tick against neatsoccer's own trial loop.

Prints JSON. The same trials (same world, seeds, cameras and scripted controllers: ``striker``
for the player, ``chase`` for the defender, the world's goalie) are played two ways, in turns,
in one run:

- ``own_loop``: ``run_trial`` records the Trace, then the player's and the defender's fitness
  modules score it once (what a generation does per match);
- ``env``: a ``SoccerParallelEnv`` with the player and the defender as agents (``blobs``
  encoder), the same scripts acting for them on ``env.observation_of(agent)`` and handing
  their actions in as arrays, as a learner would; per-tick rewards from the composite
  modules' counts (:mod:`neatsoccer.learn.rewards`; with numba, each agent's counts and
  observation in one compiled call, :mod:`neatsoccer.learn.compiled`);
- ``env_no_rewards``: the same with ``rewards=False``: observations, actions and the record,
  without the per-tick counts.

Each way's ticks are checked to be the own loop's (the env plays the same trial). Times are the
process's CPU time (``time.process_time``), so waits on a machine shared with other work do not
count, and each trial's time is its fastest of ``--repeats`` plays. Reported: microseconds per
tick (summed trial times / ticks), ticks per second, and each env's ratio to the own loop:
``added_cost`` = ratio - 1. The issue's aim is
an added cost of at most 0.2. Run: ``python benchmarks/env_overhead.py``.
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from neatsoccer.control.resolve import resolve_controller
from neatsoccer.fitness.registry import make_fitness
from neatsoccer.kernels import default_kernels
from neatsoccer.learn.parallel import SoccerParallelEnv
from neatsoccer.sim.trial import TrialOptions, run_trial, trial_streams
from neatsoccer.vision.camera import CameraRig
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world

SCRIPTS = {"player": "striker", "defender": "chase", "goalie": "goalie"}
AGENTS = ("player", "defender")


def own_loop(spec, seed, ticks, rig, controllers, fitness) -> int:
    trace = run_trial(spec, seed, controllers, rig, TrialOptions(ticks=ticks))
    for agent in AGENTS:
        fitness[agent].evaluate(trace, agent)
    return trace.ticks


def through_env(env, seed, controllers) -> int:
    env.reset(seed=seed)
    streams = trial_streams(seed, env.episode.spec.robot_names)
    for agent in AGENTS:
        controllers[agent].reset(streams[agent])
    ticks = 0
    while env.agents:
        actions = {}
        for agent in AGENTS:
            action = controllers[agent].act(env.observation_of(agent))
            actions[agent] = np.array((action.left, action.right, 1.0 if action.kick else 0.0))
        env.step(actions)
        ticks += 1
    return ticks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="phase2_wall_v1")
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--ticks", type=int, default=250)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    spec = load_world(args.world)
    camera = CameraSpec()
    rig = CameraRig(camera, AGENTS)
    controllers = {n: resolve_controller(s, spec, n) for n, s in SCRIPTS.items()}
    fitness = {"player": make_fitness("player_composite"),
               "defender": make_fitness("defender_composite")}
    envs = {"env": SoccerParallelEnv(spec, agents=AGENTS, ticks=args.ticks, camera=camera),
            "env_no_rewards": SoccerParallelEnv(spec, agents=AGENTS, ticks=args.ticks,
                                                camera=camera, rewards=False)}
    ways = {"own_loop": lambda seed: own_loop(spec, seed, args.ticks, rig, controllers,
                                              fitness)}
    for name, env in envs.items():
        ways[name] = lambda seed, env=env: through_env(env, seed, controllers)
    seeds = list(range(args.trials))
    for play in ways.values():  # warm up: numba's cache, first imports
        play(seeds[0])
    best: dict[tuple[str, int], float] = {}
    ticks = dict.fromkeys(ways, 0)
    for repeat in range(args.repeats):
        for seed in seeds:  # the ways in turns, trial by trial, so a busy spell hits all
            for name, play in ways.items():
                started = time.process_time()
                played = play(seed)
                spent = time.process_time() - started
                best[name, seed] = min(spent, best.get((name, seed), spent))
                if repeat == 0:
                    ticks[name] += played
    if len(set(ticks.values())) != 1:
        raise SystemExit(f"the ways played different trials: ticks {ticks}")
    us = {name: sum(best[name, seed] for seed in seeds) * 1e6 / ticks[name] for name in ways}
    base = us["own_loop"]
    print(json.dumps({
        "benchmark": "env_overhead",
        "world": spec.id,
        "agents": list(AGENTS),
        "scripts": SCRIPTS,
        "trials": args.trials,
        "ticks_played": ticks["own_loop"],
        "repeats": args.repeats,
        "clock": "process CPU time, each trial's fastest of the repeats",
        "kernels": default_kernels(),
        "camera_mode": camera.mode,
        "us_per_tick": {name: round(value, 1) for name, value in us.items()},
        "ticks_per_second": {name: round(1e6 / value) for name, value in us.items()},
        "ratio_to_own_loop": {name: round(us[name] / base, 3) for name in envs},
        "added_cost": {name: round(us[name] / base - 1.0, 3) for name in envs},
        "aim_added_cost": 0.2,
        "python": platform.python_version(),
    }, indent=2))


if __name__ == "__main__":
    main()
