"""Errors that the command line turns into one line on stderr and exit status 2."""

from __future__ import annotations

from pathlib import Path
from typing import Any


class NeatsoccerError(Exception):
    """Base class for user-facing errors: bad files, bad values, bad command-line input."""


class SpecError(NeatsoccerError, ValueError):
    """A value in a spec or config file is missing, unknown, of the wrong type or impossible.

    The message names the file, the dotted key and the offending value, and says what would
    be valid, e.g. ``worlds/x.toml: field.length = -3.0: must be > 0``.
    """

    def __init__(
        self,
        source: str | Path | None,
        key: str,
        value: Any,
        expected: str,
    ) -> None:
        self.source = str(source) if source is not None else "<spec>"
        self.key = key
        self.value = value
        self.expected = expected
        shown = _show(value)
        where = f"{self.source}: {key}" if key else self.source
        text = f"{where} = {shown}: {expected}" if shown is not None else f"{where}: {expected}"
        super().__init__(text)


_MISSING_VALUE = object()


def _show(value: Any) -> str | None:
    if value is _MISSING_VALUE:
        return None
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def missing() -> Any:
    """Sentinel for SpecError when there is no value to show (a missing key, an unreadable file)."""
    return _MISSING_VALUE


def os_error_text(exc: OSError) -> str:
    """An OSError as one line naming the file: ``runs/x/statistics.jsonl: No space left on
    device (errno 28)``."""
    reason = exc.strerror or str(exc) or type(exc).__name__
    if exc.errno is not None and exc.strerror:
        reason = f"{reason} (errno {exc.errno})"
    where = exc.filename if exc.filename is not None else None
    if exc.filename2 is not None:
        where = f"{exc.filename} -> {exc.filename2}"
    text = f"{where}: {reason}" if where is not None else reason
    return " ".join(text.split())
