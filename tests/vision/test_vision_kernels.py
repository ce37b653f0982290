"""The numba camera kernels give exactly what the numpy ones give (neatsoccer.kernels).

Bit for bit: identical blob rows, noisy and clean, from rigs and single cameras, with the noise
generator left in the same state; on random play, random cameras and scenes, colours split by
occluders, and degenerate poses (rays along walls, cameras against them, the ball at the lens).
And the layers in between, to the last bit of every depth: a one-ulp slip there would almost
never move a row, so the rows alone would not show it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from vision_scenes import (
    ball,
    crowded_goal_scene,
    random_actions,
    random_scene,
    random_spec,
    robot,
    view,
)

from neatsoccer import kernels as camera_kernels
from neatsoccer.vision import DEFAULT_NOISE, NOISE_OFF, Camera, CameraRig, CameraSpec, NoiseSpec
from neatsoccer.world.world import World

ROBOTS = ("player", "defender", "goalie")
HEAVY_NOISE = NoiseSpec(drop_probability=0.3, blob_jitter_px=4.0)
"""Jitter large enough to push blob edges out of the image."""


def assert_kernels_agree(spec: CameraSpec, views: list, robots=ROBOTS) -> np.ndarray:
    """Over ``views`` in order: a numba rig, and numba cameras called one by one, give what a
    numpy rig gives, and draw the same noise. Returns how often each colour was seen."""
    expected_rig = CameraRig(spec, robots, "numpy")
    rig = CameraRig(spec, robots, "numba")
    alone = [Camera(spec, name, "numba") for name in robots]
    generators = [np.random.default_rng(5) if spec.noise.enabled else None for _ in range(3)]
    expected_rng, rig_rng, alone_rng = generators
    seen = np.zeros(len(spec.colours))
    for scene in views:
        expected = expected_rig.observe(scene, expected_rng)
        got = rig.observe(scene, rig_rng)
        for camera in alone:
            blobs = expected[camera.robot]
            assert got[camera.robot] == blobs, (camera.robot, scene)
            assert camera.observe(scene, alone_rng) == blobs, (camera.robot, scene)
            seen += blobs.as_array()[:, 0]
    if spec.noise.enabled:
        assert rig_rng.bit_generator.state == expected_rng.bit_generator.state
        assert alone_rng.bit_generator.state == expected_rng.bit_generator.state
    return seen


def with_noise(spec: CameraSpec, noise: NoiseSpec) -> CameraSpec:
    return dataclasses.replace(spec, noise=noise)


def random_play(spec, trials: int, ticks: int) -> list:
    """The views of ``trials`` trials of random play, ``ticks`` each, in order."""
    views = []
    for seed in range(trials):
        rng = np.random.default_rng(seed)
        world = World.from_rng(spec, rng)
        for _ in range(ticks):
            views.append(world.view())
            world.step(random_actions(world, rng))
    return views


@pytest.mark.parametrize("noise", [NOISE_OFF, DEFAULT_NOISE, HEAVY_NOISE])
def test_kernels_agree_on_random_play(phase2, numba_kernels, noise):
    views = random_play(phase2, 10, 30)
    seen = assert_kernels_agree(CameraSpec(noise=noise, decay_ticks=2), views)
    assert np.all(seen >= 20), seen  # every colour class, many times over


@pytest.mark.parametrize("blas", ["numpy's BLAS", "numpy"])
def test_kernels_agree_with_and_without_numpy_blas(phase2, numba_kernels, monkeypatch, blas):
    """The compiled frame makes the camera's two matrix products with the BLAS numpy calls
    where that gives numpy's bits (checked per shape); without it, numpy makes them."""
    from neatsoccer.vision import compiled

    if blas == "numpy":
        monkeypatch.setattr(compiled, "numpy_blas", lambda: None)
    elif compiled.numpy_blas() is None:
        pytest.skip("this numpy does not ship its own OpenBLAS")
    views = random_play(phase2, 4, 25)
    for robots in (ROBOTS, ("player",)):  # one camera: numpy's product is a matrix-vector one
        rig = CameraRig(CameraSpec(noise=DEFAULT_NOISE), robots, "numba")
        rig.observe(views[0], np.random.default_rng(0))
        prepared = next(iter(rig.cameras[rig.robots[0]].compiled._prepared.values()))
        assert prepared.blas_agrees == (blas != "numpy")
        assert_kernels_agree(CameraSpec(noise=DEFAULT_NOISE), views, robots)


def test_kernels_agree_as_worlds_change(phase1, phase2, numba_kernels):
    """One rig and camera over trials of two worlds in turn, with other robots: every new
    world rebuilds what the compiled frame keeps."""
    views = []
    for seed in range(6):
        rng = np.random.default_rng(seed)
        world = World.from_rng((phase1, phase2)[seed % 2], rng)
        for _ in range(10):
            views.append(world.view())
            world.step(random_actions(world, rng))
    assert_kernels_agree(CameraSpec(noise=DEFAULT_NOISE), views, robots=("player",))


@pytest.mark.parametrize("batch", range(2))
def test_kernels_agree_on_random_cameras_and_scenes(geometry, numba_kernels, batch):
    rng = np.random.default_rng(2000 + batch)
    for i in range(100):
        spec = with_noise(random_spec(rng), (NOISE_OFF, DEFAULT_NOISE, HEAVY_NOISE)[i % 3])
        spec = dataclasses.replace(spec, mode="analytic")
        scenes = [random_scene(geometry, rng) for _ in range(2)]
        assert_kernels_agree(spec, scenes)
        assert_kernels_agree(spec, scenes, ("player",))


def test_kernels_agree_where_colours_split(geometry, numba_kernels):
    rng = np.random.default_rng(77)
    for _ in range(100):
        spec = CameraSpec(noise=DEFAULT_NOISE, mount_height_m=float(rng.uniform(0.05, 0.15)),
                          robot_height_m=float(rng.uniform(0.45, 0.6)),
                          width_px=int(rng.integers(40, 100)),
                          height_px=int(rng.integers(30, 80)))
        assert_kernels_agree(spec, [crowded_goal_scene(geometry, rng)])


def test_kernels_agree_in_degenerate_poses(geometry, numba_kernels):
    """Headings along the field's axes (rays parallel to walls), cameras against the walls,
    the ball at the lens, robots seen from above, a ball taller than the camera, and a camera
    whose range reaches nothing."""
    rng = np.random.default_rng(31)
    for _ in range(150):
        heading = float(rng.choice([0.0, math.pi / 2, math.pi, -math.pi / 2, math.pi / 4]))
        x = float(rng.choice([2.75 - 0.22, -2.75 + 0.22, 0.0]))
        y = float(rng.choice([0.0, 2.75 - 0.19, -2.75 + 0.19]))
        lens_x, lens_y = x + 0.22 * math.cos(heading), y + 0.22 * math.sin(heading)
        distance, bearing = float(rng.uniform(0.11, 0.4)), float(rng.uniform(-1.0, 1.0))
        robots = [robot("player", "green", x, y, heading),
                  robot("defender", "grey", float(rng.uniform(-2, 2)),
                        float(rng.uniform(-2, 2)), heading),
                  robot("goalie", "yellow", -2.5, 0.0, 0.0)]
        scene = view(geometry, robots, ball(lens_x + distance * math.cos(heading + bearing),
                                            lens_y + distance * math.sin(heading + bearing)))
        spec = CameraSpec(noise=HEAVY_NOISE,
                          mount_height_m=float(rng.choice([0.25, 0.15, 0.4])),
                          robot_height_m=float(rng.choice([0.3, 0.1])),
                          range_m=float(rng.choice([8.0, 0.1])),
                          width_px=int(rng.choice([64, 17, 128])),
                          height_px=int(rng.choice([48, 13])))
        assert_kernels_agree(spec, [scene], ("player", "defender"))


def test_the_compiled_cast_is_the_numpy_cast_to_the_bit(phase2, geometry, numba_kernels):
    rng = np.random.default_rng(8)
    world = World.from_rng(phase2, rng)
    cases = []
    for _ in range(100):
        cases.append((CameraSpec(), world.view()))
        world.step(random_actions(world, rng))
    cases += [(dataclasses.replace(random_spec(rng), mode="analytic"),
               random_scene(geometry, rng)) for _ in range(200)]
    cases += [(CameraSpec(mount_height_m=0.1, robot_height_m=0.5),
               crowded_goal_scene(geometry, rng)) for _ in range(50)]
    for spec, scene in cases:
        for robots in (ROBOTS, ("defender",)):
            camera = Camera(spec, robots[0], "numba")
            depth, start, end, wall_colour = camera.compiled.layers(scene, robots)
            cast = camera._caster.cast_layer_major(scene, robots)
            assert np.array_equal(depth.view(np.int64), cast.depth.view(np.int64))
            assert np.array_equal(start, cast.start)
            assert np.array_equal(end, cast.end)
            assert np.array_equal(wall_colour, cast.wall_colour)


def test_the_environment_picks_the_default_kernels(monkeypatch):
    monkeypatch.delenv(camera_kernels.ENVIRONMENT_VARIABLE, raising=False)
    expected = "numba" if camera_kernels.numba_imports() else "numpy"
    assert camera_kernels.default_kernels() == expected
    assert Camera(CameraSpec(), "player").kernels == expected
    monkeypatch.setenv(camera_kernels.ENVIRONMENT_VARIABLE, "0")
    assert camera_kernels.default_kernels() == "numpy"
    assert CameraRig(CameraSpec(), ROBOTS).kernels == "numpy"
    assert CameraRig(CameraSpec(), ROBOTS, "numba" if expected == "numba" else "numpy"
                     ).kernels == expected  # an explicit choice wins
    monkeypatch.setenv(camera_kernels.ENVIRONMENT_VARIABLE, "yes")
    with pytest.raises(ValueError, match="NEATSOCCER_NUMBA='yes': must be 0"):
        camera_kernels.default_kernels()


def test_without_numba_cameras_fall_back_to_numpy(monkeypatch):
    monkeypatch.setattr(camera_kernels, "numba_imports", lambda: False)
    monkeypatch.delenv(camera_kernels.ENVIRONMENT_VARIABLE, raising=False)
    assert Camera(CameraSpec(), "player").kernels == "numpy"
    with pytest.raises(ImportError, match=r"neatsoccer\[fast\]"):
        Camera(CameraSpec(), "player", "numba")
    monkeypatch.setenv(camera_kernels.ENVIRONMENT_VARIABLE, "1")
    with pytest.raises(ImportError, match="numba does not import"):
        CameraRig(CameraSpec(), ROBOTS)


def test_unknown_kernels_are_refused():
    with pytest.raises(ValueError, match="kernels = 'cuda': must be one of numpy, numba"):
        Camera(CameraSpec(), "player", "cuda")
