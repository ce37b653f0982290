"""A camera rig computes several robots' cameras together and gives what each camera gives."""

from __future__ import annotations

import numpy as np
import pytest

from neatsoccer.vision import DEFAULT_NOISE, NOISE_OFF, Camera, CameraRig, CameraSpec, NoiseSpec
from neatsoccer.vision.blobs import rows_from_boxes
from neatsoccer.vision.noise import corrupt_rows, noisy_rows_from_boxes
from neatsoccer.world.state import Action
from neatsoccer.world.world import World


@pytest.mark.parametrize("mode", ["image", "analytic"])
@pytest.mark.parametrize("noise", [NOISE_OFF, DEFAULT_NOISE])
def test_a_rig_equals_its_cameras_called_in_order(phase2, mode, noise):
    spec = CameraSpec(mode=mode, noise=noise, decay_ticks=3)
    robots = ("defender", "player", "goalie")
    rig = CameraRig(spec, robots)
    alone = {name: Camera(spec, name) for name in robots}
    world_rng = np.random.default_rng(3)
    world = World.from_rng(phase2, world_rng)
    rig_rng, alone_rng = np.random.default_rng(9), np.random.default_rng(9)
    for _ in range(40):
        view = world.view()
        together = rig.observe(view, rig_rng)
        assert list(together) == list(robots)
        for name in robots:
            assert together[name] == alone[name].observe(view, alone_rng)
        world.step({n: Action(float(world_rng.uniform(-1, 1)), float(world_rng.uniform(-1, 1)))
                    for n in world.robots})
    assert rig_rng.bit_generator.state == alone_rng.bit_generator.state


def test_a_rig_needs_distinct_robots_it_can_find(scene):
    with pytest.raises(ValueError, match="distinct robot names"):
        CameraRig(CameraSpec(), ("player", "player"))
    rig = CameraRig(CameraSpec(noise=NOISE_OFF), ("player", "striker"))
    with pytest.raises(KeyError, match="'striker'"):
        rig.observe(scene())
    rig.reset()


@pytest.mark.parametrize("noise", [NOISE_OFF, DEFAULT_NOISE,
                                   NoiseSpec(drop_probability=0.4, blob_jitter_px=6.0)])
def test_the_fused_finish_equals_rows_then_noise(noise):
    """The analytic camera turns boxes into noisy rows in one pass; it must give what
    ``rows_from_boxes`` then ``corrupt_rows`` give, camera after camera, with the same draws
    (the jitter large enough to push edges out of the image)."""
    width, height, colours = 40, 30, 6
    rng = np.random.default_rng(17)
    for _ in range(50):
        boxes = np.zeros((2, colours, 5), dtype=np.int64)
        for camera, colour in zip(*np.nonzero(rng.random((2, colours)) < 0.6), strict=True):
            w, h = int(rng.integers(1, width + 1)), int(rng.integers(1, height + 1))
            boxes[camera, colour] = (int(rng.integers(0, width - w + 1)),
                                     int(rng.integers(0, height - h + 1)), w, h,
                                     int(rng.integers(1, w * h + 1)))
        shown = np.flatnonzero(rng.random(colours) < 0.8)  # the classes the plan computed
        boxes[:, np.setdiff1d(np.arange(colours), shown)] = 0
        fused_rng, apart_rng = np.random.default_rng(5), np.random.default_rng(5)
        fused = noisy_rows_from_boxes(boxes[:, shown], shown, colours, noise, fused_rng,
                                      width, height, 2)
        apart = np.stack([corrupt_rows(rows_from_boxes(frame, width, height, 2), noise,
                                       apart_rng, "analytic", width, height)
                          for frame in boxes])
        assert np.array_equal(fused, apart)
        assert fused_rng.bit_generator.state == apart_rng.bit_generator.state
