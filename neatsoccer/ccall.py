"""Calling C functions by address from numba-compiled code.

numba calls a C function given as a ctypes or cffi object, but bakes its address into the
machine code, which then cannot be cached. These intrinsics take the address as an ordinary
integer argument instead, so the code that uses them caches (``cache=True``) and each process
passes its own addresses. :mod:`neatsoccer.world.compiled` calls Chipmunk's functions with them,
and compiled code calls the C library's ``cos``, ``sin``, ``exp`` and ``tanh`` (the very
functions Python's ``math`` calls, so the bits are Python's) through :func:`libm`, and
``log1p`` with ``exp`` for :mod:`neatsoccer.draws`.

The types are those of C on x86-64 and ARM64 (Linux, macOS): a pointer is an address, and a
struct of two doubles travels as two doubles and comes back in two registers. numba's cache
checks only the file of the function it compiles; :func:`neatsoccer.kernels.fresh_caches`
clears the caches of the modules that use these when this file changes.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from neatsoccer.kernels import fresh_caches

fresh_caches()  # before any kernel here loads its cache (see neatsoccer.kernels)

_POINTER = ir.IntType(8).as_pointer()
_DOUBLE = ir.DoubleType()
_VECT = ir.LiteralStructType([_DOUBLE, _DOUBLE])
_INT32, _INT64 = ir.IntType(32), ir.IntType(64)

# -- calling C by address ------------------------------------------------------------------


def _codegen(returns: str, takes: str):
    """The code of a call to the C function whose address is the first argument. ``takes``:
    one letter per further argument, ``p`` a pointer (an address as an integer), ``l`` a
    64-bit integer or ``d`` a double; ``returns``: ``v`` nothing, ``d`` a double, ``l`` a
    64-bit integer, ``p`` a pointer (as an integer), ``2`` a two-double struct (a tuple)."""
    kinds = {"p": _POINTER, "d": _DOUBLE, "l": _INT64}
    llvm_type = ir.FunctionType(
        {"v": ir.VoidType(), "d": _DOUBLE, "2": _VECT, "p": _POINTER, "l": _INT64}[returns],
        [kinds[kind] for kind in takes])

    def codegen(context, builder, signature, values):
        target = builder.inttoptr(values[0], llvm_type.as_pointer())
        arguments = [builder.inttoptr(value, _POINTER) if kind == "p" else value
                     for kind, value in zip(takes, values[1:], strict=True)]
        result = builder.call(target, arguments)
        if returns == "v":
            return context.get_dummy_value()
        if returns in "dl":
            return result
        if returns == "p":
            return builder.ptrtoint(result, _INT64)
        return context.make_tuple(builder, signature.return_type,
                                  [builder.extract_value(result, 0),
                                   builder.extract_value(result, 1)])

    return codegen


_PAIR = types.UniTuple(types.float64, 2)


@intrinsic
def get_vect(typingctx, function, pointer):
    """``cpVect f(void *)``."""
    return _PAIR(types.intp, types.intp), _codegen("2", "p")


@intrinsic
def get_double(typingctx, function, pointer):
    """``double f(void *)``."""
    return types.float64(types.intp, types.intp), _codegen("d", "p")


@intrinsic
def get_uint64(typingctx, function, pointer):
    """``uint64_t f(void *)``."""
    return types.uint64(types.intp, types.intp), _codegen("l", "p")


@intrinsic
def set_vect(typingctx, function, pointer, x, y):
    """``void f(void *, cpVect)``."""
    return types.void(types.intp, types.intp, types.float64, types.float64), \
        _codegen("v", "pdd")


@intrinsic
def set_double(typingctx, function, pointer, value):
    """``void f(void *, double)``."""
    return types.void(types.intp, types.intp, types.float64), _codegen("v", "pd")


@intrinsic
def of_double(typingctx, function, value):
    """``double f(double)``."""
    return types.float64(types.intp, types.float64), _codegen("d", "d")


@functools.cache
def _libm() -> ctypes.CDLL:
    name = ctypes.util.find_library("m")
    if name is None:
        raise OSError("no C math library found (find_library('m'))")
    return ctypes.CDLL(name)


@functools.cache
def libm_found() -> bool:
    """Whether :func:`libm` can give addresses here (not on Windows, which has no ``libm``)."""
    try:
        _libm()
    except OSError:
        return False
    return True


def libm(*names: str) -> list[int]:
    """The addresses of the C library's functions ``names`` (``cos``, ``exp``, ...)."""
    library = _libm()
    return [ctypes.cast(getattr(library, name), ctypes.c_void_p).value for name in names]


_ROW_MAJOR, _NO_TRANSPOSE = 101, 111
_DGEMM = ir.FunctionType(ir.VoidType(), [_INT32, _INT32, _INT32, _INT64, _INT64, _INT64,
                                         _DOUBLE, _POINTER, _INT64, _POINTER, _INT64, _DOUBLE,
                                         _POINTER, _INT64])
_DGEMV = ir.FunctionType(ir.VoidType(), [_INT32, _INT32, _INT64, _INT64, _DOUBLE, _POINTER,
                                         _INT64, _POINTER, _INT64, _DOUBLE, _POINTER, _INT64])


def _matrices(*arrays) -> bool:
    return all(isinstance(t, types.Array) and t.ndim == 2 and t.layout == "C"
               and t.dtype == types.float64 for t in arrays)


@intrinsic
def matmul(typingctx, dgemm, dgemv, a, b, c):
    """``c = a @ b`` for C-contiguous float64 matrices, by an ILP64 CBLAS (64-bit integers)
    at addresses ``dgemm`` and ``dgemv``, with the call numpy's ``matmul`` makes for such
    matrices: ``cblas_dgemm`` (row-major, neither transposed, alpha 1, beta 0), or
    ``cblas_dgemv`` when ``b`` is one column. (numpy makes other calls when ``a`` is one row
    or ``a`` is ``b``'s transpose; :func:`numpy_blas`'s users check their shapes' bits.)"""
    if not _matrices(a, b, c):
        return None
    signature = types.void(types.intp, types.intp, a, b, c)

    def codegen(context, builder, sig, values):
        from numba.core import cgutils

        arrays = [context.make_array(t)(context, builder, v)
                  for t, v in zip(sig.args[2:], values[2:], strict=True)]
        m, k = cgutils.unpack_tuple(builder, arrays[0].shape, 2)
        n = cgutils.unpack_tuple(builder, arrays[1].shape, 2)[1]
        a_data, b_data, c_data = (builder.bitcast(array.data, _POINTER) for array in arrays)
        one_column = builder.icmp_signed("==", n, _INT64(1))
        with builder.if_else(one_column) as (column, matrix):
            with column:
                target = builder.inttoptr(values[1], _DGEMV.as_pointer())
                builder.call(target, [_INT32(_ROW_MAJOR), _INT32(_NO_TRANSPOSE), m, k,
                                      _DOUBLE(1.0), a_data, k, b_data, _INT64(1),
                                      _DOUBLE(0.0), c_data, _INT64(1)])
            with matrix:
                target = builder.inttoptr(values[0], _DGEMM.as_pointer())
                builder.call(target, [_INT32(_ROW_MAJOR), _INT32(_NO_TRANSPOSE),
                                      _INT32(_NO_TRANSPOSE), m, n, k, _DOUBLE(1.0), a_data, k,
                                      b_data, n, _DOUBLE(0.0), c_data, n])
        return context.get_dummy_value()

    return signature, codegen


@functools.cache
def numpy_blas() -> tuple[int, int] | None:
    """The addresses of ``cblas_dgemm`` and ``cblas_dgemv`` in the OpenBLAS that numpy's own
    wheel ships and calls (ILP64: 64-bit integers), or None for a numpy built otherwise."""
    import glob
    import os

    import numpy

    folder = os.path.join(os.path.dirname(os.path.dirname(numpy.__file__)), "numpy.libs")
    for path in sorted(glob.glob(os.path.join(folder, "libscipy_openblas64_*.so*"))):
        try:
            library = ctypes.CDLL(path)
            found = (library.scipy_cblas_dgemm64_, library.scipy_cblas_dgemv64_)
        except (OSError, AttributeError):
            continue
        return tuple(ctypes.cast(f, ctypes.c_void_p).value for f in found)
    return None


# -- calling a Python function of two floats ------------------------------------------------


@intrinsic
def _new_float(typingctx, function, value):
    """``PyObject *PyFloat_FromDouble(double)``."""
    return types.intp(types.intp, types.float64), _codegen("p", "d")


@intrinsic
def _vectorcall(typingctx, function, callable_, arguments, count, names):
    """``PyObject *PyObject_Vectorcall(PyObject *, PyObject *const *, size_t, PyObject *)``."""
    return types.intp(types.intp, types.intp, types.intp, types.int64, types.intp), \
        _codegen("p", "pplp")


@intrinsic
def _release(typingctx, function, pointer):
    """``void Py_DecRef(PyObject *)``."""
    return types.void(types.intp, types.intp), _codegen("v", "p")


PY_NEW_FLOAT, PY_VECTORCALL, PY_AS_DOUBLE, PY_RELEASE = range(4)


@functools.cache
def python_api() -> np.ndarray:
    """The addresses of the C-API functions :func:`call_python` uses, at the slots above."""
    api = ctypes.pythonapi
    table = np.array([ctypes.cast(getattr(api, name), ctypes.c_void_p).value for name in (
        "PyFloat_FromDouble", "PyObject_Vectorcall", "PyFloat_AsDouble", "Py_DecRef")],
        dtype=np.intp)
    table.setflags(write=False)
    return table


@numba.njit(cache=True)
def call_python(api, function, x, y, scratch):
    """``function(x, y)`` for the Python function at address ``function`` (``id`` of a
    function that lives as long as the process, such as ``math.hypot``) that takes two floats
    and returns a float and never raises: Python's own result, bits included, from compiled
    code that holds the GIL (numba's ``nopython`` mode without ``nogil``). ``api`` is
    :func:`python_api`'s table; ``scratch`` an int64 array of 2, for the arguments."""
    x_object = _new_float(api[PY_NEW_FLOAT], x)
    y_object = _new_float(api[PY_NEW_FLOAT], y)
    scratch[0], scratch[1] = x_object, y_object
    result = _vectorcall(api[PY_VECTORCALL], function, scratch.ctypes.data, 2, 0)
    value = get_double(api[PY_AS_DOUBLE], result)
    _release(api[PY_RELEASE], result)
    _release(api[PY_RELEASE], x_object)
    _release(api[PY_RELEASE], y_object)
    return value
