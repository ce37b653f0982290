"""WorldSpec: everything a world file describes, as frozen dataclasses.

Units: metres, seconds, radians, kilograms; newtons and newton-seconds for forces and impulses.
Coordinates: the origin is the centre of the field, x runs along its length toward the right
goal, y across its width; a heading of 0 faces +x and angles grow counter-clockwise.

Each ``__post_init__`` checks what it can see on its own and raises
:class:`~neatsoccer.strict_toml.FieldCheckError`; :func:`validate_world` checks what needs the
whole world (a robot that does not fit the field, a start region outside it). The loader turns
both into errors that name the file, the key and the value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import field as dc_field
from typing import Literal

from neatsoccer.strict_toml import FieldCheckError
from neatsoccer.world.colours import PALETTE, ROLE_COLOURS, ROLES, valid_colours
from neatsoccer.world.sonar import SonarSpec

Side = Literal["left", "right"]
Team = Side
"""A team is named by the goal it attacks: team ``left`` is every robot with ``attacks =
"left"`` (it defends the right goal)."""
Role = str
"""A robot's role name: free-form (``striker2``); ``player``, ``defender`` and ``goalie`` keep
the study's meaning and defaults (see :data:`~neatsoccer.world.colours.ROLE_COLOURS`)."""
GoalieMode = Literal["static", "track", "active"]
FaceTarget = Literal["none", "ball", "attacked_goal", "defended_goal"]


def _positive(key: str, value: float) -> None:
    if not value > 0:
        raise FieldCheckError(key, value, "must be > 0")


def _non_negative(key: str, value: float) -> None:
    if value < 0:
        raise FieldCheckError(key, value, "must be >= 0")


def _unit_interval(key: str, value: float) -> None:
    if not 0.0 <= value <= 1.0:
        raise FieldCheckError(key, value, "must be between 0 and 1")


def _colour(key: str, value: str) -> None:
    if value not in PALETTE:
        raise FieldCheckError(key, value, f"unknown colour; valid colours: {valid_colours()}")


def _range(key: str, value: tuple[float, float]) -> None:
    low, high = value
    if low > high:
        raise FieldCheckError(key, list(value), "must be [low, high] with low <= high")


@dataclass(frozen=True)
class PhysicsSpec:
    """Time stepping of the pymunk Space."""

    physics_dt: float = 0.02
    """Seconds per physics step (pymunk ``Space.step``)."""
    control_dt: float = 0.1
    """Seconds per control tick: controllers act and events are reported once per control tick.
    Must be a whole number of physics steps. The study's 250 steps at 0.1 s are 25 s."""
    iterations: int = 10
    """Constraint-solver iterations per physics step."""

    def __post_init__(self) -> None:
        _positive("physics_dt", self.physics_dt)
        _positive("control_dt", self.control_dt)
        if self.iterations < 1:
            raise FieldCheckError("iterations", self.iterations, "must be >= 1")
        ratio = self.control_dt / self.physics_dt
        if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
            raise FieldCheckError(
                "control_dt", self.control_dt,
                f"must be a whole number of physics steps (physics_dt = {self.physics_dt}); "
                f"it is {ratio:.4g} steps",
            )

    @property
    def substeps(self) -> int:
        """Physics steps per control tick."""
        return round(self.control_dt / self.physics_dt)


@dataclass(frozen=True)
class FieldSpec:
    """The playing area: a rectangle walled all round. Sizes are inside the walls."""

    length: float = 6.0
    """Metres along x, goal line to goal line."""
    width: float = 4.0
    """Metres along y, side wall to side wall."""
    wall_thickness: float = 0.1
    """Metres. Walls are thick so that nothing tunnels through them."""
    wall_colour: str = "white"
    wall_elasticity: float = 0.5
    wall_friction: float = 0.5

    def __post_init__(self) -> None:
        _positive("length", self.length)
        _positive("width", self.width)
        _positive("wall_thickness", self.wall_thickness)
        _colour("wall_colour", self.wall_colour)
        _unit_interval("wall_elasticity", self.wall_elasticity)
        _non_negative("wall_friction", self.wall_friction)


@dataclass(frozen=True)
class GoalSpec:
    """A goal: an opening in one end wall with a recess behind it and a goal box in front."""

    side: Side
    """Which end wall: ``left`` (x = -length/2) or ``right`` (x = +length/2)."""
    colour: str
    """The goal's camera colour (the study: the player attacks blue, the defender purple)."""
    mouth_width: float = 1.2
    """Metres, the opening in the end wall."""
    depth: float = 0.4
    """Metres the recess extends behind the goal line."""
    box_depth: float = 0.9
    """Metres the goal box extends into the field from the goal line."""
    box_width: float = 2.2
    """Metres across the goal box (at least the mouth)."""
    net_elasticity: float = 0.05
    """Restitution of the recess walls: a net absorbs the ball instead of bouncing it out."""

    def __post_init__(self) -> None:
        _colour("colour", self.colour)
        _positive("mouth_width", self.mouth_width)
        _positive("depth", self.depth)
        _positive("box_depth", self.box_depth)
        _positive("box_width", self.box_width)
        _unit_interval("net_elasticity", self.net_elasticity)
        if self.box_width < self.mouth_width:
            raise FieldCheckError("box_width", self.box_width,
                                  f"must be >= mouth_width ({self.mouth_width})")


@dataclass(frozen=True)
class StartSpec:
    """A distribution of start poses: uniform over a box, heading uniform over a range.

    With ``face`` set, the heading range is relative to the direction toward that target, so
    ``face = "ball"`` with ``heading = [-0.5, 0.5]`` starts the robot looking at the ball within
    half a radian either way (the study's player start).
    """

    x: tuple[float, float] = (0.0, 0.0)
    """Metres, [low, high]."""
    y: tuple[float, float] = (0.0, 0.0)
    """Metres, [low, high]."""
    heading: tuple[float, float] = (-math.pi, math.pi)
    """Radians, [low, high]; absolute, or relative to ``face``."""
    face: FaceTarget = "none"

    def __post_init__(self) -> None:
        _range("x", self.x)
        _range("y", self.y)
        _range("heading", self.heading)


@dataclass(frozen=True)
class BallSpec:
    """The ball: a disc that rolls, bounces and slows down."""

    radius: float = 0.1
    """Metres."""
    mass: float = 0.3
    """Kilograms."""
    elasticity: float = 0.6
    friction: float = 0.4
    rolling_damping: float = 0.6
    """Per second: the ball's free speed decays as exp(-rolling_damping * t) (rolling
    friction, a per-body damping)."""
    max_speed: float = 4.0
    """Metres per second; faster motion (a hard kick) is capped."""
    colour: str = "red"
    start: StartSpec = dc_field(default_factory=StartSpec)

    def __post_init__(self) -> None:
        _positive("radius", self.radius)
        _positive("mass", self.mass)
        _unit_interval("elasticity", self.elasticity)
        _non_negative("friction", self.friction)
        _non_negative("rolling_damping", self.rolling_damping)
        _positive("max_speed", self.max_speed)
        _colour("colour", self.colour)


@dataclass(frozen=True)
class KickerSpec:
    """A solenoid kicker in the front bumper."""

    enabled: bool = True
    impulse: float = 0.9
    """Newton-seconds given to the ball along the robot's heading."""
    zone_depth: float = 0.12
    """Metres in front of the bumper within which the ball's edge must be for a kick to hit."""
    zone_width: float = 0.3
    """Metres across the kick zone, centred on the heading."""
    cooldown_ticks: int = 5
    """Control ticks after firing before the kicker can fire again."""

    def __post_init__(self) -> None:
        _positive("impulse", self.impulse)
        _positive("zone_depth", self.zone_depth)
        _positive("zone_width", self.zone_width)
        if self.cooldown_ticks < 0:
            raise FieldCheckError("cooldown_ticks", self.cooldown_ticks, "must be >= 0")


@dataclass(frozen=True)
class GripperSpec:
    """Two paddles in front of the robot and a breakbeam across them (Pyrobot's 'inner' beam)."""

    enabled: bool = False
    paddle_length: float = 0.18
    """Metres the paddles reach forward from the bumper."""
    opening: float = 0.26
    """Metres between the paddles' inner faces."""
    paddle_thickness: float = 0.03
    beam_depth: float = 0.08
    """Metres from the bumper to the breakbeam."""

    def __post_init__(self) -> None:
        _positive("paddle_length", self.paddle_length)
        _positive("opening", self.opening)
        _positive("paddle_thickness", self.paddle_thickness)
        _positive("beam_depth", self.beam_depth)
        if self.beam_depth > self.paddle_length:
            raise FieldCheckError("beam_depth", self.beam_depth,
                                  f"must be <= paddle_length ({self.paddle_length})")


@dataclass(frozen=True)
class StallSpec:
    """When a robot counts as stalled: commanded to move but not moving."""

    min_command: float = 0.2
    """A wheel command magnitude (of 1) above which the robot is trying to move."""
    speed_fraction: float = 0.15
    """Stalled when its wheels achieve less than this fraction of the commanded speed."""

    def __post_init__(self) -> None:
        _unit_interval("min_command", self.min_command)
        _unit_interval("speed_fraction", self.speed_fraction)


@dataclass(frozen=True)
class RecoverySpec:
    """The study's hand-coded stuck reflex: after N stalled ticks, back off and turn."""

    enabled: bool = False
    blocked_ticks: int = 10
    """Consecutive stalled control ticks that trigger the reflex."""
    backoff_ticks: int = 5
    """Control ticks of full reverse."""
    turn_ticks: int = 4
    """Control ticks of turning on the spot after backing off."""

    def __post_init__(self) -> None:
        for key in ("blocked_ticks", "backoff_ticks", "turn_ticks"):
            if getattr(self, key) < 1:
                raise FieldCheckError(key, getattr(self, key), "must be >= 1")


@dataclass(frozen=True)
class RobotSpec:
    """A Pioneer-like differential-drive robot."""

    role: Role
    """A role name: ``player``, ``defender``, ``goalie`` (the study's three, with default
    colours; only a goalie has a ``goalie_mode``) or any other name of letters, digits and
    ``_`` (``striker2``), which then needs a ``colour``. Several robots may share a role."""
    attacks: Side
    """The goal this robot tries to score in; the goalie defends the other one. It is also the
    robot's team (:attr:`team`): robots attacking the same goal are teammates."""
    name: str = ""
    """Unique name in the world; defaults to the role."""
    colour: str = ""
    """Camera colour; defaults by role (player green, defender grey, goalie yellow)."""
    length: float = 0.44
    """Metres, front to back."""
    width: float = 0.38
    """Metres, side to side."""
    mass: float = 9.0
    """Kilograms."""
    wheel_base: float = 0.33
    """Metres between the wheels."""
    max_wheel_speed: float = 0.7
    """Metres per second of a wheel at command 1."""
    traction: float = 70.0
    """Newtons: the most force the wheels can push with before slipping."""
    turn_torque: float = 25.0
    """Newton-metres: the most torque the wheels can turn with before slipping."""
    goalie_mode: GoalieMode | None = None
    """For a scripted goalie: which of the study's behaviours it plays (static, track, active)."""
    kicker: KickerSpec = dc_field(default_factory=KickerSpec)
    gripper: GripperSpec = dc_field(default_factory=GripperSpec)
    stall: StallSpec = dc_field(default_factory=StallSpec)
    recovery: RecoverySpec = dc_field(default_factory=RecoverySpec)
    start: StartSpec = dc_field(default_factory=StartSpec)
    sonar: SonarSpec = dc_field(default_factory=SonarSpec)
    """Range sensors (seed 003's sonars, :mod:`neatsoccer.world.sonar`); none by default."""

    def __post_init__(self) -> None:
        if not self.role or not all(c.isalnum() or c == "_" for c in self.role):
            raise FieldCheckError("role", self.role,
                                  "must be a role name of letters, digits and '_'")
        if not self.colour and self.role not in ROLE_COLOURS:
            raise FieldCheckError("role", self.role,
                                  f"must be one of {', '.join(repr(r) for r in ROLES)}, or come "
                                  f"with a colour (only those roles have a default colour)")
        if not self.name:
            object.__setattr__(self, "name", self.role)
        if not self.colour:
            object.__setattr__(self, "colour", ROLE_COLOURS[self.role])
        _colour("colour", self.colour)
        for key in ("length", "width", "mass", "wheel_base", "max_wheel_speed", "traction",
                    "turn_torque"):
            _positive(key, getattr(self, key))
        if self.wheel_base > self.width:
            raise FieldCheckError("wheel_base", self.wheel_base,
                                  f"must be <= the robot's width ({self.width})")
        if self.goalie_mode is not None and self.role != "goalie":
            raise FieldCheckError("goalie_mode", self.goalie_mode,
                                  f"only a goalie has a goalie_mode (role is {self.role!r})")
        if self.gripper.enabled and self.gripper.opening + 2 * self.gripper.paddle_thickness \
                > self.width + 1e-9:
            raise FieldCheckError("gripper.opening", self.gripper.opening,
                                  f"paddles must fit the robot's width ({self.width})")

    @property
    def team(self) -> Team:
        """The robot's team: the side of the goal it attacks."""
        return self.attacks

    @property
    def defends(self) -> Side:
        """The side of the goal its team defends."""
        return "left" if self.attacks == "right" else "right"

    @property
    def radius(self) -> float:
        """Metres from the centre to the farthest corner (paddles included)."""
        reach = self.length / 2 + (self.gripper.paddle_length if self.gripper.enabled else 0.0)
        return math.hypot(reach, self.width / 2)


@dataclass(frozen=True)
class WorldSpec:
    """A whole world: what :func:`neatsoccer.world.load_world` reads from a TOML file."""

    id: str
    """Versioned world id, e.g. ``phase2_v1``; the file is ``worlds/<id>.toml``."""
    description: str = ""
    physics: PhysicsSpec = dc_field(default_factory=PhysicsSpec)
    field: FieldSpec = dc_field(default_factory=FieldSpec)
    goals: tuple[GoalSpec, ...] = ()
    ball: BallSpec = dc_field(default_factory=BallSpec)
    robots: tuple[RobotSpec, ...] = ()

    def __post_init__(self) -> None:
        if not self.id or not all(c.isalnum() or c in "_-." for c in self.id):
            raise FieldCheckError("id", self.id,
                                  "must be a non-empty id of letters, digits, '_', '-', '.'")
        validate_world(self)

    def robot(self, name: str) -> RobotSpec:
        """The robot with this name; KeyError lists the names there are."""
        for robot in self.robots:
            if robot.name == name:
                return robot
        raise KeyError(f"no robot named {name!r} in world {self.id}; "
                       f"robots: {', '.join(r.name for r in self.robots)}")

    def goal(self, side: str) -> GoalSpec:
        """The goal in this end wall; KeyError if there is none."""
        for goal in self.goals:
            if goal.side == side:
                return goal
        raise KeyError(f"world {self.id} has no {side} goal")

    @property
    def goalie_mode(self) -> str:
        """The mode the file names for its scripted goalie; ``active`` if it names none."""
        modes = [r.goalie_mode for r in self.robots if r.role == "goalie" and r.goalie_mode]
        return modes[0] if modes else "active"

    @property
    def robot_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.robots)

    def team(self, side: str) -> tuple[RobotSpec, ...]:
        """The robots of team ``side`` (those attacking the ``side`` goal), in file order."""
        return tuple(r for r in self.robots if r.attacks == side)

    @property
    def teams(self) -> dict[str, tuple[RobotSpec, ...]]:
        """Team name -> its robots in file order, for each team with a robot (left first)."""
        return {side: self.team(side) for side in ("left", "right") if self.team(side)}

    def teammates(self, name: str) -> tuple[RobotSpec, ...]:
        """The other robots of robot ``name``'s team, in file order."""
        me = self.robot(name)
        return tuple(r for r in self.robots if r.attacks == me.attacks and r.name != name)

    def opponents(self, name: str) -> tuple[RobotSpec, ...]:
        """The robots of the other team, in file order."""
        me = self.robot(name)
        return tuple(r for r in self.robots if r.attacks != me.attacks)

    @property
    def is_team_world(self) -> bool:
        """Whether a team has more than one robot besides its goalie (n vs m with n or m > 1,
        not the study's player, defender and goalie)."""
        return any(sum(1 for r in team if r.role != "goalie") > 1
                   for team in self.teams.values())


def validate_world(spec: WorldSpec) -> None:
    """Checks that need the whole world; raises FieldCheckError with a dotted key."""
    fld = spec.field
    half_length, half_width = fld.length / 2, fld.width / 2

    sides = [g.side for g in spec.goals]
    for i, goal in enumerate(spec.goals):
        if sides.index(goal.side) != i:
            raise FieldCheckError(f"goals[{i}].side", goal.side, "a wall has at most one goal")
        if goal.mouth_width >= fld.width:
            raise FieldCheckError(f"goals[{i}].mouth_width", goal.mouth_width,
                                  f"must be narrower than its wall (field.width = {fld.width})")
        if goal.box_width > fld.width:
            raise FieldCheckError(f"goals[{i}].box_width", goal.box_width,
                                  f"must be <= field.width ({fld.width})")
        if goal.box_depth >= half_length:
            raise FieldCheckError(f"goals[{i}].box_depth", goal.box_depth,
                                  f"must be < half the field's length ({half_length})")
        if goal.mouth_width <= 2 * spec.ball.radius:
            raise FieldCheckError(f"goals[{i}].mouth_width", goal.mouth_width,
                                  f"must be wider than the ball ({2 * spec.ball.radius})")

    ball = spec.ball
    step = ball.max_speed * spec.physics.physics_dt
    if step >= ball.radius:
        raise FieldCheckError(
            "ball.max_speed", ball.max_speed,
            f"the ball would move {step:.3g} m per physics step, more than its radius "
            f"({ball.radius}); lower it or physics.physics_dt so it cannot tunnel")

    names: list[str] = []
    colours = {fld.wall_colour: "the walls"}
    _claim_colour(colours, ball.colour, "ball.colour", "the ball")
    for i, goal in enumerate(spec.goals):
        _claim_colour(colours, goal.colour, f"goals[{i}].colour", f"the {goal.side} goal")
    if ball.start.face != "none":
        raise FieldCheckError("ball.start.face", ball.start.face, "the ball faces nothing; "
                              "leave it out or set \"none\"")
    _check_start(ball.start, "ball.start", ball.radius, half_length, half_width)
    for i, robot in enumerate(spec.robots):
        key = f"robots[{i}]"
        if robot.name in names:
            raise FieldCheckError(f"{key}.name", robot.name, "robot names must be unique")
        names.append(robot.name)
        _claim_colour(colours, robot.colour, f"{key}.colour", f"robot {robot.name!r}")
        if 2 * robot.radius >= min(fld.length, fld.width):
            raise FieldCheckError(f"{key}.length", robot.length,
                                  f"the robot ({2 * robot.radius:.3g} m across) does not fit the "
                                  f"field ({fld.length} x {fld.width} m)")
        if robot.attacks not in sides:
            raise FieldCheckError(f"{key}.attacks", robot.attacks,
                                  f"there is no goal there; goals: {', '.join(sides) or 'none'}")
        if robot.start.face in ("attacked_goal", "defended_goal"):
            wanted = robot.attacks if robot.start.face == "attacked_goal" else \
                ("left" if robot.attacks == "right" else "right")
            if wanted not in sides:
                raise FieldCheckError(f"{key}.start.face", robot.start.face,
                                      f"there is no {wanted} goal to face")
    from neatsoccer.world.limits import check_crowding, check_limits  # they read this module

    check_crowding(spec)
    for i, robot in enumerate(spec.robots):
        _check_start(robot.start, f"robots[{i}].start", min(robot.width, robot.length) / 2,
                     half_length, half_width)
    check_limits(spec)


def _claim_colour(colours: dict[str, str], colour: str, key: str, owner: str) -> None:
    if colour in colours:
        raise FieldCheckError(key, colour, f"already the colour of {colours[colour]}; the camera "
                                           "could not tell them apart")
    colours[colour] = owner


def _check_start(start: StartSpec, key: str, margin: float, half_length: float,
                 half_width: float) -> None:
    for axis, limit in (("x", half_length), ("y", half_width)):
        low, high = getattr(start, axis)
        if low - margin < -limit - 1e-9 or high + margin > limit + 1e-9:
            raise FieldCheckError(
                f"{key}.{axis}", [low, high],
                f"start region leaves the field: with a margin of {margin:.3g} m it must lie "
                f"within [{-limit + margin:.3g}, {limit - margin:.3g}]")
