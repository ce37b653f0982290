"""The top-down renderer: OpenCV drawing on numpy arrays, for replay, snapshots and debugging.

:func:`render_top_down` draws the field as the world sees it: floor, walls and goals in their
colours, goal boxes and field markings, robots with their headings, the ball, and each camera's
view cone (translucent purple, as in the study's Fig. 2a, cut off where the camera's rays
meet something). :func:`camera_panel` draws a robot's
camera image enlarged, with the detected blob boxes (the study's Fig. 2b); :func:`render_scene`
puts the two side by side. The world never imports this module.

Images are BGR uint8 (OpenCV's order). World x runs right and y up in the picture.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import cv2
import numpy as np

from neatsoccer.vision.blobs import Blobs
from neatsoccer.vision.camera import Camera
from neatsoccer.vision.colours import bgr
from neatsoccer.vision.raycast import ColumnCaster, camera_pose
from neatsoccer.world.state import WorldView

MARGIN_M = 0.25
"""Metres of margin drawn around the outermost wall."""
CONE_BGR = bgr("purple")
CONE_ALPHA = 0.22
INK = (20, 20, 20)
LINE = (200, 200, 200)
PANEL_BGR = (48, 48, 48)
FONT = cv2.FONT_HERSHEY_SIMPLEX


class _Frame:
    """World metres to picture pixels."""

    def __init__(self, view: WorldView, px_per_m: float) -> None:
        if not px_per_m > 0:
            raise ValueError(f"px_per_m = {px_per_m}: must be > 0")
        walls = view.geometry.walls
        reach_x = max(max(abs(w.x0), abs(w.x1)) + w.thickness for w in walls) if walls else \
            view.geometry.half_length
        reach_y = max(max(abs(w.y0), abs(w.y1)) + w.thickness for w in walls) if walls else \
            view.geometry.half_width
        self.x_min, self.y_max = -reach_x - MARGIN_M, reach_y + MARGIN_M
        self.scale = px_per_m
        self.width = int(math.ceil(2 * (reach_x + MARGIN_M) * px_per_m))
        self.height = int(math.ceil(2 * (reach_y + MARGIN_M) * px_per_m))

    def point(self, x: float, y: float) -> tuple[int, int]:
        return (int(round((x - self.x_min) * self.scale)),
                int(round((self.y_max - y) * self.scale)))

    def points(self, xy: Sequence[tuple[float, float]]) -> np.ndarray:
        return np.array([self.point(x, y) for x, y in xy], dtype=np.int32)

    def length(self, metres: float) -> int:
        return max(1, int(round(metres * self.scale)))


def _box(x: float, y: float, heading: float, length: float,
         width: float) -> list[tuple[float, float]]:
    c, s = math.cos(heading), math.sin(heading)
    corners = ((length / 2, width / 2), (-length / 2, width / 2), (-length / 2, -width / 2),
               (length / 2, -width / 2))
    return [(x + c * a - s * b, y + s * a + c * b) for a, b in corners]


def _cone(view: WorldView, name: str, camera: Camera) -> list[tuple[float, float]]:
    """What a camera sees, as a floor polygon: from the camera out along each pixel column's
    ray to the first thing it meets, or to the camera's range."""
    if name not in view.robots:
        raise KeyError(f"no robot {name!r} to draw a camera cone for; robots: "
                       f"{', '.join(view.robots)}")
    layers = camera.layers(view)
    caster = ColumnCaster(camera.spec)
    depth = np.minimum(layers.depth.min(axis=0), caster.depth_limit)
    x, y, heading = camera_pose(view.robots[name])
    ch, sh = math.cos(heading), math.sin(heading)
    xs = x + depth * (ch + caster.u * sh)
    ys = y + depth * (sh - caster.u * ch)
    return [(x, y), *zip(xs.tolist(), ys.tolist(), strict=True)]


def render_top_down(view: WorldView, cameras: Mapping[str, Camera] | None = None,
                    px_per_m: float = 100.0) -> np.ndarray:
    """The field seen from above, with the view cone of each robot named in ``cameras``: the
    floor its camera sees, cut off by walls, robots and the ball, outlined in its colour.

    ``px_per_m``: picture pixels per metre. Returns a BGR uint8 image.
    """
    frame = _Frame(view, px_per_m)
    image = np.empty((frame.height, frame.width, 3), np.uint8)
    image[:] = bgr("floor")
    geometry = view.geometry
    thin = max(1, frame.length(0.02))

    # Field markings: halfway line, centre circle and goal boxes.
    hw = geometry.half_width
    cv2.line(image, frame.point(0, -hw), frame.point(0, hw), LINE, thin)
    cv2.circle(image, frame.point(0, 0), frame.length(0.5), LINE, thin)
    for goal in geometry.goals.values():
        inner = goal.line_x + goal.inward * goal.box_depth
        corners = [(goal.line_x, -goal.box_half_width), (inner, -goal.box_half_width),
                   (inner, goal.box_half_width), (goal.line_x, goal.box_half_width)]
        cv2.polylines(image, [frame.points(corners)], False, LINE, thin)

    for wall in geometry.walls:
        dx, dy = wall.x1 - wall.x0, wall.y1 - wall.y0
        length = math.hypot(dx, dy)
        if length == 0:
            continue
        corners = _box((wall.x0 + wall.x1) / 2, (wall.y0 + wall.y1) / 2, math.atan2(dy, dx),
                       length, wall.thickness)
        cv2.fillConvexPoly(image, frame.points(corners), bgr(wall.colour))

    if cameras:
        overlay = image.copy()
        cones = [frame.points(_cone(view, name, camera)) for name, camera in cameras.items()]
        for cone in cones:
            cv2.fillPoly(overlay, [cone], CONE_BGR)
        cv2.addWeighted(overlay, CONE_ALPHA, image, 1 - CONE_ALPHA, 0, dst=image)
        for name, cone in zip(cameras, cones, strict=True):
            cv2.polylines(image, [cone], True, bgr(view.robots[name].colour), thin,
                          cv2.LINE_AA)

    for robot in view.robots.values():
        outline = frame.points(_box(robot.x, robot.y, robot.heading, robot.length, robot.width))
        cv2.fillConvexPoly(image, outline, bgr(robot.colour))
        cv2.polylines(image, [outline], True, INK, thin)
        nose = (robot.x + robot.length / 2 * math.cos(robot.heading),
                robot.y + robot.length / 2 * math.sin(robot.heading))
        cv2.line(image, frame.point(robot.x, robot.y), frame.point(*nose), INK, thin + 1)
        label = frame.point(robot.x - robot.length / 2, robot.y - robot.width / 2 - 0.06)
        cv2.putText(image, robot.name, (label[0], label[1] + frame.length(0.12)), FONT,
                    max(0.3, px_per_m / 250), (240, 240, 240), 1, cv2.LINE_AA)

    ball = view.ball
    centre = frame.point(ball.x, ball.y)
    cv2.circle(image, centre, frame.length(ball.radius), bgr(ball.colour), -1, cv2.LINE_AA)
    cv2.circle(image, centre, frame.length(ball.radius), INK, thin, cv2.LINE_AA)
    return image


def camera_panel(image: np.ndarray, blobs: Blobs, title: str, scale: int = 4) -> np.ndarray:
    """A camera image enlarged ``scale`` times (nearest neighbour, so pixels stay visible) with
    each seen blob's bounding box outlined and labelled, under a title bar."""
    if scale < 1:
        raise ValueError(f"scale = {scale}: must be >= 1")
    height, width = image.shape[:2]
    big = cv2.resize(image, (width * scale, height * scale), interpolation=cv2.INTER_NEAREST)
    for colour, blob in blobs.items():
        if not blob.seen:
            continue
        left = (blob.x - blob.width + 1) / 2 * width * scale
        top = (blob.y - blob.height + 1) / 2 * height * scale
        right = left + blob.width * width * scale - 1
        bottom = top + blob.height * height * scale - 1
        corner = (int(round(left)), int(round(top)))
        cv2.rectangle(big, corner, (int(round(right)), int(round(bottom))), INK, 2)
        cv2.rectangle(big, corner, (int(round(right)), int(round(bottom))), (250, 250, 250), 1)
        cv2.putText(big, colour, (corner[0] + 2, max(10, corner[1] - 3)), FONT, 0.35,
                    (250, 250, 250), 1, cv2.LINE_AA)
    bar = np.empty((22, big.shape[1], 3), np.uint8)
    bar[:] = PANEL_BGR
    cv2.putText(bar, title, (4, 15), FONT, 0.45, (240, 240, 240), 1, cv2.LINE_AA)
    return np.vstack((bar, big))


def render_scene(view: WorldView, cameras: Mapping[str, Camera],
                 insets: Sequence[str] | None = None, rng: np.random.Generator | None = None,
                 px_per_m: float = 100.0, inset_scale: int = 4) -> np.ndarray:
    """The top-down view with every camera's cone, beside a column of camera panels.

    ``insets`` names the robots whose camera images to show (default: every camera). Each panel
    shows the camera's image (corrupted with ``rng`` if given) and the blobs OpenCV extracts
    from it, whatever the camera's mode.
    """
    field = render_top_down(view, cameras, px_per_m)
    names = list(cameras) if insets is None else list(insets)
    panels = []
    for name in names:
        camera = cameras.get(name)
        if camera is None:
            raise KeyError(f"no camera on {name!r}; cameras: {', '.join(cameras)}")
        image = camera.image(view, rng)
        panels.append(camera_panel(image, camera.extract(image), f"{name}'s camera",
                                   inset_scale))
    if not panels:
        return field
    gap = 8
    column_width = max(p.shape[1] for p in panels) + 2 * gap
    column_height = sum(p.shape[0] + gap for p in panels) + gap
    height = max(field.shape[0], column_height)
    canvas = np.empty((height, field.shape[1] + column_width, 3), np.uint8)
    canvas[:] = PANEL_BGR
    canvas[:field.shape[0], :field.shape[1]] = field
    y = gap
    for panel in panels:
        x = field.shape[1] + gap
        canvas[y:y + panel.shape[0], x:x + panel.shape[1]] = panel
        y += panel.shape[0] + gap
    return canvas
