"""The corruptor: seeded, reproducible, scene-independent in its draws; and perceptual decay."""

from __future__ import annotations

import numpy as np
import pytest

from neatsoccer.vision import NOISE_OFF, Camera, CameraSpec, NoiseSpec
from neatsoccer.vision.decay import Afterimage
from neatsoccer.vision.noise import GRAIN_LEVELS, corrupt_image, draw_grain, grain_table

BALL_AHEAD = (1.2, 0.1)
NOISY = NoiseSpec(pixel_sigma=8.0, colour_jitter=12.0, drop_probability=0.1,
                  blob_jitter_px=0.7)


def camera(mode: str, noise: NoiseSpec = NOISY, **changes) -> Camera:
    return Camera(CameraSpec(mode=mode, noise=noise, **changes), "player")


@pytest.mark.parametrize("mode", ["image", "analytic"])
def test_the_same_seed_gives_the_same_noisy_blobs(scene, mode):
    frame = scene(ball_at=BALL_AHEAD)
    runs = []
    for seed in (5, 5, 6):
        rng = np.random.default_rng(seed)
        cam = camera(mode)
        runs.append(np.stack([cam.observe(frame, rng).as_array() for _ in range(20)]))
    assert np.array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0], runs[2])


def test_the_same_seed_gives_the_same_noisy_image(scene):
    frame = scene(ball_at=BALL_AHEAD)
    cam = camera("image")
    first = cam.image(frame, np.random.default_rng(3))
    again = cam.image(frame, np.random.default_rng(3))
    clean = cam.image(frame)
    assert np.array_equal(first, again)
    assert not np.array_equal(first, clean)
    assert np.abs(first.astype(int) - clean).mean() < 20


def test_no_generator_means_no_noise(scene):
    frame = scene(ball_at=BALL_AHEAD)
    assert camera("image").observe(frame) == camera("image", NOISE_OFF).observe(frame)
    assert camera("analytic").observe(frame) == camera("analytic", NOISE_OFF).observe(frame)


@pytest.mark.parametrize("mode", ["image", "analytic"])
def test_draws_per_frame_do_not_depend_on_the_scene(scene, mode):
    states = []
    for ball_at in (BALL_AHEAD, (-2.0, -2.0)):  # seen, and behind the camera
        rng = np.random.default_rng(11)
        camera(mode).observe(scene(ball_at=ball_at), rng)
        states.append(rng.bit_generator.state["state"]["state"])
    assert states[0] == states[1]


@pytest.mark.parametrize("mode", ["image", "analytic"])
def test_dropped_sightings(scene, mode):
    frame = scene(ball_at=BALL_AHEAD)
    always = camera(mode, NoiseSpec(drop_probability=1.0))
    assert not any(b.seen for b in always.observe(frame, np.random.default_rng(0)).values())
    some = camera(mode, NoiseSpec(drop_probability=0.3))
    rng = np.random.default_rng(1)
    seen = [some.observe(frame, rng)["red"].seen for _ in range(400)]
    assert 0.6 < np.mean(seen) < 0.8


def test_mild_pixel_noise_keeps_the_ball_near_its_clean_blob(scene):
    frame = scene(ball_at=BALL_AHEAD)
    clean = camera("image", NOISE_OFF).observe(frame)["red"]
    noisy_camera = camera("image", NoiseSpec(pixel_sigma=6.0, colour_jitter=10.0))
    rng = np.random.default_rng(2)
    for _ in range(20):
        blob = noisy_camera.observe(frame, rng)["red"]
        assert blob.seen
        assert abs(blob.x - clean.x) <= 2 / 64
        assert blob.area == pytest.approx(clean.area, rel=0.25)


def test_analytic_blob_jitter_moves_edges_by_about_the_stated_pixels(scene):
    frame = scene(ball_at=BALL_AHEAD)
    clean = camera("analytic", NOISE_OFF).observe(frame)["red"]
    jittery = camera("analytic", NoiseSpec(blob_jitter_px=0.5))
    rng = np.random.default_rng(4)
    xs = np.array([jittery.observe(frame, rng)["red"].x for _ in range(300)])
    # The centre moves by the mean of two edges' jitter: sigma 0.5 / sqrt(2) pixels.
    shift_px = (xs - clean.x) * 64 / 2
    assert abs(shift_px.mean()) < 0.1
    assert 0.25 < shift_px.std() < 0.45
    # Image mode ignores it: its edges fray through pixel noise instead.
    image_mode = camera("image", NoiseSpec(blob_jitter_px=0.5))
    assert image_mode.observe(frame, rng)["red"] == camera("image", NOISE_OFF).observe(
        frame)["red"]


def test_the_grain_is_a_discrete_normal():
    table = grain_table()
    assert table.dtype == np.float32 and table.shape == (GRAIN_LEVELS,)
    assert np.all(np.diff(table) > 0) and np.array_equal(table, -table[::-1])
    assert abs(float(table.astype(float).std()) - 1.0) < 1e-4
    assert -4.4 < table[0] < -4.3  # the quantile of 0.5 / 65536
    # Its midpoint quantiles: a quarter of the levels lie below the lower quartile.
    assert np.searchsorted(table, -0.6744897501960817) == GRAIN_LEVELS // 4


def test_pixel_noise_draws_three_indices_per_uniform_and_has_the_stated_sigma():
    rng, twin = np.random.default_rng(4), np.random.default_rng(4)
    indices = draw_grain(rng, 3 * 40_000 - 1)
    twin.random(40_000)
    assert rng.bit_generator.state == twin.bit_generator.state
    assert indices.shape == (3 * 40_000 - 1,) and indices.max() < GRAIN_LEVELS
    for field in range(3):  # each of a double's fields is uniform over the levels
        counts = np.bincount(indices[field::3] >> 12, minlength=16)
        assert counts.min() > 0.9 * counts.mean() and counts.max() < 1.1 * counts.mean()
    grey = np.full((120, 160, 3), 128, dtype=np.uint8)
    noisy = corrupt_image(grey, NoiseSpec(pixel_sigma=6.0), np.random.default_rng(1))
    error = noisy.astype(float) - 128
    assert abs(error.mean()) < 0.05
    assert abs(error.std() - np.hypot(6.0, 1 / np.sqrt(12))) < 0.05  # rint adds 1/12


def test_noise_spec_rejects_bad_values():
    with pytest.raises(ValueError, match="drop_probability = 1.5"):
        NoiseSpec(drop_probability=1.5)
    with pytest.raises(ValueError, match="pixel_sigma = -1"):
        NoiseSpec(pixel_sigma=-1.0)
    assert not NOISE_OFF.enabled and NOISY.enabled


@pytest.mark.parametrize("mode", ["image", "analytic"])
def test_the_ball_afterimage_persists_for_k_ticks_then_fades(scene, mode):
    cam = camera(mode, NOISE_OFF, decay_ticks=3)
    seen = cam.observe(scene(ball_at=BALL_AHEAD, tick=0))
    assert seen["red"].seen
    gone = (-2.0, -2.0)
    for tick in (1, 2, 3):
        frame = cam.observe(scene(ball_at=gone, tick=tick))
        assert frame["red"] == seen["red"]  # indistinguishable from a real sighting
    assert not cam.observe(scene(ball_at=gone, tick=4))["red"].seen
    # Only the ball decays: a goal lost is lost at once.
    facing_goal = (0.0, 0.0, np.pi)
    assert cam.observe(scene(ball_at=gone, player=facing_goal, tick=5))["blue"].seen
    assert not cam.observe(scene(ball_at=gone, tick=6))["blue"].seen


def test_reset_and_a_new_trial_forget_the_afterimage(scene):
    cam = camera("analytic", NOISE_OFF, decay_ticks=5)
    cam.observe(scene(ball_at=BALL_AHEAD, tick=0))
    cam.reset()
    assert not cam.observe(scene(ball_at=(-2.0, -2.0), tick=1))["red"].seen
    cam.observe(scene(ball_at=BALL_AHEAD, tick=7))
    assert not cam.observe(scene(ball_at=(-2.0, -2.0), tick=2))["red"].seen  # tick went back


def test_decay_covers_dropped_sightings(scene):
    cam = camera("analytic", NoiseSpec(drop_probability=0.5), decay_ticks=2)
    rng = np.random.default_rng(8)
    frame = [cam.observe(scene(ball_at=BALL_AHEAD, tick=t), rng)["red"].seen
             for t in range(200)]
    raw = camera("analytic", NoiseSpec(drop_probability=0.5))
    rng = np.random.default_rng(8)
    undecayed = [raw.observe(scene(ball_at=BALL_AHEAD, tick=t), rng)["red"].seen
                 for t in range(200)]
    assert np.mean(frame) > np.mean(undecayed) + 0.2


def test_afterimage_alone():
    memory = Afterimage(2, np.array([True, False]))
    seen = np.array([[1, 0.1, 0.2, 0.1, 0.1, 0.01], [1, 0.5, 0.5, 0.1, 0.1, 0.01]])
    none = np.zeros((2, 6))
    assert np.array_equal(memory.apply(seen, 10), seen)
    out = memory.apply(none, 12)
    assert np.array_equal(out[0], seen[0]) and np.array_equal(out[1], none[1])
    assert np.array_equal(memory.apply(none, 13), none)
    with pytest.raises(ValueError, match="ticks = -1"):
        Afterimage(-1, np.array([True]))
