"""Draws in compiled code (neatsoccer.draws) are the Generator's own: the same numbers to the
bit, and the generator left in the same state, interleaved with its Python methods."""

import numpy as np
import pytest

from neatsoccer.kernels import numba_imports

pytestmark = pytest.mark.skipif(not numba_imports(), reason="numba is not installed")


@pytest.fixture
def drawing():
    from neatsoccer import ccall, draws

    if not ccall.libm_found():
        pytest.skip("no C math library here: the kernels draw in Python")
    return draws


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_compiled_draws_are_the_generators_own(drawing, seed):
    ours, numpys = np.random.default_rng(seed), np.random.default_rng(seed)
    generator = drawing.addresses(ours)
    # 300,000 normals reach the ziggurat's slow paths many times over: about one draw in 67
    # leaves the fast path, one in 4,000 for the tail.
    for size in (1, 7, 24, 1000, 300_000):
        normals = np.empty(size)
        drawing.fill_standard_normal(generator, normals)
        assert np.array_equal(normals.view(np.int64),
                              numpys.standard_normal(size).view(np.int64)), size
        uniforms = np.empty((size, 1))
        drawing.fill_uniform01(generator, uniforms)
        assert np.array_equal(uniforms[:, 0], numpys.random(size)), size
        assert ours.bit_generator.state == numpys.bit_generator.state
    # Python's calls and compiled ones continue one stream.
    drawing.fill_standard_normal(generator, np.empty(5))
    assert np.array_equal(ours.random(3), (numpys.standard_normal(5), numpys.random(3))[1])
    assert ours.bit_generator.state == numpys.bit_generator.state


def test_the_addresses_are_the_generators_state_and_functions(drawing):
    rng = np.random.default_rng(4)
    generator = drawing.addresses(rng)
    assert generator.dtype == np.int64 and generator.shape == (5,)
    assert generator[drawing.STATE] == rng.bit_generator.ctypes.state_address
    assert drawing.uniform01(generator) == np.random.default_rng(4).random()
