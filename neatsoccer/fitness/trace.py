"""Trace: the per-tick record of one trial, which fitness modules read.

A Trace is plain data (numpy arrays, frozen records); it knows nothing of pymunk, OpenCV or
neat-python, so a fitness module can be tested on a Trace built by hand.

Time indexing: a trial of ``T`` control ticks has ``T + 1`` states: index 0 is the start pose,
index ``t + 1`` the state after tick ``t``. Observations and actions have ``T`` rows: row ``t``
is what the robot saw when it chose action ``t``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from neatsoccer.layout import BLOB_FIELDS
from neatsoccer.world.geometry import FieldGeometry
from neatsoccer.world.state import Event

__all__ = ["BLOB_FIELDS", "POSE_FIELDS", "ACTION_FIELDS", "Trace"]

POSE_FIELDS: tuple[str, ...] = ("x", "y", "heading")
ACTION_FIELDS: tuple[str, ...] = ("left", "right", "kick")


@dataclass(frozen=True)
class Trace:
    """One trial, tick by tick.

    Arrays (``T`` = ticks played, ``R`` = robots, ``C`` = blob colours):

    - ``poses``: (T+1, R, 3) float, x and y in metres and heading in radians, per robot in
      ``robots`` order.
    - ``ball``: (T+1, 4) float, x, y (m) and vx, vy (m/s).
    - ``actions``: (T, R, 3) float, left, right wheel command in [-1, 1] and kick 0/1.
    - ``breakbeam``, ``stalled``: (T+1, R) bool.
    - ``blobs``: name -> (T, C, 6) float, per evaluated robot, columns ``BLOB_FIELDS``, colour
      rows in ``blob_colours`` order.
    - ``outputs``: name -> (T, k) float, raw network outputs of evolved controllers.
    """

    world_id: str
    scenario_seed: int
    control_dt: float
    """Seconds per control tick."""
    robots: tuple[str, ...]
    roles: dict[str, str]
    attacks: dict[str, str]
    """Robot name -> the side of the goal it attacks ("left" or "right")."""
    geometry: FieldGeometry
    poses: np.ndarray
    ball: np.ndarray
    actions: np.ndarray
    breakbeam: np.ndarray
    stalled: np.ndarray
    events: tuple[Event, ...] = ()
    blob_colours: tuple[str, ...] = ()
    blobs: dict[str, np.ndarray] = field(default_factory=dict)
    outputs: dict[str, np.ndarray] = field(default_factory=dict)
    controllers: dict[str, str] = field(default_factory=dict)
    """Robot name -> a description of its controller (genome file, goalie mode, module:Class)."""
    metadata: dict[str, Any] = field(default_factory=dict)
    max_ticks: int | None = None
    """Control ticks the trial was allowed (the experiment's trial length, 250 in the study).
    A trial that ends early on a goal has ``ticks < max_ticks``; None means the trial ran its
    full length (``max_ticks == ticks``). Fitness that rewards early goals reads it."""
    ball_colour: str = "red"
    """The ball's camera colour: the blob colour that fitness reads as "the ball"."""

    # -- shape ----------------------------------------------------------------------------

    @property
    def ticks(self) -> int:
        """Control ticks played (the trial may end early on a goal)."""
        return int(self.actions.shape[0])

    @property
    def allowed_ticks(self) -> int:
        """Control ticks the trial was allowed: ``max_ticks``, or ``ticks`` if that is None."""
        return self.ticks if self.max_ticks is None else int(self.max_ticks)

    @property
    def duration(self) -> float:
        """Seconds played."""
        return self.ticks * self.control_dt

    def index(self, name: str) -> int:
        """Column of a robot in the per-robot arrays."""
        try:
            return self.robots.index(name)
        except ValueError:
            raise KeyError(f"no robot {name!r} in this trace; robots: {self.robots}") from None

    def robot_of_role(self, role: str) -> str:
        """The (first) robot with this role."""
        for name in self.robots:
            if self.roles[name] == role:
                return name
        raise KeyError(f"no robot with role {role!r} in this trace")

    def has_role(self, role: str) -> bool:
        return role in self.roles.values()

    # -- per-robot series -----------------------------------------------------------------

    def pose(self, name: str) -> np.ndarray:
        """(T+1, 3): x, y, heading of one robot."""
        return self.poses[:, self.index(name), :]

    def blob(self, name: str, colour: str) -> np.ndarray:
        """(T, 6): the blob rows one robot saw of one colour, columns ``BLOB_FIELDS``."""
        try:
            column = self.blob_colours.index(colour)
        except ValueError:
            raise KeyError(f"no blob colour {colour!r}; colours: {self.blob_colours}") from None
        if name not in self.blobs:
            raise KeyError(f"no blobs recorded for {name!r}; recorded: {sorted(self.blobs)}")
        return self.blobs[name][:, column, :]

    def ball_distance(self, name: str) -> np.ndarray:
        """(T+1,): metres from a robot's centre to the ball's centre."""
        pose = self.pose(name)
        return np.hypot(self.ball[:, 0] - pose[:, 0], self.ball[:, 1] - pose[:, 1])

    def goal_distance(self, side: str, points: np.ndarray) -> np.ndarray:
        """Metres from each (x, y) row of ``points`` to the centre of the ``side`` goal mouth."""
        gx, gy = self.geometry.goal(side).centre
        return np.hypot(points[:, 0] - gx, points[:, 1] - gy)

    # -- events ---------------------------------------------------------------------------

    def events_of(self, kind: str, robot: str | None = None) -> list[Event]:
        return [e for e in self.events if e.kind == kind and (robot is None or e.robot == robot)]

    def goals_in(self, side: str) -> list[Event]:
        """Goal events in the ``side`` goal (whoever scored them)."""
        return [e for e in self.events if e.kind == "goal" and e.goal == side]

    def goals_for(self, name: str) -> int:
        """Goals in the goal this robot attacks."""
        return len(self.goals_in(self.attacks[name]))

    def goals_against(self, name: str) -> int:
        """Goals in the goal this robot defends."""
        own = "left" if self.attacks[name] == "right" else "right"
        return len(self.goals_in(own))

    # -- teams (a team is named by the goal it attacks) -------------------------------------

    def team_of(self, name: str) -> str:
        """Robot ``name``'s team: the side of the goal it attacks."""
        self.index(name)  # a KeyError that lists the robots
        return self.attacks[name]

    def team(self, side: str) -> tuple[str, ...]:
        """The robots of team ``side``, in ``robots`` order."""
        return tuple(n for n in self.robots if self.attacks[n] == side)

    def teammates(self, name: str) -> tuple[str, ...]:
        """The other robots of robot ``name``'s team."""
        return tuple(n for n in self.team(self.team_of(name)) if n != name)

    def opponents(self, name: str) -> tuple[str, ...]:
        """The robots of the other team."""
        side = self.team_of(name)
        return tuple(n for n in self.robots if self.attacks[n] != side)

    def goals_by_team(self) -> dict[str, int]:
        """Team -> goals it scored, for both teams (a team without robots scores none)."""
        return {side: len(self.goals_in(side)) for side in ("left", "right")}

    def own_goals(self, side: str) -> list[Event]:
        """Goals team ``side`` conceded whose last touch was one of its own robots."""
        other = "left" if side == "right" else "right"
        return [e for e in self.goals_in(other)
                if e.robot is not None and self.attacks.get(e.robot) == side]

    def first_goal_tick(self, side: str) -> int | None:
        """Control tick of the earliest goal in the ``side`` goal, or None."""
        goals = self.goals_in(side)
        return min(e.tick for e in goals) if goals else None

    def check(self) -> None:
        """Raise ValueError if the arrays' shapes disagree (for hand-built traces in tests)."""
        t, r = self.ticks, len(self.robots)
        expected = {
            "poses": (self.poses.shape, (t + 1, r, 3)),
            "ball": (self.ball.shape, (t + 1, 4)),
            "actions": (self.actions.shape, (t, r, 3)),
            "breakbeam": (self.breakbeam.shape, (t + 1, r)),
            "stalled": (self.stalled.shape, (t + 1, r)),
        }
        for name, blobs in self.blobs.items():
            expected[f"blobs[{name}]"] = (blobs.shape, (t, len(self.blob_colours), 6))
        for key, (got, want) in expected.items():
            if tuple(got) != want:
                raise ValueError(f"trace {key} has shape {tuple(got)}, expected {want}")
        if not math.isfinite(self.control_dt) or self.control_dt <= 0:
            raise ValueError(f"trace control_dt = {self.control_dt}: must be > 0")
        if self.max_ticks is not None and self.max_ticks < t:
            raise ValueError(f"trace max_ticks = {self.max_ticks}: must be >= ticks played ({t})")
