"""Draws from a numpy Generator in compiled code: bit for bit, and state for state, what its
own ``random`` and ``standard_normal`` methods give.

A ``numpy.random.Generator`` costs about a microsecond a method call from Python, and numba
takes one as an argument only slowly (it unboxes through ctypes), so compiled code that draws
a few dozen numbers a frame pays more for the calls than for the numbers. Every numpy bit
generator offers its C interface (``bit_generator.ctypes``): the address of its state and of
its ``next_uint64`` and ``next_double`` functions. :func:`addresses` gathers them with the C
library's ``exp`` and ``log1p`` (the functions numpy's C code calls; on glibc numpy may bind
an older version of ``exp``'s symbol, which the current one serves); with those,
:func:`standard_normal` is numpy's ``random_standard_normal`` (its 256-layer ziggurat, numba's
copy of numpy's tables) and :func:`uniform01` numpy's ``next_double``, so a compiled draw
advances the very state the Generator's next Python call continues from. Any numpy bit
generator works (each has the interface); the tests try them all.

The addresses are plain integers: the Generator they came from must outlive every use of
them (a freed generator's state is freed memory). :func:`neatsoccer.sim.compiled.play` takes
them per trial from the trial's live generator. A numba without its copy of the tables (they
live in a private module) makes :func:`addresses` give None, and callers draw in Python.
"""

from __future__ import annotations

import ctypes

import numba
import numpy as np

try:
    from numba.np.random._constants import (
        fi_double,
        ki_double,
        wi_double,
        ziggurat_nor_inv_r,
        ziggurat_nor_r,
    )
    TABLES = True
except ImportError:  # tables of the right types, never drawn from: addresses() gives None
    TABLES = False
    fi_double = wi_double = np.zeros(256)
    ki_double = np.zeros(256, dtype=np.uint64)
    ziggurat_nor_inv_r = ziggurat_nor_r = 0.0

from neatsoccer.ccall import get_double, get_uint64, libm, libm_found, of_double
from neatsoccer.kernels import fresh_caches

fresh_caches()  # before any kernel here loads its cache (see neatsoccer.kernels)

STATE, NEXT_UINT64, NEXT_DOUBLE, EXP, LOG1P = range(5)
"""Slots of :func:`addresses`' array."""


def addresses(rng: np.random.Generator) -> np.ndarray | None:
    """(5,) int64: ``rng``'s bit generator's state, its ``next_uint64`` and ``next_double``,
    and the C library's ``exp`` and ``log1p`` (numpy's ``random_standard_normal`` calls
    those); None where there is no C library to call (Windows) or no ziggurat tables: draw in
    Python. The state is ``rng``'s own: draws through these advance it, and ``rng`` must
    outlive them."""
    if not (TABLES and libm_found()):
        return None
    interface = rng.bit_generator.ctypes
    pointers = [ctypes.cast(f, ctypes.c_void_p).value
                for f in (interface.next_uint64, interface.next_double)]
    return np.array([interface.state_address, *pointers, *libm("exp", "log1p")],
                    dtype=np.int64)


@numba.njit(cache=True)
def uniform01(generator) -> float:
    """``Generator.random()``: one double in [0, 1), 53 random bits."""
    return get_double(generator[NEXT_DOUBLE], generator[STATE])


@numba.njit(cache=True)
def standard_normal(generator) -> float:
    """``Generator.standard_normal()``: numpy's ``random_standard_normal``, step for step."""
    state, next_uint64 = generator[STATE], generator[NEXT_UINT64]
    while True:
        r = get_uint64(next_uint64, state)
        index = np.intp(r & np.uint64(0xFF))
        r >>= np.uint64(8)
        sign = r & np.uint64(1)
        magnitude = (r >> np.uint64(1)) & np.uint64(0x000FFFFFFFFFFFFF)
        x = magnitude * wi_double[index]
        if sign & np.uint64(1):
            x = -x
        if magnitude < ki_double[index]:
            return x  # 99.3% of the time
        if index == 0:
            while True:
                xx = -ziggurat_nor_inv_r * of_double(generator[LOG1P], -uniform01(generator))
                yy = -of_double(generator[LOG1P], -uniform01(generator))
                if yy + yy > xx * xx:
                    if (magnitude >> np.uint64(8)) & np.uint64(1):
                        return -(ziggurat_nor_r + xx)
                    return ziggurat_nor_r + xx
        elif ((fi_double[index - 1] - fi_double[index]) * uniform01(generator)
              + fi_double[index]) < of_double(generator[EXP], -0.5 * x * x):
            return x


@numba.njit(cache=True)
def fill_uniform01(generator, out) -> None:
    """``Generator.random(out=out)`` for a C-contiguous float64 array."""
    flat = out.reshape(-1)
    for i in range(flat.shape[0]):
        flat[i] = uniform01(generator)


@numba.njit(cache=True)
def fill_standard_normal(generator, out) -> None:
    """``Generator.standard_normal(out=out)`` for a C-contiguous float64 array."""
    flat = out.reshape(-1)
    for i in range(flat.shape[0]):
        flat[i] = standard_normal(generator)
