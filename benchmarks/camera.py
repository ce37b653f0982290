"""Camera cost per frame, against the physics it rides on.

    .venv/bin/python benchmarks/camera.py [--quick] [--out FILE]

Prints JSON: microseconds per frame for the analytic camera, the image camera (whole, and on
numpy and OpenCV also its render alone, extraction alone and noise alone), and both modes in a
CameraRig of the three robots' cameras (per camera frame), at the default resolution and at 2x
and 4x it; ``rig_call_us``, the reference workload's rig (the player's and the defender's
cameras, default resolution) per ``CameraRig.observe`` call, noise-free and with the default
noise, in both modes; and
the physics measured in the same run: ``pymunk_step_us`` (one ``Space.step`` of the phase-2
world) and ``world_tick_us`` (one ``World.step`` control tick: 5 physics steps plus the world's
own bookkeeping). ``ratios`` divide each camera figure by both. ``image_noise_us`` is the
image mode's pixel noise and colour jitter alone (numpy), ``pixel_noise_draws_us`` the generator
calls of its pixel noise alone (which no faster code can skip: the noise is those bits), and
``reference_generation_s`` those and a whole noisy image frame at the default resolution times
the reference workload's camera frames per generation (2 cameras x 90 matches x 250 ticks).

The figures of both modes come once per camera kernel (``numpy``, and ``numba`` when it
imports; see ``neatsoccer.kernels``), timed alternately in the same run, and ``numba_speedup``
divides each numpy figure by its numba twin.

Frames are the three robots' views of 180 phase-2 scenes: 12 trials (start poses drawn from the
world file) of 15 ticks of random play, in trial order as a trial runner would see them. Each
figure is the best of several repeats, so it measures the code, not the neighbours.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from neatsoccer.kernels import numba_imports  # noqa: E402
from neatsoccer.vision import (  # noqa: E402
    DEFAULT_NOISE,
    NOISE_OFF,
    Camera,
    CameraRig,
    CameraSpec,
)
from neatsoccer.vision.noise import corrupt_image, grain_draws  # noqa: E402
from neatsoccer.world.loading import load_world  # noqa: E402
from neatsoccer.world.state import Action  # noqa: E402
from neatsoccer.world.world import World  # noqa: E402

RESOLUTIONS = ((64, 48), (128, 96), (256, 192))
REFERENCE_FRAMES = 2 * 30 * 3 * 250
"""Camera frames of one generation of the reference workload: the player's and the
defender's cameras in each of 30 x 3 matches of 250 control ticks."""
WORLD = "phase2_v1"


def best_us(run: Callable[[], int], repeats: int) -> float:
    """Best over ``repeats`` of microseconds per item; ``run`` returns how many items it did."""
    return best_of({"run": run}, repeats)["run"]


def best_of(runs: dict[str, Callable[[], int]], repeats: int) -> dict[str, float]:
    """:func:`best_us` of each run, the runs taking turns in every repeat, so that a busy
    spell on the machine slows them alike."""
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(repeats):
        for name, run in runs.items():
            start = time.perf_counter()
            items = run()
            best[name] = min(best[name], (time.perf_counter() - start) / items * 1e6)
    return best


KERNELS = ("numpy", "numba") if numba_imports() else ("numpy",)
"""The cameras' kernels measured here."""


def speedups(figures: dict[str, float]) -> dict[str, float]:
    """Each ``..._numpy_us`` figure divided by its ``..._numba_us`` twin."""
    return {key.removesuffix("_numpy_us"): round(value / figures[numba], 2)
            for key, value in figures.items() if key.endswith("_numpy_us")
            and (numba := key.removesuffix("_numpy_us") + "_numba_us") in figures}


def random_play(world: World, rng: np.random.Generator) -> dict[str, Action]:
    return {n: Action(float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1))) for n in world.robots}


def scenes(trials: int, ticks: int) -> list:
    """Views as a trial produces them: one world per trial, stepped with random play."""
    spec = load_world(WORLD)
    views = []
    for seed in range(trials):
        rng = np.random.default_rng(seed)
        world = World.from_rng(spec, rng)
        for _ in range(ticks):
            views.append(world.view())
            world.step(random_play(world, rng))
    return views


def physics(repeats: int, ticks: int) -> dict[str, float]:
    spec = load_world(WORLD)

    def world_ticks() -> int:
        rng = np.random.default_rng(0)
        world = World.from_rng(spec, rng)
        actions = [random_play(world, rng) for _ in range(ticks)]
        start = time.perf_counter()
        for action in actions:
            world.step(action)
        world_ticks.elapsed = time.perf_counter() - start  # type: ignore[attr-defined]
        return ticks

    def space_steps() -> int:
        rng = np.random.default_rng(0)
        world = World.from_rng(spec, rng)
        for _ in range(5):
            world.step(random_play(world, rng))  # get things moving
        dt = spec.physics.physics_dt
        step = world.space.step
        for _ in range(ticks * spec.physics.substeps):
            step(dt)
        return ticks * spec.physics.substeps

    def timed_world() -> float:
        best = float("inf")
        for _ in range(repeats):
            world_ticks()
            best = min(best, world_ticks.elapsed / ticks * 1e6)  # type: ignore[attr-defined]
        return best

    return {"pymunk_step_us": best_us(space_steps, repeats), "world_tick_us": timed_world()}


def camera_figures(width: int, height: int, views: list, repeats: int) -> dict[str, float]:
    def camera(mode: str, noise=NOISE_OFF, kernels: str = "numpy") -> dict[str, Camera]:
        spec = CameraSpec(mode=mode, width_px=width, height_px=height, noise=noise)
        return {name: Camera(spec, name, kernels) for name in views[0].robots}

    frames = [(name, view) for view in views for name in view.robots]
    image = camera("image")
    images = [image[name].image(view) for name, view in frames]

    def each(cameras: dict[str, Camera], call: str, rng=None) -> Callable[[], int]:
        def run() -> int:
            for name, view in frames:
                method = getattr(cameras[name], call)
                method(view) if rng is None else method(view, rng)
            return len(frames)
        return run

    def extraction() -> int:
        extract = image["player"].extract
        for picture in images:
            extract(picture)
        return len(images)

    noise_rng = np.random.default_rng(3)

    doubles = np.empty(grain_draws(height * width * 3))

    def pixel_noise_draws() -> int:
        # The generator calls of a frame's pixel noise: its doubles, three 16-bit indices each.
        for _ in images:
            noise_rng.random(out=doubles)
        return len(images)

    def image_noise() -> int:
        for picture in images:
            corrupt_image(picture, DEFAULT_NOISE, noise_rng)
        return len(images)

    def rig(mode: str, noise=NOISE_OFF, kernels: str = "numpy") -> Callable[[], int]:
        spec = CameraSpec(mode=mode, width_px=width, height_px=height, noise=noise)
        cameras = CameraRig(spec, tuple(views[0].robots), kernels)
        generator = None if noise is NOISE_OFF else np.random.default_rng(2)

        def run() -> int:
            for view in views:
                cameras.observe(view, generator)
            return len(views) * len(cameras.robots)
        return run

    rng = np.random.default_rng(1)
    observed = {}
    for mode in ("analytic", "image"):
        for kernels in KERNELS:
            observed |= {
                f"{mode}_rig_{kernels}_us": rig(mode, kernels=kernels),
                f"{mode}_rig_noisy_{kernels}_us": rig(mode, DEFAULT_NOISE, kernels),
                f"{mode}_{kernels}_us": each(camera(mode, kernels=kernels), "observe"),
                f"{mode}_noisy_{kernels}_us": each(camera(mode, DEFAULT_NOISE, kernels),
                                                   "observe", rng)}
    return {
        **best_of(observed, repeats),
        "layers_us": best_us(each(camera("analytic"), "layers"), repeats),
        "image_render_us": best_us(each(image, "image"), repeats),
        "extraction_us": best_us(extraction, repeats),
        "image_noise_us": best_us(image_noise, repeats),
        "pixel_noise_draws_us": best_us(pixel_noise_draws, repeats),
    }


def rig_calls(views: list, repeats: int) -> dict[str, float]:
    """Microseconds per ``CameraRig.observe`` call of the evolution loop's rig: the player's
    and the defender's cameras at the default resolution."""
    robots = ("player", "defender")
    runs = {}
    for mode, kernels in [(m, k) for m in ("analytic", "image") for k in KERNELS]:
        for label, noise in (("", NOISE_OFF), ("_noisy", DEFAULT_NOISE)):
            rig = CameraRig(CameraSpec(mode=mode, noise=noise), robots, kernels)
            generator = None if noise is NOISE_OFF else np.random.default_rng(2)

            def run(rig=rig, generator=generator) -> int:
                for view in views:
                    rig.observe(view, generator)
                return len(views)

            runs[f"{mode}{label}_{kernels}_us"] = run
    return {key: round(value, 1) for key, value in best_of(runs, repeats).items()}


def numba_version() -> str | None:
    if not numba_imports():
        return None
    import numba

    return numba.__version__


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer scenes and repeats")
    parser.add_argument("--out", type=Path, help="also write the JSON here")
    args = parser.parse_args(argv)
    repeats = 3 if args.quick else 7
    views = scenes(4 if args.quick else 12, 5 if args.quick else 15)
    result: dict = {
        "benchmark": "camera", "world": WORLD, "frames": 3 * len(views), "repeats": repeats,
        "python": platform.python_version(), "numpy": np.__version__,
        "opencv": cv2.__version__, "numba": numba_version(), "machine": platform.machine(),
    }
    result.update(physics(repeats, 100 if args.quick else 400))
    result["rig_call_us"] = rig_calls(views, repeats)
    result["rig_call_numba_speedup"] = speedups(result["rig_call_us"])
    result["rig_call_ratios_to_world_tick"] = {
        k.removesuffix("_us"): round(v / result["world_tick_us"], 2)
        for k, v in result["rig_call_us"].items()}
    result["resolutions"] = {}
    for width, height in RESOLUTIONS:
        figures = camera_figures(width, height, views, repeats)
        speedup = speedups(figures)
        figures["ratios_to_pymunk_step"] = {k.removesuffix("_us"): round(
            v / result["pymunk_step_us"], 2) for k, v in figures.items()}
        figures["ratios_to_world_tick"] = {k.removesuffix("_us"): round(
            v / result["world_tick_us"], 2) for k, v in figures.items()
            if not isinstance(v, dict)}
        figures["numba_speedup"] = speedup
        result["resolutions"][f"{width}x{height}"] = {
            k: round(v, 1) if isinstance(v, float) else v for k, v in figures.items()}
    default = result["resolutions"]["64x48"]
    result["reference_generation_s"] = {
        key: round(default[f"{key}_us"] * REFERENCE_FRAMES / 1e6, 2)
        for key in (*(f"image_noisy_{k}" for k in KERNELS), "image_noise",
                    "pixel_noise_draws")}
    result["pymunk_step_us"] = round(result["pymunk_step_us"], 2)
    result["world_tick_us"] = round(result["world_tick_us"], 1)
    text = json.dumps(result, indent=2)
    print(text)
    if args.out:
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
