"""Calling C functions by address from numba-compiled code.

numba calls a C function given as a ctypes or cffi object, but bakes its address into the
machine code, which then cannot be cached. These intrinsics take the address as an ordinary
integer argument instead, so the code that uses them caches (``cache=True``) and each process
passes its own addresses. :mod:`neatsoccer.world.compiled` calls Chipmunk's functions with them,
and compiled code calls the C library's ``cos``, ``sin``, ``exp`` and ``tanh`` (the very
functions Python's ``math`` calls, so the bits are Python's) through :func:`libm`.

The types are those of C on x86-64 and ARM64 (Linux, macOS): a pointer is an address, and a
struct of two doubles travels as two doubles and comes back in two registers. numba's cache
checks only the file of the function it compiles, so a change here needs the caches of the
modules that use these cleared (``find . -name '*.nbi' -delete``).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools

from llvmlite import ir
from numba import types
from numba.extending import intrinsic

_POINTER = ir.IntType(8).as_pointer()
_DOUBLE = ir.DoubleType()
_VECT = ir.LiteralStructType([_DOUBLE, _DOUBLE])

# -- calling C by address ------------------------------------------------------------------


def _codegen(returns: str, takes: str):
    """The code of a call to the C function whose address is the first argument. ``takes``:
    one letter per further argument, ``p`` a pointer (an address as an integer) or ``d`` a
    double; ``returns``: ``v`` nothing, ``d`` a double, ``2`` a two-double struct (a
    tuple)."""
    llvm_type = ir.FunctionType({"v": ir.VoidType(), "d": _DOUBLE, "2": _VECT}[returns],
                                [_POINTER if kind == "p" else _DOUBLE for kind in takes])

    def codegen(context, builder, signature, values):
        target = builder.inttoptr(values[0], llvm_type.as_pointer())
        arguments = [builder.inttoptr(value, _POINTER) if kind == "p" else value
                     for kind, value in zip(takes, values[1:], strict=True)]
        result = builder.call(target, arguments)
        if returns == "v":
            return context.get_dummy_value()
        if returns == "d":
            return result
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
    return ctypes.CDLL(ctypes.util.find_library("m"))


def libm(*names: str) -> list[int]:
    """The addresses of the C library's functions ``names`` (``cos``, ``exp``, ...)."""
    library = _libm()
    return [ctypes.cast(getattr(library, name), ctypes.c_void_p).value for name in names]
