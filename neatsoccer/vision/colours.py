"""The camera's colour table: the world's palette in OpenCV's BGR order, plus floor and backdrop.

The camera draws every object in its palette colour exactly (no shading, no anti-aliasing), so a
noise-free image holds only palette colours and the two background colours below. Blob
extraction looks for each colour class inside a per-channel tolerance box; the boxes of
different colours must not overlap, which bounds the tolerance (:func:`max_tolerance`).
"""

from __future__ import annotations

import numpy as np

from neatsoccer.world.colours import PALETTE

FLOOR_RGB: tuple[int, int, int] = (100, 80, 40)
"""The carpet, below the horizon: 88 or more (in some channel) from every default colour class
and 80 from every palette colour."""
BACKDROP_RGB: tuple[int, int, int] = (40, 40, 80)
"""Above the horizon where no wall is in range: 88 or more from every default colour class."""

COLOUR_NAMES: tuple[str, ...] = (*PALETTE, "floor", "backdrop")
"""Index -> name for the colour indices used inside the camera (palette first)."""
COLOUR_INDEX: dict[str, int] = {name: i for i, name in enumerate(COLOUR_NAMES)}
FLOOR = COLOUR_INDEX["floor"]
BACKDROP = COLOUR_INDEX["backdrop"]

_RGB = np.array([*PALETTE.values(), FLOOR_RGB, BACKDROP_RGB], dtype=np.int16)
BGR_TABLE: np.ndarray = np.ascontiguousarray(_RGB[:, ::-1]).astype(np.uint8)
"""(len(COLOUR_NAMES), 3) uint8: the BGR pixel drawn for each colour index."""
BGR_TABLE.setflags(write=False)


def bgr(name: str) -> tuple[int, int, int]:
    """The BGR pixel of a palette colour (or ``floor``/``backdrop``); KeyError lists the names."""
    try:
        b, g, r = BGR_TABLE[COLOUR_INDEX[name]]
    except KeyError:
        raise KeyError(f"unknown colour {name!r}; colours: {', '.join(COLOUR_NAMES)}") from None
    return int(b), int(g), int(r)


def colour_index(name: str) -> int:
    """The camera's index of a colour name; KeyError lists the valid names."""
    try:
        return COLOUR_INDEX[name]
    except KeyError:
        raise KeyError(f"unknown colour {name!r}; colours: {', '.join(COLOUR_NAMES)}") from None


def max_tolerance(classes: tuple[str, ...]) -> int:
    """The largest per-channel tolerance (0-255) at which no two tolerance boxes overlap.

    Each class's box must stay clear of the box around every other drawable colour (the whole
    palette, since any object may wear any palette colour, and the two background colours), so
    the tolerance must be below half the smallest Chebyshev distance from a class colour to any
    other colour.
    """
    smallest = 255
    for name in classes:
        own = _RGB[colour_index(name)]
        others = np.delete(_RGB, colour_index(name), axis=0)
        smallest = min(smallest, int(np.abs(others - own).max(axis=1).min()))
    return (smallest - 1) // 2
