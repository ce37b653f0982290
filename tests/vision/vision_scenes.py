"""Scenes for the camera tests: hand-built ones (a WorldView needs no pymunk), random ones, and
random play's actions."""

from __future__ import annotations

import math

import numpy as np

from neatsoccer.vision import NOISE_OFF, CameraSpec
from neatsoccer.world.state import Action, BallState, RobotState, WorldView
from neatsoccer.world.world import World

ROBOT_LENGTH = 0.44
ROBOT_WIDTH = 0.38
BALL_RADIUS = 0.1


def robot(name: str, colour: str, x: float, y: float, heading: float = 0.0) -> RobotState:
    return RobotState(name=name, role=name if name in ("player", "defender", "goalie")
                      else "player", colour=colour, x=x, y=y, heading=heading, vx=0.0, vy=0.0,
                      angular_velocity=0.0, length=ROBOT_LENGTH, width=ROBOT_WIDTH,
                      attacks="left", breakbeam=False, stalled=False, touching_ball=False,
                      kick_ready=True)


def ball(x: float, y: float, colour: str = "red") -> BallState:
    return BallState(x=x, y=y, vx=0.0, vy=0.0, radius=BALL_RADIUS, colour=colour,
                     last_touch=None)


def view(geometry, robots: list[RobotState], ball_state: BallState, tick: int = 0) -> WorldView:
    return WorldView(tick=tick, time=tick * 0.1, ball=ball_state,
                     robots={r.name: r for r in robots}, geometry=geometry)


def camera_front(x: float, heading: float = 0.0) -> float:
    """The x of a robot whose camera (its front face) is at x, for heading 0."""
    return x - ROBOT_LENGTH / 2 * math.cos(heading)


def random_spec(rng: np.random.Generator) -> CameraSpec:
    mount = float(rng.uniform(0.05, 0.45))
    return CameraSpec(
        mode="image", noise=NOISE_OFF, fov_deg=float(rng.uniform(30, 120)),
        width_px=int(rng.integers(9, 130)), height_px=int(rng.integers(7, 100)),
        range_m=float(rng.uniform(1.0, 9.0)), mount_height_m=mount,
        robot_height_m=float(rng.uniform(0.1, 0.6)), min_blob_px=int(rng.integers(1, 4)))


def random_scene(geometry, rng: np.random.Generator):
    """The ball and three robots anywhere on the field (some crowding the camera), not
    overlapping one another."""
    placed: list[tuple[float, float, float]] = []

    def spot(radius: float, near=None) -> tuple[float, float]:
        for attempt in range(1000):
            if near is not None and attempt < 200:
                angle, distance = rng.uniform(-1, 1), rng.uniform(0.45, 1.5)
                x = near[0] + distance * math.cos(near[2] + angle)
                y = near[1] + distance * math.sin(near[2] + angle)
            else:
                x, y = rng.uniform(-2.7, 2.7), rng.uniform(-2.5, 2.5)
            if abs(x) < 2.75 - radius and abs(y) < 2.75 - radius and all(
                    math.hypot(x - px, y - py) > radius + pr + 0.01 for px, py, pr in placed):
                placed.append((x, y, radius))
                return x, y
        raise AssertionError("could not place an object")

    reach = math.hypot(0.22, 0.19)
    px, py = spot(reach)
    heading = float(rng.uniform(-math.pi, math.pi))
    robots = [robot("player", "green", px, py, heading)]
    for name, colour in (("defender", "grey"), ("goalie", "yellow")):
        x, y = spot(reach, near=(px, py, heading) if rng.random() < 0.5 else None)
        robots.append(robot(name, colour, x, y, float(rng.uniform(-math.pi, math.pi))))
    bx, by = spot(0.1, near=(px, py, heading) if rng.random() < 0.5 else None)
    return view(geometry, robots, ball(bx, by))


def crowded_goal_scene(geometry, rng: np.random.Generator):
    """The player faces the left goal with robots part way to it, under a low camera and
    tall robots: the goal (and a robot behind a robot) split into pieces, the case where
    "largest blob" matters."""
    px, py = float(rng.uniform(-0.5, 2.5)), float(rng.uniform(-1.0, 1.0))
    to_goal = math.atan2(-py, -3.0 - px)
    robots = [robot("player", "green", px, py, to_goal + float(rng.uniform(-0.15, 0.15)))]
    for name, colour, share in (("defender", "grey", (0.35, 0.55)),
                                ("goalie", "yellow", (0.65, 0.85))):
        along = float(rng.uniform(*share))
        x, y = px + along * (-3.0 - px), py + along * -py
        offset = float(rng.uniform(-0.5, 0.5))
        robots.append(robot(name, colour, x - offset * math.sin(to_goal),
                            y + offset * math.cos(to_goal), float(rng.uniform(-math.pi,
                                                                               math.pi))))
    return view(geometry, robots, ball(px - 0.5, py + float(rng.choice((-0.45, 0.45)))))


def random_actions(world: World, rng: np.random.Generator) -> dict[str, Action]:
    return {name: Action(float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)),
                         bool(rng.random() < 0.2)) for name in world.robots}
