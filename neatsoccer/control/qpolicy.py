"""Seed 000's learned behaviour selection, played greedily: its state, its policy file and the
controller that plays one.

Seed 000 (section III) selects, per robot, one of its potential-field behaviours
(:mod:`neatsoccer.control.field_play`) from a tiny state of three numbers:

- **ball cell**: the ball's cell in a coarse grid over the field (the paper's best grid is
  3 x 3). Cells are counted in the robot's team's frame: column 0 is the third of the field
  next to the goal it defends, the last column the one at the goal it attacks; rows run from
  the team's right to its left (the field turned half round for team right), so both teams read
  one table alike. ``cell = column * rows + row``.
- **closest**: who is closest to the ball: 0 the robot itself, 1 a teammate, 2 an opponent
  (every robot of the world counts, goalies included; ties go to the robot itself, then to a
  teammate).
- **dominance**: in the ball's cell, teammates (the robot included) less opponents: 2 if the
  robot's team outnumbers the other there, 1 if the opponents do, 0 if level (the paper's
  coding).

A policy file is versioned JSON (``format`` ``neatsoccer-policy``, ``kind`` ``qlambda``): the
Q table (one row a state, one column an action), the state and action definitions, the
learner's settings, the world and team it was trained for, the seed, the episodes trained and
the package versions. :func:`~neatsoccer.control.resolve.resolve_controller` takes one
wherever it takes a genome file. This module is in the control room: the learner that writes
the table (``qlambda`` of the learn room) imports it, never the other way round.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from neatsoccer.atomic import atomic_write_text
from neatsoccer.control.field_play import BEHAVIOURS, behaviour_action
from neatsoccer.control.fields import FieldGains
from neatsoccer.control.genome_file import package_versions
from neatsoccer.control.protocol import Observation
from neatsoccer.errors import NeatsoccerError, SpecError, missing
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import Action, RobotState, WorldView

POLICY_FORMAT = "neatsoccer-policy"
POLICY_VERSION = 1
KIND = "qlambda"

CLOSEST = ("me", "teammate", "opponent")
"""The values of the state's ``closest`` part, by index."""
DOMINANCE = ("level", "opponents", "us")
"""The values of the state's ``dominance`` part, by index (the paper's 0, 1, 2)."""


@dataclass(frozen=True)
class Grid:
    """The coarse grid of the ball's cell: ``columns`` along the field (goal to goal),
    ``rows`` across it."""

    columns: int = 3
    rows: int = 3

    @property
    def cells(self) -> int:
        return self.columns * self.rows

    @property
    def states(self) -> int:
        """How many states: cells x closest (3) x dominance (3)."""
        return self.cells * len(CLOSEST) * len(DOMINANCE)


def team_frame(view: WorldView, me: RobotState, x: float, y: float) -> tuple[float, float]:
    """A point in ``me``'s team's frame: metres forward (toward the goal it attacks) and to
    the left of the field's middle."""
    inward = view.geometry.goal(me.attacks).inward
    return -inward * x, -inward * y


def cell_of(view: WorldView, me: RobotState, x: float, y: float, grid: Grid) -> int:
    """The grid cell of the point (x, y) in ``me``'s team's frame (see the module docstring);
    a point on a border belongs to the cell ahead of it, a point outside to the nearest cell."""
    forward, left = team_frame(view, me, x, y)
    geometry = view.geometry
    column = math.floor((forward + geometry.half_length) / (2 * geometry.half_length)
                        * grid.columns)
    # rows from the team's right (row 0) to its left
    row = math.floor((left + geometry.half_width) / (2 * geometry.half_width) * grid.rows)
    column = min(grid.columns - 1, max(0, column))
    row = min(grid.rows - 1, max(0, row))
    return column * grid.rows + row


def encode_state(view: WorldView, me: RobotState, grid: Grid) -> int:
    """Seed 000's state for ``me`` as one index: ``(cell * 3 + closest) * 3 + dominance``."""
    ball = view.ball
    cell = cell_of(view, me, ball.x, ball.y, grid)

    def distance(r: RobotState) -> float:
        return math.hypot(r.x - ball.x, r.y - ball.y)

    best, closest = distance(me), 0
    for robot in sorted(view.robots.values(), key=lambda r: r.name):
        if robot.name == me.name:
            continue
        d = distance(robot)
        mate = robot.attacks == me.attacks
        if d < best or (d == best and mate and closest == 2):
            best, closest = d, 1 if mate else 2
    balance = 0
    for robot in view.robots.values():
        if cell_of(view, me, robot.x, robot.y, grid) == cell:
            balance += 1 if robot.attacks == me.attacks else -1
    dominance = 2 if balance > 0 else 1 if balance < 0 else 0
    return (cell * len(CLOSEST) + closest) * len(DOMINANCE) + dominance


def describe_state(index: int, grid: Grid) -> dict[str, Any]:
    """What a state index means: its cell (with column and row), closest and dominance."""
    cell, rest = divmod(index, len(CLOSEST) * len(DOMINANCE))
    closest, dominance = divmod(rest, len(DOMINANCE))
    column, row = divmod(cell, grid.rows)
    return {"cell": cell, "column": column, "row": row, "closest": CLOSEST[closest],
            "dominance": DOMINANCE[dominance]}


def team_actions(spec: WorldSpec, team: str) -> tuple[str, ...]:
    """The behaviours that make sense for ``team``'s field players in ``spec``: attack, defend,
    support, and the two passes where the team has a second field player to pass to."""
    players = [r for r in spec.robots if r.attacks == team and r.role != "goalie"]
    if len(players) >= 2:
        return BEHAVIOURS
    return ("attack", "defend", "support")


def greedy(row: np.ndarray) -> int:
    """The action with the highest value; ties go to the first (so play is deterministic)."""
    return int(np.argmax(row))


@dataclass(frozen=True)
class QPolicy:
    """The contents of a policy file of kind ``qlambda``."""

    table: np.ndarray
    """(states, actions) Q values."""
    actions: tuple[str, ...]
    grid: Grid = Grid()
    decision_ticks: int = 5
    """Control ticks a chosen behaviour is played before the next choice."""
    world: str = ""
    team: str = "left"
    robots: tuple[str, ...] = ()
    seed: int | None = None
    episodes: int = 0
    settings: dict[str, Any] = field(default_factory=dict)
    provenance: dict[str, Any] = field(default_factory=dict)
    source: str = ""
    """The file it was loaded from (not saved)."""

    def to_json(self) -> dict[str, Any]:
        return {
            "format": POLICY_FORMAT,
            "version": POLICY_VERSION,
            "kind": KIND,
            "world": self.world,
            "team": self.team,
            "robots": list(self.robots),
            "seed": self.seed,
            "episodes": self.episodes,
            "state": {"grid": {"columns": self.grid.columns, "rows": self.grid.rows},
                      "closest": list(CLOSEST), "dominance": list(DOMINANCE),
                      "index": "(cell * 3 + closest) * 3 + dominance; cell = column * rows + "
                               "row, column 0 at the team's own goal, row 0 on its right"},
            "actions": list(self.actions),
            "decision_ticks": self.decision_ticks,
            "settings": self.settings,
            "table": self.table.tolist(),
            "provenance": {**package_versions(),
                           "created": datetime.now(UTC).isoformat(timespec="seconds"),
                           **self.provenance},
        }

    def controller(self, spec: WorldSpec | None = None, robot: str | None = None
                   ) -> QPolicyController:
        """A controller that plays this policy greedily (any robot, any world: the state and
        the behaviours are defined for every team size; a pass without a teammate attacks)."""
        label = Path(self.source).name if self.source else "qlambda-policy"
        return QPolicyController(self.table, self.actions, self.grid, self.decision_ticks,
                                 label=label)


class QPolicyController:
    """Plays a Q table greedily: every ``decision_ticks`` control ticks (the first at tick 0)
    it reads seed 000's state and picks the behaviour of highest value, which it plays until
    the next decision."""

    def __init__(self, table: np.ndarray, actions: tuple[str, ...], grid: Grid = Grid(),
                 decision_ticks: int = 5, gains: FieldGains | None = None,
                 label: str = "qlambda-policy") -> None:
        self.table = np.asarray(table, dtype=float)
        self.actions = tuple(actions)
        self.grid = grid
        self.decision_ticks = decision_ticks
        self.gains = gains or FieldGains()
        self.label = label
        self.playing = self.actions[0]
        self._tick = 0

    def reset(self, rng: np.random.Generator) -> None:
        self._tick = 0
        self.playing = self.actions[0]

    def act(self, observation: Observation) -> Action:
        if self._tick % self.decision_ticks == 0:
            state = encode_state(observation.view, observation.me, self.grid)
            self.playing = self.actions[greedy(self.table[state])]
        self._tick += 1
        return behaviour_action(self.playing, observation, self.gains)

    def __repr__(self) -> str:
        return self.label


def save_policy_file(policy: QPolicy, path: str | Path) -> Path:
    """Write atomically (temporary file, fsync, rename). Floats are written as Python's
    shortest repr, so the table reads back bit for bit."""
    path = Path(path)
    try:
        atomic_write_text(path, json.dumps(policy.to_json(), indent=1) + "\n")
    except OSError as exc:
        raise NeatsoccerError(f"{path}: cannot write policy file ({exc.strerror})") from None
    return path


def policy_kind(path: str | Path) -> str | None:
    """The ``kind`` of a policy file (``"qlambda"``), or None for anything else (a genome
    file, a damaged or missing file: the genome file reader reports those)."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    if isinstance(data, dict) and data.get("format") == POLICY_FORMAT:
        return str(data.get("kind"))
    return None


def load_policy_file(path: str | Path) -> QPolicy:
    """Read a policy file; a missing, foreign or damaged one is a SpecError naming it."""
    source = str(path)
    try:
        data = json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise SpecError(source, "", missing(), "no such policy file") from None
    except (OSError, ValueError) as exc:
        raise SpecError(source, "", missing(), f"not a policy file ({exc})") from None
    if not isinstance(data, dict) or data.get("format") != POLICY_FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise SpecError(source, "format", found, f"expected format {POLICY_FORMAT!r}")
    if data.get("version") != POLICY_VERSION:
        raise SpecError(source, "version", data.get("version"),
                        f"unsupported policy file version; this neatsoccer reads version "
                        f"{POLICY_VERSION}")
    if data.get("kind") != KIND:
        raise SpecError(source, "kind", data.get("kind"), f"unknown policy kind; known: {KIND}")
    actions = data.get("actions")
    if not isinstance(actions, list) or not actions or \
            any(a not in BEHAVIOURS for a in actions):
        raise SpecError(source, "actions", actions,
                        f"must be a list of behaviours ({', '.join(BEHAVIOURS)})")
    try:
        grid_data = data["state"]["grid"]
        grid = Grid(int(grid_data["columns"]), int(grid_data["rows"]))
    except (KeyError, TypeError, ValueError):
        raise SpecError(source, "state.grid", data.get("state"),
                        "must give columns and rows") from None
    if grid.columns < 1 or grid.rows < 1:
        raise SpecError(source, "state.grid", grid_data, "columns and rows must be >= 1")
    try:
        table = np.array(data["table"], dtype=float)
    except (KeyError, TypeError, ValueError):
        raise SpecError(source, "table", missing(), "must be rows of numbers") from None
    if table.shape != (grid.states, len(actions)):
        raise SpecError(source, "table", list(table.shape),
                        f"must be {grid.states} states x {len(actions)} actions")
    if not np.isfinite(table).all():
        raise SpecError(source, "table", "non-finite", "every Q value must be finite")
    ticks = data.get("decision_ticks")
    if isinstance(ticks, bool) or not isinstance(ticks, int) or ticks < 1:
        raise SpecError(source, "decision_ticks", ticks, "must be a whole number >= 1")
    seed = data.get("seed")
    return QPolicy(table=table, actions=tuple(actions), grid=grid, decision_ticks=ticks,
                   world=str(data.get("world") or ""), team=str(data.get("team") or "left"),
                   robots=tuple(data.get("robots") or ()),
                   seed=seed if isinstance(seed, int) else None,
                   episodes=int(data.get("episodes") or 0),
                   settings=data.get("settings") or {},
                   provenance=data.get("provenance") or {}, source=source)
