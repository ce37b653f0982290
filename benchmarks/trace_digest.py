"""Does a change alter what evolution sees? One hash of many held-out trials' full traces.

    .venv/bin/python benchmarks/trace_digest.py [--trials 10] [--player P] [--defender D]
        [--camera analytic|image]

Plays ``--trials`` held-out scenarios (evaluation seed 0) of every condition of ``evaluate``,
in the v1 worlds and in the wall worlds (twelve conditions), with the shipped player and
defender by default, and prints one SHA-256 of every trace's poses, ball, actions, blobs,
network outputs and events, through the camera the player's file records (``--camera``: in
that mode). A speed-up that claims the same bits must leave it unchanged, on both kernels
(``NEATSOCCER_NUMBA=0`` and ``1``): run it before and after.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import sys
import time

import numpy as np

from neatsoccer.control.resolve import resolve_controller
from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import (
    MOUTH_CONDITIONS,
    WALL_CONDITIONS,
    EvaluationJob,
    held_out_trial,
    recorded_camera,
)
from neatsoccer.vision.camera import Camera
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world


def check(world: str, player: str, defender: str) -> None:
    """Raise NeatsoccerError unless both controllers resolve in ``world`` and their recorded
    cameras agree."""
    spec = load_world(world)
    resolve_controller(player, spec, "player", "--player")
    resolve_controller(defender, spec, "defender", "--defender")
    recorded_camera(player, defender)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=10, help="trials per condition")
    parser.add_argument("--player", default="genomes/phase2-seed1-player.json")
    parser.add_argument("--defender", default="genomes/phase2-seed1-defender.json")
    parser.add_argument("--camera", choices=("analytic", "image"))
    args = parser.parse_args()
    if args.trials < 1:
        parser.error(f"--trials {args.trials}: must be >= 1")
    started = time.perf_counter()
    try:
        for condition in (MOUTH_CONDITIONS[-1], WALL_CONDITIONS[-1]):  # names checked first
            check(condition.world, args.player, args.defender)
    except NeatsoccerError as error:
        print(f"trace_digest: {error}", file=sys.stderr)
        return 2
    job = EvaluationJob.of(args.player, args.defender, None, 250, 4, 0)
    if args.camera:
        job = dataclasses.replace(job, camera=dataclasses.replace(job.camera, mode=args.camera))
    digest = hashlib.sha256()
    played = 0
    for conditions in (MOUTH_CONDITIONS, WALL_CONDITIONS):
        for index, condition in enumerate(conditions):
            for trial in range(args.trials):
                trace, _ = held_out_trial(job, index, condition, trial)
                for array in (trace.poses, trace.ball, trace.actions, *trace.blobs.values(),
                              *trace.outputs.values()):
                    digest.update(np.ascontiguousarray(array).tobytes())
                digest.update(repr(trace.events).encode())
                played += 1
    kernels = Camera(CameraSpec(), "player").kernels
    print(json.dumps({"benchmark": "trace_digest", "trials": played, "kernels": kernels,
                      "camera": job.camera.mode,
                      "player": args.player, "defender": args.defender,
                      "sha256": digest.hexdigest(),
                      "seconds": round(time.perf_counter() - started, 1)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
