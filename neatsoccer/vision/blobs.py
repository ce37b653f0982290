"""Colour blobs: the camera's observation, and their extraction from an image with OpenCV.

For each colour class the camera reports its largest blob (8-connected), as Pyrobot's blobify
and the Pioneer's vision board did. A blob row has the columns of
:data:`neatsoccer.layout.BLOB_FIELDS`: ``seen`` (0 or 1); ``x`` and ``y``, the centre of
the blob's bounding box in [-1, 1] (x = -1 the image's left edge, +1 its right; y = -1 the top,
+1 the bottom); ``width`` and ``height`` of the bounding box as fractions of the image's width
and height; ``area``, the blob's pixel count as a fraction of the image's. Unseen is all zeros.

"Largest" is by pixel count; equal counts go to the blob whose bounding box starts higher, then
further left, then whose first pixel in reading order comes first, so the choice never depends
on a labelling algorithm's numbering.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import cv2
import numpy as np

from neatsoccer.frozen import frozen
from neatsoccer.layout import BLOB_FIELDS
from neatsoccer.vision.colours import bgr

SEEN, X, Y, WIDTH, HEIGHT, AREA = (BLOB_FIELDS.index(name) for name in
                                   ("seen", "x", "y", "width", "height", "area"))


@dataclass(frozen=True)
class Blob:
    """One colour's largest blob in one frame. Fractions and [-1, 1] coordinates, see module."""

    seen: bool
    x: float = 0.0
    y: float = 0.0
    width: float = 0.0
    height: float = 0.0
    area: float = 0.0

    def as_row(self) -> np.ndarray:
        """The blob as a row in ``BLOB_FIELDS`` order."""
        return np.array([float(self.seen), self.x, self.y, self.width, self.height, self.area])


class Blobs(Mapping[str, Blob]):
    """A frame's blobs: one :class:`Blob` per colour class, backed by a (C, 6) array.

    Read-only. ``blobs["red"]`` is the red blob; ``blobs.as_array()`` the rows in the camera's
    colour order, ``blobs.as_array(("red", "blue"))`` in any other order.
    """

    __slots__ = ("_colours", "_index", "_rows")

    def __init__(self, colours: tuple[str, ...], rows: np.ndarray) -> None:
        rows = np.asarray(rows, dtype=float)
        if rows.shape != (len(colours), len(BLOB_FIELDS)):
            raise ValueError(f"blob rows have shape {rows.shape}, expected "
                             f"({len(colours)}, {len(BLOB_FIELDS)}) for colours {colours}")
        rows.setflags(write=False)
        self._colours = tuple(colours)
        self._index = {name: i for i, name in enumerate(self._colours)}
        self._rows = rows

    @classmethod
    def of_rows(cls, colours: tuple[str, ...], index: Mapping[str, int], rows: np.ndarray
                ) -> Blobs:
        """A camera's own fast constructor, without checks: ``rows`` is already a (C, 6)
        float64 array that nothing else writes to, and ``index`` maps ``colours`` to rows."""
        blobs = cls.__new__(cls)
        rows.flags.writeable = False
        blobs._colours, blobs._index, blobs._rows = colours, index, rows
        return blobs

    @classmethod
    def unseen(cls, colours: tuple[str, ...]) -> Blobs:
        """Nothing seen in any colour."""
        return cls(colours, np.zeros((len(colours), len(BLOB_FIELDS))))

    @property
    def colours(self) -> tuple[str, ...]:
        """The colour classes, in row order (the same tuple object for every frame of a
        camera, so that compiled readers can tell a camera's frames apart by identity)."""
        return self._colours

    @property
    def colour_index(self) -> Mapping[str, int]:
        """Colour class -> its row. Read only."""
        return self._index

    @property
    def rows(self) -> np.ndarray:
        """(C, 6) the rows, in ``colours`` order, fields as :data:`BLOB_FIELDS` (read-only;
        :meth:`as_array` gives the same)."""
        return self._rows

    def __getitem__(self, colour: str) -> Blob:
        # A row is in BLOB_FIELDS order; tolist() gives Python floats, as float() would.
        seen, x, y, width, height, area = self._rows[self._row(colour)].tolist()
        return frozen(Blob, {"seen": bool(seen), "x": x, "y": y, "width": width,
                             "height": height, "area": area})

    def _row(self, colour: str) -> int:
        try:
            return self._index[colour]
        except KeyError:
            raise KeyError(f"no blob colour {colour!r}; this camera sees "
                           f"{', '.join(self._colours)}") from None

    def __contains__(self, colour: object) -> bool:
        return colour in self._index

    def __iter__(self) -> Iterator[str]:
        return iter(self._colours)

    def __len__(self) -> int:
        return len(self._colours)

    def as_array(self, colours: tuple[str, ...] | None = None) -> np.ndarray:
        """(C, 6) float rows in ``BLOB_FIELDS`` order, for ``colours`` (default: the camera's).

        The default is a read-only view; pass colours to get a reordered copy.
        """
        if colours is None or tuple(colours) == self._colours:
            return self._rows
        return self._rows[[self._row(c) for c in colours]]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Blobs):
            return NotImplemented
        return self._colours == other._colours and np.array_equal(self._rows, other._rows)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        seen = [f"{name}@({b.x:+.2f},{b.y:+.2f}) a={b.area:.4f}"
                for name, b in self.items() if b.seen]
        return f"Blobs({', '.join(seen) or 'nothing seen'})"


def rows_from_boxes(boxes: np.ndarray, width_px: int, height_px: int,
                    min_blob_px: int) -> np.ndarray:
    """Blob rows from pixel boxes.

    ``boxes`` is (..., C, 5) integers per colour: left column, top row, width and height of the
    bounding box in pixels, and the pixel count. A colour whose count is below ``min_blob_px``
    becomes unseen. Both camera modes end here, so equal boxes give bit-identical rows.
    """
    boxes = np.asarray(boxes)
    rows = np.zeros((*boxes.shape[:-1], 6))
    flat = rows.reshape(-1, 6)
    pixels = width_px * height_px
    # Python's int / int is the correctly rounded quotient; a few seen colours a frame make
    # this cheaper than array arithmetic.
    for i, (left, top, w, h, count) in enumerate(boxes.reshape(-1, 5).tolist()):
        if count >= min_blob_px:
            flat[i] = (1.0, (2 * left + w) / width_px - 1.0, (2 * top + h) / height_px - 1.0,
                       w / width_px, h / height_px, count / pixels)
    return rows


class BlobExtractor:
    """OpenCV blob extraction: per colour class, a tolerance mask and its largest component."""

    def __init__(self, colours: tuple[str, ...], tolerance: int, min_blob_px: int) -> None:
        """``tolerance``: per-channel distance (0-255) from a class colour that still counts as
        that colour. ``min_blob_px``: pixels the largest blob needs to count as seen."""
        if not 0 <= tolerance <= 255:
            raise ValueError(f"tolerance = {tolerance}: must be between 0 and 255")
        if min_blob_px < 1:
            raise ValueError(f"min_blob_px = {min_blob_px}: must be >= 1")
        self.colours = tuple(colours)
        self.tolerance = tolerance
        self.min_blob_px = min_blob_px
        self._bounds = []
        for name in self.colours:
            centre = np.array(bgr(name), dtype=np.int16)
            low = np.clip(centre - tolerance, 0, 255).astype(np.uint8)
            high = np.clip(centre + tolerance, 0, 255).astype(np.uint8)
            low.setflags(write=False)
            high.setflags(write=False)
            self._bounds.append((low, high))

    @property
    def bounds(self) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
        """Per colour class, its least and greatest BGR values (uint8, read-only), which
        ``cv2.inRange`` tests a pixel against."""
        return tuple(self._bounds)

    def boxes(self, image: np.ndarray) -> np.ndarray:
        """(C, 5) left, top, width, height, pixel count of each colour's largest blob in a BGR
        uint8 image (all zeros where the colour is absent)."""
        if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
            raise ValueError(f"expected an (H, W, 3) uint8 BGR image, got shape {image.shape} "
                             f"dtype {image.dtype}")
        boxes = np.zeros((len(self.colours), 5), dtype=np.int64)
        # OpenCV's parallel labelling costs more than it saves on camera-sized images, so drop
        # to one thread for the extraction and put the setting back.
        threads = cv2.getNumThreads()
        cv2.setNumThreads(1)
        try:
            for i, (low, high) in enumerate(self._bounds):
                mask = cv2.inRange(image, low, high)
                if cv2.countNonZero(mask) < self.min_blob_px:
                    continue
                count, labels, stats, _ = cv2.connectedComponentsWithStatsWithAlgorithm(
                    mask, 8, cv2.CV_32S, cv2.CCL_GRANA)
                boxes[i] = stats[_largest(labels, stats[:count])]
        finally:
            cv2.setNumThreads(threads)
        return boxes

    def extract(self, image: np.ndarray) -> Blobs:
        """The blobs of a BGR uint8 image."""
        height, width = image.shape[:2]
        rows = rows_from_boxes(self.boxes(image), width, height, self.min_blob_px)
        return Blobs(self.colours, rows)


def _largest(labels: np.ndarray, stats: np.ndarray) -> int:
    """The label of the largest component (see the module: by count, then the higher box,
    then the one further left, then the first pixel in reading order) among OpenCV's
    ``stats`` rows 1 on (row 0 is the background) of the label image ``labels``."""
    if len(stats) == 2:
        return 1
    keys = np.stack((-stats[1:, cv2.CC_STAT_AREA], stats[1:, cv2.CC_STAT_TOP],
                     stats[1:, cv2.CC_STAT_LEFT]), axis=1)
    best = keys[np.lexsort(keys.T[::-1])[0]]
    tied = np.flatnonzero((keys == best).all(axis=1)) + 1
    if len(tied) == 1:
        return int(tied[0])
    flat = labels.ravel()
    return min(tied.tolist(), key=lambda label: int(np.argmax(flat == label)))
