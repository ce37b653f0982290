"""Crash-safe file writes, for everything a run or an export saves.

:func:`atomic_write` writes a temporary file in the target's folder, flushes and fsyncs it,
renames it over the target and fsyncs the folder. A process killed at any moment, even by
SIGKILL in the middle of a write, leaves the old file or the new one, never half of one (at
worst a stray hidden ``.tmp`` file, which nothing reads).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` all or nothing; an OSError names ``path``."""
    path = Path(path)
    try:
        _atomic_write(path, data)
    except OSError as exc:
        # The temporary file's name (or none, for a failed write()) would mislead: name the target.
        raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from None


def _atomic_write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as out:
            out.write(data)
            out.flush()
            os.fsync(out.fileno())
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes 0600; give a normal file's mode
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise
    folder = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(folder)
    finally:
        os.close(folder)


def atomic_write_text(path: str | Path, text: str) -> None:
    atomic_write(path, text.encode())


def atomic_copy(source: str | Path, target: str | Path) -> None:
    """Copy a file's bytes to ``target`` with :func:`atomic_write` (a copy cut short by a full
    disk leaves no half file)."""
    atomic_write(target, Path(source).read_bytes())
