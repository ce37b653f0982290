"""The compiled image camera (neatsoccer.vision.compiled_image) gives exactly what the numpy
and OpenCV path gives: the same blob rows, the same corrupted images, the same draws.

On random play, random cameras and scenes, scenes where two objects wear one colour (which
the image mode allows), noise heavy enough to move pixels between classes, and on random class
images against OpenCV's labelling, ties included.
"""

from __future__ import annotations

import dataclasses
import itertools

import cv2
import numpy as np
import pytest
from test_vision_kernels import assert_kernels_agree, random_play, with_noise
from vision_scenes import ball, random_scene, random_spec, robot, view

from neatsoccer.vision import DEFAULT_NOISE, NOISE_OFF, Camera, CameraSpec, NoiseSpec
from neatsoccer.vision.blobs import BlobExtractor, _largest
from neatsoccer.vision.colours import bgr
from neatsoccer.vision.noise import grain_table
from neatsoccer.vision.spec import DEFAULT_COLOURS

ROBOTS = ("player", "defender", "goalie")
IMAGE = CameraSpec(mode="image")
GRAINY = NoiseSpec(pixel_sigma=25.0, colour_jitter=30.0, drop_probability=0.2)
"""Noise that moves pixels into and out of classes: blobs fray and split."""
GRAIN_ONLY = NoiseSpec(pixel_sigma=20.0)
SHIFT_ONLY = NoiseSpec(colour_jitter=60.0)


@pytest.mark.parametrize("noise", [NOISE_OFF, DEFAULT_NOISE, GRAINY, GRAIN_ONLY, SHIFT_ONLY],
                         ids=["off", "default", "grainy", "grain-only", "shift-only"])
def test_compiled_image_cameras_agree_on_random_play(phase2, numba_kernels, noise):
    views = random_play(phase2, 6, 25)
    seen = assert_kernels_agree(with_noise(IMAGE, noise), views)
    assert np.all(seen >= 10), seen  # every colour class, many times over


def test_compiled_image_cameras_agree_on_random_cameras_and_scenes(geometry, numba_kernels):
    rng = np.random.default_rng(4000)
    for i in range(60):
        spec = with_noise(random_spec(rng), (NOISE_OFF, DEFAULT_NOISE, GRAINY)[i % 3])
        spec = dataclasses.replace(spec, colour_tolerance=int(rng.integers(0, 40)))
        scenes = [random_scene(geometry, rng) for _ in range(2)]
        assert_kernels_agree(spec, scenes)
        assert_kernels_agree(spec, scenes, ("defender",))


def test_compiled_image_cameras_agree_where_two_objects_share_a_colour(geometry,
                                                                       numba_kernels):
    """The image mode's blobs are whatever the pixels make: a robot wearing the ball's red
    merges with it or competes with it for the largest blob."""
    rng = np.random.default_rng(12)
    scenes = []
    for _ in range(60):
        x, y = float(rng.uniform(-1.0, 0.5)), float(rng.uniform(-1.0, 1.0))
        robots = [robot("player", "green", -2.0, 0.0, 0.0),
                  robot("defender", "red", x, y, float(rng.uniform(-3, 3))),
                  robot("goalie", "blue", -2.5, float(rng.uniform(-1, 1)), 0.0)]
        scenes.append(view(geometry, robots, ball(x + float(rng.uniform(0.3, 0.8)),
                                                  y + float(rng.uniform(-0.5, 0.5)))))
    for noise in (NOISE_OFF, GRAINY):
        assert_kernels_agree(with_noise(IMAGE, noise), scenes, ("player",))


@pytest.mark.parametrize("noise", [NOISE_OFF, DEFAULT_NOISE, GRAINY, GRAIN_ONLY, SHIFT_ONLY],
                         ids=["off", "default", "grainy", "grain-only", "shift-only"])
def test_the_compiled_frame_paints_and_corrupts_the_numpy_image(phase2, numba_kernels, noise):
    spec = with_noise(IMAGE, noise)
    views = random_play(phase2, 3, 20)
    for robots in (ROBOTS, ("goalie",)):
        compiled = Camera(spec, robots[0], "numba").compiled
        cameras = [Camera(spec, name, "numpy") for name in robots]
        rng, expected_rng = np.random.default_rng(3), np.random.default_rng(3)
        for scene in views:
            rows, images = compiled.frame(scene, robots, rng if noise.enabled else None)
            for n, camera in enumerate(cameras):
                image = camera.image(scene, expected_rng if noise.enabled else None)
                assert np.array_equal(images[n], image), (camera.robot, scene.tick)
                if noise.drop_probability > 0:
                    expected_rng.random(len(spec.colours))  # the drop draws, which rows makes
                assert np.array_equal(rows[n], Camera(dataclasses.replace(
                    spec, noise=NOISE_OFF), camera.robot, "numpy").extract(image).as_array()
                    * _kept(rows[n])), (camera.robot, scene.tick)
        assert rng.bit_generator.state == expected_rng.bit_generator.state


def _kept(rows: np.ndarray) -> np.ndarray:
    """1 for the rows a drop left, else 0 (as a column to scale extracted rows by)."""
    return (rows[:, :1] > 0).astype(float)


def _compiled_boxes(classes: np.ndarray, colours: int) -> np.ndarray:
    from neatsoccer.vision.compiled_image import _largest_components

    height, width = classes.shape
    pixels = height * width
    found = np.zeros((colours, 5), dtype=np.int64)
    _largest_components(classes.reshape(-1).astype(np.int64), width,
                        np.empty(pixels, np.int64), np.empty(pixels, np.int64),
                        np.empty((pixels, 4), np.int64), found)
    return found


def test_the_labelling_is_opencvs_on_random_class_images(numba_kernels):
    """Random images of class colours, in blocks and specks: each class's largest
    8-connected component is the one the OpenCV extractor picks, to the pixel count."""
    rng = np.random.default_rng(9)
    extractor = BlobExtractor(DEFAULT_COLOURS, 20, 1)
    palette = np.array([bgr(name) for name in DEFAULT_COLOURS] + [(0, 0, 0)], dtype=np.uint8)
    for _ in range(400):
        height, width = int(rng.integers(1, 20)), int(rng.integers(1, 20))
        block = int(rng.integers(1, 4))
        classes = rng.integers(-1, len(DEFAULT_COLOURS), (-(-height // block),
                                                           -(-width // block)))
        classes = np.kron(classes, np.ones((block, block), dtype=np.int64))[:height, :width]
        specks = rng.random((height, width)) < rng.uniform(0, 0.5)
        classes[specks] = rng.integers(-1, len(DEFAULT_COLOURS), int(specks.sum()))
        assert np.array_equal(_compiled_boxes(classes, len(DEFAULT_COLOURS)),
                              extractor.boxes(palette[classes])), classes


# Two components of 12 pixels whose boxes both start at row 0, column 0: A (the block) and B
# (the hook around it). A's first pixel comes first in reading order.
TIE = np.array([[1, 1, 1, 1, 0, 1],
                [1, 1, 1, 1, 0, 1],
                [1, 1, 1, 1, 0, 1],
                [0, 0, 0, 0, 0, 1],
                [0, 0, 0, 0, 0, 1],
                [0, 0, 0, 0, 0, 1],
                [1, 1, 1, 1, 1, 1]], dtype=np.uint8)


def test_a_full_tie_goes_to_the_first_pixel_in_reading_order(numba_kernels):
    block = (0, 0, 4, 3, 12)  # left, top, width, height, count
    assert tuple(BlobExtractor(("red",), 0, 1).boxes(
        np.where(TIE[..., None] == 1, np.uint8(bgr("red")), np.uint8(0)))[0]) == block
    assert tuple(_compiled_boxes(TIE.astype(np.int64) - 1, 1)[0]) == block
    # Whatever the labelling's numbering: with the hook labelled first, the block still wins.
    count, labels, stats, _ = cv2.connectedComponentsWithStats(TIE, connectivity=8)
    assert count == 3 and tuple(stats[1, :4]) == block[:4]
    swapped = np.choose(labels, [0, 2, 1]).astype(np.int32)
    assert _largest(swapped, stats[[0, 2, 1]]) == 2
    assert _largest(labels, stats) == 1


def test_the_default_pixel_noise_never_changes_a_pixels_class(numba_kernels):
    """What the README says: at the default noise and tolerance, every palette colour keeps
    its class whatever the frame's shift and grain (the kernel then skips the arithmetic);
    a pixel sigma of 7 frays blobs."""
    from neatsoccer.vision.compiled_image import UNFIXED, _fixed_classes

    compiled = Camera(IMAGE, "player", "numba").compiled
    fixed = np.empty((2, len(compiled.above)), dtype=np.int64)
    extremes = [np.array(shift, dtype=np.float32)
                for shift in itertools.product((-10.0, 0.0, 10.0), repeat=3)]
    for shift in extremes:
        _fixed_classes(compiled.above, compiled.below, compiled.bounds, shift, grain_table(),
                       np.float32(DEFAULT_NOISE.pixel_sigma), True, True, fixed)
        assert not np.any(fixed == UNFIXED), shift
    _fixed_classes(compiled.above, compiled.below, compiled.bounds, extremes[-1],
                   grain_table(), np.float32(7.0), True, True, fixed)
    assert np.any(fixed == UNFIXED)
