"""check_world: the checks a world author (and the test suite) runs on a world file.

Like Gymnasium's ``check_env``: it loads nothing itself, it takes a spec and exercises it —
scenarios can be drawn, the ball stays on the field under random play, and two runs of the same
scenario give the same trajectory bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import Action
from neatsoccer.world.world import World


@dataclass(frozen=True)
class WorldCheck:
    """What :func:`check_world` found."""

    world_id: str
    scenarios: int
    ticks: int
    goals: int
    problems: tuple[str, ...]

    @property
    def ok(self) -> bool:
        return not self.problems


def random_actions(world: World, rng: np.random.Generator) -> dict[str, Action]:
    """Full-range random wheel commands and kicks for every robot (a stress controller)."""
    return {
        name: Action(float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), bool(rng.random() < 0.3))
        for name in world.robots
    }


def trajectory(spec: WorldSpec, seed: int, ticks: int) -> np.ndarray:
    """(ticks, 2 + 3R) array of ball x, y and every robot's x, y, angle under seeded random play."""
    rng = np.random.default_rng(seed)
    world = World.from_rng(spec, rng)
    rows = []
    for _ in range(ticks):
        world.step(random_actions(world, rng))
        row = [*world.ball.position]
        for robot in world.robots.values():
            row.extend((*robot.body.position, robot.body.angle))
        rows.append(row)
    return np.asarray(rows)


def ball_outside_field(world: World) -> bool:
    """Whether the ball's centre is outside the walls and goal recesses (it has escaped)."""
    x, y = world.ball.position
    geometry = world.geometry
    if abs(y) > geometry.half_width:
        return True
    if abs(x) <= geometry.half_length:
        return False
    side = "left" if x < 0 else "right"
    goal = geometry.goals.get(side)
    return goal is None or abs(y) > goal.mouth_half_width or abs(x) > geometry.half_length \
        + goal.depth


def check_world(spec: WorldSpec, scenarios: int = 20, ticks: int = 200,
                seed: int = 0) -> WorldCheck:
    """Draw ``scenarios`` scenarios, play each ``ticks`` control ticks of random play, and check
    the ball never leaves the field and a repeated run is identical. Never raises on a problem:
    returns them."""
    problems: list[str] = []
    goals = 0
    for index in range(scenarios):
        rng = np.random.default_rng([seed, index])
        try:
            world = World.from_rng(spec, rng)
        except Exception as exc:  # a scenario that cannot be drawn is the finding itself
            problems.append(f"scenario {index}: {exc}")
            continue
        for tick in range(ticks):
            events = world.step(random_actions(world, rng))
            goals += sum(1 for e in events if e.kind == "goal")
            if ball_outside_field(world):
                problems.append(f"scenario {index}, tick {tick}: the ball left the field at "
                                f"{tuple(round(v, 3) for v in world.ball.position)}")
                break
    first = trajectory(spec, seed, min(ticks, 50))
    second = trajectory(spec, seed, min(ticks, 50))
    if not np.array_equal(first, second):
        problems.append("two runs of the same scenario and actions differ: not deterministic")
    return WorldCheck(spec.id, scenarios, ticks, goals, tuple(problems))
