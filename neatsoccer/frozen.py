"""A frozen dataclass made in one step, for the records the trial loop makes every tick.

A frozen dataclass's ``__init__`` sets each field through ``object.__setattr__``, about a
sixth of a microsecond apiece; the trial loop makes a few such records a tick (observations,
blobs), so :func:`frozen` sets all the fields at once instead. The record is the same: equal
to one made by ``__init__``, and frozen.
"""

from __future__ import annotations

from typing import Any, TypeVar

T = TypeVar("T")

_new = object.__new__
_set = object.__setattr__


def frozen(cls: type[T], fields: dict[str, Any]) -> T:
    """An instance of the frozen dataclass ``cls`` with ``fields`` (every field, by name; no
    ``__post_init__`` runs, so pass only values its ``__init__`` would accept as they are)."""
    made = _new(cls)
    _set(made, "__dict__", fields)
    return made
