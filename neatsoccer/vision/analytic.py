"""The analytic camera: the image path's blobs computed from the column layers, without pixels.

It reproduces, exactly, what drawing the layers and running OpenCV on the drawing gives for a
noise-free frame. Three facts about the layers (see :mod:`neatsoccer.vision.raycast`) make that
possible without drawing:

1. Occlusion. Every layer stands on the floor, so in a column a nearer layer covers from its top
   row down at least as far as any farther layer reaches. What is left of a layer is one run of
   rows: from its own top down to the highest top of the layers in front of it.
2. Colours. The ball, the robots and the goals each have their own colour (the world file
   forbids sharing one), so in a column a colour class is at most one run of rows.
3. Connectivity. With one run per column, two runs in neighbouring columns belong to the same
   8-connected blob exactly when their row ranges touch (overlap, or meet at a corner). A colour
   is then a sequence of column chains; a chain breaks at a column without the colour, or where
   neighbouring runs do not touch (a colour split by an occluder). Each chain is one blob, and
   the largest chain is the largest blob, with the same tie rule as the image path.

Nearly always each colour is one chain or none, and then every box is a few reductions over all
colours and cameras at once; a frame where some colour is split takes a general path.

The work is done layer-major, on arrays (L, N, W) for L layers of N cameras of W columns (see
:class:`~neatsoccer.vision.raycast.Cast`), with rows as int16, because at a camera's size numpy's
cost is mostly per call and per byte.
"""

from __future__ import annotations

import numpy as np

from neatsoccer.vision.raycast import WALL_LAYER, Cast, Layers

_FAR = 12000
"""Added to a row or column where a class is absent, to put it beyond any image (4096 pixels
at most) while the sums of two such values in the touching test still fit in int16."""


class AnalyticBlobs:
    """Computes blob boxes from layers for one camera's resolution and colour classes."""

    def __init__(self, class_of_colour: np.ndarray, n_classes: int, width_px: int,
                 height_px: int) -> None:
        """``class_of_colour`` maps each camera colour index to its class row, or -1 for a
        colour that is not a class (walls, floor)."""
        self.class_of_colour = np.asarray(class_of_colour, dtype=np.int64)
        self.n_classes = n_classes
        self.width = width_px
        self.height = height_px
        colour_of_class = np.zeros(n_classes, dtype=np.int64)
        for colour, cls in enumerate(self.class_of_colour.tolist()):
            if cls >= 0:
                colour_of_class[cls] = colour
        self.colour_of_class = colour_of_class
        """(C,) each class's colour index."""
        self._plans: dict[tuple, _Plan] = {}

    # -- the camera's own path: layer-major ---------------------------------------------------

    def boxes_of(self, cast: Cast, layer_colours: np.ndarray) -> np.ndarray:
        """(N, C, 5) left, top, width, height and pixel count of each class's largest blob
        (zeros where it has none), for layer-major layers and the layers' colours (L,)."""
        found, classes = self.found_of(cast, layer_colours)
        boxes = np.zeros((cast.depth.shape[1], self.n_classes, 5), dtype=np.int64)
        if found is not None:
            boxes[:, classes] = found * (found[..., 4:] > 0)
        return boxes

    def found_of(self, cast: Cast, layer_colours: np.ndarray
                 ) -> tuple[np.ndarray | None, np.ndarray]:
        """The camera's own form of :meth:`boxes_of`: boxes (N, C', 5) of the classes the
        plan computes (their rows in the second array), with anything at all in the first four
        columns where the pixel count is 0; None when no class is found anywhere."""
        plan = self._plan(layer_colours, cast)
        runs = plan.runs
        top, low = runs[0], runs[1]
        cast.start.take(plan.source, axis=0, out=top)
        cast.end.take(plan.source, axis=0, out=low)
        if plan.occluders:
            cover = plan.cover(cast.depth, cast.start, self.height)
            np.minimum(low, cover.take(plan.source_seen, axis=0), out=low)
            np.maximum(low, top, out=low)
        count = np.subtract(low, top, out=plan.count)
        if plan.wall_classes:
            # The walls show a class only in the columns where they wear its colour.
            count[plan.n_objects:] *= cast.wall_colour == plan.wall_colours
        absent = np.less_equal(count, 0, out=plan.absent)
        chains = count.size - np.count_nonzero(absent)
        if chains == 0:
            return None, plan.classes
        pixels = np.add.reduce(count, axis=-1, dtype=np.int64)
        # Extents (top, -bottom, left, -right) of each run, pushed beyond the image where the
        # class is absent: one minimum over the columns then gives the box of a single chain.
        np.negative(low, out=low)
        runs[2:] = plan.columns
        runs += np.multiply(absent, plan.far, out=plan.penalty)
        # Neighbouring runs touch when each starts at or above where the other ends.
        touch = np.add(runs[0:2, ..., 1:], runs[1::-1, ..., :-1], out=plan.touch)
        np.maximum(touch[0], touch[1], out=touch[0])
        chains -= np.count_nonzero(np.less_equal(touch[0], 0, out=plan.touching))
        if chains == np.count_nonzero(pixels):  # every class is one chain or none
            parts = plan.parts
            np.minimum.reduce(runs, axis=-1, out=parts[:4])
            parts[4] = pixels
            found = plan.assemble @ parts.reshape(6, -1)
            return found.reshape(5, *pixels.shape).transpose(2, 1, 0), plan.classes
        found = _chain_boxes(top, low, count, ~absent, self.width)
        return found.transpose(1, 0, 2), plan.classes

    def bottom_of(self, cast: Cast, layer_colours: np.ndarray) -> np.ndarray:
        """(L, N, W) int16 one-past-last row of what is left of each layer after occlusion,
        for layer-major layers (the first row is ``cast.start``)."""
        plan = self._plan(layer_colours, cast)
        bottom = cast.end.copy()
        if plan.occluders:
            seen = plan.seen
            cover = plan.cover(cast.depth, cast.start, self.height)
            np.minimum(bottom[seen], cover, out=cover)
            bottom[seen] = np.maximum(cover, cast.start[seen], out=cover)
        return bottom

    def _plan(self, layer_colours: np.ndarray, cast: Cast) -> _Plan:
        """Which layer can show each class (:meth:`sources`: the wall layer for a goal colour,
        or a colour nothing in view wears), and which of those layers anything is seen in.
        Cached: the colours are fixed for a world."""
        key = (tuple(layer_colours.tolist()), cast.depth.shape[1], cast.seen)
        plan = self._plans.get(key)
        if plan is None:
            plan = self._plans[key] = _Plan(self.sources(layer_colours), self.colour_of_class,
                                            cast.seen, key[1], self.width)
        return plan

    def sources(self, layer_colours: np.ndarray) -> np.ndarray:
        """(C,) the layer that can show each class, for the layers' colours (L,): the ball's
        or a robot's layer for its colour, else the wall layer."""
        source = np.full(self.n_classes, WALL_LAYER, dtype=np.intp)
        for layer, colour in enumerate(layer_colours.tolist()):
            cls = self.class_of_colour[colour] if colour >= 0 else -1
            if layer != WALL_LAYER and cls >= 0:
                source[cls] = layer
        return source

    # -- any layers, camera-major ---------------------------------------------------------------

    def visible(self, layers: Layers) -> tuple[np.ndarray, np.ndarray]:
        """(..., L, W) first row and one-past-last row of what is left of each layer in each
        column after occlusion; the two are equal where nothing is left."""
        cast = _layer_major(layers)
        bottom = self.bottom_of(cast, np.full(cast.depth.shape[0], -1))
        shape = layers.start.shape
        return layers.start, bottom.transpose(1, 0, 2).reshape(shape).astype(np.int64)

    def boxes(self, layers: Layers) -> np.ndarray:
        """(..., C, 5) left, top, width, height and pixel count of each class's largest blob,
        for layers of one camera (L, W) or of several (N, L, W)."""
        cast = _layer_major(layers)
        boxes = self.boxes_of(cast, cast.layer_colours)
        return boxes.reshape(*layers.start.shape[:-2], self.n_classes, 5)


def _layer_major(layers: Layers) -> Cast:
    """Camera-major layers (..., L, W) as a layer-major :class:`Cast` (every layer counted as
    seen)."""
    depth = layers.depth.reshape(-1, *layers.depth.shape[-2:])

    def swap(a: np.ndarray, dtype: type) -> np.ndarray:
        return np.ascontiguousarray(a.reshape(depth.shape).transpose(1, 0, 2), dtype=dtype)

    colour = layers.colour.reshape(depth.shape)
    layer_colours = colour[0, :, 0].copy()
    layer_colours[WALL_LAYER] = -1
    return Cast(swap(depth, np.float64), swap(layers.start, np.int16),
                swap(layers.end, np.int16), np.ascontiguousarray(colour[:, WALL_LAYER]),
                tuple(range(depth.shape[1])), layer_colours)


class _Plan:
    """How a frame's boxes are found, for one world's colours, N cameras and the set of layers
    seen in the frame; and the scratch arrays that takes.

    Only classes whose layer is seen are computed: first those the ball or a robot shows, then
    those only the walls can show. Occlusion is worked out among the seen layers only: the
    others are empty.
    """

    def __init__(self, source: np.ndarray, colour_of_class: np.ndarray, seen: tuple[int, ...],
                 cameras: int, width: int) -> None:
        objects = [c for c in range(len(source)) if source[c] != WALL_LAYER
                   and source[c] in seen]
        walls = [c for c in range(len(source)) if source[c] == WALL_LAYER]
        self.classes = np.array(objects + walls, dtype=np.intp)
        """The computed classes' rows, in computing order."""
        self.source = source[self.classes]
        self.n_objects = len(objects)
        self.wall_classes = len(walls)
        self.wall_colours = colour_of_class[walls].astype(np.int16)[:, None, None]
        self.far = np.int16(_FAR)
        """(C_walls, 1, 1) the colour index of each class only the walls can show."""
        self.seen = np.array(seen, dtype=np.intp)
        self.source_seen = np.array([seen.index(s) for s in self.source], dtype=np.intp)
        classes = len(self.classes)
        self.runs = np.empty((4, classes, cameras, width), dtype=np.int16)
        self.count = np.empty((classes, cameras, width), dtype=np.int16)
        self.absent = np.empty((classes, cameras, width), dtype=bool)
        self.penalty = np.empty((classes, cameras, width), dtype=np.int16)
        self.touch = np.empty((2, classes, cameras, width - 1), dtype=np.int16)
        self.touching = np.empty((classes, cameras, width - 1), dtype=bool)
        self.columns = np.empty((2, classes, cameras, width), dtype=np.int16)
        self.columns[0] = np.arange(width)
        self.columns[1] = -np.arange(width)
        self.parts = np.ones((6, classes, cameras), dtype=np.int64)
        """Scratch: the four extents' minima, the pixel count and a 1, per class and camera."""
        self.assemble = np.array([[0, 0, 1, 0, 0, 0],     # left
                                  [1, 0, 0, 0, 0, 0],     # top
                                  [0, 0, -1, -1, 0, 1],   # width: right - left + 1
                                  [-1, -1, 0, 0, 0, 0],   # height: bottom - top
                                  [0, 0, 0, 0, 1, 0]])    # pixel count
        # Occlusion among the seen layers, by pairs: for each seen layer n and each other one
        # k, the pair of the two (lower index first), and whether k comes first in it, which
        # decides the tie rule.
        count = len(seen)
        self.occluders = count > 1
        pairs = [(m, n) for i, m in enumerate(seen) for n in seen[i + 1:]]
        self.pair_front = np.array([m for m, _ in pairs], dtype=np.intp)
        self.pair_back = np.array([n for _, n in pairs], dtype=np.intp)
        others = [[k for k in seen if k != n] for n in seen]
        self.other = np.array(others, dtype=np.intp).reshape(-1)
        self.other_pair = np.array([pairs.index((min(k, n), max(k, n)))
                                    for n, row in zip(seen, others, strict=True) for k in row],
                                   dtype=np.intp)
        self.other_first = np.broadcast_to(
            np.array([k < n for n, row in zip(seen, others, strict=True)
                      for k in row])[:, None, None],
            (len(self.other), cameras, width)).copy()
        self.pair_depths = np.empty((2, len(pairs), cameras, width))
        self.pair_order = np.empty((len(pairs), cameras, width), dtype=bool)
        self.hidden = np.empty((len(self.other), cameras, width), dtype=bool)
        self.covers = np.empty((len(self.other), cameras, width), dtype=np.int16)

    def cover(self, depth: np.ndarray, start: np.ndarray, height: int) -> np.ndarray:
        """(S, N, W) int16 for the S seen layers: the first row of the nearest of the layers
        in front of each, or ``height``. Layer k is in front of layer l when (depth k, k) <
        (depth l, l)."""
        front, back = self.pair_depths
        depth.take(self.pair_front, axis=0, out=front)
        depth.take(self.pair_back, axis=0, out=back)
        # For a pair (m, n), m < n: m is in front of n when depth m <= depth n, else n is in
        # front of m; depths are never NaN.
        m_in_front = np.less_equal(front, back, out=self.pair_order)
        hidden = m_in_front.take(self.other_pair, axis=0, out=self.hidden)
        # hidden[l, k] is "k does not cover l": m_in_front read for the pair, negated when k
        # is the pair's first layer.
        np.logical_xor(hidden, self.other_first, out=hidden)
        covers = start.take(self.other, axis=0, out=self.covers)
        np.putmask(covers, hidden, height)
        count = len(self.seen)
        if count == 2:
            return covers
        return np.minimum.reduce(covers.reshape(count, count - 1, *depth.shape[1:]), axis=1)


def _chain_boxes(top: np.ndarray, low: np.ndarray, count: np.ndarray, present: np.ndarray,
                 width: int) -> np.ndarray:
    """(C, N, 5) boxes of each class's largest chain for any number of chains per class, from
    (C, N, W) runs: first rows, minus one-past-last rows (masked beyond the image where
    absent), pixel counts and presence."""
    shape = (*top.shape[:-1], 5)
    run_top = top.reshape(-1, width).astype(np.int64)
    run_bottom = np.negative(low.reshape(-1, width), dtype=np.int64)
    count = count.reshape(-1, width).astype(np.int64)
    present = present.reshape(-1, width)
    boxes = np.zeros((len(count), 5), dtype=np.int64)
    link = (present[:, 1:] & present[:, :-1]
            & (np.maximum(run_top[:, 1:], run_top[:, :-1])
               <= np.minimum(run_bottom[:, 1:], run_bottom[:, :-1])))
    starts = present.copy()
    starts[:, 1:] &= ~link
    cells = np.flatnonzero(present)
    first = np.flatnonzero(starts.ravel()[cells])
    counts = np.add.reduceat(count.ravel()[cells], first).tolist()
    highs = np.minimum.reduceat(run_top.ravel()[cells], first).tolist()
    lows = np.maximum.reduceat(run_bottom.ravel()[cells], first).tolist()
    firsts = cells[first].tolist()
    lasts = cells[np.append(first[1:], len(cells)) - 1].tolist()
    best: dict[int, tuple[int, int, int, int, int]] = {}
    for n, high, low_row, head, tail in zip(counts, highs, lows, firsts, lasts, strict=True):
        row, left = divmod(head, width)
        held = best.get(row)
        # Largest count; on a tie, the box that starts higher, then further left.
        if held is None or (n, -high, -left) > (held[4], -held[1], -held[0]):
            best[row] = (left, high, tail - head + 1, low_row - high, n)
    for row, box in best.items():
        boxes[row] = box
    return boxes.reshape(shape)
