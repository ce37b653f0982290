"""The image camera's frame in numba-compiled kernels, bit for bit the numpy and OpenCV path's.

Selected by :mod:`neatsoccer.kernels`, as the analytic camera's kernels are
(:mod:`neatsoccer.vision.compiled`), whose cast this shares: one compiled call a frame
(:func:`project_image_rows`) does, for all of a rig's cameras at once, the cast and occlusion
(:func:`~neatsoccer.vision.compiled.cast_layers`, :func:`~neatsoccer.vision.compiled.occlude`),
then :func:`image_rows`: what :class:`~neatsoccer.vision.camera.Painter` paints,
:func:`~neatsoccer.vision.noise.corrupt_image` corrupts, :class:`BlobExtractor
<neatsoccer.vision.blobs.BlobExtractor>` finds with OpenCV and
:func:`~neatsoccer.vision.noise.corrupt_rows` drops, in one pass over the pixels and one
labelling of them. What keeps the bits the same:

- The painting is the Painter's difference image, summed down each column: integers.
- The noise is :func:`~neatsoccer.vision.noise.corrupt_image`'s float32 arithmetic in its
  order (the pixel, plus the frame's shift, plus ``sigma`` times the grain; then ``rint`` and
  the clip); every draw is made before the kernel runs, with the same generator calls in the
  same order, in Python or by the compiled trial loop (:mod:`neatsoccer.draws`); the shift's
  uniforms are ``Generator.random``'s doubles, which ``Generator.uniform`` scales as ``low +
  (high - low) * u``, and the kernel scales them so.
- A pixel belongs to a class where each channel lies in the class's tolerance range, as
  ``cv2.inRange`` tests it; the classes' ranges never overlap (:func:`max_tolerance
  <neatsoccer.vision.colours.max_tolerance>`), so a pixel has at most one class, and one
  labelling of the class image finds every class's components.
- The components are 8-connected, as OpenCV's labelling makes them; a component is a set of
  pixels whatever the algorithm, so its count and box are too, and the largest is chosen by
  :mod:`~neatsoccer.vision.blobs`' rule (count, then top, then left, then the first pixel in
  reading order), which names one component whatever the numbering.

``cache=True``, as in :mod:`neatsoccer.vision.compiled`.
"""

from __future__ import annotations

import numba
import numpy as np

from neatsoccer.ccall import numpy_blas
from neatsoccer.kernels import fresh_caches
from neatsoccer.vision.analytic import AnalyticBlobs
from neatsoccer.vision.blobs import BlobExtractor
from neatsoccer.vision.compiled import (
    CompiledAnalytic,
    Prepared,
    cast_layers,
    occlude,
    project_products,
)
from neatsoccer.vision.noise import grain_draws, grain_table
from neatsoccer.vision.raycast import WALL_LAYER, ColumnCaster, Workspace
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.state import WorldView

fresh_caches()  # before any kernel here loads its cache (see neatsoccer.kernels)


class CompiledImage(CompiledAnalytic):
    """The image camera's frame on the compiled kernels, for one camera's caster, painter
    and blob extractor, serving any set of cameras of its spec (as the numpy path's do)."""

    def __init__(self, spec: CameraSpec, caster: ColumnCaster, analytic: AnalyticBlobs,
                 extractor: BlobExtractor, above: np.ndarray, below: np.ndarray,
                 horizon: int) -> None:
        """``above`` and ``below`` are the Painter's (labels, 3) palettes above and below its
        ``horizon`` row."""
        super().__init__(spec, caster, analytic)
        self.channel_bits = channel_bits(extractor)
        self.bounds = np.array(extractor.bounds, dtype=np.int64).reshape(-1, 2, 3)
        """(C, 2, 3) each class's least and greatest BGR values (``cv2.inRange``'s)."""
        self.above, self.below, self.horizon = above, below, horizon

    def rows(self, view: WorldView, robots: tuple[str, ...],
             rng: np.random.Generator | None) -> np.ndarray:
        """(N, C, 6) blob rows of the cameras on ``robots`` in ``view``: what the numpy path
        gives from the painted image, corrupted with ``rng``'s draws when given (pixel noise,
        colour shift and dropped sightings, the same draws), then extracted by OpenCV."""
        return self._frame(view, robots, rng, False)[0]

    def frame(self, view: WorldView, robots: tuple[str, ...],
              rng: np.random.Generator | None) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`rows`, and (N, H, W, 3) the cameras' corrupted BGR uint8 images, as
        :meth:`Camera.image <neatsoccer.vision.camera.Camera.image>` gives them (a copy).
        The draws are :meth:`rows`' (each camera's image's, then its dropped sightings')."""
        rows, prepared = self._frame(view, robots, rng, True)
        return rows, prepared.images.copy()

    def _frame(self, view: WorldView, robots: tuple[str, ...], rng: np.random.Generator | None,
               full: bool) -> tuple[np.ndarray, ImagePrepared]:
        prepared, ball_args, tail = self._frame_inputs(view, robots, rng)
        if full:
            tail = (*tail[:-2], True, tail[-1])
        if prepared.blas_agrees:
            rows, painted = project_image_rows(*numpy_blas(), *prepared.projection,
                                               prepared.local, *prepared.head, *ball_args,
                                               *tail)
        else:
            rows, painted = image_frame(self._products(prepared)[1], *prepared.head,
                                        *ball_args, *tail)
        check_painted(painted)
        return rows, prepared

    def _prepare(self, work: Workspace, view: WorldView, robots: tuple[str, ...]
                 ) -> ImagePrepared:
        return ImagePrepared(self, work, view, robots)


def check_painted(painted: bool) -> None:
    """The kernels' painting flag: False where the runs overlapped into a colour the palette
    lacks (the cast never makes such runs; where they sum past the palette the Painter's
    ``np.take`` raises too, though below it, it wraps)."""
    if not painted:
        raise IndexError("the camera's runs overlap into a colour index outside the palette")


def channel_bits(extractor: BlobExtractor) -> np.ndarray:
    """(3, 256) int64: bit ``k`` of entry ``[channel, value]`` is set where ``value`` lies in
    class ``k``'s tolerance range on that BGR channel, as ``cv2.inRange`` tests it."""
    bits = np.zeros((3, 256), dtype=np.int64)
    values = np.arange(256)
    for k, (low, high) in enumerate(extractor.bounds):
        for channel in range(3):
            inside = (values >= low[channel]) & (values <= high[channel])
            bits[channel, inside] |= 1 << k
    return bits


class ImagePrepared(Prepared):
    """What the compiled image frame keeps for one workspace: the analytic frame's (its cast
    arguments), scratch for the pixel noise, colour shift and drop draws, and the images."""

    def __init__(self, compiled: CompiledImage, work: Workspace, view: WorldView,
                 robots: tuple[str, ...]) -> None:
        super().__init__(compiled, work, view, robots)
        spec = compiled.spec
        cameras, noise = len(robots), spec.noise
        self.shifts = np.zeros((cameras, 3))
        self.grains = np.zeros((cameras, grain_draws(spec.pixels * 3)))
        self.images = np.zeros((cameras, spec.height_px, spec.width_px, 3), dtype=np.uint8)
        self.jitters = noise.colour_jitter > 0
        self.grainy = noise.pixel_sigma > 0
        self.drops = noise.drop_probability > 0
        low = -float(noise.colour_jitter)
        span = float(noise.colour_jitter) - low  # Generator.uniform's high - low
        head = (work.layer_colours, compiled.above, compiled.below, compiled.horizon,
                compiled.channel_bits, compiled.bounds)
        scratch = np.empty(scratch_size(spec.height_px, spec.width_px), dtype=np.int64)
        tail = (self.shifts, self.grains, grain_table(), self.chance, spec.min_blob_px,
                scratch, False, self.images)
        self.noisy = (*self.tail, *head, self.jitters, low, span, self.grainy,
                      float(noise.pixel_sigma), float(noise.drop_probability), *tail)
        """:func:`image_frame`'s arguments after the ball's, with noise (and ``full``
        false: only the rows)."""
        self.clean = (*self.tail, *head, False, 0.0, 0.0, False, 0.0, 0.0, *tail)
        """The same without noise."""

    def kernel_draws(self) -> tuple:
        """What a kernel needs to make :meth:`draw`'s draws itself (see
        :func:`neatsoccer.sim.compiled.sense_image`): whether to draw the shifts, the grains
        and the drops, and the arrays they go into."""
        return self.jitters, self.grainy, self.drops, self.shifts, self.grains, self.chance

    def draw(self, rng: np.random.Generator) -> None:
        """A frame's noise draws, camera by camera, as the numpy path makes them: the shift's
        three uniforms, the pixel noise's doubles (those of
        :func:`~neatsoccer.vision.noise.draw_grain`), then one uniform per colour for the
        dropped sightings, each only where the spec has it."""
        for n in range(self.shifts.shape[0]):
            if self.jitters:
                rng.random(out=self.shifts[n])
            if self.grainy:
                rng.random(out=self.grains[n])
            if self.drops:
                rng.random(out=self.chance[n])


@numba.njit(cache=True)
def project_image_rows(dgemm, dgemv, state, cameras, half_lengths, robot_slots, u, constants,
                       trig, rays, positions, local, offset, directions, half_bounds, limit,
                       wall_colours, n_walls, head_trig, head_positions, ball_x, ball_y,
                       ball_radius, ball_looks_down, robots_look_down, tail_u, norm_sq,
                       inv_norm_sq, top_scales, bottom_scale, centre, height, near_m,
                       layer_colours, above, below, horizon, bits, bounds, jitters, low, span,
                       grainy, sigma, drop, shifts, grains, table, chance, min_blob_px, work,
                       full, images):
    """A whole image frame in one call: the projection and its matrix products by numpy's own
    BLAS (:func:`~neatsoccer.vision.compiled.project_products`), then :func:`image_frame`.
    Returns the rows and the painting flag (:func:`check_painted`)."""
    project_products(dgemm, dgemv, state, cameras, half_lengths, robot_slots, u, constants,
                     trig, rays, positions, local, offset, directions)
    return image_frame(local, offset, directions, half_bounds, limit, wall_colours, n_walls,
                       head_trig, head_positions, ball_x, ball_y, ball_radius, ball_looks_down,
                       robots_look_down, tail_u, norm_sq, inv_norm_sq, top_scales, bottom_scale,
                       centre, height, near_m, layer_colours, above, below, horizon, bits,
                       bounds, jitters, low, span, grainy, sigma, drop, shifts, grains, table,
                       chance, min_blob_px, work, full, images)


@numba.njit(cache=True)
def image_frame(local, offset, directions, half_bounds, limit, wall_colours, n_walls, trig,
                positions, ball_x, ball_y, ball_radius, ball_looks_down, robots_look_down,
                u, norm_sq, inv_norm_sq, top_scales, bottom_scale, centre, height, near_m,
                layer_colours, above, below, horizon, bits, bounds, jitters, low, span, grainy,
                sigma, drop, shifts, grains, table, chance, min_blob_px, work, full, images):
    """(N, C, 6) blob rows of N image cameras and the painting flag: the cast
    (:func:`~neatsoccer.vision.compiled.cast_layers`), occlusion, then :func:`image_rows`."""
    near, start, end, wall_colour = cast_layers(
        local, offset, directions, half_bounds, limit, wall_colours, n_walls, trig, positions,
        ball_x, ball_y, ball_radius, ball_looks_down, robots_look_down, u, norm_sq,
        inv_norm_sq, top_scales, bottom_scale, centre, height, near_m)
    bottom = occlude(near, start, end, height)
    return image_rows(start, bottom, wall_colour, layer_colours, above, below, horizon, bits,
                      bounds, jitters, low, span, grainy, sigma, drop, shifts, grains, table,
                      chance, min_blob_px, work, full, images)


@numba.njit(cache=True)
def image_rows(start, bottom, wall_colour, layer_colours, above, below, horizon, bits, bounds,
               jitters, low, span, grainy, sigma, drop, shifts, grains, table, chance,
               min_blob_px, work, full, images):
    """(N, C, 6) blob rows of N cameras' images and whether every pixel got a palette colour.

    ``start`` and ``bottom`` (L, N, W) are each layer's visible runs (``wall_colour`` (N, W)
    the wall layer's colours, ``layer_colours`` (L,) the others'); ``above`` and ``below``
    the Painter's palettes either side of row ``horizon``. Each pixel is painted, corrupted
    (where ``jitters``: the shift ``low + span * shifts[n]``; where ``grainy``: ``sigma``
    times ``table`` at the indices of ``grains[n]``'s doubles (see
    :func:`~neatsoccer.vision.noise.grain_index`), the pixels' channels in order) and classed
    by ``bits`` (:func:`channel_bits`); then each class's largest 8-connected component is
    its blob, unless it covers fewer than ``min_blob_px`` pixels or its ``chance`` (N, C)
    falls below ``drop``. ``work`` is int64 scratch of :func:`scratch_size`. With ``full``
    every pixel's corrupted value goes into ``images`` (N, H, W, 3); without, a pixel whose
    class no draw could change (:func:`_fixed_classes`) is classed without its arithmetic,
    and ``images`` holds only what was computed."""
    layers, cameras, width = start.shape
    height = images.shape[1]
    classes = chance.shape[1]
    labels = above.shape[0]
    pixels = height * width
    rows = np.zeros((cameras, classes, 6))
    if work.shape[0] < scratch_size(height, width):
        raise ValueError("the image kernel's scratch is too small for the image")
    steps = work[:(height + 1) * width].reshape(height + 1, width)
    at = (height + 1) * width
    pixel_class, parent = work[at:at + pixels], work[at + pixels:at + 2 * pixels]
    count = work[at + 2 * pixels:at + 3 * pixels]
    box = work[at + 3 * pixels:at + 7 * pixels].reshape(pixels, 4)
    found = np.zeros((classes, 5), dtype=np.int64)
    shift = np.zeros(3, dtype=np.float32)
    scale = np.float32(sigma)
    fixed = np.empty((2, labels), dtype=np.int64)
    painted = True
    for n in range(cameras):
        # The Painter's difference image: +label where a run starts, -label where it stops.
        steps[:] = 0
        for layer in range(layers):
            for c in range(width):
                colour = wall_colour[n, c] if layer == WALL_LAYER else layer_colours[layer]
                steps[start[layer, n, c], c] += colour + 1
                steps[bottom[layer, n, c], c] -= colour + 1
        for r in range(1, height):
            for c in range(width):
                steps[r, c] += steps[r - 1, c]
        if jitters:
            for channel in range(3):
                shift[channel] = np.float32(low + span * shifts[n, channel])
        if full:
            fixed[:] = UNFIXED
        else:
            _fixed_classes(above, below, bounds, shift, table, scale, jitters, grainy, fixed)
        grain = grains[n]
        image = images[n]
        for r in range(height):
            side = 0 if r < horizon else 1
            palette = above if side == 0 else below
            for c in range(width):
                label = steps[r, c]
                if label < 0 or label >= labels:
                    painted, label = False, 0
                i = r * width + c
                if fixed[side, label] != UNFIXED:
                    pixel_class[i] = fixed[side, label]
                    continue
                member = -1
                for channel in range(3):
                    value = palette[label, channel]
                    if grainy:
                        value = _corrupted(value, shift[channel], True,
                                           table[_grain_index(grain, 3 * i + channel)], scale)
                    elif jitters:
                        value = _corrupted(value, shift[channel], False, 0.0, scale)
                    image[r, c, channel] = value
                    member &= bits[channel, value]
                pixel_class[i] = _lowest_bit(member, classes)

        _largest_components(pixel_class, width, parent, count, box, found)
        for k in range(classes):
            left, top, w, h, size = found[k, 0], found[k, 1], found[k, 2], found[k, 3], \
                found[k, 4]
            if size < min_blob_px or (drop > 0 and chance[n, k] < drop):
                continue
            row = rows[n, k]
            row[0] = 1.0
            row[1], row[2] = (2 * left + w) / width - 1.0, (2 * top + h) / height - 1.0
            row[3], row[4], row[5] = w / width, h / height, size / pixels
    return rows, painted


@numba.njit(cache=True)
def scratch_size(height: int, width: int) -> int:
    """int64 values of :func:`image_rows`' scratch (``work``) for a height x width image:
    the difference image, and per pixel its class, its parent, its component's count and
    box."""
    return (height + 1) * width + 7 * height * width


@numba.njit(cache=True)
def _largest_components(pixel_class, width, parent, count, box, found) -> None:
    """Each class's largest 8-connected component in ``pixel_class`` (H * W,) (-1: none) into
    ``found`` (C, 5): left column, top row, width, height and pixel count, as
    :meth:`BlobExtractor.boxes <neatsoccer.vision.blobs.BlobExtractor.boxes>` gives them (all
    zeros where a class has no pixel). Largest by count, then top, then left, then first pixel
    in reading order. ``parent``, ``count`` (H * W,) and ``box`` (H * W, 4) are scratch."""
    pixels = pixel_class.shape[0]
    # Union-find over the class image; each root is its component's first pixel.
    for i in range(pixels):
        parent[i] = i
        k = pixel_class[i]
        if k < 0:
            continue
        c = i % width
        if c > 0 and pixel_class[i - 1] == k:
            _union(parent, i, i - 1)
        if i >= width:
            j = i - width
            if c > 0 and pixel_class[j - 1] == k:
                _union(parent, i, j - 1)
            if pixel_class[j] == k:
                _union(parent, i, j)
            if c < width - 1 and pixel_class[j + 1] == k:
                _union(parent, i, j + 1)
    # Each component's count and box (top, bottom, left, right), at its root.
    for i in range(pixels):
        if pixel_class[i] < 0:
            continue
        root = _find(parent, i)
        r, c = i // width, i % width
        if root == i:  # the first pixel: the top row
            count[i] = 0
            box[i, 0], box[i, 1], box[i, 2], box[i, 3] = r, r, c, c
        count[root] += 1
        if r > box[root, 1]:
            box[root, 1] = r
        if c < box[root, 2]:
            box[root, 2] = c
        if c > box[root, 3]:
            box[root, 3] = c
    # Roots in reading order: on a full tie the first is kept.
    found[:] = 0
    for i in range(pixels):
        k = pixel_class[i]
        if k < 0 or parent[i] != i:
            continue
        size, top, left = count[i], box[i, 0], box[i, 2]
        if found[k, 4] == 0 or size > found[k, 4] or (size == found[k, 4] and (
                top < found[k, 1] or (top == found[k, 1] and left < found[k, 0]))):
            found[k, 0], found[k, 1] = left, top
            found[k, 2], found[k, 3] = box[i, 3] - left + 1, box[i, 1] - top + 1
            found[k, 4] = size


UNFIXED = -2
"""A palette colour whose class the frame's draws could change (see :func:`_fixed_classes`)."""


@numba.njit(cache=True)
def _corrupted(value, shift, grainy, grain, scale):
    """One channel of one pixel, as :func:`~neatsoccer.vision.noise.corrupt_image` corrupts
    it: ``rint(value + shift + grain * scale)`` in float32 (the grain only if ``grainy``;
    a zero shift adds nothing), clipped to 0-255."""
    noisy = np.float32(value) + shift
    if grainy:
        noisy = noisy + grain * scale
    noisy = np.rint(noisy)
    return 0 if noisy < 0 else 255 if noisy > 255 else np.uint8(noisy)


@numba.njit(cache=True)
def _grain_index(doubles, j):
    """Index ``j`` of :func:`~neatsoccer.vision.noise.grain_index`: field ``j % 3`` of the
    53-bit integer of double ``j // 3``."""
    whole = np.uint64(doubles[j // 3] * 9007199254740992.0)  # 2**53: exact
    return (whole >> np.uint64(16 * (j % 3))) & np.uint64(0xFFFF)


@numba.njit(cache=True)
def _fixed_classes(above, below, bounds, shift, table, scale, jitters, grainy, fixed) -> None:
    """For each colour of the ``above`` and ``below`` palettes, into ``fixed`` (2, labels):
    the class every one of its pixels gets this frame whatever its grain (-1 for none), or
    UNFIXED.

    The corruption is monotone in the grain (float32 sums and products round monotonically,
    and so do ``rint`` and the clip), so a pixel's corrupted channels lie in the box between
    those of the table's least and greatest grain. A class's pixels are a box too
    (``bounds`` (C, 2, 3): each class's least and greatest values); where the corrupted box
    lies inside one class's box and clear of every other's, or clear of all, its class is
    fixed."""
    least, most = table[0], table[table.shape[0] - 1]
    first = np.empty(3, dtype=np.int64)
    last = np.empty(3, dtype=np.int64)
    for side in range(2):
        palette = above if side == 0 else below
        for label in range(palette.shape[0]):
            for channel in range(3):
                value = palette[label, channel]
                first[channel] = last[channel] = value
                if jitters or grainy:
                    first[channel] = _corrupted(value, shift[channel], grainy, least, scale)
                    last[channel] = _corrupted(value, shift[channel], grainy, most, scale)
            result = -1
            for k in range(bounds.shape[0]):
                inside, apart = True, False
                for channel in range(3):
                    low, high = bounds[k, 0, channel], bounds[k, 1, channel]
                    inside &= low <= first[channel] and last[channel] <= high
                    apart |= last[channel] < low or high < first[channel]
                if inside:
                    result = k
                elif not apart:
                    result = UNFIXED
                    break
            fixed[side, label] = result


@numba.njit(cache=True)
def _lowest_bit(member: int, classes: int) -> int:
    """The class whose bit is set in ``member`` (at most one is), or -1."""
    for k in range(classes):
        if (member >> k) & 1:
            return k
    return -1


@numba.njit(cache=True)
def _find(parent: np.ndarray, i: int) -> int:
    """The root of ``i``'s set, halving the path to it."""
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


@numba.njit(cache=True)
def _union(parent: np.ndarray, a: int, b: int) -> None:
    """Join the sets of ``a`` and ``b`` under the smaller root, so that every root is its
    set's first pixel in reading order."""
    a, b = _find(parent, a), _find(parent, b)
    if a < b:
        parent[b] = a
    elif b < a:
        parent[a] = b
