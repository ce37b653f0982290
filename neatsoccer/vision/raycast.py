"""The camera's geometry: one ray per pixel column, cast against walls, the ball and robots.

A level pinhole camera's pixel column is a vertical plane through the camera, so what a column
shows is that plane's cut through the scene. Every object the camera knows is an upright prism
standing on the floor: walls and robots are boxes, and the ball is seen as an upright cylinder of
its diameter (a drum, not a sphere). That is what makes the image simple enough to reason about
exactly: in each column an object covers one run of rows, from its projected top down to where
its nearest face meets the floor, and a nearer object's run always reaches at least as far down
as a farther one's. Both camera modes start from the :class:`Layers` cast here, so they agree by
construction on what covers which rows; they differ only in how they turn that into blobs.

Coordinates: the ray of column ``c`` leaves the camera along ``forward + u[c] * right``, where
``u[c]`` is the tangent of the column's angle right of the optical axis. With that unnormalised
direction the ray parameter ``t`` is the depth along the optical axis, so a point at depth ``t``
and height ``z`` projects to row ``cy + f * (mount_height - z) / t`` with no cosine correction.

Speed: a camera's arrays are small, so numpy's cost is per call and per byte, and several times
higher on broadcast operands. The caster keeps, per world and set of cameras, every constant at
the size of the arrays it meets and every scratch array, and casts all cameras in one pass.
Its arithmetic is fixed: the same operations in the same order (including which matrix products
numpy hands to BLAS) give the same bits, which evolved controllers and reproducible runs rely on.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from neatsoccer.vision.colours import colour_index
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.geometry import FieldGeometry
from neatsoccer.world.state import RobotState, WorldView

NEAR_M = 0.005
"""Metres: the near plane. A surface closer than this (the camera touching it) is drawn at it."""

WALL_LAYER = 0
BALL_LAYER = 1
FIRST_ROBOT_LAYER = 2


class Layers(NamedTuple):
    """What each pixel column sees, one row per object layer.

    Layer 0 is the nearest wall in each column, layer 1 the ball, then every robot in the view's
    order (the camera's own robot's layer is always empty: no camera sees its own body). Arrays
    are (L, W) for L layers and W columns, or (N, L, W) for N cameras cast together.
    """

    depth: np.ndarray
    """Metres along the optical axis to the layer's nearest surface in the column; inf if the
    layer is not hit in range."""
    start: np.ndarray
    """First image row the layer covers in the column (int64)."""
    end: np.ndarray
    """One past the last covered row; ``start == end`` where the layer covers nothing."""
    colour: np.ndarray
    """Colour index (:data:`~neatsoccer.vision.colours.COLOUR_NAMES`) of the layer in the
    column (int64; walls vary by column, the other layers do not)."""


class CameraPose(NamedTuple):
    """Where a robot's camera is: metres and radians, world frame."""

    x: float
    y: float
    heading: float


def camera_pose(robot: RobotState) -> CameraPose:
    """The camera at the middle of the robot's front face, looking along its heading."""
    half = robot.length / 2
    return CameraPose(robot.x + half * math.cos(robot.heading),
                      robot.y + half * math.sin(robot.heading), robot.heading)


class Cast(NamedTuple):
    """Layers of N cameras cast together, laid out layer-major for the camera's own use:
    arrays (L, N, W). :meth:`ColumnCaster.cast_many` gives them as :class:`Layers`."""

    depth: np.ndarray
    """(L, N, W) float64, as :attr:`Layers.depth`."""
    start: np.ndarray
    """(L, N, W) int16, as :attr:`Layers.start`."""
    end: np.ndarray
    """(L, N, W) int16, as :attr:`Layers.end`."""
    wall_colour: np.ndarray
    """(N, W) int16: the wall layer's colour index (the other layers' are ``layer_colours``)."""
    seen: tuple[int, ...]
    """The layers that some camera sees in some column (the wall layer always counts): every
    other layer is at infinite depth throughout, an empty run on the horizon."""
    layer_colours: np.ndarray
    """(L,) each layer's colour index, -1 for the wall layer (whose colour is ``wall_colour``).
    """


class Projection(NamedTuple):
    """N cameras' positions and rays in the frames of B boxes (walls, then robots), before the
    slab test: what :meth:`ColumnCaster.project` gives both cast paths."""

    work: Workspace
    """The caster's constants and scratch arrays for this world and these cameras."""
    xs: list[float]
    """(N,) metres: each camera's x (world frame)."""
    ys: list[float]
    """(N,) metres: each camera's y."""
    positions: np.ndarray
    """(2, N) metres: ``xs`` and ``ys`` as an array."""
    local: np.ndarray
    """(2B, N) metres: each camera's coordinate along each box axis (``work.frame`` times
    ``positions``), before the box centre's offset is taken off."""


class _Walls:
    """Slab-method constants of a field's walls, metres: walls never move, so built once a world.

    ``frame`` (2, K, 2) holds each wall box's unit axes (its length direction, then its width
    direction), ``offset`` (2, K) the box centre's coordinates along them, ``half`` (2, K) its
    half length and half width.
    """

    def __init__(self, geometry: FieldGeometry) -> None:
        walls = [w for w in geometry.walls if (w.x1 - w.x0) or (w.y1 - w.y0)]
        self.geometry = geometry
        self.count = len(walls)
        self.frame = np.zeros((2, self.count, 2))
        self.offset = np.zeros((2, self.count))
        self.half = np.zeros((2, self.count))
        self.colours = np.array([colour_index(w.colour) for w in walls], dtype=np.int16)
        for i, wall in enumerate(walls):
            dx, dy = wall.x1 - wall.x0, wall.y1 - wall.y0
            length = math.hypot(dx, dy)
            cos, sin = dx / length, dy / length
            x, y = (wall.x0 + wall.x1) / 2, (wall.y0 + wall.y1) / 2
            self.frame[0, i] = cos, sin
            self.frame[1, i] = -sin, cos
            self.offset[0, i] = cos * x + sin * y
            self.offset[1, i] = cos * y - sin * x
            self.half[:, i] = length / 2, wall.thickness / 2


class Workspace:
    """What :meth:`ColumnCaster.cast_many` needs for one world and one set of N cameras.

    Boxes are the walls, then the robots in the view's order; the slab test has a row per box
    axis: rows 0 to B - 1 the boxes' length axes, rows B to 2B - 1 their width axes. Constants
    that meet (rows, N, W) arrays are stored at that size, and scratch arrays are kept, because
    at a camera's size numpy is several times slower on broadcast operands and fresh arrays.
    """

    def __init__(self, caster: ColumnCaster, walls: _Walls, view: WorldView,
                 cameras: tuple[str, ...]) -> None:
        for name in cameras:
            if name not in view.robots:
                raise KeyError(f"camera on {name!r}: no such robot in the view; robots: "
                               f"{', '.join(view.robots)}")
        everyone = list(view.robots.values())
        self.walls = walls
        self.names = tuple(view.robots)
        self.statics = [(r.colour, r.length, r.width) for r in everyone]
        self.ball_colour = view.ball.colour
        self.ball_radius = view.ball.radius
        n_walls, n_robots, n_cameras = walls.count, len(everyone), len(cameras)
        boxes = n_walls + n_robots
        width = caster.spec.width_px
        self.n_walls, self.n_boxes, self.n_cameras = n_walls, boxes, n_cameras
        self.layers = layers = FIRST_ROBOT_LAYER + n_robots
        # frame (2B, 2), each row's unit axis, and offset (2B,), the box centre's coordinate
        # along it, share one buffer, so one assignment rewrites every robot's values.
        self.constants = np.zeros(6 * boxes)
        self.frame = self.constants[:4 * boxes].reshape(2 * boxes, 2)
        self.offset = self.constants[4 * boxes:]
        self.frame.reshape(2, boxes, 2)[:, :n_walls] = walls.frame
        self.offset.reshape(2, boxes)[:, :n_walls] = walls.offset
        robot_slots = []
        for i in range(n_robots):
            k = n_walls + i
            # A robot's values, in the order cast_many lists them: cos, sin (length axis),
            # -sin, cos (width axis), then the two offsets.
            robot_slots += (2 * k, 2 * k + 1, 2 * (boxes + k), 2 * (boxes + k) + 1,
                            4 * boxes + k, 5 * boxes + k)
        self.robot_slots = np.array(robot_slots, dtype=np.intp)
        half = np.zeros((2, boxes))
        half[:, :n_walls] = walls.half
        for i, robot in enumerate(everyone):
            half[:, n_walls + i] = robot.length / 2, robot.width / 2
        half = np.repeat(half.reshape(-1, 1), n_cameras, axis=1)
        self.half_bounds = np.stack((-half, half))
        """(2, 2B, N): minus and plus each box axis's half extent, the slab test's bounds."""
        names = list(self.names)
        # A camera never sees its own robot: +inf bounds on that robot's length axis put both
        # crossings at the same infinity, so the box is missed in every column.
        for i, name in enumerate(cameras):
            self.half_bounds[:, n_walls + names.index(name), i] = np.inf
        self.limit = np.broadcast_to(caster.depth_limit_above,
                                     (boxes, n_cameras, width)).copy()
        """(B, N, W) the least depth beyond each column's range."""
        self.wall_colours = walls.colours
        colours = [colour_index(view.ball.colour)] + [colour_index(r.colour) for r in everyone]
        self.layer_colours = np.array([-1, *colours], dtype=np.int64)
        """(L,) each layer's colour index; -1 for the wall layer, whose colour varies."""
        # Scratch arrays, and the views of them a frame uses.
        self.trig = np.empty((2, n_cameras))
        self.trig_swapped = self.trig[::-1, :, None]
        self.trig_column = self.trig[:, :, None]
        self.rays = np.empty((2, n_cameras, width))
        self.rays_flat = self.rays.reshape(2, n_cameras * width)
        self.offset_column = self.offset[:, None]
        self.bounds = np.empty((2, 2 * boxes, n_cameras))
        self.crossings = np.empty((2, 2 * boxes, n_cameras, width))
        self.low, self.high = self.crossings
        # Each ray's direction along each box axis (ColumnCaster.project), which the numpy
        # path then turns into its reciprocal in place.
        self.inverse = np.empty((2 * boxes, n_cameras * width))
        self.inverse_3d = self.inverse.reshape(2 * boxes, n_cameras, width)
        self.enter, self.leave = self.low[:boxes], self.low[boxes:]
        self.reach = self.high[:boxes]
        self.miss = np.empty((boxes, n_cameras, width), dtype=bool)
        self.robot_misses = self.miss[n_walls:].reshape(n_robots, -1)
        # Per layer: the depths of its top edges (0) and nearest faces (1), or its first and
        # one-past-last rows, so that the layers up to the last one seen are one block.
        self.edges_shape = (layers, 2, n_cameras, width)
        self.rows_shape = (layers, 2, n_cameras, width)
        self.scaled = np.empty(self.rows_shape)
        self.whole = np.empty(self.rows_shape, dtype=np.int32)
        self.ball = np.empty((5, n_cameras, width))
        self.ball_seen = np.empty((2, n_cameras, width), dtype=bool)
        spec = caster.spec
        heights = np.full(layers, spec.robot_height_m)
        heights[WALL_LAYER] = spec.wall_height_m
        heights[BALL_LAYER] = 2 * self.ball_radius
        self.top_scales = caster.focal_px * (spec.mount_height_m - heights)
        """(L,) pixels times metres: the focal length times each layer's top edge height
        below the camera."""
        self.bottom_scale = caster.focal_px * spec.mount_height_m
        """Pixels times metres: the focal length times the camera's height."""
        self.scales = np.empty((layers, 2, n_cameras, width))
        """(L, 2, N, W) ``top_scales`` (0) and ``bottom_scale`` (1) at the size they meet."""
        self.scales[:, 0] = self.top_scales[:, None, None]
        self.scales[:, 1] = self.bottom_scale

    def fits(self, view: WorldView) -> bool:
        """Whether this workspace was built for ``view``'s world: its geometry, robots (names,
        colours, sizes) and ball."""
        geometry = self.walls.geometry
        if view.geometry is not geometry:
            if view.geometry != geometry:
                return False
            # An equal world (each trial builds its own): remember this one, so that the
            # rest of its frames pass on identity rather than a comparison of every wall.
            self.walls.geometry = view.geometry
        ball = view.ball
        if ball.colour != self.ball_colour or ball.radius != self.ball_radius:
            return False
        statics = self.statics
        if len(view.robots) != len(statics):
            return False
        for (name, r), known, (colour, length, width) in zip(view.robots.items(), self.names,
                                                             statics, strict=True):
            if name != known or r.colour != colour or r.length != length or r.width != width:
                return False
        return True


class ColumnCaster:
    """Casts one camera's column rays. Built once per camera; ``cast`` once per frame."""

    BALL_COLUMNS_BY_HAND = 24
    """Columns (over all cameras) up to which the ball is solved column by column in Python:
    cheaper than numpy's fixed cost per call while the ball is small in the picture."""

    def __init__(self, spec: CameraSpec) -> None:
        self.spec = spec
        width, height = spec.width_px, spec.height_px
        self.focal_px = (width / 2) / math.tan(math.radians(spec.fov_deg) / 2)
        """Focal length in pixels (the same across and down: square pixels)."""
        self.centre_row = height / 2
        u = (np.arange(width) + 0.5 - width / 2) / self.focal_px
        self.u = u
        """(W,) tangent of each column's angle to the right of the optical axis."""
        self.norm_sq = 1.0 + u * u
        """(W,) squared length of each column's ray direction, ``1 + u * u``."""
        self.inv_norm_sq = 1.0 / self.norm_sq
        self._u_signed = np.stack((u, -u))[:, None, :]
        """(2, 1, W): u and -u, which turn (sin, cos) of a heading into the rays' offsets."""
        self.depth_limit = spec.range_m / np.sqrt(self.norm_sq)
        """(W,) optical depth at which each column's ray reaches ``range_m``."""
        self.depth_limit_above = np.nextafter(self.depth_limit, np.inf)
        """(W,) the least depth beyond the limit: ``depth <= limit`` is
        ``depth < depth_limit_above``."""
        self._columns = (u.tolist(), self.norm_sq.tolist(), self.inv_norm_sq.tolist(),
                         self.depth_limit_above.tolist())
        self._angles = np.arctan(u).tolist()
        # Outward unit normals (ahead, right components) of the outermost columns' rays.
        self._left_normal = (u[0] / math.hypot(1.0, u[0]), -1.0 / math.hypot(1.0, u[0]))
        self._right_normal = (-u[-1] / math.hypot(1.0, u[-1]), 1.0 / math.hypot(1.0, u[-1]))
        self.robots_look_down = spec.robot_height_m <= spec.mount_height_m
        """Whether the camera sees the robots' tops (their far top edges bound them)."""
        self._horizon = min(max(math.ceil(self.centre_row - 0.5), 0), height)
        """The first and one-past-last row of a layer at infinite depth."""
        self._walls: _Walls | None = None
        self._workspaces: dict[tuple[str, ...], Workspace] = {}

    def workspace(self, view: WorldView, cameras: tuple[str, ...]) -> Workspace:
        """The workspace for ``view``'s world and these cameras: the kept one while it fits,
        else a new one. The compiled frame (:mod:`neatsoccer.vision.compiled`) reads its
        arrays; nothing else writes them."""
        work = self._workspaces.get(cameras)
        if work is not None and work.fits(view):
            return work
        walls = self._walls
        if walls is None or (view.geometry is not walls.geometry
                             and view.geometry != walls.geometry):
            walls = self._walls = _Walls(view.geometry)
            self._workspaces.clear()
        work = self._workspaces[cameras] = Workspace(self, walls, view, cameras)
        return work

    def cast(self, view: WorldView, robot: str) -> Layers:
        """The layers seen by ``robot``'s camera in ``view``: arrays (L, W)."""
        layers = self.cast_many(view, (robot,))
        return Layers(layers.depth[0], layers.start[0], layers.end[0], layers.colour[0])

    def cast_many(self, view: WorldView, robots: Sequence[str]) -> Layers:
        """The layers seen by several robots' cameras at once: arrays (N, L, W), camera ``i``
        on ``robots[i]``. One pass over all cameras costs little more than one, because at a
        camera's size numpy's cost is per call, not per element."""
        cast = self.cast_layer_major(view, robots)
        colour = np.empty(cast.depth.shape, dtype=np.int64)
        colour[:] = cast.layer_colours[:, None, None]
        colour[WALL_LAYER] = cast.wall_colour

        def camera_major(a: np.ndarray) -> np.ndarray:
            return np.ascontiguousarray(a.transpose(1, 0, 2), dtype=np.int64 if a.dtype.kind
                                        == "i" else a.dtype)

        return Layers(camera_major(cast.depth), camera_major(cast.start),
                      camera_major(cast.end), camera_major(colour))

    def project(self, view: WorldView, robots: Sequence[str]) -> Projection:
        """The first step of a cast: every camera's position and rays in every box's frame.
        Its two matrix products are handed to BLAS, which decides their bits (by CPU), so the
        compiled path (:meth:`CompiledAnalytic.project
        <neatsoccer.vision.compiled.CompiledAnalytic.project>`) makes the same two calls.
        Sines and cosines are Python's ``math`` (the C library's), on both paths."""
        cameras = tuple(robots)
        work = self.workspace(view, cameras)
        everyone = view.robots
        values = []
        for r in everyone.values():
            cos, sin, x, y = math.cos(r.heading), math.sin(r.heading), r.x, r.y
            values += (cos, sin, -sin, cos, cos * x + sin * y, cos * y - sin * x)
        work.constants[work.robot_slots] = values
        xs, ys, headings = [], [], []
        for name in cameras:
            r = everyone[name]
            half = r.length / 2
            xs.append(r.x + half * math.cos(r.heading))
            ys.append(r.y + half * math.sin(r.heading))
            headings.append(r.heading)

        # Slab method in each box's frame. Ray c of a camera leaves along forward + u[c] *
        # right, i.e. (cos + u sin, sin - u cos) in the world; matrix products turn every
        # camera's rays and position into every box's frame.
        trig = work.trig
        trig[0] = [math.cos(h) for h in headings]
        trig[1] = [math.sin(h) for h in headings]
        rays = np.multiply(self._u_signed, work.trig_swapped, out=work.rays)
        rays += work.trig_column
        positions = np.array((xs, ys))
        local = work.frame @ positions
        np.matmul(work.frame, work.rays_flat, out=work.inverse)
        return Projection(work, xs, ys, positions, local)

    def cast_layer_major(self, view: WorldView, robots: Sequence[str]) -> Cast:
        """The layers seen by several robots' cameras at once, layer-major (see :class:`Cast`):
        what the camera itself uses."""
        work, xs, ys, _, local = self.project(view, robots)
        n_walls, boxes, trig = work.n_walls, work.n_boxes, work.trig
        local -= work.offset_column
        # Where each ray crosses each slab's two faces: (+-half - position) / direction.
        np.copyto(work.crossings, np.subtract(work.half_bounds, local, out=work.bounds)[..., None])
        low, high, inverse = work.low, work.high, work.inverse_3d
        with np.errstate(divide="ignore", invalid="ignore"):
            np.reciprocal(work.inverse, out=work.inverse)
            low *= inverse
            high *= inverse
        first = np.minimum(low, high, out=inverse)
        last = np.maximum(low, high, out=high)
        enter = np.maximum(first[:boxes], first[boxes:], out=work.enter)
        leave = np.minimum(last[:boxes], last[boxes:], out=work.leave)
        # (low is free now: enter and leave live in it; reach lives in high.)
        np.maximum(enter, NEAR_M, out=enter)
        looks_down = self.robots_look_down
        if looks_down:
            leave = leave.copy()  # its robot rows give the robots' far top edges below
        # A hit: entered before leaving, and within range (enter <= limit); else +inf. (NaN,
        # from a face exactly on a ray along it, is a miss.)
        miss = np.less(enter, np.minimum(leave, work.limit, out=work.reach), out=work.miss)
        np.logical_not(miss, out=miss)
        robots_missed = np.logical_and.reduce(work.robot_misses, axis=1).tolist()
        np.putmask(enter, miss, np.inf)
        near = enter

        # Depths of each layer's top edge (0) and nearest face (1), projected together.
        edges = np.empty(work.edges_shape)
        depth = edges[:, 1]
        walls = near[:n_walls]
        wall_colour = work.wall_colours[walls.argmin(axis=0)]
        np.minimum.reduce(walls, axis=0, out=depth[WALL_LAYER])
        depth[FIRST_ROBOT_LAYER:] = near[n_walls:]
        ball = view.ball
        ball_top = self._ball(work, ball, xs, ys, trig, depth[BALL_LAYER])
        seen = (WALL_LAYER, *((BALL_LAYER,) if ball_top is not None else ()),
                *(FIRST_ROBOT_LAYER + i for i, missed in enumerate(robots_missed)
                  if not missed))

        # The top edge: the nearest face's top, or the farthest's where the camera looks
        # down on the layer's top (the ball, under the default mounting).
        edges[:, 0] = depth
        if ball_top:
            top = edges[BALL_LAYER, 0]
            if isinstance(ball_top, list):
                for i, j, far in ball_top:
                    top[i, j] = far
            else:
                far, where = ball_top
                np.copyto(top, far, where=where)
        if looks_down:
            edges[FIRST_ROBOT_LAYER:, 0] = np.where(
                np.isfinite(depth[FIRST_ROBOT_LAYER:]), leave[n_walls:], np.inf)

        # Rows covered: those whose centre lies between the projected top and bottom; the
        # bottom is where the nearest face meets the floor. A layer at infinite depth
        # projects to an empty run on the horizon, so only layers up to the last one seen
        # need the arithmetic.
        rows = np.empty(work.rows_shape, dtype=np.int16)
        cut = seen[-1] + 1
        if cut < work.layers:
            rows[cut:] = self._horizon
        scaled = np.divide(work.scales[:cut], edges[:cut], out=work.scaled[:cut])
        scaled += self.centre_row - 0.5
        whole = np.ceil(scaled, out=work.whole[:cut], casting="unsafe")
        np.maximum(whole, 0, out=whole)
        np.minimum(whole, self.spec.height_px, out=rows[:cut], casting="unsafe")
        return Cast(depth, rows[:, 0], rows[:, 1], wall_colour, seen, work.layer_colours)

    def _ball(self, work: Workspace, ball, xs: list[float], ys: list[float], trig: np.ndarray,
              depth: np.ndarray) -> list | tuple[np.ndarray, np.ndarray] | None:
        """Writes the ball layer's depth (N, W) into ``depth``: an upright cylinder, solving
        ``|camera + t * ray - centre| = radius``. Returns None if no column sees it, else the
        far top edge where the camera looks down on the ball's top: a list of (camera,
        column, depth), or arrays of depths and where they apply (empty when it does not look
        down)."""
        radius = ball.radius
        terms = []
        spans = []
        candidates = 0
        for x, y, ch, sh in zip(xs, ys, *trig.tolist(), strict=True):
            qx, qy = ball.x - x, ball.y - y
            ahead, right = qx * ch + qy * sh, qx * sh - qy * ch
            terms += (ahead, right, qx * qx + qy * qy - radius * radius)
            span = self._ball_columns(ahead, right, radius)
            spans.append(span)
            candidates += span[1] - span[0]
        depth.fill(np.inf)
        if not candidates:
            # Every column's ray misses the ball by far more than rounding: none sees it.
            return None
        looks_down = 2 * radius <= self.spec.mount_height_m
        if candidates <= self.BALL_COLUMNS_BY_HAND:
            return self._ball_by_hand(terms, spans, depth, looks_down)
        terms = np.array(terms).reshape(len(xs), 3).T[:, :, None]
        b, disc, root, near, scratch = work.ball
        np.multiply(self.u, terms[1], out=b)
        b += terms[0]
        np.multiply(b, b, out=disc)
        disc -= np.multiply(self.norm_sq, terms[2], out=scratch)
        np.maximum(disc, 0.0, out=root)
        np.sqrt(root, out=root)
        np.subtract(b, root, out=near)
        near *= self.inv_norm_sq
        np.maximum(near, NEAR_M, out=near)
        # The camera is never inside the ball, so the ball is ahead on a ray where b > 0.
        seen, test = work.ball_seen
        np.greater(disc, 0, out=seen)
        seen &= np.greater(b, 0, out=test)
        seen &= np.less(near, self.depth_limit_above, out=test)
        np.copyto(depth, near, where=seen)
        if not seen.any():
            return None
        if not looks_down:
            return []
        np.add(b, root, out=scratch)
        scratch *= self.inv_norm_sq
        return scratch, seen

    def _ball_by_hand(self, terms: list[float], spans: list[tuple[int, int]],
                      depth: np.ndarray, looks_down: bool) -> list | None:
        """The numpy path's arithmetic, column by column in the given spans (the same
        operations in the same order, so the same bits)."""
        u, norm_sq, inv_norm_sq, limit = self._columns
        sqrt = math.sqrt
        top = []
        seen = False
        for i, (first, stop) in enumerate(spans):
            ahead, right, c = terms[3 * i:3 * i + 3]
            row = depth[i]
            for j in range(first, stop):
                b = u[j] * right + ahead
                disc = b * b - norm_sq[j] * c
                if disc > 0 and b > 0:
                    root = sqrt(disc)
                    near = (b - root) * inv_norm_sq[j]
                    if near < NEAR_M:
                        near = NEAR_M
                    if near < limit[j]:
                        seen = True
                        row[j] = near
                        if looks_down:
                            top.append((i, j, (b + root) * inv_norm_sq[j]))
        return top if seen else None

    def _ball_columns(self, ahead: float, right: float, radius: float) -> tuple[int, int]:
        """The columns ``[first, stop)`` whose rays may meet a disc ``ahead`` metres in front
        of the camera and ``right`` metres to its right; every other column's ray misses it
        by a margin (a micrometre, a microradian) far above the rounding of the exact test.
        All columns when the disc is too close to bound cheaply."""
        reach = radius + 1e-6
        left_normal, right_normal = self._left_normal, self._right_normal
        if (ahead < -reach or ahead > self.spec.range_m + reach
                or left_normal[0] * ahead + left_normal[1] * right > reach
                or right_normal[0] * ahead + right_normal[1] * right > reach):
            return 0, 0
        distance = math.hypot(ahead, right)
        if distance < 1.5 * radius:
            return 0, self.spec.width_px
        centre = math.atan2(right, ahead)
        spread = math.asin(radius / distance) + 1e-6
        angles = self._angles
        return (bisect.bisect_left(angles, centre - spread),
                bisect.bisect_right(angles, centre + spread))
