"""Calling C by address from compiled code (neatsoccer.ccall) gives what Python gets."""

import math

import numpy as np
import pytest

from neatsoccer.kernels import numba_imports

pytestmark = pytest.mark.skipif(not numba_imports(), reason="numba is not installed")


def test_libm_by_address_is_pythons_math():
    import numba

    from neatsoccer.ccall import libm, of_double

    @numba.njit
    def each(function, values, out):
        for i in range(values.shape[0]):
            out[i] = of_double(function, values[i])

    values = np.random.default_rng(0).normal(0.0, 10.0, 2000)
    for name in ("cos", "sin", "exp", "tanh"):
        out = np.empty_like(values)
        each(libm(name)[0], values, out)
        assert out.tolist() == [getattr(math, name)(v) for v in values.tolist()], name


def test_matmul_by_numpy_blas_is_numpys_matmul():
    import numba

    from neatsoccer.ccall import matmul, numpy_blas

    blas = numpy_blas()
    if blas is None:
        pytest.skip("this numpy does not ship its own OpenBLAS")

    @numba.njit
    def product(dgemm, dgemv, a, b, c):
        matmul(dgemm, dgemv, a, b, c)

    rng = np.random.default_rng(1)
    for trial in range(600):
        m, k = int(rng.integers(2, 40)), int(rng.integers(1, 4))
        n = 1 if trial % 3 == 0 else int(rng.integers(2, 200))
        a = rng.normal(size=(m, k)) * rng.uniform(0.01, 10)
        b = rng.normal(size=(k, n))
        c = np.empty((m, n))
        product(*blas, a, b, c)
        assert np.array_equal(c, a @ b), (m, k, n)


def test_call_python_gives_pythons_own_hypot_and_atan2():
    import numba

    from neatsoccer.ccall import call_python, python_api

    @numba.njit
    def each(api, function, xs, ys, scratch, out):
        for i in range(xs.shape[0]):
            out[i] = call_python(api, function, xs[i], ys[i], scratch)

    rng = np.random.default_rng(2)
    xs, ys = rng.normal(0.0, 3.0, 5000), rng.normal(0.0, 3.0, 5000)
    xs[:10], ys[:10] = 0.0, -0.0  # zeros, both signs
    api, scratch, out = python_api(), np.zeros(2, np.int64), \
        np.empty(5000)
    for function in (math.hypot, math.atan2):
        each(api, id(function), xs, ys, scratch, out)
        expected = [function(x, y) for x, y in zip(xs.tolist(), ys.tolist(), strict=True)]
        assert out.tolist() == expected


def test_numba_caches_are_cleared_when_a_compiled_source_changes(tmp_path):
    from neatsoccer.kernels import COMPILED_SOURCES, refresh_caches

    for name in COMPILED_SOURCES:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(f"# {name}\n")
    cache = tmp_path / "sim" / "__pycache__"
    cache.mkdir()
    kernel = cache / "compiled.decide-1.py311.nbi"
    assert refresh_caches(tmp_path)  # no stamp yet
    kernel.write_text("index")
    assert not refresh_caches(tmp_path) and kernel.exists()  # nothing changed
    (tmp_path / "world" / "robot.py").write_text("STRAIGHT_RADIUS = 99.0\n")
    assert refresh_caches(tmp_path) and not kernel.exists()  # another file's constant changed
