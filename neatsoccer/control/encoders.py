"""Encoders: an Observation becomes a network's input vector.

Encoders are chosen by name in the experiment config and recorded in every saved genome:

- ``paper7``: the study's seven inputs (see :class:`Paper7Encoder`).
- ``blobs``: a richer encoding of the robot's own camera (see :class:`BlobsEncoder`).
- ``blobs_edges``: ``blobs`` plus the left and right edges of the attacked goal's blob.
- ``blobs_edges_motion``: ``blobs_edges`` plus how the ball's and the other robots' blobs moved
  since the robot last looked (see :class:`MotionEncoder`).
- ``blobs_edges_met``: ``blobs_edges``, then whether the robot has seen its rival (the
  defender, for the player) yet this trial, and each ``blobs_edges`` input again times that
  (see :class:`MetEncoder`), so a network without hidden nodes can play one way before it
  meets the rival and another after.
- ``blobs_edges_sonar``: ``blobs_edges`` plus one input per sonar beam (see
  :class:`SonarEncoder`), for robots whose world file gives them sonars.
- ``blobs_aim``: ``blobs`` with the edges of the attacked goal's and the goalie's blobs, then
  where in the image to shoot: the middle of the wider gap the goalie leaves in the goal, and
  how far that lies from the ball (see :class:`AimEncoder`).
- ``blobs_aim_met``: ``blobs_aim`` with ``blobs_edges_met``'s latch and copies.

``blobs_edges_motion``, ``blobs_edges_met`` and ``blobs_aim_met`` keep state within a trial.

An encoder is bound to a world and a robot (it needs the colours of the ball, the goals and the
other robots); ``make_encoder(name, spec, robot)`` does that.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

from neatsoccer.control.protocol import Observation
from neatsoccer.errors import NeatsoccerError
from neatsoccer.world.colours import ROLE_COLOURS, ROLES
from neatsoccer.world.spec import WorldSpec

CAMERA_THIRD = 1.0 / 3.0
"""A blob whose centre x lies beyond +-1/3 of the half-width is 'left' or 'right' of the image;
within, 'middle' (the image split in three equal columns)."""


class Encoder(Protocol):
    name: str
    input_names: tuple[str, ...]

    def encode(self, observation: Observation) -> list[float]:
        """The network inputs for this observation, in ``input_names`` order."""

    def reset(self) -> None:
        """Start a new trial: forget anything kept from earlier observations."""


def closeness(distance: float, scale: float) -> float:
    """A bounded stand-in for the study's "field width / ball distance": ``scale / (scale + d)``.

    The study's ratio grows without bound as the robot reaches the ball. This form keeps its
    meaning (larger when nearer, about ``scale / d`` far away) but lies in (0, 1]: 1 at the
    ball, 1/2 at one field width, so a network input never explodes.
    """
    return scale / (scale + max(0.0, distance))


@dataclass(frozen=True)
class Paper7Encoder:
    """The study's seven inputs (seed 004, section 3), with its ambiguities resolved:

    0. ``goal_seen``: 1 if the goal this robot attacks is seen in its camera, else 0.
    1. ``ball_distance``: the global ball-to-robot distance divided by the field's diagonal, in
       [0, 1] (the study's always-non-zero input).
    2-5. ``ball_left``, ``ball_middle``, ``ball_right``, ``ball_unseen``: exactly one is
       non-zero: where the ball's blob centre lies in the image (thirds of its width), or
       ``ball_unseen`` if no ball blob. The active one carries :func:`closeness` of the global
       ball distance with the field's width as scale (the study's "ratio of the field's width to
       the ball-to-robot distance", bounded).
    6. ``breakbeam``: 1 if the ball breaks the gripper's inner beam, else 0 (always 0 without a
       gripper, as in the study's final setup).
    """

    ball_colour: str
    goal_colour: str
    field_width: float
    field_diagonal: float
    name: str = "paper7"
    input_names: tuple[str, ...] = ("goal_seen", "ball_distance", "ball_left", "ball_middle",
                                    "ball_right", "ball_unseen", "breakbeam")

    def encode(self, observation: Observation) -> list[float]:
        blobs = observation.blobs
        if blobs is None:
            raise ValueError(f"the paper7 encoder needs a camera on {observation.robot!r}")
        me, ball = observation.me, observation.view.ball
        distance = math.hypot(ball.x - me.x, ball.y - me.y)
        near = closeness(distance, self.field_width)
        goal = blobs[self.goal_colour]
        ball_blob = blobs[self.ball_colour]
        position = [0.0, 0.0, 0.0, 0.0]
        if not ball_blob.seen:
            position[3] = near
        elif ball_blob.x < -CAMERA_THIRD:
            position[0] = near
        elif ball_blob.x > CAMERA_THIRD:
            position[2] = near
        else:
            position[1] = near
        return [1.0 if goal.seen else 0.0, min(1.0, distance / self.field_diagonal), *position,
                1.0 if observation.breakbeam else 0.0]

    def reset(self) -> None:
        """Nothing to forget: the inputs depend on the current observation alone."""


@dataclass(frozen=True)
class BlobsEncoder:
    """Three inputs per tracked colour, then the robot's touch senses.

    Tracked, in order: the ball, the goal the robot attacks, the goal it defends, then the
    robot of each other role (player, defender, goalie order; always unseen where the world
    has no such robot, so the layout is the same in every world). For each: ``<what>_x``
    (blob centre, -1 left to +1 right; 0 when unseen), ``<what>_size`` (square root of the
    blob's area fraction, which shrinks roughly as 1/distance), ``<what>_seen`` (0 or 1).
    Then ``breakbeam`` and ``stalled`` (0 or 1).
    Targets named in ``edges`` also give ``<what>_left`` and ``<what>_right`` after their
    three: the blob's bounding-box edges, -1 to +1 like ``x`` (0 when unseen). A goal's
    centre and size do not say where it ends; with its edges and the goalie's ``x`` a
    network can tell which gap beside the goalie is wider and aim into it, as the scripted
    ``striker`` does from the world state. (The goalie does not split the goal's blob: the
    camera sees the goal wall above it.)
    It uses nothing but the robot's own camera and sensors.
    """

    targets: tuple[tuple[str, str], ...]
    """(input-name prefix, colour) pairs."""
    name: str = "blobs"
    edges: tuple[str, ...] = ()
    """Prefixes of the targets that also report their blob's left and right edges."""

    @property
    def input_names(self) -> tuple[str, ...]:
        names: list[str] = []
        for prefix, _ in self.targets:
            parts = ("x", "size", "seen", "left", "right") if prefix in self.edges else (
                "x", "size", "seen")
            names += (f"{prefix}_{part}" for part in parts)
        return (*names, "breakbeam", "stalled")

    def encode(self, observation: Observation) -> list[float]:
        blobs = observation.blobs
        if blobs is None:
            raise ValueError(f"the blobs encoder needs a camera on {observation.robot!r}")
        inputs: list[float] = []
        for prefix, colour in self.targets:
            blob = blobs.get(colour)
            seen = blob is not None and blob.seen
            if seen:
                inputs.extend((blob.x, math.sqrt(blob.area), 1.0))
            else:
                inputs.extend((0.0, 0.0, 0.0))
            if prefix in self.edges:
                # x is the box's centre and width its share of the image's: in x's units the
                # box spans x - width to x + width.
                inputs.extend((blob.x - blob.width, blob.x + blob.width) if seen else (0.0, 0.0))
        inputs.append(1.0 if observation.breakbeam else 0.0)
        inputs.append(1.0 if observation.stalled else 0.0)
        return inputs

    def reset(self) -> None:
        """Nothing to forget: the inputs depend on the current observation alone."""


MOTION_GAIN = 5.0
"""A motion input is this many times the change in blob x (or size) since the last encoded
tick, clipped to [-1, 1]: x spans 2 across the image, so a blob crossing a tenth of the image
between two encoded ticks gives 1."""


class MotionEncoder:
    """A base encoder's inputs, then how some blobs moved since the previous encoded tick (the
    previous tick the controller acted on: every tick, or every k-th with ``act_every`` k):
    ``<what>_dx`` for the ball and each other role's robot (the change in the blob's centre
    x), then ``ball_dsize`` (the change in the ball blob's size, positive as it nears).

    Each is :data:`MOTION_GAIN` times the change, clipped to [-1, 1], and 0 unless the blob is
    seen both now and at the previous encoded tick. The motion is in the image, so the robot's
    own turning moves every blob alike; a blob moving against the others is one moving in the
    world. A feed-forward network sees one frame; these give it a second. The previous
    readings are state: ``reset`` (called by the controller at the start of each trial) forgets
    them, and so does a tick no later than the last one encoded (a new trial), so a trial's
    inputs never depend on the one before. The base inputs come first, in the base's order, so a
    network evolved with the base encoder plays the same with this one when the new inputs
    weigh 0.
    """

    def __init__(self, base: BlobsEncoder, moving: tuple[str, ...],
                 name: str = "blobs_edges_motion") -> None:
        colours = dict(base.targets)
        unknown = [prefix for prefix in moving if prefix not in colours]
        if unknown:
            raise ValueError(f"motion of unknown targets {unknown}; targets: {', '.join(colours)}")
        self.base = base
        self.name = name
        self.moving = moving
        self._colours = tuple(colours[prefix] for prefix in moving)
        self._ball_colour = colours["ball"]
        self.input_names = (*base.input_names, *(f"{prefix}_dx" for prefix in moving),
                            "ball_dsize")
        self.reset()

    def reset(self) -> None:
        """Forget the previous readings (a new trial)."""
        self._last_tick = -1
        self._last_x: list[float | None] = [None] * len(self._colours)
        self._last_size: float | None = None

    def encode(self, observation: Observation) -> list[float]:
        """The base encoder's inputs, then the motion inputs, in ``input_names`` order."""
        inputs = self.base.encode(observation)
        if observation.tick <= self._last_tick:
            self.reset()
        self._last_tick = observation.tick
        blobs = observation.blobs
        for k, colour in enumerate(self._colours):
            blob = blobs.get(colour)
            x = blob.x if blob is not None and blob.seen else None
            last, self._last_x[k] = self._last_x[k], x
            inputs.append(_motion(x, last))
        ball = blobs.get(self._ball_colour)
        size = math.sqrt(ball.area) if ball is not None and ball.seen else None
        last_size, self._last_size = self._last_size, size
        inputs.append(_motion(size, last_size))
        return inputs

    def __repr__(self) -> str:
        return f"MotionEncoder({self.name!r}, moving={self.moving!r})"


MET_SUFFIX = "_met"


class MetEncoder:
    """A base encoder's inputs, then ``<rival>_met``: 0 until the first encoded tick at which
    the rival's blob is seen this trial, 1 from then on; then each base input times it
    (``<name>_met``, in the base's order). The rival is the defender for the player, the
    player for every other role (a world without that robot never shows it: the inputs after
    the base stay 0).

    It makes context a network without hidden nodes can use: a link from ``<rival>_met``
    moves a node's bias once the rival has been seen, and the links from the ``_met`` copies
    add a second set of weights that count only from then on. So one network can play one way
    in trials without a defender and another with one (the retired ``switched`` tool built
    one from two networks; see docs/experiments.md). The latch is state: ``reset`` (called by the
    controller at the start of each trial) clears it, and so does a tick no later than the
    last one encoded (a new trial). The base inputs come first, so a network evolved with the
    base encoder plays the same with this one when the new inputs weigh 0.
    """

    def __init__(self, base: BlobsEncoder | AimEncoder, rival: str,
                 name: str = "blobs_edges_met") -> None:
        prefixes = [prefix for prefix, _ in base.targets]
        if rival not in prefixes:
            raise ValueError(f"rival {rival!r} is not a target; targets: {', '.join(prefixes)}")
        self.base = base
        self.name = name
        self.rival = rival
        self.seen_input = base.input_names.index(f"{rival}_seen")
        """Where the rival's ``_seen`` input lies among the base inputs."""
        self.input_names = (*base.input_names, f"{rival}{MET_SUFFIX}",
                            *(f"{input_name}{MET_SUFFIX}" for input_name in base.input_names))
        self.reset()

    def reset(self) -> None:
        """Forget the rival (a new trial)."""
        self.met = False
        self.last_tick = -1

    def encode(self, observation: Observation) -> list[float]:
        """The base encoder's inputs, the latch, then the base inputs times the latch."""
        inputs = self.base.encode(observation)
        self.start_tick(observation.tick)
        if inputs[self.seen_input] != 0.0:
            self.met = True
        met = 1.0 if self.met else 0.0
        return [*inputs, met, *(value * met for value in inputs)]

    def start_tick(self, tick: int) -> None:
        """Note the tick being encoded: one no later than the last starts a new trial."""
        if tick <= self.last_tick:
            self.reset()
        self.last_tick = tick

    def __repr__(self) -> str:
        return f"MetEncoder({self.name!r}, rival={self.rival!r})"


def aim_x(goal_left: float, goal_right: float, keeper_seen: bool, keeper_left: float,
          keeper_right: float) -> float:
    """The middle of the wider gap a keeper's blob leaves in a goal's (image x, -1 to +1): the
    goal's middle where the keeper is unseen; the left gap on a tie. The compiled twin
    (:func:`neatsoccer.control.compiled._aim`) does the same float operations."""
    if not keeper_seen:
        return 0.5 * (goal_left + goal_right)
    inner_left = keeper_left if keeper_left < goal_right else goal_right
    inner_right = keeper_right if keeper_right > goal_left else goal_left
    if inner_left - goal_left >= goal_right - inner_right:
        return 0.5 * (goal_left + inner_left)
    return 0.5 * (inner_right + goal_right)


class AimEncoder:
    """A blobs encoder's inputs (with the goal's and the goalie's edges), then ``aim_x``, where
    in the image to shoot: the middle of the wider gap the goalie's blob leaves in the attacked
    goal's (the goal's middle with no goalie in view; 0 with no goal in view), and
    ``aim_offset``, ``aim_x`` less the ball's x (0 unless both are seen).

    With the robot behind the ball on the line to the gap, the ball and the aim point share an
    image column, so ``aim_offset`` is 0; its sign says to which side of the ball the robot
    must move. The scripted ``striker`` aims into the wider gap from the world state; this is
    the same choice made from the robot's own camera, a feature a network can follow without
    first learning to compare four edges. No state: the inputs depend on this tick alone.
    """

    def __init__(self, base: BlobsEncoder, goal: str = "goal", keeper: str = "goalie",
                 name: str = "blobs_aim") -> None:
        names = base.input_names
        for prefix in (goal, keeper):
            if prefix not in base.edges:
                raise ValueError(f"the aim encoder needs the edges of {prefix!r}")
        if base.targets[0][0] != "ball":
            raise ValueError("the aim encoder needs the ball as the first target")
        self.base = base
        self.name = name
        self.goal_seen = names.index(f"{goal}_seen")
        """Where the goal's ``_seen`` input lies; its ``_left`` and ``_right`` follow it."""
        self.keeper_seen = names.index(f"{keeper}_seen")
        self.input_names = (*names, "aim_x", "aim_offset")

    @property
    def targets(self) -> tuple[tuple[str, str], ...]:
        """The base's targets (what :class:`MetEncoder` checks its rival against)."""
        return self.base.targets

    def encode(self, observation: Observation) -> list[float]:
        """The base inputs, then ``aim_x`` and ``aim_offset``."""
        inputs = self.base.encode(observation)
        return [*inputs, *aim_inputs(inputs, self.goal_seen, self.keeper_seen)]

    def reset(self) -> None:
        """Nothing to forget: the inputs depend on the current observation alone."""

    def __repr__(self) -> str:
        return f"AimEncoder({self.name!r})"


def aim_inputs(inputs: Sequence[float], goal_seen: int, keeper_seen: int) -> tuple[float, float]:
    """``aim_x`` and ``aim_offset`` from a blobs encoder's inputs (the ball's first: x, size,
    seen), the goal's and the keeper's ``_seen`` slots each followed by ``_left``, ``_right``."""
    if inputs[goal_seen] == 0.0:
        return 0.0, 0.0
    aim = aim_x(inputs[goal_seen + 1], inputs[goal_seen + 2], inputs[keeper_seen] != 0.0,
                inputs[keeper_seen + 1], inputs[keeper_seen + 2])
    return aim, (aim - inputs[0] if inputs[2] != 0.0 else 0.0)


@dataclass(frozen=True)
class SonarEncoder:
    """Another encoder's inputs, then one per sonar beam: ``sonar_<degrees>`` = 1 - reading /
    range, 0 when the beam meets nothing within range, 1 when the robot touches what it meets
    (:mod:`neatsoccer.world.sonar`; the ball is never seen). Bound to a robot with beams."""

    base: Encoder
    beams: tuple[float, ...]
    range: float
    name: str = "blobs_edges_sonar"

    @property
    def input_names(self) -> tuple[str, ...]:
        return (*self.base.input_names, *(f"sonar_{beam:g}" for beam in self.beams))

    def encode(self, observation: Observation) -> list[float]:
        sonar = observation.sonar
        if sonar is None or len(sonar) != len(self.beams):
            raise ValueError(f"the {self.name} encoder needs {len(self.beams)} sonar readings "
                             f"for {observation.robot!r}, got {sonar!r}")
        return [*self.base.encode(observation), *(1.0 - r / self.range for r in sonar)]

    def reset(self) -> None:
        self.base.reset()


def _blobs_edges_sonar(spec: WorldSpec, robot: str) -> SonarEncoder:
    sonar = spec.robot(robot).sonar
    if not sonar.enabled:
        raise NeatsoccerError(f"encoder 'blobs_edges_sonar': robot {robot!r} of world "
                              f"{spec.id} has no sonar beams (give it sonar = {{ beams = [...] "
                              f"}} in the world file)")
    return SonarEncoder(_blobs_edges(spec, robot), sonar.beams, sonar.range)


def _motion(now: float | None, before: float | None) -> float:
    """:data:`MOTION_GAIN` times ``now - before``, clipped to [-1, 1]; 0 if either is None
    (the blob unseen)."""
    if now is None or before is None:
        return 0.0
    change = MOTION_GAIN * (now - before)
    return -1.0 if change < -1.0 else 1.0 if change > 1.0 else change


def _paper7(spec: WorldSpec, robot: str) -> Paper7Encoder:
    me = spec.robot(robot)
    return Paper7Encoder(
        ball_colour=spec.ball.colour,
        goal_colour=spec.goal(me.attacks).colour,
        field_width=spec.field.width,
        field_diagonal=math.hypot(spec.field.length, spec.field.width),
    )


def _blobs(spec: WorldSpec, robot: str) -> BlobsEncoder:
    # The layout depends only on the robot's role, never on which robots a world has: a slot
    # per other role (in ROLES order), unseen where that robot is absent. So a genome evolved
    # in phase 2 plays phase 1 and back.
    me = spec.robot(robot)
    defended = "left" if me.attacks == "right" else "right"
    own_goal = next((g.colour for g in spec.goals if g.side == defended), None)
    targets: list[tuple[str, str]] = [("ball", spec.ball.colour),
                                      ("goal", spec.goal(me.attacks).colour),
                                      ("own_goal", own_goal or "")]
    targets.extend((role, role_colour(spec, robot, role)) for role in ROLES if role != me.role)
    return BlobsEncoder(targets=tuple(targets))


STUDY_TEAMMATES = frozenset({("defender", "goalie"), ("goalie", "defender")})
"""(own role, other role) pairs that were teammates in the study: the defender and the goalie.
Every other pair of the three roles were opponents."""


def role_colour(spec: WorldSpec, robot: str, role: str) -> str:
    """The colour an encoder of ``robot`` tracks as "the ``role``": that of the first robot of
    that role on the team the study had it on (the defender's and the goalie's each other's
    teammates, every other pair opponents; for another role than the three, opponents), else
    the first on the other team, else the role's default colour (a slot no robot of the world
    fills, always unseen).

    In the study's worlds each role has one robot, so this is simply that robot's colour. In a
    team world each input keeps its meaning: a player genome sees the other team's defender
    and goalie, a defender genome the other team's player and its own goalie, whatever
    teammates the world adds."""
    me = spec.robot(robot)
    others = [r for r in spec.robots if r.role == role and r.name != robot]
    own = [r for r in others if r.attacks == me.attacks]
    theirs = [r for r in others if r.attacks != me.attacks]
    first, second = (own, theirs) if (me.role, role) in STUDY_TEAMMATES else (theirs, own)
    found = (first or second or [None])[0]
    return found.colour if found is not None else ROLE_COLOURS[role]


def _blobs_edges(spec: WorldSpec, robot: str) -> BlobsEncoder:
    return BlobsEncoder(targets=_blobs(spec, robot).targets, name="blobs_edges",
                        edges=("goal",))


def _blobs_aim(spec: WorldSpec, robot: str) -> AimEncoder:
    return AimEncoder(BlobsEncoder(targets=_blobs(spec, robot).targets, name="blobs_aim",
                                   edges=("goal", "goalie")))


def _blobs_aim_met(spec: WorldSpec, robot: str) -> MetEncoder:
    me = spec.robot(robot).role
    return MetEncoder(_blobs_aim(spec, robot), "defender" if me == "player" else "player",
                      name="blobs_aim_met")


def _blobs_edges_motion(spec: WorldSpec, robot: str) -> MotionEncoder:
    base = _blobs_edges(spec, robot)
    me = spec.robot(robot).role
    return MotionEncoder(base, ("ball", *(role for role in ROLES if role != me)))


def _blobs_edges_met(spec: WorldSpec, robot: str) -> MetEncoder:
    me = spec.robot(robot).role
    return MetEncoder(_blobs_edges(spec, robot), "defender" if me == "player" else "player")


ENCODERS: dict[str, Callable[[WorldSpec, str], Encoder]] = {
    "paper7": _paper7, "blobs": _blobs, "blobs_edges": _blobs_edges,
    "blobs_edges_motion": _blobs_edges_motion, "blobs_edges_met": _blobs_edges_met,
    "blobs_edges_sonar": _blobs_edges_sonar, "blobs_aim": _blobs_aim,
    "blobs_aim_met": _blobs_aim_met}


def encoder_names() -> Sequence[str]:
    return tuple(ENCODERS)


def make_encoder(name: str, spec: WorldSpec, robot: str) -> Encoder:
    """The named encoder bound to this world and robot; an unknown name lists the valid ones."""
    try:
        factory = ENCODERS[name]
    except KeyError:
        raise NeatsoccerError(f"unknown encoder {name!r}; valid encoders: "
                              f"{', '.join(ENCODERS)}") from None
    return factory(spec, robot)
