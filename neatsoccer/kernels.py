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

Each compiled path says whether it is used and why not: :func:`status` (``neatsoccer kernels``
on the command line), which also counts the trials and networks of this process that fell
back to Python, and for what reason.
"""

from __future__ import annotations

import functools
import hashlib
import os
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, get_args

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


COMPILE_GROUPS = 2
"""How many groups of kernels a worker pool's first compile is split into (the trial loop's
camera tick, and its controllers' and physics' ticks; see :func:`share_compiling`)."""

_SHARED_COMPILING: list[tuple[tuple[Any, ...], int]] = []
"""This process's part in a worker pool's first compile (see :func:`share_compiling`)."""


def share_compiling(locks: tuple[Any, ...], turn: int) -> None:
    """Make this process (one worker of a pool) compile the trial loop's kernel groups in
    its own order, each under its group's lock: ``locks`` (:data:`COMPILE_GROUPS`, shared by the
    pool's workers, e.g. ``multiprocessing`` locks) and ``turn`` (the worker's number). Two
    workers that start together then compile different groups at the same time, and each
    loads the other's from numba's cache instead of compiling it again (see
    :func:`neatsoccer.sim.compiled.compile_kernels`). Call once per worker process, at its
    start."""
    _SHARED_COMPILING[:] = [(tuple(locks), turn)]


def compiling_shared() -> tuple[tuple[Any, ...], int] | None:
    """The locks and turn :func:`share_compiling` set in this process, or None."""
    return _SHARED_COMPILING[0] if _SHARED_COMPILING else None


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


# -- which compiled paths are used, and why not ------------------------------------------------

PATHS = ("world", "camera", "network", "noise draws", "trial", "rewards")
"""The compiled paths :func:`status` reports: the world's tick, the camera's frame (both
modes), the network controllers' encoder and network, the camera noise's draws inside the
compiled trial loop, that loop itself (every part of a trial compiled), and the learning
environments' per-tick composite rewards (:mod:`neatsoccer.learn.compiled`)."""


@dataclass(frozen=True)
class PathStatus:
    """Whether a compiled path is used in this process, and why not (or with what caveat)."""

    path: str
    used: bool
    reason: str
    """Why it is not used; where it is, what it runs on or when it still falls back."""
    fallbacks: tuple[tuple[str, int], ...] = ()
    """(reason, count) of this process's cases that fell back to Python (trials, networks or
    frames), most frequent first."""
    compiled: int = 0
    """Trials of this process that ran as compiled calls (the ``trial`` path only)."""

    def line(self) -> str:
        """``world        used: ...`` or ``trial        not used: ...``, then the counts."""
        text = f"{self.path:<12} {'used' if self.used else 'not used'}: {self.reason}"
        if self.compiled:
            text += f"\n{'':<12}   {self.compiled} compiled"
        for reason, count in self.fallbacks:
            text += f"\n{'':<12}   {count} in Python: {reason}"
        return text


_FALLBACKS: Counter[tuple[str, str]] = Counter()
"""(path, reason) -> how many times this process fell back to Python there: a diagnostic tally
that :func:`status` reports and nothing else reads (results never depend on it)."""


_COMPILED: Counter[str] = Counter()
"""path -> how many times this process ran it compiled, where counted (trials)."""


def note_fallback(path: str, reason: str) -> None:
    """Count one fall-back to Python on ``path`` (one of :data:`PATHS`) for ``reason``."""
    _FALLBACKS[path, reason] += 1


def note_compiled(path: str) -> None:
    """Count one run of ``path`` as compiled calls."""
    _COMPILED[path] += 1


def _fallbacks(path: str) -> tuple[tuple[str, int], ...]:
    found = [(reason, n) for (where, reason), n in _FALLBACKS.items() if where == path]
    return tuple(sorted(found, key=lambda item: -item[1]))


def _numba_problem() -> str | None:
    """Why the numba kernels are not the default here, or None."""
    setting = os.environ.get(ENVIRONMENT_VARIABLE)
    if setting == "0":
        return f"{ENVIRONMENT_VARIABLE}=0 asks for the numpy kernels"
    if not numba_imports():
        return "numba does not import (pip install 'neatsoccer[fast]')"
    return None


def status() -> dict[str, PathStatus]:
    """Each compiled path (:data:`PATHS`): used or not in this process by default, and why.

    Checks what a path needs once a process (numba, the Chipmunk calls on a probe body, the C
    library, numpy's BLAS), which imports numba and compiles the small probe kernels. The
    ``fallbacks`` count what fell back to Python so far in this process: a trial with a part
    that has no compiled twin (a scripted controller other than the goalie, a gripper, a
    camera with perceptual decay, an observer), a network of a kind not compiled."""
    problem = _numba_problem()
    if problem is not None:
        return {path: PathStatus(path, False, problem, _fallbacks(path), _COMPILED[path])
                for path in PATHS}
    from neatsoccer.ccall import libm_found, numpy_blas
    from neatsoccer.draws import TABLES
    from neatsoccer.world.compiled import calls_problem

    world = calls_problem()
    found: dict[str, PathStatus] = {}
    found["world"] = PathStatus("world", world is None, world or
                                "World.step and World.view call Chipmunk from compiled code")
    blas = numpy_blas()
    found["camera"] = PathStatus(
        "camera", True, "analytic and image frames compiled" + (
            ", their matrix products through numpy's own BLAS" if blas is not None else
            "; numpy's BLAS is not callable from compiled code, so numpy makes the two "
            "matrix products between two compiled calls"), _fallbacks("camera"))
    network = None
    if not libm_found():
        network = "the C library's tanh, exp, sin and log cannot be found"
    elif sys.version_info >= (3, 12):
        network = ("Python 3.12 sums a network's links in another order than the kernel "
                   "does; the networks run in Python")
    found["network"] = PathStatus(
        "network", network is None,
        network or "feed-forward sum networks (tanh, sigmoid) with the paper7, blobs, "
                   "blobs_edges, blobs_edges_met, blobs_aim and blobs_aim_met encoders",
        _fallbacks("network"))
    draws = None if TABLES and libm_found() else (
        "numba's ziggurat tables or the C library are missing; the compiled trial loop "
        "draws the noise in Python before each tick")
    found["noise draws"] = PathStatus("noise draws", draws is None, draws or
                                      "drawn in the compiled trial loop from the generator's "
                                      "own C functions", _fallbacks("noise draws"))
    trial = world or (None if blas is not None else
                      "numpy's BLAS is not callable from compiled code")
    found["trial"] = PathStatus(
        "trial", trial is None,
        trial or "a trial whose every part has a compiled twin (world, one camera spec "
                 "without perceptual decay, network controllers, the scripted goalie) "
                 "runs its ticks as compiled calls", _fallbacks("trial"), _COMPILED["trial"])
    found["rewards"] = PathStatus(
        "rewards", True, "the environments' per-tick counts of player_composite and "
                         "defender_composite (ball_view_proximity 0)", _fallbacks("rewards"))
    return found
