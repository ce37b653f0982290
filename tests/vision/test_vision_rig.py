"""A camera rig computes several robots' cameras together and gives what each camera gives."""

from __future__ import annotations

import numpy as np
import pytest

from neatsoccer.vision import DEFAULT_NOISE, NOISE_OFF, Camera, CameraRig, CameraSpec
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
