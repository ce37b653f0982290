"""What the world tells the rest of the system: actions in, events and a read-only view out.

Controllers, cameras and fitness never see pymunk objects; they see these frozen records.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

from neatsoccer.world.geometry import FieldGeometry


@dataclass(frozen=True)
class Action:
    """One control tick's command for a robot.

    ``left`` and ``right`` are wheel commands in [-1, 1] (fractions of the robot's
    ``max_wheel_speed``; values outside are clipped, NaN counts as 0); ``kick`` fires the kicker.
    """

    left: float = 0.0
    right: float = 0.0
    kick: bool = False


STOP = Action()

EventKind = Literal["touch", "kick", "goal", "stall", "collision"]


@dataclass(frozen=True)
class Event:
    """Something that happened during a control tick.

    - ``touch``: ``robot`` began touching the ball.
    - ``kick``: ``robot`` fired its kicker; ``hit`` says whether the ball was in the kick zone.
    - ``goal``: the ball wholly crossed the goal line of the ``goal`` side; ``robot`` is the last
      robot to touch it (None if nobody had). The goal counts for the team attacking that
      goal (:attr:`scoring_team`), whoever touched the ball last: an own goal is one whose
      ``robot`` is of the other team.
    - ``stall``: ``robot`` was commanded to move but is not moving.
    - ``collision``: ``robot`` began touching ``other`` (a robot name, or ``"wall"``).
    """

    kind: EventKind
    tick: int
    robot: str | None = None
    other: str | None = None
    goal: str | None = None
    hit: bool = False

    @property
    def scoring_team(self) -> str | None:
        """For a goal: the team it counts for. Teams are named by the goal they attack, so
        this is the side of the goal the ball went into. None for other events."""
        return self.goal if self.kind == "goal" else None


class RobotState(NamedTuple):
    """A robot's pose and sensors at the end of a control tick. Metres, radians, m/s, rad/s.

    (A NamedTuple rather than a frozen dataclass: the world builds several every tick, and a
    NamedTuple is as immutable and several times cheaper to create.)"""

    name: str
    role: str
    colour: str
    x: float
    y: float
    heading: float
    vx: float
    vy: float
    angular_velocity: float
    length: float
    width: float
    attacks: str
    breakbeam: bool
    """The gripper's inner breakbeam is broken by the ball (False without a gripper)."""
    stalled: bool
    touching_ball: bool
    kick_ready: bool
    """The kicker is enabled and not cooling down."""

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    @property
    def defends(self) -> str:
        return "left" if self.attacks == "right" else "right"

    @property
    def team(self) -> str:
        """The robot's team: the side of the goal it attacks."""
        return self.attacks


class BallState(NamedTuple):
    """The ball at the end of a control tick. Metres and m/s."""

    x: float
    y: float
    vx: float
    vy: float
    radius: float
    colour: str
    last_touch: str | None
    """Name of the last robot to touch the ball, or None."""


class WorldView(NamedTuple):
    """A read-only snapshot of the world for sensors, scripted controllers and fitness."""

    tick: int
    """Control ticks since the start of the trial."""
    time: float
    """Seconds since the start of the trial."""
    ball: BallState
    robots: dict[str, RobotState]
    geometry: FieldGeometry

    def robot(self, name: str) -> RobotState:
        return self.robots[name]

    def team(self, side: str) -> tuple[RobotState, ...]:
        """The robots of team ``side`` (attacking the ``side`` goal), in the world's order."""
        return tuple(r for r in self.robots.values() if r.attacks == side)

    def teammates(self, name: str) -> tuple[RobotState, ...]:
        """The other robots of robot ``name``'s team, in the world's order."""
        side = self.robots[name].attacks
        return tuple(r for r in self.robots.values() if r.attacks == side and r.name != name)

    def opponents(self, name: str) -> tuple[RobotState, ...]:
        """The robots of the other team, in the world's order."""
        side = self.robots[name].attacks
        return tuple(r for r in self.robots.values() if r.attacks != side)
