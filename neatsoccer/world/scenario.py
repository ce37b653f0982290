"""Scenarios: the start positions of one trial, drawn from the world file's distributions."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from neatsoccer.errors import SpecError, missing
from neatsoccer.world.spec import StartSpec, WorldSpec

Pose = tuple[float, float, float]
"""x (m), y (m), heading (rad)."""

MAX_PLACEMENT_ATTEMPTS = 200


@dataclass(frozen=True)
class Scenario:
    """Start poses for a trial: the ball's position and each robot's pose, by robot name."""

    ball: tuple[float, float]
    robots: dict[str, Pose]

    def to_json(self) -> dict:
        return {"ball": list(self.ball), "robots": {k: list(v) for k, v in self.robots.items()}}


def _uniform(rng: np.random.Generator, bounds: tuple[float, float]) -> float:
    low, high = bounds
    return float(low) if low == high else float(rng.uniform(low, high))


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _heading(start: StartSpec, x: float, y: float, target: tuple[float, float] | None,
             rng: np.random.Generator) -> float:
    offset = _uniform(rng, start.heading)
    if target is None:
        return _wrap(offset)
    return _wrap(math.atan2(target[1] - y, target[0] - x) + offset)


def draw_scenario(spec: WorldSpec, rng: np.random.Generator) -> Scenario:
    """Draw start poses with ``rng``: the ball first, then each robot in file order.

    A robot is redrawn (up to ``MAX_PLACEMENT_ATTEMPTS`` times) while it would overlap the ball
    or a robot already placed, so start poses are always physically valid. Every draw comes
    from ``rng``, so the same generator state gives the same scenario.
    """
    ball = (_uniform(rng, spec.ball.start.x), _uniform(rng, spec.ball.start.y))
    placed: list[tuple[float, float, float]] = [(ball[0], ball[1], spec.ball.radius)]
    poses: dict[str, Pose] = {}
    for index, robot in enumerate(spec.robots):
        start = robot.start
        target: tuple[float, float] | None = None
        if start.face == "ball":
            target = ball
        elif start.face in ("attacked_goal", "defended_goal"):
            side = robot.attacks if start.face == "attacked_goal" else \
                ("left" if robot.attacks == "right" else "right")
            target = (-spec.field.length / 2 if side == "left" else spec.field.length / 2, 0.0)
        clearance = robot.radius
        for _ in range(MAX_PLACEMENT_ATTEMPTS):
            x, y = _uniform(rng, start.x), _uniform(rng, start.y)
            if all(math.hypot(x - px, y - py) > clearance + pr + 0.01 for px, py, pr in placed):
                break
        else:
            raise SpecError(spec.id, f"robots[{index}].start", [list(start.x), list(start.y)],
                            f"could not place robot {robot.name!r} clear of the ball and the other "
                            f"robots in {MAX_PLACEMENT_ATTEMPTS} draws; widen its start region")
        poses[robot.name] = (x, y, _heading(start, x, y, target, rng))
        placed.append((x, y, clearance))
    return Scenario(ball=ball, robots=poses)


def scenario_from_json(data: dict, source: str = "<scenario>") -> Scenario:
    """The inverse of :meth:`Scenario.to_json`."""
    try:
        ball = (float(data["ball"][0]), float(data["ball"][1]))
        robots = {str(k): (float(v[0]), float(v[1]), float(v[2]))
                  for k, v in data["robots"].items()}
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        raise SpecError(source, "scenario", missing(), f"not a scenario ({exc})") from None
    return Scenario(ball=ball, robots=robots)
