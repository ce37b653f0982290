"""The bounds of what an agent observes: each encoder input's range, and the blob table's.

An observation space needs the lowest and highest value of every input. They follow from what
each encoder computes (:mod:`neatsoccer.control.encoders`); an encoder of your own can state
them as an ``input_bounds`` attribute (one ``(low, high)`` pair per input name).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from neatsoccer.control.encoders import (
    AimEncoder,
    BlobsEncoder,
    Encoder,
    MetEncoder,
    MotionEncoder,
    Paper7Encoder,
)
from neatsoccer.layout import BLOB_FIELDS

BLOB_TABLE = "blob_table"
"""The observation that is no encoder's: the robot's camera rows as they are, (colours, 6)
in ``BLOB_FIELDS`` order, then nothing else."""

Bounds = tuple[np.ndarray, np.ndarray]

_BLOB_PART = {"x": (-1.0, 1.0), "size": (0.0, 1.0), "seen": (0.0, 1.0),
              "left": (-1.0, 1.0), "right": (-1.0, 1.0)}
"""A blobs-encoder input by its part: centre x and the box's edges lie in the image's [-1, 1];
size is the square root of an area fraction; seen is 0 or 1."""
_BLOB_FIELD = {"seen": (0.0, 1.0), "x": (-1.0, 1.0), "y": (-1.0, 1.0), "width": (0.0, 1.0),
               "height": (0.0, 1.0), "area": (0.0, 1.0)}


def encoder_bounds(encoder: Encoder) -> Bounds:
    """(low, high) arrays, one entry per input of ``encoder`` in ``input_names`` order. An
    encoder this module does not know must have ``input_bounds``; else a TypeError names it."""
    declared = getattr(encoder, "input_bounds", None)
    if declared is not None:
        pairs = list(declared)
    elif isinstance(encoder, BlobsEncoder | AimEncoder):
        pairs = _pairs(encoder)
    elif isinstance(encoder, MotionEncoder):
        # each motion input is a change times MOTION_GAIN, clipped to [-1, 1]
        pairs = [*_blobs_pairs(encoder.base), *[(-1.0, 1.0)] * (len(encoder.moving) + 1)]
    elif isinstance(encoder, MetEncoder):
        base = _pairs(encoder.base)
        # the latch is 0 or 1; each copy is a base input times it, so 0 joins its range
        pairs = [*base, (0.0, 1.0), *((min(lo, 0.0), max(hi, 0.0)) for lo, hi in base)]
    elif isinstance(encoder, Paper7Encoder):
        pairs = [(0.0, 1.0)] * len(encoder.input_names)  # flags, a distance ratio, closeness
    else:
        raise TypeError(f"encoder {getattr(encoder, 'name', encoder)!r} states no "
                        "input_bounds; give it one (low, high) pair per input name")
    names = tuple(encoder.input_names)
    if len(pairs) != len(names):
        raise ValueError(f"encoder {encoder.name!r}: {len(pairs)} bounds for "
                         f"{len(names)} inputs")
    low, high = (np.array(side, dtype=np.float32) for side in zip(*pairs, strict=True))
    return low, high


def blob_table_bounds(colours: Sequence[str]) -> Bounds:
    """(low, high) arrays of shape (colours, 6) for the raw blob table."""
    low = np.array([_BLOB_FIELD[f][0] for f in BLOB_FIELDS], dtype=np.float32)
    high = np.array([_BLOB_FIELD[f][1] for f in BLOB_FIELDS], dtype=np.float32)
    rows = len(colours)
    return np.tile(low, (rows, 1)), np.tile(high, (rows, 1))


def _pairs(encoder: BlobsEncoder | AimEncoder) -> list[tuple[float, float]]:
    """A blobs encoder's pairs, or an aim encoder's: aim_x lies between the goal's edges,
    aim_offset is it less the ball's x."""
    if isinstance(encoder, AimEncoder):
        return [*_blobs_pairs(encoder.base), (-1.0, 1.0), (-2.0, 2.0)]
    return _blobs_pairs(encoder)


def _blobs_pairs(encoder: BlobsEncoder) -> list[tuple[float, float]]:
    pairs = []
    for prefix, _ in encoder.targets:
        parts = ("x", "size", "seen", "left", "right") if prefix in encoder.edges else (
            "x", "size", "seen")
        pairs.extend(_BLOB_PART[part] for part in parts)
    return [*pairs, (0.0, 1.0), (0.0, 1.0)]  # breakbeam, stalled
