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


@pytest.mark.parametrize("bit_generator", ["MT19937", "Philox", "SFC64", "PCG64DXSM"])
def test_every_numpy_bit_generator_draws_the_same(drawing, bit_generator):
    make = getattr(np.random, bit_generator)
    ours, numpys = np.random.Generator(make(5)), np.random.Generator(make(5))
    generator = drawing.addresses(ours)
    normals, uniforms = np.empty(50_000), np.empty(1_000)
    drawing.fill_standard_normal(generator, normals)
    drawing.fill_uniform01(generator, uniforms)
    numpys_normals = numpys.standard_normal(50_000)
    assert np.array_equal(normals.view(np.int64), numpys_normals.view(np.int64))
    assert np.array_equal(uniforms, numpys.random(1_000))
    ours.integers(0, 7, 3, dtype=np.int32)  # a 32-bit draw, from the generator's buffer
    numpys.integers(0, 7, 3, dtype=np.int32)
    drawing.fill_standard_normal(generator, normals[:9])
    assert np.array_equal(normals[:9], numpys.standard_normal(9))
    # The same state (some bit generators keep theirs in arrays): the same next draws.
    assert np.array_equal(ours.integers(0, 2**31, 9, dtype=np.int32),
                          numpys.integers(0, 2**31, 9, dtype=np.int32))
    assert np.array_equal(ours.random(9), numpys.random(9))


def test_the_addresses_are_the_generators_state_and_functions(drawing):
    rng = np.random.default_rng(4)
    generator = drawing.addresses(rng)
    assert generator.dtype == np.int64 and generator.shape == (5,)
    assert generator[drawing.STATE] == rng.bit_generator.ctypes.state_address
    assert drawing.uniform01(generator) == np.random.default_rng(4).random()


def test_without_the_tables_or_the_c_library_there_are_no_addresses(drawing, monkeypatch):
    monkeypatch.setattr(drawing, "TABLES", False)
    assert drawing.addresses(np.random.default_rng(0)) is None
    monkeypatch.setattr(drawing, "TABLES", True)
    monkeypatch.setattr(drawing, "libm_found", lambda: False)
    assert drawing.addresses(np.random.default_rng(0)) is None
