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
"""

from __future__ import annotations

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
        self.colours = np.array([colour_index(w.colour) for w in walls], dtype=np.int64)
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


class _Workspace:
    """What :meth:`ColumnCaster.cast_many` needs for one world and one set of cameras.

    Boxes are the walls, then the robots in the view's order; the slab test has a row per box
    axis: rows 0 to B - 1 the boxes' length axes, rows B to 2B - 1 their width axes. Every
    constant is laid out at the full (rows, N * W) size of the arrays it meets, because at a
    camera's size numpy is several times slower on a broadcast operand than on a plain one.
    """

    def __init__(self, caster: ColumnCaster, walls: _Walls, view: WorldView,
                 cameras: tuple[str, ...]) -> None:
        everyone = list(view.robots.values())
        self.walls = walls
        self.names = tuple(view.robots)
        self.statics = [(r.colour, r.length, r.width) for r in everyone]
        self.ball_colour = view.ball.colour
        n_walls, n_robots, n_cameras = walls.count, len(everyone), len(cameras)
        boxes = n_walls + n_robots
        width = caster.spec.width_px
        columns = n_cameras * width
        self.n_walls, self.n_boxes, self.n_cameras = n_walls, boxes, n_cameras
        self.layers = FIRST_ROBOT_LAYER + n_robots
        # (2B, 3): each row's unit axis and minus its box centre's offset along it, so one
        # matrix product gives every camera's position along every axis, less the offset.
        self.axes = np.zeros((2 * boxes, 3))
        axes = self.axes.reshape(2, boxes, 3)
        axes[:, :n_walls, :2] = walls.frame
        axes[:, :n_walls, 2] = -walls.offset
        self.frame = self.axes[:, :2]
        robot_slots = []
        for i in range(n_robots):
            k = n_walls + i
            # A robot's values, in the order cast_many lists them: cos, sin (length axis),
            # -sin, cos (width axis), then minus the two offsets.
            robot_slots += (3 * k, 3 * k + 1, 3 * (boxes + k), 3 * (boxes + k) + 1,
                            3 * k + 2, 3 * (boxes + k) + 2)
        self.robot_slots = np.array(robot_slots, dtype=np.intp)
        half = np.zeros((2, boxes))
        half[:, :n_walls] = walls.half
        for i, robot in enumerate(everyone):
            half[:, n_walls + i] = robot.length / 2, robot.width / 2
        half = np.repeat(half.reshape(-1, 1), columns, axis=1)
        self.neg_half = -half
        self.half = half
        names = list(self.names)
        self.camera_robot = [names.index(name) for name in cameras]
        # A camera never sees its own robot: +inf slab bounds on that robot's length axis
        # put both crossings at the same infinity, so the box is missed in every column.
        for i, r in enumerate(self.camera_robot):
            cells = slice(i * width, (i + 1) * width)
            self.neg_half[n_walls + r, cells] = np.inf
            self.half[n_walls + r, cells] = np.inf
        self.limit = np.tile(caster.depth_limit_above, (boxes, n_cameras))
        self.wall_colours = walls.colours
        colour = np.zeros((n_cameras, self.layers, width), dtype=np.int64)
        colour[:, BALL_LAYER] = colour_index(view.ball.colour)
        for i, robot in enumerate(everyone):
            colour[:, FIRST_ROBOT_LAYER + i] = colour_index(robot.colour)
        self.colour = colour
        self.scales: np.ndarray | None = None
        self.scales_radius: float | None = None
        self.trig = np.empty((2, n_cameras))
        self.rays = np.empty((2, n_cameras, width))
        self.positions = np.ones((3, n_cameras, width))
        """Each camera's x, y (and a 1 for the offsets) repeated across its columns."""
        self.along = np.empty((2 * boxes, columns))
        self.inverse = np.empty((2 * boxes, columns))
        self.low = np.empty((2 * boxes, columns))
        self.hit = np.empty((boxes, columns), dtype=bool)
        self.ball = np.empty((5, n_cameras, width))
        self.ball_seen = np.empty((2, n_cameras, width), dtype=bool)

    def fits(self, view: WorldView) -> bool:
        """Whether this workspace was built for ``view``'s world: its geometry, robots (names,
        colours, sizes) and ball colour."""
        geometry = self.walls.geometry
        if view.geometry is not geometry and view.geometry != geometry:
            return False
        if tuple(view.robots) != self.names or view.ball.colour != self.ball_colour:
            return False
        return [(r.colour, r.length, r.width) for r in view.robots.values()] == self.statics

    def spans_scales(self, caster: ColumnCaster, ball_radius: float) -> np.ndarray:
        """(2, N, L, W) pixels times metres: the focal length times each layer's top edge
        height below the camera (0) and times the camera's height (1)."""
        if self.scales is None or ball_radius != self.scales_radius:
            spec = caster.spec
            heights = np.full(self.layers, spec.robot_height_m)
            heights[WALL_LAYER] = spec.wall_height_m
            heights[BALL_LAYER] = 2 * ball_radius
            scales = np.empty((2, self.n_cameras, self.layers, spec.width_px))
            scales[0] = (caster.focal_px * (spec.mount_height_m - heights))[:, None]
            scales[1] = caster.focal_px * spec.mount_height_m
            self.scales, self.scales_radius = scales, ball_radius
        return self.scales


class ColumnCaster:
    """Casts one camera's column rays. Built once per camera; ``cast`` once per frame."""

    def __init__(self, spec: CameraSpec) -> None:
        self.spec = spec
        width, height = spec.width_px, spec.height_px
        self.focal_px = (width / 2) / math.tan(math.radians(spec.fov_deg) / 2)
        """Focal length in pixels (the same across and down: square pixels)."""
        self.centre_row = height / 2
        u = (np.arange(width) + 0.5 - width / 2) / self.focal_px
        self.u = u
        """(W,) tangent of each column's angle to the right of the optical axis."""
        self._norm_sq = 1.0 + u * u
        self._inv_norm_sq = 1.0 / self._norm_sq
        self._u_signed = np.stack((u, -u))[:, None, :]
        """(2, 1, W): u and -u, which turn (sin, cos) of a heading into the rays' offsets."""
        self.depth_limit = spec.range_m / np.sqrt(self._norm_sq)
        """(W,) optical depth at which each column's ray reaches ``range_m``."""
        self.depth_limit_above = np.nextafter(self.depth_limit, np.inf)
        """(W,) the least depth beyond the limit: ``depth <= limit`` is
        ``depth < depth_limit_above``."""
        # Outward unit normals (ahead, right components) of the outermost columns' rays.
        self._left_normal = (u[0] / math.hypot(1.0, u[0]), -1.0 / math.hypot(1.0, u[0]))
        self._right_normal = (-u[-1] / math.hypot(1.0, u[-1]), 1.0 / math.hypot(1.0, u[-1]))
        self._walls: _Walls | None = None
        self._workspaces: dict[tuple[str, ...], _Workspace] = {}

    def _workspace(self, view: WorldView, cameras: tuple[str, ...]) -> _Workspace:
        work = self._workspaces.get(cameras)
        if work is not None and work.fits(view):
            return work
        walls = self._walls
        if walls is None or (view.geometry is not walls.geometry
                             and view.geometry != walls.geometry):
            walls = self._walls = _Walls(view.geometry)
            self._workspaces.clear()
        work = self._workspaces[cameras] = _Workspace(self, walls, view, cameras)
        return work

    def cast(self, view: WorldView, robot: str) -> Layers:
        """The layers seen by ``robot``'s camera in ``view``: arrays (L, W)."""
        layers = self.cast_many(view, (robot,))
        return Layers(layers.depth[0], layers.start[0], layers.end[0], layers.colour[0])

    def cast_many(self, view: WorldView, robots: Sequence[str]) -> Layers:
        """The layers seen by several robots' cameras at once: arrays (N, L, W), camera ``i``
        on ``robots[i]``. One pass over all cameras costs little more than one, because at a
        camera's size numpy's cost is per call, not per element."""
        work = self._workspace(view, tuple(robots))
        everyone = view.robots
        values = []
        for r in everyone.values():
            cos, sin, x, y = math.cos(r.heading), math.sin(r.heading), r.x, r.y
            values += (cos, sin, -sin, cos, -(cos * x + sin * y), -(cos * y - sin * x))
        work.axes.ravel()[work.robot_slots] = values
        xs, ys, headings = [], [], []
        for name in robots:
            r = everyone[name]
            half = r.length / 2
            xs.append(r.x + half * math.cos(r.heading))
            ys.append(r.y + half * math.sin(r.heading))
            headings.append(r.heading)
        n_walls, boxes, cameras = work.n_walls, work.n_boxes, work.n_cameras
        spec = self.spec
        width = spec.width_px
        columns = cameras * width

        # Slab method in each box's frame. Ray c of a camera leaves along forward + u[c] *
        # right, i.e. (cos + u sin, sin - u cos) in the world; matrix products turn every
        # camera's rays and position into every box's frame.
        trig = work.trig
        heading = np.array(headings)
        np.cos(heading, out=trig[0])
        np.sin(heading, out=trig[1])
        rays = work.rays
        np.multiply(self._u_signed, trig[::-1, :, None], out=rays)
        rays += trig[:, :, None]
        positions = work.positions
        positions[:2] = np.array((xs, ys))[:, :, None]
        along = np.matmul(work.axes, positions.reshape(3, columns), out=work.along)
        # Where each ray crosses each slab's two faces: (+-half - position) / direction.
        with np.errstate(divide="ignore", invalid="ignore"):
            inverse = np.matmul(work.frame, rays.reshape(2, columns), out=work.inverse)
            np.divide(1.0, inverse, out=inverse)
            low = np.subtract(work.neg_half, along, out=work.low)
            high = np.subtract(work.half, along, out=along)
            low *= inverse
            high *= inverse
        first = np.minimum(low, high, out=inverse)
        last = np.maximum(low, high, out=high)
        enter = np.maximum(first[:boxes], first[boxes:], out=low[:boxes])
        leave = np.minimum(last[:boxes], last[boxes:], out=low[boxes:])
        np.maximum(enter, NEAR_M, out=enter)
        looks_down = spec.robot_height_m <= spec.mount_height_m
        if looks_down:
            leave = leave.copy()  # its robot rows give the robots' far top edges below
        # A hit: entered before leaving, and within range (enter <= limit).
        hit = np.less(enter, np.minimum(leave, work.limit, out=low[boxes:]), out=work.hit)
        near = np.where(hit, enter, np.inf).reshape(boxes, cameras, width)

        # Depths of each layer's top edge (0) and nearest face (1), projected together.
        edges = np.empty((2, cameras, work.layers, width))
        depth = edges[1]
        walls = near[:n_walls]
        walls.min(axis=0, out=depth[:, WALL_LAYER])
        colour = work.colour.copy()
        colour[:, WALL_LAYER] = work.wall_colours[walls.argmin(axis=0)]
        depth[:, FIRST_ROBOT_LAYER:] = near[n_walls:].transpose(1, 0, 2)
        ball = view.ball
        ball_top = self._ball(work, ball, xs, ys, trig, depth[:, BALL_LAYER])

        # The top edge: the nearest face's top, or the farthest's where the camera looks
        # down on the layer's top (the ball, under the default mounting).
        edges[0] = depth
        if ball_top is not None:
            top, seen = ball_top
            np.copyto(edges[0, :, BALL_LAYER], top, where=seen)
        if looks_down:
            edges[0, :, FIRST_ROBOT_LAYER:] = np.where(
                np.isfinite(depth[:, FIRST_ROBOT_LAYER:]),
                leave[n_walls:].reshape(-1, cameras, width).transpose(1, 0, 2), np.inf)

        # Rows covered: those whose centre lies between the projected top and bottom; the
        # bottom is where the nearest face meets the floor. A layer at infinite depth
        # projects to an empty run on the horizon.
        rows = np.divide(work.spans_scales(self, ball.radius), edges)
        rows += self.centre_row - 0.5
        np.ceil(rows, out=rows)
        np.maximum(rows, 0, out=rows)
        np.minimum(rows, spec.height_px, out=rows)
        rows = rows.astype(np.int64)
        return Layers(depth, rows[0], rows[1], colour)

    def _ball(self, work: _Workspace, ball, xs: list[float], ys: list[float],
              trig: np.ndarray, depth: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """Writes the ball layer's depth (N, W) into ``depth``: an upright cylinder, solving
        ``|camera + t * ray - centre| = radius``. Returns the far top edge's depths and where
        they apply, when the camera looks down on the ball's top, else None."""
        radius = ball.radius
        terms = []
        outside = True
        for x, y, ch, sh in zip(xs, ys, *trig.tolist(), strict=True):
            qx, qy = ball.x - x, ball.y - y
            ahead, right = qx * ch + qy * sh, qx * sh - qy * ch
            terms += (ahead, right, qx * qx + qy * qy - radius * radius)
            if outside:
                outside = self._out_of_view(ahead, right, radius)
        if outside:
            # Every column's ray misses the ball by far more than rounding: none sees it.
            depth.fill(np.inf)
            return None
        cameras = len(xs)
        terms = np.array(terms).reshape(cameras, 3).T[:, :, None]
        b, disc, root, near, scratch = work.ball
        np.multiply(self.u, terms[1], out=b)
        b += terms[0]
        np.multiply(b, b, out=disc)
        disc -= np.multiply(self._norm_sq, terms[2], out=scratch)
        np.maximum(disc, 0.0, out=root)
        np.sqrt(root, out=root)
        np.subtract(b, root, out=near)
        near *= self._inv_norm_sq
        np.maximum(near, NEAR_M, out=near)
        # The camera is never inside the ball, so the ball is ahead on a ray where b > 0.
        seen, test = work.ball_seen
        np.greater(disc, 0, out=seen)
        seen &= np.greater(b, 0, out=test)
        seen &= np.less(near, self.depth_limit_above, out=test)
        depth.fill(np.inf)
        np.copyto(depth, near, where=seen)
        if 2 * radius > self.spec.mount_height_m:
            return None
        np.add(b, root, out=scratch)
        scratch *= self._inv_norm_sq
        return scratch, seen

    def _out_of_view(self, ahead: float, right: float, radius: float) -> bool:
        """Whether a disc ``ahead`` metres in front of the camera and ``right`` metres to its
        right lies wholly behind it, beyond its range, or outside its outermost columns'
        rays, each by a margin (a micrometre) far above the rounding of the exact test."""
        reach = radius + 1e-6
        return (ahead < -reach or ahead > self.spec.range_m + reach
                or self._left_normal[0] * ahead + self._left_normal[1] * right > reach
                or self._right_normal[0] * ahead + self._right_normal[1] * right > reach)
