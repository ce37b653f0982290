"""The Controller contract: what a robot's brain receives each tick and what it returns.

Scripted and evolved controllers are interchangeable: each has ``reset(rng)`` (called once per
trial with that trial's generator) and ``act(observation) -> Action`` (called once per control
tick). A user's own controller is any class with these two methods, named on the command line
as ``package.module:Class``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from neatsoccer.world.state import Action, RobotState, WorldView


class BlobReading(Protocol):
    """One colour's blob in a camera image (see ``neatsoccer.fitness.trace.BLOB_FIELDS``)."""

    seen: bool
    x: float
    """Centre, -1 (image left edge) to +1 (right edge)."""
    y: float
    """Centre, -1 (top) to +1 (bottom)."""
    width: float
    height: float
    area: float
    """Fraction of the image's pixels."""


@dataclass(frozen=True)
class Observation:
    """What a robot senses at the start of a control tick.

    ``blobs`` maps a colour name to that colour's largest blob in the robot's own camera image
    (None when the robot has no camera). ``view`` is the global, read-only state: scripted
    controllers and fitness may use it; NEAT encoders use only the robot's own senses unless
    configured otherwise. ``sonar`` holds the robot's range readings, metres, one per beam in
    its world file's ``sonar.beams`` order (None when it has no sonar; see
    :mod:`neatsoccer.world.sonar`): walls and robots, never the ball.
    """

    robot: str
    tick: int
    blobs: Mapping[str, BlobReading] | None
    breakbeam: bool
    touching_ball: bool
    stalled: bool
    view: WorldView
    sonar: tuple[float, ...] | None = None

    @property
    def me(self) -> RobotState:
        """This robot's own state in the global view."""
        return self.view.robots[self.robot]


@runtime_checkable
class Controller(Protocol):
    """A robot's brain."""

    def reset(self, rng: np.random.Generator) -> None:
        """Start a new trial; ``rng`` is this controller's own generator for the trial."""

    def act(self, observation: Observation) -> Action:
        """Choose this tick's wheel commands and kick."""


class Stop:
    """A controller that never moves (the study's stationary 'null' opponent)."""

    def reset(self, rng: np.random.Generator) -> None:
        pass

    def act(self, observation: Observation) -> Action:
        return Action()

    def __repr__(self) -> str:
        return "stop"
