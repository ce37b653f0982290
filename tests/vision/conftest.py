"""Fixtures for the camera tests (helpers live in vision_scenes.py)."""

from __future__ import annotations

import os

import pytest
from vision_scenes import ball, robot, view

from neatsoccer.kernels import numba_imports
from neatsoccer.vision import NOISE_OFF, CameraSpec
from neatsoccer.world.geometry import field_geometry


@pytest.fixture()
def numba_kernels():
    """The numba camera kernels' name; the test is skipped where numba is not installed, and
    fails on CI, which must test them."""
    if not numba_imports():
        if os.environ.get("CI"):
            pytest.fail("CI must test the numba camera kernels: install neatsoccer[fast]")
        pytest.skip("numba is not installed (pip install 'neatsoccer[fast]')")
    return "numba"


@pytest.fixture(params=["numpy", "numba"])
def kernels(request):
    """Each camera kernel in turn (see neatsoccer.kernels)."""
    if request.param == "numba":
        return request.getfixturevalue("numba_kernels")
    return request.param


@pytest.fixture(scope="session")
def geometry(phase2):
    return field_geometry(phase2)


@pytest.fixture()
def clean_spec():
    return CameraSpec(noise=NOISE_OFF)


@pytest.fixture()
def scene(geometry):
    """scene(ball=(x, y), player=(x, y, heading), others=[(name, colour, x, y, heading)])

    The player's camera is what the tests look through. Robots not named stand behind the
    player's back, out of its view.
    """

    def make(ball_at=(1.0, 0.0), player=(0.0, 0.0, 0.0), others=None, tick=0):
        if others is None:
            others = [("defender", "grey", -2.5, 2.0, 0.0), ("goalie", "yellow", -2.5, -2.0, 0.0)]
        robots = [robot("player", "green", *player)] + [robot(*o) for o in others]
        return view(geometry, robots, ball(*ball_at), tick)

    return make
