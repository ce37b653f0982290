"""The analytic camera's frame in numba-compiled kernels, bit for bit the numpy path's.

Selected by :mod:`neatsoccer.kernels`; this module imports numba. One compiled call a frame
(:func:`project_rows`; two where numpy must make the matrix products, see below) does, for
all of a rig's cameras at once, what :meth:`ColumnCaster.cast_layer_major
<neatsoccer.vision.raycast.ColumnCaster.cast_layer_major>`,
:meth:`AnalyticBlobs.found_of <neatsoccer.vision.analytic.AnalyticBlobs.found_of>` and
:func:`~neatsoccer.vision.noise.noisy_rows_from_boxes` do in numpy: :func:`prepare` works out
every robot box's frame and every camera's position and rays (:func:`fill_rays`), and after
the matrix products :func:`frame_rows` does the slab tests, the ball's drum, projection to
rows (:func:`cast_layers`), then occlusion, column chains and blob rows with their noise
(:func:`blob_rows`). What keeps the bits the same:

- Every floating-point operation is the numpy path's, in its order, with the same rounding:
  no fastmath (numba contracts nothing into fused multiply-adds without it), Python's
  ``min``/``max`` tie rules where the numpy path uses them, and numpy's NaN-propagating
  ``minimum``/``maximum`` in the slab test.
- Sines and cosines are Python's ``math`` (the C library's) on both paths, computed before
  the kernels run: not numpy's vectorized ones, which may pick their bits by CPU, nor
  compiled ones, which numba may vectorize (with Intel's SVML, when installed).
- The two matrix products of :meth:`ColumnCaster.project
  <neatsoccer.vision.raycast.ColumnCaster.project>` are BLAS's, whose bits depend on the CPU
  (fusing multiply-adds or not): the kernel calls the very BLAS functions numpy calls for them
  (:func:`neatsoccer.ccall.matmul`, numpy's own OpenBLAS), where a check on random matrices of
  the workspace's shapes gives numpy's bits; else numpy makes them between two calls. Every
  noise draw is made before the kernel runs, with the same generator calls in the same order
  (a frame's draws never depend on the scene): in Python (:meth:`Prepared.draw`), or in the
  compiled trial loop from the generator's own C functions (:mod:`neatsoccer.draws`).
- The rest is integers: rows, runs and boxes.

Two shortcuts of the numpy path are not taken, because they change no result: the kernel works
out the ball's drum in every column (the numpy path skips columns that miss it by a margin far
above rounding), and lets every layer occlude (a layer nothing sees is at infinite depth, so
it covers nothing that shows).

``cache=True``: the first call in a checkout compiles (about 4 seconds); later processes,
evolution's workers among them, load the machine code from ``__pycache__``. numba's cache
checks this file only, so the constants it takes from :mod:`~neatsoccer.vision.raycast` are
the layer numbers alone, which fix the :class:`~neatsoccer.vision.raycast.Cast` layout; the
rest comes in as arguments.
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np

from neatsoccer.ccall import matmul, numpy_blas
from neatsoccer.kernels import fresh_caches, note_fallback
from neatsoccer.vision.analytic import AnalyticBlobs
from neatsoccer.vision.raycast import (
    BALL_LAYER,
    FIRST_ROBOT_LAYER,
    NEAR_M,
    WALL_LAYER,
    ColumnCaster,
    Workspace,
)
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.state import WorldView

fresh_caches()  # before any kernel here loads its cache (see neatsoccer.kernels)


class CompiledAnalytic:
    """The analytic camera's frame on the compiled kernels, for one camera's caster and blob
    finder, serving any set of cameras of its spec (as the numpy path's do)."""

    def __init__(self, spec: CameraSpec, caster: ColumnCaster, analytic: AnalyticBlobs) -> None:
        self.spec = spec
        self.caster = caster
        self.analytic = analytic
        self.colour_count = len(spec.colours)
        self.class_colour = analytic.colour_of_class.astype(np.int64)
        self._prepared: dict[tuple[str, ...], Prepared] = {}

    def layers(self, view: WorldView, robots: tuple[str, ...]
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The compiled cast alone: (L, N, W) depths, first rows and one-past-last rows, and
        (N, W) wall colours; bit for bit the numpy path's :class:`~neatsoccer.vision.raycast.Cast`
        ``depth``, ``start``, ``end`` and ``wall_colour``."""
        return cast_layers(*self._cast_arguments(view, robots))

    def rows(self, view: WorldView, robots: tuple[str, ...],
             rng: np.random.Generator | None) -> np.ndarray:
        """(N, C, 6) blob rows of the cameras on ``robots`` in ``view``, with blob noise when
        ``rng`` is given: what ``noisy_rows_from_boxes`` gives from the numpy path's boxes,
        with the same draws."""
        prepared, ball_args, tail = self._frame_inputs(view, robots, rng)
        if prepared.blas_agrees:  # the whole frame in one compiled call
            return project_rows(*numpy_blas(), *prepared.projection, prepared.local,
                                *prepared.head, *ball_args, *tail)
        return frame_rows(self._products(prepared)[1], *prepared.head, *ball_args, *tail)

    def project(self, view: WorldView, robots: tuple[str, ...]
                ) -> tuple[Workspace, np.ndarray, np.ndarray]:
        """:meth:`ColumnCaster.project <neatsoccer.vision.raycast.ColumnCaster.project>`
        compiled, with the same bits: the workspace, (2, N) the cameras' positions, and
        (2B, N) ``local``; the workspace's rays and their matrix product as there. One compiled
        call (:func:`prepare`) does the per-robot arithmetic and the rays, and numpy makes the
        same two matrix products, because BLAS decides their bits."""
        prepared = self.poses(view, robots)
        positions, local = self._products(prepared)
        return prepared.work, positions, local

    def poses(self, view: WorldView, robots: tuple[str, ...]) -> Prepared:
        """The prepared workspace for ``view`` and these cameras, with this frame's robot
        poses in it (x, y, and the heading's cosine and sine: Python's ``math``, as on the
        numpy path)."""
        work = self.caster.workspace(view, robots)
        prepared = self._prepared.get(robots)
        if prepared is None or prepared.work is not work:
            prepared = self._prepared[robots] = self._prepare(work, view, robots)
        cos, sin = math.cos, math.sin
        values: list[float] = []
        for robot in view.robots.values():
            heading = robot.heading
            values += (robot.x, robot.y, cos(heading), sin(heading))
        prepared.flat_state[:] = values
        return prepared

    def _prepare(self, work: Workspace, view: WorldView, robots: tuple[str, ...]
                 ) -> Prepared:
        return Prepared(self, work, view, robots)

    def _products(self, prepared: Prepared) -> tuple[np.ndarray, np.ndarray]:
        """:func:`prepare`, then numpy's two matrix products: (2, N) the cameras' positions
        and (2B, N) ``local``; the rays' product into the workspace."""
        prepare(*prepared.projection)
        work = prepared.work
        local = work.frame @ prepared.positions
        np.matmul(work.frame, work.rays_flat, out=work.inverse)
        return prepared.positions, local

    def _frame_inputs(self, view: WorldView, robots: tuple[str, ...],
                      rng: np.random.Generator | None) -> tuple[Prepared, tuple, tuple]:
        """A frame's prepared workspace (with this frame's poses, and its noise drawn from
        ``rng`` when given), the ball's arguments and the arguments after them (with or
        without noise)."""
        prepared = self.poses(view, robots)
        tail = prepared.clean
        if rng is not None:
            tail = prepared.noisy
            prepared.draw(rng)
        return prepared, self._ball_arguments(view), tail

    def _ball_arguments(self, view: WorldView) -> tuple:
        """The kernels' ball arguments: its x, y and radius, and whether the camera looks down
        on it."""
        ball = view.ball
        return (float(ball.x), float(ball.y), float(ball.radius),
                2 * ball.radius <= self.spec.mount_height_m)

    def _cast_arguments(self, view: WorldView, robots: tuple[str, ...]) -> tuple:
        """:func:`cast_layers`' arguments for ``view``; prepares what a new workspace (a new
        world or set of cameras) needs."""
        local = self.project(view, robots)[2]
        prepared = self._prepared[robots]
        return (local, *prepared.head, *self._ball_arguments(view), *prepared.tail)


class Prepared:
    """What the compiled frame keeps for one workspace (a world and a set of cameras): the
    blob finder's class layers, scratch for the noise draws and the robots' poses, which robot
    carries each camera, and the cameras' distances ahead of their robots' centres; and the
    kernels' arguments that stay the same from frame to frame (before and after the ball's)."""

    def __init__(self, compiled: CompiledAnalytic, work: Workspace, view: WorldView,
                 robots: tuple[str, ...]) -> None:
        self.work = work
        self.class_layer = compiled.analytic.sources(work.layer_colours).astype(np.int64)
        self.edges = np.zeros((len(robots), compiled.colour_count, 4))
        self.chance = np.zeros((len(robots), compiled.colour_count))
        self.state = np.zeros((len(work.names), 4))
        self.flat_state = self.state.reshape(-1)
        self.cameras = np.array([work.names.index(name) for name in robots], dtype=np.int64)
        self.half_lengths = np.array([view.robots[name].length / 2 for name in robots])
        self.positions = np.zeros((2, len(robots)))
        spec, caster = compiled.spec, compiled.caster
        self.projection = (self.state, self.cameras, self.half_lengths, work.robot_slots,
                           caster.u, work.constants, work.trig, work.rays, self.positions)
        """:func:`prepare`'s arguments."""
        self.local = np.zeros((work.frame.shape[0], len(robots)))
        blas = numpy_blas()
        shapes = ((work.frame.shape, self.positions.shape),
                  (work.frame.shape, work.rays_flat.shape))
        self.blas_agrees = blas is not None and all(_blas_agrees(blas, *s) for s in shapes)
        """Whether numpy's BLAS (:func:`~neatsoccer.ccall.numpy_blas`, whose addresses are
        this process's: they are looked up at each call, never kept) gives numpy's bits for
        this workspace's two products, so that :func:`project_rows` makes them; else numpy
        does."""
        if not self.blas_agrees:
            note_fallback("camera", "numpy makes a workspace's matrix products (its BLAS "
                          "is not callable here, or gives other bits for these shapes)")
        self.head = (work.offset, work.inverse_3d, work.half_bounds, caster.depth_limit_above,
                     work.wall_colours, work.n_walls, work.trig, self.positions)
        """:func:`cast_layers`' arguments between ``local`` and the ball's."""
        self.tail = (caster.robots_look_down, caster.u, caster.norm_sq, caster.inv_norm_sq,
                     work.top_scales, work.bottom_scale, caster.centre_row - 0.5,
                     spec.height_px, NEAR_M)
        """:func:`cast_layers`' arguments after the ball's."""
        self.jitter = float(spec.noise.blob_jitter_px)
        self.drop = float(spec.noise.drop_probability)
        blobs = (self.class_layer, compiled.class_colour, self.edges, self.chance)
        self.noisy = (*self.tail, *blobs, self.jitter, self.drop, spec.min_blob_px)
        """:func:`frame_rows`' arguments after the ball's, with the spec's blob noise."""
        self.clean = (*self.tail, *blobs, 0.0, 0.0, spec.min_blob_px)
        """The same without noise."""
        cameras = range(len(robots))
        self._draws = [*((self.edges[n], self.chance[n]) for n in cameras)] \
            if self.jitter > 0 or self.drop > 0 else []

    def kernel_draws(self) -> tuple:
        """What a kernel needs to make :meth:`draw`'s draws itself (see
        :func:`neatsoccer.sim.compiled.sense`): whether to draw the edges' normals and the
        drops' uniforms, and the arrays they go into."""
        return self.jitter > 0, self.drop > 0, self.edges, self.chance

    def draw(self, rng: np.random.Generator) -> None:
        """A frame's noise draws into ``edges`` and ``chance``, camera by camera, as
        ``noisy_rows_from_boxes`` makes them (none when the spec has no blob noise)."""
        jitter, drop = self.jitter > 0, self.drop > 0
        for edges, chance in self._draws:
            if jitter:
                rng.standard_normal(out=edges)
            if drop:
                rng.random(out=chance)


@numba.njit(cache=True)
def prepare(state, cameras, half_lengths, robot_slots, u, constants, trig, rays,
            positions) -> None:
    """The per-robot arithmetic of :meth:`ColumnCaster.project
    <neatsoccer.vision.raycast.ColumnCaster.project>`, in its order: from (R, 4) each robot's
    x, y and its heading's cosine and sine (Python's ``math``, as on the numpy path: compiled
    code could vectorize its own with other last bits), every robot box's axes and offsets
    into ``constants`` (at ``robot_slots``), then each camera's (``cameras``: its robot's row)
    heading cosine and sine into ``trig``, its position ``half_lengths`` ahead of the robot's
    centre into ``positions`` (2, N), and its rays (:func:`fill_rays`)."""
    for i in range(state.shape[0]):
        x, y, cos, sin = state[i, 0], state[i, 1], state[i, 2], state[i, 3]
        k = 6 * i
        constants[robot_slots[k]] = cos
        constants[robot_slots[k + 1]] = sin
        constants[robot_slots[k + 2]] = -sin
        constants[robot_slots[k + 3]] = cos
        constants[robot_slots[k + 4]] = cos * x + sin * y
        constants[robot_slots[k + 5]] = cos * y - sin * x
    for n in range(cameras.shape[0]):
        i = cameras[n]
        x, y, cos, sin = state[i, 0], state[i, 1], state[i, 2], state[i, 3]
        half = half_lengths[n]
        positions[0, n] = x + half * cos
        positions[1, n] = y + half * sin
        trig[0, n] = cos
        trig[1, n] = sin
    fill_rays(u, trig, rays)


@functools.cache
def _blas_agrees(blas: tuple[int, int], a_shape: tuple[int, int],
                 b_shape: tuple[int, int]) -> bool:
    """Whether :func:`neatsoccer.ccall.matmul` with ``blas`` gives numpy's ``@`` bit for bit
    on random matrices of these shapes (numpy may call BLAS otherwise, or not at all)."""
    rng = np.random.default_rng(0)
    for _ in range(8):
        a = rng.normal(size=a_shape) * rng.uniform(0.01, 100)
        b = rng.normal(size=b_shape) * rng.uniform(0.01, 100)
        c = np.empty((a_shape[0], b_shape[1]))
        _product(*blas, a, b, c)
        if not np.array_equal(c, a @ b):
            return False
    return True


@numba.njit(cache=True)
def _product(dgemm, dgemv, a, b, c) -> None:
    matmul(dgemm, dgemv, a, b, c)


@numba.njit(cache=True)
def project_rows(dgemm, dgemv, state, cameras, half_lengths, robot_slots, u, constants, trig,
                 rays, positions, local, offset, directions, half_bounds, limit, wall_colours,
                 n_walls, head_trig, head_positions, ball_x, ball_y, ball_radius,
                 ball_looks_down, robots_look_down, tail_u, norm_sq, inv_norm_sq, top_scales,
                 bottom_scale, centre, height, near_m, class_layer, class_colour, edges, chance,
                 jitter, drop, min_blob_px):
    """A whole frame in one call: :func:`project_products` (the projection and its two matrix
    products by numpy's own BLAS), then :func:`frame_rows`."""
    project_products(dgemm, dgemv, state, cameras, half_lengths, robot_slots, u, constants,
                     trig, rays, positions, local, offset, directions)
    return frame_rows(local, offset, directions, half_bounds, limit, wall_colours, n_walls,
                      head_trig, head_positions, ball_x, ball_y, ball_radius, ball_looks_down,
                      robots_look_down, tail_u, norm_sq, inv_norm_sq, top_scales, bottom_scale,
                      centre, height, near_m, class_layer, class_colour, edges, chance, jitter,
                      drop, min_blob_px)


@numba.njit(cache=True)
def project_products(dgemm, dgemv, state, cameras, half_lengths, robot_slots, u, constants,
                     trig, rays, positions, local, offset, directions) -> None:
    """:func:`prepare`, then the two matrix products of :meth:`ColumnCaster.project
    <neatsoccer.vision.raycast.ColumnCaster.project>` by numpy's own BLAS (the call numpy
    makes, so its bits): ``local`` (2B, N) receives the first; ``directions`` (the
    workspace's ``inverse_3d``) the second."""
    prepare(state, cameras, half_lengths, robot_slots, u, constants, trig, rays, positions)
    axes = offset.shape[0]  # two per box: the workspace's frame is (2B, 2)
    frame = constants[:2 * axes].reshape(axes, 2)
    matmul(dgemm, dgemv, frame, positions, local)
    matmul(dgemm, dgemv, frame, rays.reshape(2, rays.shape[1] * rays.shape[2]),
           directions.reshape(axes, directions.shape[1] * directions.shape[2]))


@numba.njit(cache=True)
def _slab(low_along: float, high_along: float, low_across: float, high_across: float,
          step_along: np.ndarray, step_across: np.ndarray, limit: np.ndarray, near_m: float,
          depth: np.ndarray, leave: np.ndarray) -> None:
    """One box's slab test along one camera's W rays (inverse directions ``step_along``,
    ``step_across``): the depth where each ray enters it (+inf on a miss) into ``depth``, and
    where it leaves into ``leave``.

    numpy's ``minimum`` and ``maximum`` propagate NaN, and NaN (0 times inf: a ray along a
    face that the camera lies on) fails the hit test; so here a NaN crossing is a miss, and
    the rest picks the same values by plain comparisons, which the compiler vectorizes (on a
    tie of 0 and -0 either may come out: such a value only meets comparisons and the clamp to
    the near plane)."""
    for c in range(depth.shape[0]):
        low, high = low_along * step_along[c], high_along * step_along[c]
        nan = (low != low) | (high != high)
        first, last = (low, high) if low < high else (high, low)
        low, high = low_across * step_across[c], high_across * step_across[c]
        nan |= (low != low) | (high != high)
        if low > high:
            low, high = high, low
        enter = first if first > low else low
        out = last if last < high else high
        if enter < near_m:
            enter = near_m
        reach = out if out < limit[c] else limit[c]
        depth[c] = enter if enter < reach and not nan else math.inf
        leave[c] = out


@numba.njit(cache=True)
def _clamp(value: float, low: float, high: float) -> float:
    """Python's ``min(max(value, low), high)``, ties included: ``max`` keeps its first
    argument unless the second is greater, ``min`` unless the second is less."""
    if low > value:
        value = low
    if high < value:
        value = high
    return value


@numba.njit(cache=True)
def _jittered(centre: float, size: float, low_shift: float, high_shift: float, jitter: float,
              pixels: int) -> tuple[float, float]:
    """``noise._moved_edges``, compiled: a box's centre and size (image fractions, as in a blob
    row) after its low and high edges move by ``low_shift`` and ``high_shift`` times
    ``jitter`` pixels, kept inside the image's ``pixels`` and at least a pixel across."""
    half = pixels / 2
    first = _clamp((centre + 1 - size) * half + low_shift * jitter, 0.0, pixels - 1.0)
    stop = _clamp((centre + 1 + size) * half + high_shift * jitter, first + 1.0,
                  float(pixels))
    return (first + stop) / pixels - 1, (stop - first) / pixels


@numba.njit(cache=True)
def _row(scaled: float, height: int) -> int:
    """The first image row whose centre is at or below ``scaled``, kept inside the image."""
    whole = np.ceil(scaled)
    if whole < 0:
        return 0
    if whole > height:
        return height
    return int(whole)


@numba.njit(cache=True)
def fill_rays(u: np.ndarray, trig: np.ndarray, rays: np.ndarray) -> None:
    """(2, N, W) each camera's ray directions from (W,) column tangents ``u`` and (2, N)
    headings' cosines and sines: ``(cos + u sin, sin - u cos)``, multiplied then added as
    :meth:`ColumnCaster.project <neatsoccer.vision.raycast.ColumnCaster.project>` does."""
    for n in range(trig.shape[1]):
        cos, sin = trig[0, n], trig[1, n]
        for c in range(u.shape[0]):
            rays[0, n, c] = u[c] * sin + cos
            rays[1, n, c] = -u[c] * cos + sin


@numba.njit(cache=True)
def frame_rows(local, offset, directions, half_bounds, limit, wall_colours, n_walls, trig,
               positions, ball_x, ball_y, ball_radius, ball_looks_down, robots_look_down,
               u, norm_sq, inv_norm_sq, top_scales, bottom_scale, centre, height, near_m,
               class_layer, class_colour, edges, chance, jitter, drop, min_blob_px):
    """(N, C, 6) blob rows of N cameras: :func:`cast_layers` then :func:`blob_rows`, in one
    call from Python."""
    near, start, end, wall_colour = cast_layers(
        local, offset, directions, half_bounds, limit, wall_colours, n_walls, trig, positions,
        ball_x, ball_y, ball_radius, ball_looks_down, robots_look_down, u, norm_sq,
        inv_norm_sq, top_scales, bottom_scale, centre, height, near_m)
    return blob_rows(near, start, end, wall_colour, height, class_layer, class_colour, edges,
                     chance, jitter, drop, min_blob_px)


@numba.njit(cache=True)
def cast_layers(local, offset, directions, half_bounds, limit, wall_colours, n_walls, trig,
                positions, ball_x, ball_y, ball_radius, ball_looks_down, robots_look_down,
                u, norm_sq, inv_norm_sq, top_scales, bottom_scale, centre, height, near_m):
    """The layers of N cameras, as :meth:`ColumnCaster.cast_layer_major
    <neatsoccer.vision.raycast.ColumnCaster.cast_layer_major>` gives them: (L, N, W) depths,
    first rows and one-past-last rows, and (N, W) the wall layer's colours. Arguments are the
    caster's (see :mod:`~neatsoccer.vision.raycast`): ``local`` (2B, N) and ``directions``
    (2B, N, W) are :meth:`ColumnCaster.project
    <neatsoccer.vision.raycast.ColumnCaster.project>`'s raw matrix products."""
    cameras, width, layers = local.shape[1], directions.shape[2], top_scales.shape[0]
    near = np.empty((layers, cameras, width))    # depth of each layer's nearest face
    top = np.empty((layers, cameras, width))     # depth of each layer's top edge
    wall_colour = np.empty((cameras, width), dtype=np.int64)
    _boxes(local, offset, _reciprocals(directions), half_bounds, limit, wall_colours, n_walls,
           robots_look_down, near_m, near, top, wall_colour)
    for n in range(cameras):
        _ball(trig[0, n], trig[1, n], ball_x - positions[0, n], ball_y - positions[1, n],
              ball_radius, ball_looks_down, u, norm_sq, inv_norm_sq, limit, near_m,
              near[BALL_LAYER, n], top[BALL_LAYER, n])
    # Rows covered: those whose centre lies between the projected top and bottom.
    start = np.empty((layers, cameras, width), dtype=np.int64)
    end = np.empty((layers, cameras, width), dtype=np.int64)
    for layer in range(layers):
        for n in range(cameras):
            for c in range(width):
                start[layer, n, c] = _row(top_scales[layer] / top[layer, n, c] + centre,
                                          height)
                end[layer, n, c] = _row(bottom_scale / near[layer, n, c] + centre, height)
    return near, start, end, wall_colour


@numba.njit(cache=True, error_model="numpy")  # x / 0 is +-inf or NaN, as in numpy
def _reciprocals(directions: np.ndarray) -> np.ndarray:
    """``np.reciprocal`` of a C-contiguous array, as a new array."""
    inverse = np.empty_like(directions)
    flat_directions, flat_inverse = directions.reshape(-1), inverse.reshape(-1)
    for i in range(flat_inverse.shape[0]):
        flat_inverse[i] = 1.0 / flat_directions[i]
    return inverse


@numba.njit(cache=True)
def _boxes(local, offset, inverse, half_bounds, limit, wall_colours, n_walls, robots_look_down,
           near_m, near, top, wall_colour) -> None:
    """The wall layer and the robots' layers of ``near``, ``top`` and ``wall_colour`` (see
    :func:`cast_layers`), by the slab test of every box: ``inverse`` (2B, N, W) holds the
    reciprocals of the rays' directions along the box axes."""
    boxes, cameras, width = local.shape[0] // 2, local.shape[1], inverse.shape[2]
    box_near, box_leave = np.empty(width), np.empty(width)
    for n in range(cameras):
        wall_near, wall_top = near[WALL_LAYER, n], top[WALL_LAYER, n]
        wall_near[:] = math.inf
        wall_colour[n, :] = wall_colours[0]
        for k in range(boxes):
            along, across = k, boxes + k
            place = local[along, n] - offset[along]
            low_along = half_bounds[0, along, n] - place
            high_along = half_bounds[1, along, n] - place
            place = local[across, n] - offset[across]
            _slab(low_along, high_along, half_bounds[0, across, n] - place,
                  half_bounds[1, across, n] - place, inverse[along, n], inverse[across, n],
                  limit, near_m, box_near, box_leave)
            if k < n_walls:  # the nearest wall, the first of equals
                for c in range(width):
                    if box_near[c] < wall_near[c]:
                        wall_near[c] = box_near[c]
                        wall_colour[n, c] = wall_colours[k]
                continue
            layer = FIRST_ROBOT_LAYER + k - n_walls
            robot_near, robot_top = near[layer, n], top[layer, n]
            for c in range(width):
                robot_near[c] = box_near[c]
                if not robots_look_down:
                    robot_top[c] = box_near[c]
                else:
                    robot_top[c] = box_leave[c] if box_near[c] < math.inf else math.inf
        for c in range(width):  # (a loop: an array assignment compiles its error path)
            wall_top[c] = wall_near[c]


@numba.njit(cache=True)
def _ball(cos, sin, qx, qy, radius, looks_down, u, norm_sq, inv_norm_sq, limit, near_m,
          near, top) -> None:
    """One camera's ball layer into ``near`` and ``top`` (W,): an upright drum, solving
    ``|camera + t * ray - centre| = radius``, as the numpy path's ``ColumnCaster._ball``
    does (the camera's heading has cosine ``cos`` and sine ``sin``; the ball's centre is
    ``qx``, ``qy`` metres from it)."""
    ahead, right = qx * cos + qy * sin, qx * sin - qy * cos
    offset_sq = qx * qx + qy * qy - radius * radius
    for c in range(near.shape[0]):
        b = u[c] * right + ahead
        disc = b * b - norm_sq[c] * offset_sq
        depth = far = math.inf
        if disc > 0 and b > 0:
            root = math.sqrt(disc)
            hit = (b - root) * inv_norm_sq[c]
            if hit < near_m:
                hit = near_m
            if hit < limit[c]:
                depth = far = hit
                if looks_down:
                    far = (b + root) * inv_norm_sq[c]
        near[c] = depth
        top[c] = far


@numba.njit(cache=True)
def occlude(near, start, end, height):
    """(L, N, W) one-past-last row of what occlusion leaves of each layer of :func:`cast_layers`
    (its first row is ``start``), as :meth:`AnalyticBlobs.bottom_of
    <neatsoccer.vision.analytic.AnalyticBlobs.bottom_of>` gives it: down to the highest top of
    the layers in front of it, (depth, layer) before its own."""
    layers, cameras, width = near.shape
    bottom = end.copy()
    cover = np.empty(width, dtype=np.int64)
    for n in range(cameras):
        for layer in range(layers):
            own, cover[:] = near[layer, n], height
            for other in range(layers):
                if other == layer:
                    continue
                other_near, other_start = near[other, n], start[other, n]
                for c in range(width):
                    in_front = other_near[c] < own[c] or (other < layer
                                                         and other_near[c] == own[c])
                    if in_front and other_start[c] < cover[c]:
                        cover[c] = other_start[c]
            layer_start, layer_bottom = start[layer, n], bottom[layer, n]
            for c in range(width):
                layer_bottom[c] = max(min(layer_bottom[c], cover[c]), layer_start[c])
    return bottom


@numba.njit(cache=True)
def blob_rows(near, start, end, wall_colour, height, class_layer, class_colour, edges, chance,
              jitter, drop, min_blob_px):
    """(N, C, 6) blob rows from :func:`cast_layers`' layers, as the numpy path's
    :meth:`AnalyticBlobs.found_of <neatsoccer.vision.analytic.AnalyticBlobs.found_of>` then
    :func:`~neatsoccer.vision.noise.noisy_rows_from_boxes` give them. ``class_layer`` (C,) is
    the layer that can show each class, ``class_colour`` (C,) its colour index; ``edges``
    (N, C, 4) and ``chance`` (N, C) are the noise draws, read when ``jitter`` or ``drop`` is
    positive."""
    layers, cameras, width = near.shape
    classes = class_layer.shape[0]
    bottom = occlude(near, start, end, height)

    # Each class's largest column chain, then its blob row.
    rows = np.zeros((cameras, classes, 6))
    pixels = width * height
    for n in range(cameras):
        for cls in range(classes):
            layer = class_layer[cls]
            best_count = best_high = best_low = best_head = best_tail = 0
            count = high = low = head = 0
            run_top = run_bottom = above = below = 0  # this column's run and the previous one's
            for c in range(width + 1):
                run = 0
                if c < width:
                    run_top, run_bottom = start[layer, n, c], bottom[layer, n, c]
                    run = run_bottom - run_top
                    if layer == WALL_LAYER and wall_colour[n, c] != class_colour[cls]:
                        run = 0
                if (run > 0 and count > 0 and run_top <= below and above <= run_bottom):
                    count += run
                    high, low = min(high, run_top), max(low, run_bottom)
                else:
                    # Largest count; on a tie, the box that starts higher, then further left.
                    if count > best_count or (count == best_count and count > 0 and (
                            high < best_high or (high == best_high and head < best_head))):
                        best_count, best_high, best_low = count, high, low
                        best_head, best_tail = head, c - 1
                    count = 0
                    if run > 0:
                        count, high, low, head = run, run_top, run_bottom, c
                if run > 0:
                    above, below = run_top, run_bottom
            if best_count < min_blob_px or (drop > 0 and chance[n, cls] < drop):
                continue
            left, w, h = best_head, best_tail - best_head + 1, best_low - best_high
            x, y = (2 * left + w) / width - 1.0, (2 * best_high + h) / height - 1.0
            blob_width, blob_height, area = w / width, h / height, best_count / pixels
            row = rows[n, cls]
            row[0] = 1.0
            if not jitter > 0:
                row[1], row[2], row[3], row[4], row[5] = x, y, blob_width, blob_height, area
                continue
            # noise._moved_edges, as noisy_rows_from_boxes calls it.
            x, new_width = _jittered(x, blob_width, edges[n, cls, 0], edges[n, cls, 1], jitter,
                                     width)
            area *= new_width / blob_width
            y, new_height = _jittered(y, blob_height, edges[n, cls, 2], edges[n, cls, 3],
                                      jitter, height)
            area *= new_height / blob_height
            row[1], row[2], row[3], row[4], row[5] = x, y, new_width, new_height, area
    return rows
