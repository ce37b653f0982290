"""Build Traces by hand, to unit-test fitness modules without physics or a camera.

::

    from neatsoccer.fitness.testing import TraceBuilder

    b = TraceBuilder(ticks=10)                       # player, defender, goalie; 6 x 5.5 m field
    b.move("player", start=(1.0, 0.0), end=(0.2, 0.0))   # walks toward the ball at the centre
    b.see("player", "red", x=0.0, area=0.01)         # the ball, middle of its image, every tick
    b.goal("left", tick=7, robot="player")           # the player scores in the blue goal
    trace = b.build()

Conventions (those of :class:`~neatsoccer.fitness.trace.Trace`): a trial of ``ticks`` control
ticks has ``ticks + 1`` **states** (0 the start, ``t + 1`` after tick ``t``) and ``ticks``
**observation rows** (row ``t`` is what a robot saw when it chose action ``t``). Methods that
take ``states=`` index states; methods that take ``ticks=`` index observation rows; either
defaults to all of them. Positions are metres, headings radians, blob x in [-1, 1].

The default scene is the study's phase 2: the player (green) attacks the blue goal on the left;
the defender (grey) and the goalie (yellow) attack the purple goal on the right, so the goalie
and defender guard the blue goal. The ball is red and starts at the centre.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from neatsoccer.fitness.trace import BLOB_FIELDS, Trace
from neatsoccer.world.geometry import FieldGeometry, field_geometry
from neatsoccer.world.spec import FieldSpec, GoalSpec, WorldSpec
from neatsoccer.world.state import Event

DEFAULT_COLOURS: tuple[str, ...] = ("red", "green", "grey", "yellow", "blue", "purple")
ROLE_ATTACKS: dict[str, str] = {"player": "left", "defender": "right", "goalie": "right"}
START_POSES: dict[str, tuple[float, float, float]] = {
    "player": (1.0, 0.0, math.pi),
    "defender": (-1.8, 0.0, 0.0),
    "goalie": (-2.55, 0.0, math.pi / 2),
}


def hand_field(length: float = 6.0, width: float = 5.5, mouth_width: float = 1.2,
               sides: Sequence[str] = ("left", "right"),
               colours: Sequence[str] = ("blue", "purple")) -> FieldGeometry:
    """Field geometry as a world file would give it: metres; goals on ``sides`` (the left one
    blue, the right one purple by default)."""
    colour_of = dict(zip(("left", "right"), colours, strict=True))
    goals = tuple(GoalSpec(side=side, colour=colour_of[side], mouth_width=mouth_width)
                  for side in sides)
    return field_geometry(WorldSpec(id="hand_built", field=FieldSpec(length=length, width=width),
                                    goals=goals))


class TraceBuilder:
    """A mutable Trace in the making; :meth:`build` checks and freezes it.

    ``robots`` are names that are also roles (player, defender, goalie) unless ``roles`` maps
    them; blobs are recorded for ``observers`` (by default every robot but the goalie, which is
    scripted). The arrays are public (``poses``, ``ball``, ``actions``, ``breakbeam``,
    ``stalled``, ``blobs``) for anything the methods do not cover.
    """

    def __init__(
        self,
        ticks: int = 10,
        robots: Sequence[str] = ("player", "defender", "goalie"),
        roles: dict[str, str] | None = None,
        attacks: dict[str, str] | None = None,
        observers: Sequence[str] | None = None,
        geometry: FieldGeometry | None = None,
        colours: Sequence[str] = DEFAULT_COLOURS,
        control_dt: float = 0.1,
        max_ticks: int | None = None,
        world_id: str = "hand_built",
        scenario_seed: int = 0,
    ) -> None:
        if ticks < 0:
            raise ValueError(f"ticks = {ticks}: must be >= 0")
        self.ticks = ticks
        self.robots = tuple(robots)
        self.roles = dict(roles) if roles else {r: r for r in self.robots}
        self.attacks = dict(attacks) if attacks else \
            {r: ROLE_ATTACKS.get(self.roles[r], "left") for r in self.robots}
        self.geometry = geometry if geometry is not None else hand_field()
        self.colours = tuple(colours)
        self.control_dt = control_dt
        self.max_ticks = max_ticks
        self.world_id = world_id
        self.scenario_seed = scenario_seed
        n = len(self.robots)
        self.poses = np.zeros((ticks + 1, n, 3))
        for i, name in enumerate(self.robots):
            self.poses[:, i, :] = START_POSES.get(self.roles[name], (0.0, 1.0 + i, 0.0))
        self.ball = np.zeros((ticks + 1, 4))
        self.actions = np.zeros((ticks, n, 3))
        self.breakbeam = np.zeros((ticks + 1, n), dtype=bool)
        self.stalled = np.zeros((ticks + 1, n), dtype=bool)
        watchers = observers if observers is not None else \
            [r for r in self.robots if self.roles[r] != "goalie"]
        self.blobs = {r: np.zeros((ticks, len(self.colours), len(BLOB_FIELDS))) for r in watchers}
        self.events: list[Event] = []

    # -- where things are ----------------------------------------------------------------

    def place(self, robot: str, x: float, y: float, heading: float | None = None,
              states: Iterable[int] | None = None) -> TraceBuilder:
        """Put a robot at (x, y) (and heading) in the given states (default: all)."""
        rows = self._states(states)
        i = self.robots.index(robot)
        self.poses[rows, i, 0] = x
        self.poses[rows, i, 1] = y
        if heading is not None:
            self.poses[rows, i, 2] = heading
        return self

    def move(self, robot: str, start: tuple[float, float], end: tuple[float, float],
             heading: float | None = None) -> TraceBuilder:
        """Move a robot in a straight line from ``start`` (state 0) to ``end`` (state T)."""
        i = self.robots.index(robot)
        self.poses[:, i, :2] = _line(start, end, self.ticks + 1)
        if heading is not None:
            self.poses[:, i, 2] = heading
        return self

    def ball_at(self, x: float, y: float, states: Iterable[int] | None = None) -> TraceBuilder:
        """Put the ball at rest at (x, y) in the given states (default: all)."""
        rows = self._states(states)
        self.ball[rows, 0] = x
        self.ball[rows, 1] = y
        self.ball[rows, 2:] = 0.0
        return self

    def ball_path(self, start: tuple[float, float], end: tuple[float, float]) -> TraceBuilder:
        """Roll the ball in a straight line from ``start`` (state 0) to ``end`` (state T)."""
        self.ball[:, :2] = _line(start, end, self.ticks + 1)
        if self.ticks:
            self.ball[:, 2:] = (np.asarray(end) - np.asarray(start)) / (
                self.ticks * self.control_dt)
        return self

    # -- sensors ---------------------------------------------------------------------------

    def see(self, robot: str, colour: str, x: float = 0.0, y: float = 0.0, area: float = 0.01,
            width: float | None = None, height: float | None = None,
            ticks: Iterable[int] | None = None) -> TraceBuilder:
        """``robot``'s camera sees a ``colour`` blob centred at (x, y) in [-1, 1] with this area
        fraction on the given observation rows (default: all). Width and height default to a
        square of that area."""
        rows = self._ticks(ticks)
        side = math.sqrt(max(area, 0.0))
        values = {"seen": 1.0, "x": x, "y": y, "width": side if width is None else width,
                  "height": side if height is None else height, "area": area}
        column = self.colours.index(colour)
        for field_name, value in values.items():
            self.blobs[robot][rows, column, BLOB_FIELDS.index(field_name)] = value
        return self

    def unsee(self, robot: str, colour: str, ticks: Iterable[int] | None = None) -> TraceBuilder:
        """Clear a blob (not seen) on the given observation rows."""
        self.blobs[robot][self._ticks(ticks), self.colours.index(colour), :] = 0.0
        return self

    def grip(self, robot: str, states: Iterable[int] | None = None) -> TraceBuilder:
        """Break ``robot``'s gripper breakbeam in the given states (default: all)."""
        self.breakbeam[self._states(states), self.robots.index(robot)] = True
        return self

    # -- events ----------------------------------------------------------------------------

    def goal(self, side: str, tick: int, robot: str | None = None) -> TraceBuilder:
        """A goal in the ``side`` goal during control tick ``tick``; ``robot`` touched last."""
        self.events.append(Event("goal", tick, robot=robot, goal=side))
        return self

    def event(self, event: Event) -> TraceBuilder:
        self.events.append(event)
        return self

    # -- result ----------------------------------------------------------------------------

    def build(self) -> Trace:
        """A checked, independent Trace (later changes to the builder do not affect it)."""
        trace = Trace(
            world_id=self.world_id,
            scenario_seed=self.scenario_seed,
            control_dt=self.control_dt,
            robots=self.robots,
            roles=dict(self.roles),
            attacks=dict(self.attacks),
            geometry=self.geometry,
            poses=self.poses.copy(),
            ball=self.ball.copy(),
            actions=self.actions.copy(),
            breakbeam=self.breakbeam.copy(),
            stalled=self.stalled.copy(),
            events=tuple(sorted(self.events, key=lambda e: e.tick)),
            blob_colours=self.colours,
            blobs={name: rows.copy() for name, rows in self.blobs.items()},
            max_ticks=self.max_ticks,
        )
        trace.check()
        return trace

    def _states(self, states: Iterable[int] | None) -> list[int] | slice:
        return slice(None) if states is None else list(states)

    def _ticks(self, ticks: Iterable[int] | None) -> list[int] | slice:
        return slice(None) if ticks is None else list(ticks)


def _line(start: tuple[float, float], end: tuple[float, float], n: int) -> np.ndarray:
    return np.linspace(np.asarray(start, dtype=float), np.asarray(end, dtype=float), n)
