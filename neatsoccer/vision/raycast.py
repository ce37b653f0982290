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


class _Boxes:
    """Slab-method constants for the walls and room for the other robots, in one buffer.

    ``frame`` (2, K, 2) holds each box's unit axes (its length direction, then its width
    direction), ``offset`` (2, K) the box centre's coordinates along them, ``half`` (2, K) its
    half length and half width: metres. Walls come first and never change; robot rows are
    rewritten every frame.
    """

    def __init__(self, geometry: FieldGeometry, robots: int) -> None:
        walls = [w for w in geometry.walls if (w.x1 - w.x0) or (w.y1 - w.y0)]
        self.n_walls = len(walls)
        self.n_boxes = self.n_walls + robots
        self.frame = np.zeros((2, self.n_boxes, 2))
        self.offset = np.zeros((2, self.n_boxes))
        self.half = np.zeros((2, self.n_boxes))
        self.colours = np.array([colour_index(w.colour) for w in walls], dtype=np.int64)
        for i, wall in enumerate(walls):
            dx, dy = wall.x1 - wall.x0, wall.y1 - wall.y0
            length = math.hypot(dx, dy)
            self._set(i, (wall.x0 + wall.x1) / 2, (wall.y0 + wall.y1) / 2, dx / length,
                      dy / length, length / 2, wall.thickness / 2)

    def _set(self, i: int, x: float, y: float, cos: float, sin: float, half_length: float,
             half_width: float) -> None:
        frame, offset, half = self.frame, self.offset, self.half
        frame[0, i, 0], frame[0, i, 1] = cos, sin
        frame[1, i, 0], frame[1, i, 1] = -sin, cos
        offset[0, i] = cos * x + sin * y
        offset[1, i] = cos * y - sin * x
        half[0, i], half[1, i] = half_length, half_width

    def set_robots(self, robots: list[RobotState]) -> None:
        for i, r in enumerate(robots, start=self.n_walls):
            self._set(i, r.x, r.y, math.cos(r.heading), math.sin(r.heading), r.length / 2,
                      r.width / 2)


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
        self._ray_basis = np.stack((np.ones(width), u))
        """(2, W): ray c's direction is (forward, right) @ (1, u[c])."""
        self._columns = np.arange(width)
        self.depth_limit = spec.range_m / np.sqrt(self._norm_sq)
        """(W,) optical depth at which each column's ray reaches ``range_m``."""
        self._geometry: FieldGeometry | None = None
        self._boxes: _Boxes | None = None
        self._scale_cache: dict[tuple[int, float], np.ndarray] = {}

    def _boxes_for(self, geometry: FieldGeometry, robots: int) -> _Boxes:
        boxes = self._boxes
        if boxes is None or boxes.n_boxes - boxes.n_walls != robots or (
                geometry is not self._geometry and geometry != self._geometry):
            boxes = self._boxes = _Boxes(geometry, robots)
        self._geometry = geometry
        return boxes

    def cast(self, view: WorldView, robot: str) -> Layers:
        """The layers seen by ``robot``'s camera in ``view``: arrays (L, W)."""
        layers = self.cast_many(view, (robot,))
        return Layers(layers.depth[0], layers.start[0], layers.end[0], layers.colour[0])

    def cast_many(self, view: WorldView, robots: Sequence[str]) -> Layers:
        """The layers seen by several robots' cameras at once: arrays (N, L, W), camera ``i``
        on ``robots[i]``. One pass over all cameras costs little more than one, because at a
        camera's size numpy's cost is per call, not per element."""
        everyone = list(view.robots.values())
        boxes = self._boxes_for(view.geometry, len(everyone))
        boxes.set_robots(everyone)
        n_walls, n_boxes = boxes.n_walls, boxes.n_boxes
        poses = [camera_pose(view.robots[name]) for name in robots]
        cameras = len(poses)
        ox = np.array([p.x for p in poses])
        oy = np.array([p.y for p in poses])
        heading = np.array([p.heading for p in poses])
        ch, sh = np.cos(heading)[:, None], np.sin(heading)[:, None]
        spec = self.spec
        width = spec.width_px
        u = self.u
        limit = self.depth_limit
        layers = FIRST_ROBOT_LAYER + len(everyone)

        # Slab method in each box's frame. Ray c of a camera leaves along forward + u[c] *
        # right; one matrix product turns every camera's rays into every box's frame. Rows:
        # each box's length axis, then each box's width axis.
        frame = boxes.frame.reshape(2 * n_boxes, 2)
        local = (frame @ np.stack((ox, oy)) - boxes.offset.reshape(-1, 1))[:, :, None]
        half = boxes.half.reshape(-1, 1, 1)
        rays = np.stack((ch + u * sh, sh - u * ch)).reshape(2, cameras * width)
        with np.errstate(divide="ignore", invalid="ignore"):
            inverse = (1.0 / (frame @ rays)).reshape(2 * n_boxes, cameras, width)
            low = (-half - local) * inverse
            high = (half - local) * inverse
        first = np.minimum(low, high)
        last = np.maximum(low, high)
        enter = np.maximum(first[:n_boxes], first[n_boxes:])
        leave = np.minimum(last[:n_boxes], last[n_boxes:])
        np.maximum(enter, NEAR_M, out=enter)
        near = np.where((leave > enter) & (enter <= limit), enter, np.inf)
        names = list(view.robots)
        for i, name in enumerate(robots):
            near[n_walls + names.index(name), i] = np.inf  # a camera never sees its own robot

        # Depths of each layer's top edge (0) and nearest face (1), projected together.
        edges = np.empty((2, cameras, layers, width))
        depth = edges[1]
        colour = np.empty(depth.shape, dtype=np.int64)
        walls = near[:n_walls]
        depth[:, WALL_LAYER] = walls.min(axis=0)
        colour[:, WALL_LAYER] = boxes.colours[walls.argmin(axis=0)]
        depth[:, FIRST_ROBOT_LAYER:] = near[n_walls:].transpose(1, 0, 2)
        for i, other in enumerate(everyone):
            colour[:, FIRST_ROBOT_LAYER + i] = colour_index(other.colour)

        # The ball: an upright cylinder; solve |camera + t * ray - centre| = radius.
        ball = view.ball
        qx, qy = ball.x - ox[:, None], ball.y - oy[:, None]
        b = (qx * ch + qy * sh) + u * (qx * sh - qy * ch)
        disc = b * b - self._norm_sq * (qx * qx + qy * qy - ball.radius * ball.radius)
        root = np.sqrt(np.maximum(disc, 0.0))
        ball_near = np.maximum((b - root) * self._inv_norm_sq, NEAR_M)
        # The camera is never inside the ball, so the ball is ahead on a ray where b > 0.
        ball_seen = (disc > 0) & (b > 0) & (ball_near <= limit)
        depth[:, BALL_LAYER] = np.where(ball_seen, ball_near, np.inf)
        colour[:, BALL_LAYER] = colour_index(ball.colour)

        # The top edge: the nearest face's top, or the farthest's where the camera looks
        # down on the layer's top (the ball, under the default mounting).
        top_depth = edges[0]
        top_depth[:] = depth
        mount = spec.mount_height_m
        if 2 * ball.radius <= mount:
            top_depth[:, BALL_LAYER] = np.where(ball_seen, (b + root) * self._inv_norm_sq,
                                                np.inf)
        if spec.robot_height_m <= mount:
            top_depth[:, FIRST_ROBOT_LAYER:] = np.where(
                np.isfinite(depth[:, FIRST_ROBOT_LAYER:]), leave[n_walls:].transpose(1, 0, 2),
                np.inf)
        return self._spans(edges, ball.radius, colour)

    def _scales(self, layers: int, ball_radius: float) -> np.ndarray:
        """(2, L, 1) pixels times metres: the focal length times each layer's top edge height
        below the camera (row 0) and times the camera's height (row 1)."""
        key = (layers, ball_radius)
        scales = self._scale_cache.get(key)
        if scales is None:
            spec = self.spec
            heights = np.full(layers, spec.robot_height_m)
            heights[WALL_LAYER] = spec.wall_height_m
            heights[BALL_LAYER] = 2 * ball_radius
            scales = np.empty((2, layers, 1))
            scales[0, :, 0] = self.focal_px * (spec.mount_height_m - heights)
            scales[1] = self.focal_px * spec.mount_height_m
            self._scale_cache[key] = scales
        return scales

    def _spans(self, edges: np.ndarray, ball_radius: float, colour: np.ndarray) -> Layers:
        """Rows covered: those whose centre lies between the projected top and bottom.

        ``edges`` (2, N, L, W) holds the depth of each layer's top edge and of its nearest face,
        metres; the bottom is where the nearest face meets the floor. A layer at infinite
        depth projects to an empty run on the horizon.
        """
        height = self.spec.height_px
        scales = self._scales(colour.shape[-2], ball_radius)[:, None]
        rows = np.ceil((self.centre_row - 0.5) + scales / edges)
        np.minimum(np.maximum(rows, 0, out=rows), height, out=rows)
        rows = rows.astype(np.int64)
        return Layers(edges[1], rows[0], rows[1], colour)
