import pytest

from neatsoccer.world.loading import load_world


@pytest.fixture(scope="session")
def phase2():
    return load_world("phase2_v1")


@pytest.fixture(scope="session")
def phase1():
    return load_world("phase1_static_v1")
