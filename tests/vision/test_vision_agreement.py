"""The two camera modes agree on random noise-free scenes.

The guarantee is exact, not approximate: both modes read the same column layers, and the
analytic twin reproduces the image path's pixels (occlusion), 8-connected components and
largest-blob choice. So the test asks for identical blob rows, which is stricter than the issue's
"centre within one pixel column, area within a tolerance, same seen flag" (asserted too, so a
regression shows which promise broke).
"""

from __future__ import annotations

import numpy as np
import pytest
from vision_scenes import crowded_goal_scene, random_actions, random_scene, random_spec

from neatsoccer.fitness.trace import BLOB_FIELDS
from neatsoccer.vision import NOISE_OFF, Camera, CameraSpec
from neatsoccer.vision.colours import BACKDROP, BGR_TABLE, FLOOR, bgr
from neatsoccer.world.world import World

SEEN, X, AREA = (BLOB_FIELDS.index(k) for k in ("seen", "x", "area"))
AREA_TOLERANCE = 0.0
"""Stated tolerance on the area fraction between the modes: none (they agree exactly)."""


def assert_modes_agree(spec: CameraSpec, scene, robot_name: str) -> np.ndarray:
    image_rows = Camera(spec, robot_name).observe(scene).as_array()
    twin = Camera(CameraSpec(**{**spec.__dict__, "mode": "analytic"}), robot_name)
    analytic_rows = twin.observe(scene).as_array()
    assert np.array_equal(image_rows[:, SEEN], analytic_rows[:, SEEN])
    assert np.all(np.abs(image_rows[:, X] - analytic_rows[:, X]) <= 2 / spec.width_px)
    assert np.all(np.abs(image_rows[:, AREA] - analytic_rows[:, AREA]) <= AREA_TOLERANCE)
    assert np.array_equal(image_rows, analytic_rows)
    return image_rows


def test_modes_agree_on_200_phase2_scenes(phase2):
    spec = CameraSpec(mode="image", noise=NOISE_OFF)
    seen = np.zeros(len(spec.colours))
    for seed in range(200):
        rng = np.random.default_rng(seed)
        world = World.from_rng(phase2, rng)
        for _ in range(seed % 30):
            world.step(random_actions(world, rng))
        scene = world.view()
        for name in scene.robots:
            seen += assert_modes_agree(spec, scene, name)[:, SEEN]
    # The scenes exercise every colour class, not just an empty field.
    assert np.all(seen >= 20), dict(zip(spec.colours, seen, strict=True))


@pytest.mark.parametrize("batch", range(4))
def test_modes_agree_on_random_cameras_and_scenes(geometry, batch):
    rng = np.random.default_rng(1000 + batch)
    for _ in range(50):
        spec = random_spec(rng)
        assert_modes_agree(spec, random_scene(geometry, rng), "player")


def reference_image(camera: Camera, scene) -> np.ndarray:
    """A plain depth-buffer painter: every pixel takes the nearest layer covering it."""
    layers = camera.layers(scene)
    height = camera.spec.height_px
    rows = np.arange(height)[None, :, None]
    cover = (rows >= layers.start[:, None, :]) & (rows < layers.end[:, None, :])
    depth = np.where(cover, layers.depth[:, None, :], np.inf)
    nearest = depth.argmin(axis=0)
    colour = np.take_along_axis(layers.colour, nearest, axis=0)
    background = np.where(np.arange(height)[:, None] + 0.5 < height / 2, BACKDROP, FLOOR)
    return BGR_TABLE[np.where(cover.any(axis=0), colour, background)]


def test_the_painter_matches_a_depth_buffer_pixel_for_pixel(geometry):
    rng = np.random.default_rng(7)
    for _ in range(100):
        camera = Camera(random_spec(rng), "player")
        scene = random_scene(geometry, rng)
        assert np.array_equal(camera.image(scene), reference_image(camera, scene))


def test_modes_agree_where_colours_split(geometry):
    rng = np.random.default_rng(99)
    split = 0
    for _ in range(150):
        spec = CameraSpec(mode="image", noise=NOISE_OFF, mount_height_m=float(
            rng.uniform(0.05, 0.15)), robot_height_m=float(rng.uniform(0.45, 0.6)),
            width_px=int(rng.integers(40, 100)), height_px=int(rng.integers(30, 80)))
        scene = crowded_goal_scene(geometry, rng)
        assert_modes_agree(spec, scene, "player")
        image = Camera(spec, "player").image(scene)
        blue = np.nonzero(np.all(image == bgr("blue"), axis=2).any(axis=0))[0]
        split += bool(len(blue) and np.any(np.diff(blue) > 1))
    assert split >= 10  # the scenes do split the goal (15 of these 150 do)
