"""The camera's corruptor: sensor noise drawn from the trial's generator.

Every frame draws the same number of variates whatever the scene holds (they depend only on the
spec and the resolution), so one trial's noise never shifts with what a robot happens to see and
the same generator state always gives the same corrupted frame.

- Image mode: :func:`corrupt_image` adds a per-frame colour shift (lighting) and per-pixel
  Gaussian noise before extraction, so blobs fray, shrink or break up as a real camera's do.
- Both modes: :func:`corrupt_rows` drops sightings; in analytic mode it also jitters each edge of
  a blob's bounding box, the analytic stand-in for the ragged edges pixel noise gives an image.
"""

from __future__ import annotations

import numpy as np

from neatsoccer.vision.blobs import AREA, HEIGHT, SEEN, WIDTH, X, Y
from neatsoccer.vision.spec import CameraMode, NoiseSpec


def corrupt_image(image: np.ndarray, noise: NoiseSpec, rng: np.random.Generator) -> np.ndarray:
    """A corrupted copy of a BGR uint8 image (the image itself when the spec adds nothing).

    Draws: 3 uniforms (colour jitter) if ``colour_jitter > 0``, then one normal per pixel and
    channel if ``pixel_sigma > 0``. Intensities are 0-255.
    """
    if noise.colour_jitter <= 0 and noise.pixel_sigma <= 0:
        return image
    noisy = image.astype(np.float32)
    if noise.colour_jitter > 0:
        noisy += rng.uniform(-noise.colour_jitter, noise.colour_jitter, 3).astype(np.float32)
    if noise.pixel_sigma > 0:
        noisy += rng.standard_normal(image.shape, dtype=np.float32) * np.float32(
            noise.pixel_sigma)
    np.rint(noisy, out=noisy)
    np.clip(noisy, 0, 255, out=noisy)
    return noisy.astype(np.uint8)


def corrupt_rows(rows: np.ndarray, noise: NoiseSpec, rng: np.random.Generator,
                 mode: CameraMode, width_px: int, height_px: int) -> np.ndarray:
    """Blob rows (C, 6) after blob-level noise; a new array, the input is left alone.

    Draws: in analytic mode with ``blob_jitter_px > 0``, 4 normals per colour (left, right,
    top and bottom edge, in pixels); then, if ``drop_probability > 0``, one uniform per colour.
    """
    jitter = mode == "analytic" and noise.blob_jitter_px > 0
    if not jitter and noise.drop_probability <= 0:
        return rows
    colours = rows.shape[0]
    edges = rng.standard_normal((colours, 4)).tolist() if jitter else None
    dropped = (rng.random(colours) < noise.drop_probability).tolist() \
        if noise.drop_probability > 0 else [False] * colours
    out = rows.copy()
    for i, row in enumerate(rows.tolist()):
        if row[SEEN] <= 0:
            continue
        if dropped[i]:
            out[i] = 0.0
        elif edges is not None:
            out[i] = _jittered(row, [e * noise.blob_jitter_px for e in edges[i]], width_px,
                               height_px)
    return out


def _jittered(row: list[float], edges: list[float], width_px: int,
              height_px: int) -> list[float]:
    """A seen blob row with its box's left, right, top and bottom edges moved by ``edges``
    pixels (kept inside the image and at least a pixel across), its area scaled with the box."""
    result = list(row)
    area = row[AREA]
    for size, centre, extent, low, high in ((width_px, X, WIDTH, edges[0], edges[1]),
                                            (height_px, Y, HEIGHT, edges[2], edges[3])):
        half = size / 2
        start = (row[centre] + 1 - row[extent]) * half + low
        stop = (row[centre] + 1 + row[extent]) * half + high
        start = min(max(start, 0.0), size - 1.0)
        stop = min(max(stop, start + 1.0), float(size))
        new = (stop - start) / size
        area *= new / row[extent]
        result[centre] = (start + stop) / size - 1
        result[extent] = new
    result[AREA] = area
    return result
