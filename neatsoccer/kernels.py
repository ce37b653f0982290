"""What a trial computes with: Python and numpy, or numba-compiled kernels.

- ``numpy``: the reference implementations: :meth:`World.step
  <neatsoccer.world.world.World.step>` and the network controllers in Python, the camera in
  numpy (:mod:`~neatsoccer.vision.raycast`, :mod:`~neatsoccer.vision.analytic`) and, in image
  mode, OpenCV (:mod:`~neatsoccer.vision.blobs`). At a camera's size its cost is mostly per
  numpy call; a tick's is mostly Python's per call.
- ``numba``: the same world tick (:mod:`neatsoccer.world.compiled`, which calls Chipmunk
  itself), the same network controllers (:mod:`neatsoccer.control.compiled`, with the
  scripted goalie) and the same camera frame, from the robots' poses to the blob rows
  (:mod:`neatsoccer.vision.compiled`; in image mode through the pixels,
  :mod:`neatsoccer.vision.compiled_image`), in compiled kernels; a trial whose every part has
  one runs its ticks as compiled calls (:mod:`neatsoccer.sim.compiled`). Same operations in
  the same order, so the same bits: identical bodies, blob rows, outputs and draws from the
  noise generator.

The default is ``numba`` when numba imports (``pip install 'neatsoccer[fast]'``), else
``numpy``. The environment variable ``NEATSOCCER_NUMBA`` overrides the default: ``0`` forces
numpy, ``1`` demands numba (an error if it does not import). A world, camera or network
controller built with an explicit ``kernels=`` argument ignores both.
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path
from typing import Literal, get_args

Kernels = Literal["numpy", "numba"]

KERNELS: tuple[str, ...] = get_args(Kernels)

ENVIRONMENT_VARIABLE = "NEATSOCCER_NUMBA"


@functools.cache
def numba_imports() -> bool:
    """Whether numba is installed and imports (checked once a process)."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def default_kernels() -> Kernels:
    """The kernels a world or camera uses unless told otherwise (see the module docstring)."""
    setting = os.environ.get(ENVIRONMENT_VARIABLE)
    if setting is None:
        return "numba" if numba_imports() else "numpy"
    if setting == "0":
        return "numpy"
    if setting == "1":
        return check_kernels("numba")
    raise ValueError(f"{ENVIRONMENT_VARIABLE}={setting!r}: must be 0 (numpy kernels) or 1 "
                     "(numba kernels), or unset (numba if it imports)")


def check_kernels(kernels: str) -> Kernels:
    """``kernels`` itself, once it is known to be valid and usable here."""
    if kernels not in KERNELS:
        raise ValueError(f"kernels = {kernels!r}: must be one of {', '.join(KERNELS)}")
    if kernels == "numba" and not numba_imports():
        raise ImportError("kernels = 'numba', but numba does not import; install it "
                          "with pip install 'neatsoccer[fast]', or set "
                          f"{ENVIRONMENT_VARIABLE}=0")
    return kernels  # type: ignore[return-value]


COMPILED_SOURCES = ("ccall.py", "draws.py", "world/compiled.py", "world/robot.py",
                    "control/compiled.py", "control/encoders.py", "vision/blobs.py",
                    "vision/compiled.py", "vision/compiled_image.py", "vision/raycast.py",
                    "sim/compiled.py")
"""The package's files whose code or constants numba compiles into another file's kernels."""
_STAMP = "numba-sources.sha256"


@functools.cache
def fresh_caches() -> None:
    """Clear the package's numba caches when :data:`COMPILED_SOURCES` have changed since
    they were written (checked once a process; each compiled module calls this on import).

    numba keys a cached kernel on its own file alone, but the kernels here call kernels and
    read constants of other files: after an edit there, a kernel would load old machine code
    and silently compute the old way. A stamp of all these files' contents in the package's
    ``__pycache__`` catches that; the next calls compile afresh (a few seconds per module).
    Caches numba keeps elsewhere (``NUMBA_CACHE_DIR``, or an unwritable install) are not
    touched: in an install the files change only with a new install, but a checkout run with
    ``NUMBA_CACHE_DIR`` set must have that folder cleared after an edit to these files."""
    refresh_caches(Path(__file__).resolve().parent)


def refresh_caches(root: Path) -> bool:
    """:func:`fresh_caches` for the package at ``root``; returns whether it cleared them."""
    digest = hashlib.sha256()
    for name in COMPILED_SOURCES:
        digest.update(name.encode() + b"\0" + (root / name).read_bytes())
    stamp = root / "__pycache__" / _STAMP
    try:
        if stamp.read_text() == digest.hexdigest():
            return False
    except OSError:
        pass
    try:
        for cached in root.rglob("__pycache__/*.nb[ic]"):
            cached.unlink(missing_ok=True)
        stamp.parent.mkdir(exist_ok=True)
        partial = stamp.with_suffix(f".{os.getpid()}")
        partial.write_text(digest.hexdigest())
        partial.replace(stamp)
    except OSError:
        return False  # a read-only install: numba keeps its caches elsewhere
    return True
