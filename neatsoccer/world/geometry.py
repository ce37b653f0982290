"""Static geometry derived from a WorldSpec: wall segments, goal mouths and goal boxes.

One source for the physics (which builds pymunk shapes from it), the cameras (which cast rays
against it) and the renderer (which draws it), so the three can never disagree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from neatsoccer.world.spec import GoalSpec, WorldSpec


@dataclass(frozen=True)
class WallSegment:
    """A straight wall between two points, metres; ``thickness`` is its full width."""

    x0: float
    y0: float
    x1: float
    y1: float
    colour: str
    thickness: float
    goal: str | None = None
    """The side of the goal this wall belongs to (its recess), or None for a field wall."""


@dataclass(frozen=True)
class GoalGeometry:
    """Where a goal is. ``line_x`` is the goal line; ``inward`` is +1 for the left goal (the
    field lies toward +x) and -1 for the right one."""

    side: str
    colour: str
    line_x: float
    inward: float
    mouth_half_width: float
    depth: float
    box_depth: float
    box_half_width: float

    @property
    def centre(self) -> tuple[float, float]:
        """The middle of the goal mouth, on the goal line."""
        return (self.line_x, 0.0)

    @property
    def back_x(self) -> float:
        """The inner face of the goal's back wall."""
        return self.line_x - self.inward * self.depth

    def in_box(self, x: float, y: float) -> bool:
        """Whether a point is inside the goal box (the area in front of the mouth)."""
        into_field = (x - self.line_x) * self.inward
        return 0.0 <= into_field <= self.box_depth and abs(y) <= self.box_half_width

    def crossed_line(self, x: float, y: float, radius: float) -> bool:
        """Whether a disc of this radius has wholly crossed the goal line into the mouth."""
        return (self.line_x - x) * self.inward > radius and abs(y) < self.mouth_half_width


@dataclass(frozen=True)
class FieldGeometry:
    """The field's walls and goals, in world coordinates (metres)."""

    half_length: float
    half_width: float
    walls: tuple[WallSegment, ...]
    goals: dict[str, GoalGeometry]

    def goal(self, side: str) -> GoalGeometry:
        return self.goals[side]


def _goal_geometry(goal: GoalSpec, half_length: float) -> GoalGeometry:
    inward = 1.0 if goal.side == "left" else -1.0
    return GoalGeometry(
        side=goal.side,
        colour=goal.colour,
        line_x=-inward * half_length,
        inward=inward,
        mouth_half_width=goal.mouth_width / 2,
        depth=goal.depth,
        box_depth=goal.box_depth,
        box_half_width=goal.box_width / 2,
    )


def field_geometry(spec: WorldSpec) -> FieldGeometry:
    """Walls as segments along their centre lines, so that their inner faces lie exactly on the
    field's boundary and on the goal recess's boundary."""
    fld = spec.field
    hl, hw, t = fld.length / 2, fld.width / 2, fld.wall_thickness
    h = t / 2
    colour = fld.wall_colour
    goals = {g.side: _goal_geometry(g, hl) for g in spec.goals}
    walls: list[WallSegment] = [
        WallSegment(-hl - t, -hw - h, hl + t, -hw - h, colour, t),
        WallSegment(-hl - t, hw + h, hl + t, hw + h, colour, t),
    ]
    for side, sign in (("left", -1.0), ("right", 1.0)):
        x = sign * (hl + h)
        goal = goals.get(side)
        if goal is None:
            walls.append(WallSegment(x, -hw - t, x, hw + t, colour, t))
            continue
        m = goal.mouth_half_width
        walls.append(WallSegment(x, -hw - t, x, -m - h, colour, t))
        walls.append(WallSegment(x, m + h, x, hw + t, colour, t))
        back = sign * (hl + goal.depth + h)
        post = sign * hl
        walls.append(WallSegment(back, -m - t, back, m + t, goal.colour, t, side))
        walls.append(WallSegment(post, -m - h, back, -m - h, goal.colour, t, side))
        walls.append(WallSegment(post, m + h, back, m + h, goal.colour, t, side))
    return FieldGeometry(half_length=hl, half_width=hw, walls=tuple(walls), goals=goals)


def segment_distance(x0: float, y0: float, x1: float, y1: float, px: float, py: float) -> float:
    """Distance from the point (px, py) to the segment from (x0, y0) to (x1, y1), in metres."""
    dx, dy = x1 - x0, y1 - y0
    along = ((px - x0) * dx + (py - y0) * dy) / ((dx * dx + dy * dy) or 1.0)
    along = max(0.0, min(1.0, along))
    return math.hypot(px - (x0 + along * dx), py - (y0 + along * dy))
