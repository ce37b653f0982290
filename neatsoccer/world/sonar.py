"""Range sensors: sonar-like beams that see walls, goals and robots, but not the ball.

Seed 003's Pioneers had five forward sonars, raised (Werger, section 4.1) so that they "would
not perceive the ball, but would perceive other robots and walls". A robot's
``sonar = { beams = [-60, -30, 0, 30, 60], range = 3.0, noise = 0.0 }`` in a world file gives it
such beams; without one (the default) it has none and costs nothing.

Geometry: each beam is a ray from the robot's centre at the beam's angle to its heading. It
stops at the first wall (a field wall or a goal's recess wall, thickened to its full
thickness) or other robot (its body rectangle; gripper paddles are not seen). A reading is the
distance from the robot's own outline to that point, in metres, so a robot touching a wall
reads 0 on a beam pointing at it; a beam that meets nothing within ``range`` reads ``range``.
Noise, if any, is Gaussian with ``noise`` metres of standard deviation, clipped to
[0, range], drawn from a generator handed in (the trial gives each sonar robot its own).

This module reads a :class:`~neatsoccer.world.state.WorldView` only; it imports no physics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from neatsoccer.strict_toml import FieldCheckError

if TYPE_CHECKING:
    from neatsoccer.world.geometry import FieldGeometry
    from neatsoccer.world.state import WorldView

SONAR_STREAM_KEY = 1 << 20
"""First spawn-key word of a trial's sonar generators (robot i's is (SONAR_STREAM_KEY, i)),
far above the trial's own children (0, 1, 2, ...), so the two never coincide."""


@dataclass(frozen=True)
class SonarSpec:
    """A robot's range sensors. No beams (the default): no sonar."""

    beams: tuple[float, ...] = ()
    """Degrees from the robot's heading, counter-clockwise positive (+90 is its left)."""
    range: float = 3.0
    """Metres: the farthest a beam sees; a beam that meets nothing reads this."""
    noise: float = 0.0
    """Metres: standard deviation of the Gaussian noise on each reading (0: exact)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "beams", tuple(float(b) for b in self.beams))
        for i, beam in enumerate(self.beams):
            if not -180.0 <= beam <= 180.0:
                raise FieldCheckError(f"beams[{i}]", beam, "must be between -180 and 180 degrees")
        if not self.range > 0:
            raise FieldCheckError("range", self.range, "must be > 0 (metres)")
        if not self.noise >= 0:
            raise FieldCheckError("noise", self.noise, "must be >= 0 (metres)")

    @property
    def enabled(self) -> bool:
        """Whether the robot has any beam."""
        return bool(self.beams)


def sonar_generator(entropy: list[int], robot_index: int) -> np.random.Generator:
    """The sonar noise generator of the robot at ``robot_index`` (its place in the world file)
    in the trial whose seed has this entropy: its own SeedSequence child, independent of every
    other stream of the trial."""
    return np.random.default_rng(np.random.SeedSequence(
        entropy, spawn_key=(SONAR_STREAM_KEY, robot_index)))


_WALLS: dict[int, tuple[object, np.ndarray]] = {}


def _wall_boxes(geometry: FieldGeometry) -> np.ndarray:
    """The walls as boxes, one row each: centre x, y, cos, sin, half-length, half-width."""
    cached = _WALLS.get(id(geometry))
    if cached is not None and cached[0] is geometry:
        return cached[1]
    rows = []
    for wall in geometry.walls:
        dx, dy = wall.x1 - wall.x0, wall.y1 - wall.y0
        length = math.hypot(dx, dy) or 1.0
        half = wall.thickness / 2
        # pymunk's segment has round caps of the wall's half-thickness; a square cap is within
        # a hair of it and keeps one shape for walls and robots.
        rows.append(((wall.x0 + wall.x1) / 2, (wall.y0 + wall.y1) / 2, dx / length,
                     dy / length, length / 2 + half, half))
    boxes = np.array(rows, dtype=float).reshape(-1, 6)
    if len(_WALLS) > 16:
        _WALLS.clear()
    _WALLS[id(geometry)] = (geometry, boxes)
    return boxes


def ray_box_distances(x: float, y: float, angles: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """Metres from (x, y) along each ray (world angles, radians) to the nearest box, inf where
    a ray meets none. ``boxes`` has rows (centre x, y, cos, sin, half-length, half-width); a
    ray starting inside a box meets it at 0."""
    dx, dy = np.cos(angles)[:, None], np.sin(angles)[:, None]
    cx, cy, cos, sin, hx, hy = boxes.T
    rx, ry = x - cx, y - cy
    ox, oy = rx * cos + ry * sin, -rx * sin + ry * cos
    lx, ly = dx * cos + dy * sin, -dx * sin + dy * cos
    with np.errstate(divide="ignore", invalid="ignore"):
        ax, bx = (-hx - ox) / lx, (hx - ox) / lx
        ay, by = (-hy - oy) / ly, (hy - oy) / ly
    # fmin/fmax skip the NaN of a ray parallel to a face and starting on it.
    near = np.fmax(np.fmin(ax, bx), np.fmin(ay, by))
    far = np.fmin(np.fmax(ax, bx), np.fmax(ay, by))
    hit = (far >= near) & (far >= 0.0)
    distances = np.where(hit, np.maximum(near, 0.0), np.inf)
    return distances.min(axis=1) if distances.shape[1] else np.full(len(angles), np.inf)


def read_sonar(view: WorldView, robot: str, spec: SonarSpec,
               rng: np.random.Generator | None = None) -> tuple[float, ...]:
    """``robot``'s sonar readings in ``view``, one per beam in ``spec.beams`` order, metres
    from its outline (see the module). ``rng`` draws the noise (one normal per beam per call);
    None, or ``spec.noise`` 0, gives exact readings."""
    if not spec.beams:
        return ()
    me = view.robots[robot]
    others = [r for name, r in view.robots.items() if name != robot]
    robot_boxes = np.array([(r.x, r.y, math.cos(r.heading), math.sin(r.heading),
                             r.length / 2, r.width / 2) for r in others],
                           dtype=float).reshape(-1, 6)
    boxes = np.concatenate([_wall_boxes(view.geometry), robot_boxes])
    local = np.radians(np.array(spec.beams))
    hit = ray_box_distances(me.x, me.y, me.heading + local, boxes)
    # The beam leaves the robot at its outline: the nearer of its front/back and side faces.
    with np.errstate(divide="ignore"):
        outline = np.minimum(me.length / 2 / np.abs(np.cos(local)),
                             me.width / 2 / np.abs(np.sin(local)))
    readings = np.clip(hit - outline, 0.0, spec.range)
    if rng is not None and spec.noise > 0:
        readings = np.clip(readings + rng.normal(0.0, spec.noise, len(readings)), 0.0,
                           spec.range)
    return tuple(float(r) for r in readings)
