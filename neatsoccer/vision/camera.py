"""The robot-eye camera: the entry point other layers use.

``Camera(spec, robot).observe(view, rng)`` returns the :class:`~neatsoccer.vision.blobs.Blobs`
the robot sees this control tick. In ``image`` mode it draws a perspective image of the layers
(nearest first, exact palette colours, no anti-aliasing), corrupts it, and extracts blobs with
OpenCV; in ``analytic`` mode it computes the noise-free blobs straight from the layers and
corrupts those. Both modes then drop sightings and apply perceptual decay.

A Camera holds per-trial state (the afterimage), so call :meth:`Camera.reset` between trials.
:class:`CameraRig` runs several robots' cameras of one spec together, with identical results.
Both modes run on numba-compiled kernels when numba imports (:mod:`neatsoccer.vision.compiled`
and :mod:`neatsoccer.vision.compiled_image`), else on numpy and OpenCV, with identical results
too (see :mod:`neatsoccer.kernels`); :meth:`Camera.image` and :meth:`Camera.extract`, for
replay and debugging, are always numpy's and OpenCV's.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import numpy as np

from neatsoccer.kernels import Kernels, check_kernels, default_kernels
from neatsoccer.vision.analytic import AnalyticBlobs
from neatsoccer.vision.blobs import BlobExtractor, Blobs, rows_from_boxes
from neatsoccer.vision.colours import BACKDROP, BGR_TABLE, COLOUR_NAMES, FLOOR, colour_index
from neatsoccer.vision.decay import Afterimage
from neatsoccer.vision.noise import corrupt_image, corrupt_rows, noisy_rows_from_boxes
from neatsoccer.vision.raycast import WALL_LAYER, CameraPose, Cast, ColumnCaster, Layers
from neatsoccer.vision.raycast import camera_pose as _camera_pose
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.state import WorldView


class Painter:
    """Draws a camera's visible runs into a BGR uint8 image, exactly: no anti-aliasing, every
    pixel an exact palette colour, the floor below the horizon and the backdrop above it."""

    def __init__(self, width_px: int, height_px: int) -> None:
        self.width = width_px
        self.height = height_px
        self.horizon = height_px // 2
        """First floor row: the first whose centre is not above the image centre."""
        labels = len(BGR_TABLE) + 1
        above = np.zeros((labels, 3), np.uint8)
        below = np.zeros((labels, 3), np.uint8)
        above[1:] = below[1:] = BGR_TABLE
        above[0] = BGR_TABLE[BACKDROP]
        below[0] = BGR_TABLE[FLOOR]
        above.setflags(write=False)
        below.setflags(write=False)
        self.above, self.below = above, below
        """(labels, 3) BGR palettes above and below the horizon: label 0 (no run) is the
        backdrop or the floor, label k + 1 colour index k. Read only."""
        self._cells = (height_px + 1) * width_px
        self._columns = np.arange(width_px)

    def paint(self, colour: np.ndarray, top: np.ndarray, bottom: np.ndarray) -> np.ndarray:
        """The image of disjoint runs: in column ``c``, rows ``top[l, c]`` to ``bottom[l, c]``
        (exclusive) have colour index ``colour[l, c]``; all arrays (L, W)."""
        # A difference image: +label where a run starts, -label where it stops; summing down
        # each column gives every pixel its run's label (0 where no run covers it).
        label = (colour + 1).ravel()
        width = self.width
        starts = (top * width + self._columns).ravel()
        stops = (bottom * width + self._columns).ravel()
        steps = np.bincount(np.concatenate((starts, stops)),
                            np.concatenate((label, -label)), self._cells)
        labels = steps.reshape(self.height + 1, width)[:-1].cumsum(axis=0).astype(np.intp)
        image = np.empty((self.height, width, 3), np.uint8)
        h = self.horizon
        np.take(self.above, labels[:h], axis=0, out=image[:h])
        np.take(self.below, labels[h:], axis=0, out=image[h:])
        return image


class Camera:
    """One robot's camera. ``spec`` says what it is; ``robot`` names the robot carrying it;
    ``kernels`` what its observations compute with (default: :func:`default_kernels
    <neatsoccer.kernels.default_kernels>`)."""

    def __init__(self, spec: CameraSpec, robot: str, kernels: Kernels | None = None) -> None:
        self.spec = spec
        self.robot = robot
        self.colours = spec.colours
        self._index = {name: i for i, name in enumerate(spec.colours)}
        self._index_view = MappingProxyType(self._index)
        self._robots = (robot,)
        self._caster = ColumnCaster(spec)
        width, height = spec.width_px, spec.height_px
        class_of_colour = np.full(len(COLOUR_NAMES), -1, dtype=np.int64)
        for i, name in enumerate(spec.colours):
            class_of_colour[colour_index(name)] = i
        self._class_of_colour = class_of_colour
        self._analytic = AnalyticBlobs(class_of_colour, len(spec.colours), width, height)
        self._extractor = BlobExtractor(spec.colours, spec.colour_tolerance, spec.min_blob_px)
        self._painter = Painter(width, height)
        decaying = np.array([name in spec.decay_colours for name in spec.colours])
        self._afterimage = Afterimage(spec.decay_ticks, decaying)
        self._checked_geometry: object = None
        self.kernels = default_kernels() if kernels is None else check_kernels(kernels)
        """``numpy`` or ``numba``: what the observations compute with (numpy and OpenCV, or
        the compiled kernels)."""
        self._compiled = None
        if self.kernels == "numba" and spec.mode == "analytic":
            from neatsoccer.vision.compiled import CompiledAnalytic

            self._compiled = CompiledAnalytic(spec, self._caster, self._analytic)
        elif self.kernels == "numba":
            from neatsoccer.vision.compiled_image import CompiledImage

            painter = self._painter
            self._compiled = CompiledImage(spec, self._caster, self._analytic,
                                           self._extractor, painter.above, painter.below,
                                           painter.horizon)

    # -- what the compiled trial loop reads (neatsoccer.sim.compiled) ----------------------

    @property
    def compiled(self):
        """The compiled frame this camera's observations use
        (:class:`~neatsoccer.vision.compiled.CompiledAnalytic` or
        :class:`~neatsoccer.vision.compiled_image.CompiledImage`), or None with the numpy
        kernels."""
        return self._compiled

    @property
    def colour_index(self) -> Mapping[str, int]:
        """Colour class -> its row in this camera's blobs. Read only."""
        return self._index_view

    @property
    def decay_ticks(self) -> int:
        """Control ticks a lost sighting persists (perceptual decay; 0: none)."""
        return self._afterimage.ticks

    # -- the observation ------------------------------------------------------------------

    def observe(self, view: WorldView, rng: np.random.Generator | None = None) -> Blobs:
        """The blobs this robot sees in ``view`` (one call per control tick).

        ``rng`` is the trial's camera generator: the spec's noise draws from it, a fixed
        number of draws per frame whatever the scene. ``None`` gives the noise-free blobs
        (perceptual decay still applies).
        """
        self._check_robot(view)
        return _observe((self,), self._robots, view, rng)[0]

    def _check_robot(self, view: WorldView) -> None:
        if self.robot not in view.robots:
            raise KeyError(f"camera on {self.robot!r}: no such robot in the view; robots: "
                           f"{', '.join(view.robots)}")

    def _from_image(self, image: np.ndarray, view: WorldView,
                    rng: np.random.Generator | None) -> Blobs:
        if rng is not None:
            image = corrupt_image(image, self.spec.noise, rng)
        return self._finish(self._extractor.boxes(image), view, rng)

    def _finish(self, boxes: np.ndarray, view: WorldView,
                rng: np.random.Generator | None) -> Blobs:
        """Pixel boxes to blob rows, then blob noise and perceptual decay."""
        spec = self.spec
        rows = rows_from_boxes(boxes, spec.width_px, spec.height_px, spec.min_blob_px)
        if rng is not None:
            rows = corrupt_rows(rows, spec.noise, rng, spec.mode, spec.width_px,
                                spec.height_px)
        return self._remember(rows, view.tick)

    def _remember(self, rows: np.ndarray, tick: int) -> Blobs:
        """Blobs of this frame's rows (C, 6), after perceptual decay."""
        return Blobs.of_rows(self.colours, self._index, self._afterimage.apply(rows, tick))

    def reset(self) -> None:
        """Forget the afterimage: call at the start of every trial."""
        self._afterimage.reset()

    # -- parts, for debugging, replay and benchmarks ---------------------------------------

    def layers(self, view: WorldView) -> Layers:
        """What each pixel column sees (see :mod:`neatsoccer.vision.raycast`)."""
        self._check_robot(view)
        return self._caster.cast(view, self.robot)

    def image(self, view: WorldView, rng: np.random.Generator | None = None) -> np.ndarray:
        """The (height_px, width_px, 3) BGR uint8 image; corrupted by the spec's pixel noise
        and colour jitter when ``rng`` is given, clean otherwise."""
        self._check_robot(view)
        robots = (self.robot,)
        cast = self._caster.cast_layer_major(view, robots)
        image = self._paint(cast, self._analytic.bottom_of(cast, cast.layer_colours), 0)
        if rng is not None:
            image = corrupt_image(image, self.spec.noise, rng)
        return image

    def _paint(self, cast: Cast, bottom: np.ndarray, camera: int) -> np.ndarray:
        """The clean image of camera ``camera`` of layer-major layers, whose visible runs end
        at ``bottom`` (L, N, W)."""
        colour = np.repeat(cast.layer_colours[:, None], self.spec.width_px, axis=1)
        colour[WALL_LAYER] = cast.wall_colour[camera]
        return self._painter.paint(colour, cast.start[:, camera].astype(np.intp),
                                   bottom[:, camera].astype(np.intp))

    def extract(self, image: np.ndarray) -> Blobs:
        """Blob extraction alone, on any BGR uint8 image (no noise, no decay)."""
        return self._extractor.extract(image)

    def analytic(self, view: WorldView) -> Blobs:
        """The analytic noise-free blobs (no noise, no decay), whatever the spec's mode."""
        self.check_colours(view)
        boxes = self._analytic.boxes(self.layers(view))
        return Blobs(self.colours, rows_from_boxes(boxes, self.spec.width_px,
                                                   self.spec.height_px, self.spec.min_blob_px))

    def pose(self, view: WorldView) -> CameraPose:
        """Where the camera is in ``view``: metres and radians, world frame."""
        return _camera_pose(view.robots[self.robot])

    def check_colours(self, view: WorldView) -> None:
        """The analytic mode needs each colour class on at most one object (fact 2 of
        :mod:`neatsoccer.vision.analytic`). World files guarantee it; hand-built views may not.
        Colours are fixed for a world, so this checks once per world (its geometry object)."""
        if view.geometry is self._checked_geometry:
            return
        owners = [view.ball.colour] + [r.colour for name, r in view.robots.items()
                                       if name != self.robot]
        walls = {w.colour for w in view.geometry.walls}
        classes = [c for c in owners if c in self.colours]
        if len(set(classes)) != len(classes) or walls & set(classes):
            raise ValueError(f"camera on {self.robot!r}: two objects share a colour class "
                             f"(ball and robots: {owners}; walls: {sorted(walls)}); the "
                             "analytic camera needs one object per colour class; use "
                             "mode = 'image'")
        self._checked_geometry = view.geometry


class CameraRig:
    """The cameras of several robots with one spec, computed together each control tick.

    ``rig.observe(view, rng)`` gives the same blobs as calling each robot's
    :meth:`Camera.observe` in ``robots`` order with the same generator (noise included), in
    about the time of one or two: a camera's arrays are small, so numpy's cost is per call, and
    the rig makes each call once for all its cameras.
    """

    def __init__(self, spec: CameraSpec, robots: Sequence[str],
                 kernels: Kernels | None = None) -> None:
        if not robots or len(set(robots)) != len(robots):
            raise ValueError(f"a camera rig needs distinct robot names, got {list(robots)}")
        self.spec = spec
        self.robots = tuple(robots)
        self.colours = spec.colours
        self.cameras = {name: Camera(spec, name, kernels) for name in self.robots}
        self.kernels = self.cameras[self.robots[0]].kernels
        """``numpy`` or ``numba``: what the observations compute with."""
        self._cameras = tuple(self.cameras.values())

    def observe(self, view: WorldView, rng: np.random.Generator | None = None
                ) -> dict[str, Blobs]:
        """Each robot's blobs in ``view``, by robot name (see :meth:`Camera.observe`)."""
        missing = [name for name in self.robots if name not in view.robots]
        if missing:
            raise KeyError(f"camera rig on {missing[0]!r}: no such robot in the view; robots: "
                           f"{', '.join(view.robots)}")
        return dict(zip(self.robots, _observe(self._cameras, self.robots, view, rng),
                        strict=True))

    def reset(self) -> None:
        """Forget every camera's afterimage: call at the start of every trial."""
        for camera in self.cameras.values():
            camera.reset()


_NO_CLASSES = np.zeros(0, dtype=np.intp)


def _observe(cameras: Sequence[Camera], robots: tuple[str, ...], view: WorldView,
             rng: np.random.Generator | None) -> list[Blobs]:
    """Each camera's blobs in ``view``, computed together (the cameras share a spec; the
    first one's caster and blob finder serve them all; ``robots`` names their robots). Draws
    from ``rng`` as the cameras' own calls would, one camera after another."""
    lead = cameras[0]
    spec = lead.spec
    caster = lead._caster
    tick = view.tick
    if spec.mode == "image" and lead._compiled is not None:
        rows = lead._compiled.rows(view, robots, rng)
        return [camera._remember(rows[i], tick) for i, camera in enumerate(cameras)]
    if spec.mode == "image":
        cast = caster.cast_layer_major(view, robots)
        bottom = lead._analytic.bottom_of(cast, cast.layer_colours)
        return [camera._from_image(lead._paint(cast, bottom, i), view, rng)
                for i, camera in enumerate(cameras)]
    for camera in cameras:
        camera.check_colours(view)
    if lead._compiled is not None:
        rows = lead._compiled.rows(view, robots, rng)
    else:
        cast = caster.cast_layer_major(view, robots)
        found, classes = lead._analytic.found_of(cast, cast.layer_colours)
        if found is None:  # nothing seen: rows of zeros, but the noise's draws all the same
            found, classes = np.zeros((len(cameras), 0, 5), dtype=np.int64), _NO_CLASSES
        rows = noisy_rows_from_boxes(found, classes, len(spec.colours), spec.noise, rng,
                                     spec.width_px, spec.height_px, spec.min_blob_px)
    return [camera._remember(rows[i], tick) for i, camera in enumerate(cameras)]
