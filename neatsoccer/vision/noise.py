"""The camera's corruptor: sensor noise drawn from the trial's generator.

Every frame draws the same number of variates whatever the scene holds (they depend only on the
spec and the resolution), so one trial's noise never shifts with what a robot happens to see and
the same generator state always gives the same corrupted frame.

- Image mode: :func:`corrupt_image` adds a per-frame colour shift (lighting) and per-pixel
  Gaussian noise before extraction, so that blobs can fray, shrink or break up as a real
  camera's do. They do only where the shift and the noise can carry a pixel across a class's
  tolerance: at the default noise (sigma 6, shift up to 10) and tolerance (36) no pixel ever
  changes class, so the image changes but its blobs do not. The pixel noise is the normal
  distribution made discrete: each pixel and channel draws one of 65,536 equally likely
  values, the normal quantiles at their midpoints (:func:`grain_table`), which reach 4.3
  standard deviations either way and whose standard deviation is the distribution's to
  about 1e-5. Three 16-bit draws come from one uniform double, which costs a tenth of the
  three normals they replace.
- Both modes: :func:`corrupt_rows` drops sightings; in analytic mode it also jitters each edge of
  a blob's bounding box, the analytic stand-in for the ragged edges pixel noise gives an image.
"""

from __future__ import annotations

import functools
import statistics

import numpy as np

from neatsoccer.vision.blobs import SEEN
from neatsoccer.vision.spec import CameraMode, NoiseSpec

GRAIN_LEVELS = 65536
"""How many values a pixel's noise can take: one 16-bit draw picks one."""


@functools.cache
def grain_table() -> np.ndarray:
    """(GRAIN_LEVELS,) float32: the standard normal's quantiles at the midpoints
    ``(k + 0.5) / GRAIN_LEVELS``, in order; a uniform index into it is a discrete normal
    variate. Read-only; made once a process (Python's :class:`statistics.NormalDist`)."""
    half = GRAIN_LEVELS // 2
    normal = statistics.NormalDist()
    lower = [normal.inv_cdf((k + 0.5) / GRAIN_LEVELS) for k in range(half)]
    # The midpoints are symmetric about 1/2, and so are the quantiles.
    table = np.array(lower + [-q for q in reversed(lower)], dtype=np.float32)
    table.setflags(write=False)
    return table


GRAINS_PER_DRAW = 3
"""Indices one double of ``Generator.random`` gives: three 16-bit fields of its 53 bits."""


def draw_grain(rng: np.random.Generator, size: int) -> np.ndarray:
    """``size`` uniform 16-bit indices into :func:`grain_table`, one frame's pixel noise: the
    fields of :func:`grain_draws` ``(size)`` doubles (:func:`grain_index`)."""
    return grain_index(rng.random(grain_draws(size)), size)


def grain_draws(size: int) -> int:
    """How many doubles :func:`draw_grain` draws for ``size`` indices."""
    return -(-size // GRAINS_PER_DRAW)


def grain_index(doubles: np.ndarray, size: int) -> np.ndarray:
    """The first ``size`` 16-bit indices of ``Generator.random`` doubles: each double ``u``
    is ``k / 2**53`` for a uniform 53-bit integer ``k``, and gives the lowest three 16-bit
    fields of ``k``, lowest first."""
    whole = (doubles * 2.0 ** 53).astype(np.uint64)
    fields = (whole[:, None] >> np.array([0, 16, 32], dtype=np.uint64)) & np.uint64(0xFFFF)
    return fields.reshape(-1)[:size]


def corrupt_image(image: np.ndarray, noise: NoiseSpec, rng: np.random.Generator) -> np.ndarray:
    """A corrupted copy of a BGR uint8 image (the image itself when the spec adds nothing).

    Draws: 3 uniforms (colour jitter) if ``colour_jitter > 0``, then a 16-bit index per
    pixel and channel, in the image's order, three to a uniform (:func:`draw_grain`), if
    ``pixel_sigma > 0``.
    Intensities are 0-255: each channel of a pixel becomes ``rint(value + shift + sigma *
    grain)`` in float32 arithmetic, clipped to 0-255.
    """
    if noise.colour_jitter <= 0 and noise.pixel_sigma <= 0:
        return image
    noisy = image.astype(np.float32)
    if noise.colour_jitter > 0:
        shift = rng.uniform(-noise.colour_jitter, noise.colour_jitter, 3).astype(np.float32)
        # Channel by channel: numpy is slow to broadcast a 3-vector over an image.
        for channel, value in enumerate(shift):
            plane = noisy[..., channel]
            np.add(plane, value, out=plane)
    if noise.pixel_sigma > 0:
        grain = grain_table()[draw_grain(rng, image.size)].reshape(image.shape)
        noisy += np.multiply(grain, np.float32(noise.pixel_sigma), out=grain)
    np.rint(noisy, out=noisy)
    np.clip(noisy, 0, 255, out=noisy)
    return noisy.astype(np.uint8)


def corrupt_rows(rows: np.ndarray, noise: NoiseSpec, rng: np.random.Generator,
                 mode: CameraMode, width_px: int, height_px: int) -> np.ndarray:
    """Blob rows (C, 6) after blob-level noise; a new array, the input is left alone.

    Draws: in analytic mode with ``blob_jitter_px > 0``, 4 normals per colour (left, right,
    top and bottom edge, in pixels); then, if ``drop_probability > 0``, one uniform per colour.
    Rows (N, C, 6) of N cameras make those draws camera after camera, as N calls would.
    """
    jitter = noise.blob_jitter_px if mode == "analytic" and noise.blob_jitter_px > 0 else 0.0
    drop = noise.drop_probability
    if not jitter and drop <= 0:
        return rows
    out = rows.copy()
    frames = out.reshape(-1, *rows.shape[-2:])
    colours = frames.shape[1]
    for frame in frames:
        edges = rng.standard_normal((colours, 4)).tolist() if jitter else None
        dropped = (rng.random(colours) < drop).tolist() if drop > 0 else None
        seen = frame[:, SEEN].tolist()
        for i in range(colours):
            if seen[i] <= 0:
                continue
            if dropped is not None and dropped[i]:
                frame[i] = 0.0
            elif edges is not None:
                left, right, top, bottom = edges[i]
                frame[i] = _jittered(frame[i].tolist(), left * jitter, right * jitter,
                                     top * jitter, bottom * jitter, width_px, height_px)
    return out


def _jittered(row: list[float], left: float, right: float, top: float, bottom: float,
              width_px: int, height_px: int) -> list[float]:
    """A seen blob row with its box's left, right, top and bottom edges moved by that many
    pixels (kept inside the image and at least a pixel across), its area scaled with the box.
    """
    _, x, y, width, height, area = row
    new_x, new_width = _moved_edges(x, width, left, right, width_px)
    area *= new_width / width
    new_y, new_height = _moved_edges(y, height, top, bottom, height_px)
    area *= new_height / height
    return [row[SEEN], new_x, new_y, new_width, new_height, area]


def _moved_edges(centre: float, extent: float, low: float, high: float,
                 size_px: int) -> tuple[float, float]:
    """One axis of :func:`_jittered`: a box's centre and extent (fractions of the image, as in
    a blob row) after its low and high edges move by ``low`` and ``high`` pixels."""
    half = size_px / 2
    start = (centre + 1 - extent) * half + low
    stop = (centre + 1 + extent) * half + high
    start = min(max(start, 0.0), size_px - 1.0)
    stop = min(max(stop, start + 1.0), float(size_px))
    return (start + stop) / size_px - 1, (stop - start) / size_px


def noisy_rows_from_boxes(boxes: np.ndarray, classes: np.ndarray, colours: int,
                          noise: NoiseSpec, rng: np.random.Generator | None, width_px: int,
                          height_px: int, min_blob_px: int) -> np.ndarray:
    """The analytic camera's finish in one pass, for N cameras: blob rows (N, C, 6) from
    boxes (N, C', 5) of the colour rows ``classes`` (C' of the ``colours`` C; the others are
    unseen), then (with a generator) their blob noise, camera after camera. The same rows and
    the same draws as ``rows_from_boxes`` then ``corrupt_rows`` in analytic mode."""
    rows = np.zeros((len(boxes), colours, 6))
    jitter = noise.blob_jitter_px if rng is not None else 0.0
    drop = noise.drop_probability if rng is not None else 0.0
    pixels = width_px * height_px
    classes = classes.tolist()
    for frame, found in zip(rows, boxes.tolist(), strict=True):
        edges = rng.standard_normal((colours, 4)).tolist() if jitter > 0 else None
        chance = rng.random(colours).tolist() if drop > 0 else None
        for i, (left, top, w, h, count) in zip(classes, found, strict=True):
            if count < min_blob_px or (chance is not None and chance[i] < drop):
                continue
            # Python's int / int is the correctly rounded quotient, as in rows_from_boxes.
            x, y = (2 * left + w) / width_px - 1.0, (2 * top + h) / height_px - 1.0
            width, height, area = w / width_px, h / height_px, count / pixels
            if edges is None:
                frame[i] = (1.0, x, y, width, height, area)
                continue
            e_left, e_right, e_top, e_bottom = edges[i]
            x, new_width = _moved_edges(x, width, e_left * jitter, e_right * jitter, width_px)
            area *= new_width / width
            y, new_height = _moved_edges(y, height, e_top * jitter, e_bottom * jitter, height_px)
            area *= new_height / height
            frame[i] = (1.0, x, y, new_width, new_height, area)
    return rows
