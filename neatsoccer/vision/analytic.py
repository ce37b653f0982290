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
"""

from __future__ import annotations

import numpy as np

from neatsoccer.vision.raycast import Layers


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
        self._order: dict[int, np.ndarray] = {}
        self._plans: dict[tuple[int, ...], tuple[np.ndarray, np.ndarray]] = {}
        colour_of_class = np.zeros(n_classes, dtype=np.int64)
        for colour, cls in enumerate(self.class_of_colour.tolist()):
            if cls >= 0:
                colour_of_class[cls] = colour
        self._class_colour = colour_of_class[:, None]

    def _index_order(self, layers: int) -> np.ndarray:
        """(L, L, 1) True where layer m comes before layer l when their depths are equal: the
        tie rule of the image path's depth test, which keeps the first layer."""
        order = self._order.get(layers)
        if order is None:
            m, n = np.indices((layers, layers))
            order = self._order[layers] = (m < n)[:, :, None]
        return order

    def visible(self, layers: Layers) -> tuple[np.ndarray, np.ndarray]:
        """(..., L, W) first row and one-past-last row of what is left of each layer in each
        column after occlusion; the two are equal where nothing is left."""
        depth, start, end = layers.depth, layers.start, layers.end
        d_front = depth[..., :, None, :]
        d_back = depth[..., None, :, :]
        order = self._index_order(depth.shape[-2])
        in_front = (d_front < d_back) | ((d_front == d_back) & order)
        cover = np.where(in_front, start[..., :, None, :], self.height).min(axis=-3)
        return start, np.maximum(np.minimum(end, cover), start)

    def _plan(self, layers: Layers) -> tuple[np.ndarray, np.ndarray]:
        """Which layer can show each class: the ball's or a robot's layer for its colour, else
        the wall layer (a goal colour, or a colour nothing in view wears). Also each class's
        colour index, (C, 1). Cached on the layers' colours, which are fixed for a world."""
        colour = layers.colour
        key = tuple(colour.reshape(-1, *colour.shape[-2:])[0, 1:, 0].tolist())
        plan = self._plans.get(key)
        if plan is None:
            source = np.zeros(self.n_classes, dtype=np.intp)
            for layer, colour in enumerate(key, start=1):
                cls = self.class_of_colour[colour]
                if cls >= 0:
                    source[cls] = layer
            plan = self._plans[key] = (source, self._class_colour)
        return plan

    def boxes(self, layers: Layers) -> np.ndarray:
        """(..., C, 5) left, top, width, height and pixel count of each class's largest blob,
        for layers of one camera (L, W) or of several (N, L, W)."""
        top, bottom = self.visible(layers)
        source, class_colour = self._plan(layers)
        # (rows, W) runs, a row per camera and class: the rows of the class's source layer
        # where that layer wears the class colour.
        width = self.width
        run_top = top[..., source, :].reshape(-1, width)
        run_bottom = bottom[..., source, :].reshape(-1, width)
        wears = (layers.colour[..., source, :] == class_colour).reshape(-1, width)
        count = (run_bottom - run_top) * wears
        present = count > 0
        shape = (*top.shape[:-2], self.n_classes, 5)
        boxes = np.zeros((len(count), 5), dtype=np.int64)
        if not present.any():
            return boxes.reshape(shape)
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
        for n, high, low, head, tail in zip(counts, highs, lows, firsts, lasts, strict=True):
            row, left = divmod(head, width)
            held = best.get(row)
            # Largest count; on a tie, the box that starts higher, then further left.
            if held is None or (n, -high, -left) > (held[4], -held[1], -held[0]):
                best[row] = (left, high, tail - head + 1, low - high, n)
        for row, box in best.items():
            boxes[row] = box
        return boxes.reshape(shape)
