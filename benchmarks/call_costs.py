"""What the pieces of a control tick cost from Python: one call of each kind, in microseconds.

    .venv/bin/python benchmarks/call_costs.py [--calls 200000]

The trial loop's per-tick Python is what keeps a generation above the co-evolution issue's aim
(see ``benchmarks/generation.py``). This prints the cost of each kind of call it makes or a
compiled tick would make: a Chipmunk getter and setter through pymunk's cffi functions,
``cpSpaceStep`` on the phase-2 world at its start poses (at rest, so cheaper than in play), a
numba call with eight small arrays and with a ``numpy.random.Generator`` among its arguments,
the analytic camera noise's draws for one frame, and how many Chipmunk calls the Python world
tick (``kernels="numpy"``) makes; the compiled tick (:mod:`neatsoccer.world.compiled`) makes
the same calls from compiled code. Each timed figure is the best of five runs of ``--calls``
calls. Without numba the numba figures are null.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from neatsoccer.kernels import numba_imports  # noqa: E402
from neatsoccer.vision.spec import CameraSpec  # noqa: E402
from neatsoccer.world import chipmunk as cp  # noqa: E402
from neatsoccer.world.loading import load_world  # noqa: E402
from neatsoccer.world.scenario import draw_scenario  # noqa: E402
from neatsoccer.world.state import Action  # noqa: E402
from neatsoccer.world.world import World  # noqa: E402


def best_us(call: Callable[[], object], calls: int, repeats: int = 5) -> float:
    """Microseconds per call of ``call``, the best of ``repeats`` runs of ``calls`` calls."""
    call()
    best = float("inf")
    for _ in range(repeats):
        started = time.perf_counter()
        for _ in range(calls):
            call()
        best = min(best, time.perf_counter() - started)
    return round(best * 1e6 / calls, 3)


def numba_calls(calls: int) -> dict[str, float | None]:
    """A numba call with eight small arrays, and with a Generator as well."""
    if not numba_imports():
        return {"numba_call_8_arrays_us": None, "numba_call_with_generator_us": None}
    import numba

    @numba.njit
    def arrays(a, b, c, d, e, f, g, h):
        return a[0] + b[0] + c[0] + d[0] + e[0] + f[0] + g[0] + h[0]

    @numba.njit
    def with_generator(a, b, c, d, e, f, g, h, rng):
        return a[0] + b[0] + c[0] + d[0] + e[0] + f[0] + g[0] + h[0] + rng.random()

    data = [np.zeros(8) for _ in range(8)]
    rng = np.random.default_rng(0)
    return {"numba_call_8_arrays_us": best_us(lambda: arrays(*data), calls),
            "numba_call_with_generator_us": best_us(lambda: with_generator(*data, rng),
                                                    calls)}


def chipmunk_calls_per_tick(ticks: int = 20) -> dict[str, float]:
    """How many Chipmunk functions one control tick of the phase-2 world calls from Python
    (``World.step`` and ``World.view`` on the Python tick, all three robots driving), counted
    with a profile hook: the body and joint calls, and the ``cpSpaceStep`` calls apart."""
    spec = load_world("phase2_v1")
    world = World(spec, draw_scenario(spec, np.random.default_rng(0)), "numpy")
    actions = {name: Action(0.5, 0.3) for name in world.robots}
    counts = {"body": 0, "step": 0}

    def count(_frame, event, function) -> None:
        name = getattr(function, "__name__", "")
        if event == "c_call" and name.startswith("cp"):
            counts["step" if name == "cpSpaceStep" else "body"] += 1

    sys.setprofile(count)
    try:
        for _ in range(ticks):
            world.step(actions)
            world.view()
    finally:
        sys.setprofile(None)
    return {"world_chipmunk_calls_per_tick": counts["body"] / ticks,
            "world_space_steps_per_tick": counts["step"] / ticks}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200_000)
    args = parser.parse_args(argv)
    if args.calls < 1:
        parser.error(f"--calls {args.calls}: must be >= 1")
    spec = load_world("phase2_v1")
    world = World.from_rng(spec, np.random.default_rng(0))
    body = cp.handle(world.robots["player"].body)
    space = cp.handle(world.space)
    dt = spec.physics.physics_dt
    colours = len(CameraSpec().colours)
    rng = np.random.default_rng(1)
    result = {
        "benchmark": "call_costs", "calls": args.calls,
        "cffi_get_position_us": best_us(lambda: cp.get_position(body), args.calls),
        "cffi_set_velocity_us": best_us(lambda: cp.set_velocity(body, (0.1, 0.2)), args.calls),
        "cffi_space_step_us": best_us(lambda: cp.space_step(space, dt), args.calls // 10),
        **numba_calls(args.calls),
        **chipmunk_calls_per_tick(),
        "analytic_noise_draws_per_frame_us": best_us(
            lambda: (rng.standard_normal((colours, 4)), rng.random(colours)), args.calls // 10),
    }
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
