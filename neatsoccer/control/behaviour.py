"""Seed 003's behaviour-based soccer player, the "Spirit of Bolivia" (Werger 1999), and a goalie.

The fielder is the paper's Fig. 5 system: **Safety** (section 4.1) sets the forward speed from
the sonars, **Patrol** (4.2) a fixed rotation when the ball is not seen, and the **Orienter**
(4.3.2, Table 1) picks one of three ball-manipulation basis behaviours, **Orbit-CW**,
**Orbit-CCW** and **Kick-Ahead** (4.3.1), each a lookup table from the ball's cell in a 5 x 5
grid over the image to a rotation (4.3.4). The ball's blob has **perceptual decay** (2.3,
4.3.3): its last sighting persists, undistinguished from a real one, for ``decay_ticks``.

Team play (section 5.1) adds **Disperse**: a turn away from anything close beside the robot on
its side sonars, summed with every other rotation. Safety reads the forward beams, Disperse
the side ones. Where ``bolivia`` plays a robot with field teammates it plays the paper's team
lineup (:mod:`neatsoccer.control.behaviour_team`), which also gives each fielder the
Pioneer's sonar ring (:data:`PIONEER_SONAR`) where the world file mounts none.

It is driven by the robot's own senses: camera blobs, sonar ranges and its heading (the
paper's dead reckoning, exact here). From the global view it reads only fixed facts: which
colour is the ball and which goal colour is whose. Rotation and translation are decoupled, as in
the paper: wheel commands are ``forward - turn`` and ``forward + turn``, scaled into [-1, 1];
a positive turn is counter-clockwise (to the robot's left).

Where the paper gives no number (its Fig. 6 tables are drawn as arrows, not printed), the
values here are ours, chosen by the rules the text states; each is a named constant.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np

from neatsoccer.control.protocol import BlobReading, Observation
from neatsoccer.control.steering import wrap_angle
from neatsoccer.world.sonar import SonarSpec, read_sonar
from neatsoccer.world.state import Action

Behaviour = Literal["orbit_cw", "orbit_ccw", "kick_ahead"]
Heading = Literal["north", "east", "west"]

ORIENTER_TABLE: tuple[tuple[int | None, int | None, int | None, int | None, Heading | None,
                            Behaviour], ...] = (
    # ball left of goal, ball right of goal, ball left of my goal, ball right of my goal,
    # heading -> behaviour; None is the table's "?" (any value).
    (0, 1, None, None, None, "orbit_ccw"),
    (1, 0, None, None, None, "orbit_cw"),
    (1, 1, None, None, None, "kick_ahead"),
    (0, 0, 0, 1, None, "orbit_cw"),
    (0, 0, 1, None, None, "orbit_ccw"),
    (0, 0, 0, 0, "west", "orbit_cw"),
    (0, 0, 0, 0, "east", "orbit_ccw"),
    (0, 0, 0, 0, "north", "kick_ahead"),
)
"""Werger's Table 1, "a reactive policy for the Orienter behavior", row by row; the first row
that matches wins. "Ball left of goal" is 1 when part of the ball's bounding box lies left of
the opponent goal's right edge, "ball right of goal" when part lies right of its left edge:
(1, 0) is the text's "B is left of OG", (0, 1) "right of", (1, 1) "B overlaps OG", and an
unseen goal gives (0, 0). The same for the robot's own goal. "North" is toward the opponent's
goal; the heading is north within 60 degrees of it (section 4.3.7's tolerance), else east (to
north's right) or west."""

NORTH_TOLERANCE = math.radians(60)
"""Radians either side of north that count as facing north (section 4.3.7: "+/-60 degrees")."""

GRID = 5
"""The visual field's grid, GRID x GRID cells (section 4.3.4)."""

_FAR = (0.8, 0.4, 0.1, -0.4, -0.8)
ORBIT_CW_TABLE: tuple[tuple[float, ...], ...] = (
    _FAR, _FAR, _FAR,
    (0.8, 0.6, 0.4, 0.0, -0.8),
    (0.8, 0.8, 0.7, 0.5, -1.0),
)
"""Orbit-CW: rotation per cell, rows from the image's top to its bottom (far to near), columns
left to right. Far, it approaches the ball, centring it with a little left bias; near, it
turns away to its left so that the ball leaves the image at the right edge, whose cells turn
back hard toward it: the "tacking" of section 4.3.4, which circles the ball clockwise with the
ball on the robot's right. Every edge cell steers back toward the ball (the built-in
recovery)."""

ORBIT_CCW_TABLE: tuple[tuple[float, ...], ...] = tuple(
    tuple(-value for value in reversed(row)) for row in ORBIT_CW_TABLE)
"""Orbit-CCW: Orbit-CW mirrored left to right ("they differ only in direction")."""

_AHEAD = (0.6, 0.25, 0.0, -0.25, -0.6)
KICK_AHEAD_TABLE: tuple[tuple[float, ...], ...] = (
    _AHEAD, _AHEAD, _AHEAD, _AHEAD,
    (-1.0, 0.2, 0.0, -0.2, 1.0),
)
"""Kick-Ahead: small corrections that keep the ball centred while Safety drives it forward; in
the two lower corners, where the ball is just beside the robot, a very fast rotation *away*
from it (section 4.3.6's "rear-end kick")."""

BASIS_TABLES: Mapping[Behaviour, tuple[tuple[float, ...], ...]] = {
    "orbit_cw": ORBIT_CW_TABLE, "orbit_ccw": ORBIT_CCW_TABLE, "kick_ahead": KICK_AHEAD_TABLE}


@dataclass(frozen=True)
class Box:
    """A blob's bounding box in image coordinates ([-1, 1], x right, y down)."""

    left: float
    right: float
    top: float
    bottom: float

    @classmethod
    def of(cls, blob: BlobReading) -> Box:
        # width and height are fractions of the image, whose coordinates span 2.
        return cls(blob.x - blob.width, blob.x + blob.width, blob.y - blob.height,
                   blob.y + blob.height)


def heading_class(heading: float, north: float) -> Heading:
    """North, east or west (see :data:`ORIENTER_TABLE`) for a heading and north, radians."""
    off = wrap_angle(heading - north)
    if abs(off) <= NORTH_TOLERANCE:
        return "north"
    return "east" if off < 0 else "west"


def sides_of(ball: Box, goal: Box | None) -> tuple[int, int]:
    """Table 1's (ball left of goal, ball right of goal) flags; (0, 0) for an unseen goal."""
    if goal is None:
        return 0, 0
    return int(ball.left < goal.right), int(ball.right > goal.left)


def orient(ball: Box, goal: Box | None, my_goal: Box | None, heading: Heading) -> Behaviour:
    """The Orienter (section 4.3.2): the first row of :data:`ORIENTER_TABLE` that matches."""
    flags = (*sides_of(ball, goal), *sides_of(ball, my_goal), heading)
    for *pattern, behaviour in ORIENTER_TABLE:
        if all(want is None or want == have for want, have in zip(pattern, flags, strict=True)):
            return behaviour
    raise AssertionError(f"Table 1 has no row for {flags}")  # it covers every case


def grid_cell(x: float, y: float) -> tuple[int, int]:
    """(row, column) of an image point in the GRID x GRID grid; row 0 is the top."""
    def index(v: float) -> int:
        return min(GRID - 1, max(0, int((v + 1.0) / 2.0 * GRID)))
    return index(y), index(x)


PIONEER_SONAR = SonarSpec(beams=(90.0, 30.0, 15.0, 0.0, -15.0, -30.0, -90.0), range=3.0)
"""The Pioneer's sonar ring (section 3.1: "five forward- and two side-facing sonars"), raised
above the ball (4.1): the ring a seed-003 fielder carries where its world file mounts none
(:mod:`neatsoccer.control.behaviour_team`). The forward beams' 15-degree steps are ours; the
paper gives their number, not their angles. Noise-free: it draws nothing."""

SIDE_BEAM = 75.0
"""Degrees off the heading from which a beam counts as a side beam (Disperse's, section 5.1);
nearer the heading, a forward beam (Safety's, section 4.1)."""


def split_beams(beams: tuple[float, ...] | None, readings: tuple[float, ...]
                ) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """(forward readings, left-side readings, right-side readings) of a sonar's ``readings``
    taken along ``beams`` (degrees, counter-clockwise positive); without ``beams`` every
    reading is a forward one."""
    if beams is None or len(beams) != len(readings):
        return tuple(readings), (), ()
    forward = tuple(r for b, r in zip(beams, readings, strict=True) if abs(b) < SIDE_BEAM)
    left = tuple(r for b, r in zip(beams, readings, strict=True) if b >= SIDE_BEAM)
    right = tuple(r for b, r in zip(beams, readings, strict=True) if b <= -SIDE_BEAM)
    return forward, left, right


def disperse_turn(left: tuple[float, ...], right: tuple[float, ...], disperse_range: float,
                  gain: float) -> float:
    """Disperse (section 5.1, after Mataric): "when the robots sense something close to their
    sides through sonar, they move away from it a little bit". A rotation away from each side
    whose nearest reading is within ``disperse_range`` metres, ``gain`` (a fraction of full
    rotation) at contact and falling linearly to 0 at the range; + is counter-clockwise."""
    def push(readings: tuple[float, ...]) -> float:
        if not readings or disperse_range <= 0:
            return 0.0
        return gain * max(0.0, 1.0 - min(readings) / disperse_range)
    return push(right) - push(left)


def safety_speed(sonar: tuple[float, ...] | None, full_speed_range: float,
                 blind_speed: float) -> float:
    """Safety (section 4.1): forward speed, a fraction of full, proportional to the nearest
    sonar reading and full at ``full_speed_range`` metres or more. Without sonar readings,
    ``blind_speed``."""
    if not sonar:
        return blind_speed
    return max(0.0, min(1.0, min(sonar) / full_speed_range))


def wheels(forward: float, turn: float, kick: bool = False) -> Action:
    """Decoupled translation and rotation as wheel commands in [-1, 1]."""
    left, right = forward - turn, forward + turn
    scale = max(1.0, abs(left), abs(right))
    return Action(left / scale, right / scale, kick)


class Afterimage:
    """Perceptual decay of one blob (sections 2.3 and 4.3.3): the last sighting persists,
    unchanged, for ``ticks`` control ticks after the blob is lost."""

    def __init__(self, ticks: int) -> None:
        if ticks < 0:
            raise ValueError(f"decay ticks = {ticks}: must be >= 0")
        self.ticks = ticks
        self.reset()

    def reset(self) -> None:
        self._last: BlobReading | None = None
        self._tick = -1

    def see(self, blob: BlobReading | None, tick: int) -> BlobReading | None:
        """The blob as perceived at control tick ``tick``: itself if seen, else its afterimage
        while it lasts, else None."""
        if blob is not None and blob.seen:
            self._last, self._tick = blob, tick
            return blob
        if self._last is not None and tick - self._tick <= self.ticks:
            return self._last
        return None


class _Senses:
    """What a seed-003 controller looks through: the trial's camera blobs, or, for a robot the
    trial gives no camera (a goalie in ``neatsoccer trial``), its own default analytic camera,
    noise-free."""

    def __init__(self) -> None:
        self._camera = None

    def blobs(self, observation: Observation) -> Mapping[str, BlobReading]:
        if observation.blobs is not None:
            return observation.blobs
        if self._camera is None or self._camera.robot != observation.robot:
            from neatsoccer.vision.camera import Camera
            from neatsoccer.vision.spec import CameraSpec

            self._camera = Camera(CameraSpec(), observation.robot)
        return self._camera.observe(observation.view, None)


def _seen(blobs: Mapping[str, BlobReading], colour: str) -> BlobReading | None:
    blob = blobs.get(colour)
    return blob if blob is not None and blob.seen else None


class Bolivia:
    """Seed 003's fielder (Werger, sections 4.1-4.3, Fig. 5), for a player or a defender: it
    attacks whichever goal its robot attacks.

    ``patrol_turn``: Patrol's rotation (a fraction of full; its sign is the direction, + is
    counter-clockwise), raised ``territory_gain`` times while the robot's own goal is "within
    range", its blob's top edge above image row ``home_top``, or the opponent's goal, above
    ``away_top`` (section 4.2's two territory parameters; with the default camera the top edge
    of a goal d metres away is at about -0.6 / d, so -0.15 is about 4 m and -0.6 about 1 m).
    The defaults are the paper's offensive setting, a large own-goal range and a small
    opponent-goal one, so that it patrols the opponent's half; :func:`home_player` swaps them.
    ``decay_ticks``:
    control ticks of the ball's afterimage ("a few seconds" in the paper; 20 is 2 s).
    ``full_speed_range``: metres of sonar clearance at which Safety allows full speed.
    ``blind_speed``: Safety's forward speed for a robot without sonar (the shipped phase
    worlds give none; ``phase2_wall_sonar_v1`` does): it then drives at this constant speed and
    relies on the world's stall reflex where it has one, a documented degradation.
    ``kick``: fire the kicker in Kick-Ahead when the ball sits in the bottom row's middle
    cells (our robots have a solenoid kicker; the paper's had only the rear-end kick).
    ``beams``: the degrees of the world's sonar beams for this robot (None: all forward), so
    that Safety reads the forward beams and Disperse the side ones (:data:`SIDE_BEAM`).
    ``carry_sonar``: a sonar ring the robot carries where its world file mounts none (the
    team lineup's :data:`PIONEER_SONAR`; None, the default: none, and Safety is blind); its
    readings come from :func:`neatsoccer.world.sonar.read_sonar` on the robot's own pose, as
    the trial computes a mounted sonar's.
    ``disperse_range``, ``disperse_gain``: Disperse (section 5.1, :func:`disperse_turn`),
    summed with every other rotation; it acts only through side beams, so not at all without
    them.
    """

    def __init__(self, patrol_turn: float = 0.4, territory_gain: float = 2.0,
                 home_top: float = -0.15, away_top: float = -0.6, decay_ticks: int = 20,
                 full_speed_range: float = 1.0, blind_speed: float = 0.6,
                 kick: bool = True, name: str = "bolivia",
                 beams: tuple[float, ...] | None = None, carry_sonar: SonarSpec | None = None,
                 disperse_range: float = 0.5, disperse_gain: float = 0.3) -> None:
        if not -1.0 <= patrol_turn <= 1.0:
            raise ValueError(f"patrol_turn = {patrol_turn}: must be in [-1, 1]")
        if not full_speed_range > 0:
            raise ValueError(f"full_speed_range = {full_speed_range}: must be > 0")
        if not disperse_range >= 0:
            raise ValueError(f"disperse_range = {disperse_range}: must be >= 0 metres")
        self.beams = None if beams is None else tuple(float(b) for b in beams)
        self.carry_sonar = carry_sonar
        self.disperse_range = disperse_range
        self.disperse_gain = disperse_gain
        self.patrol_turn = patrol_turn
        self.territory_gain = territory_gain
        self.home_top = home_top
        self.away_top = away_top
        self.full_speed_range = full_speed_range
        self.blind_speed = blind_speed
        self.kick = kick
        self.name = name
        self.ball = Afterimage(decay_ticks)
        self._senses = _Senses()
        self.behaviour: Behaviour | Literal["patrol"] = "patrol"
        """What drove the rotation at the last tick (for tests and replays)."""

    def reset(self, rng: np.random.Generator) -> None:
        self.ball.reset()
        self.behaviour = "patrol"

    def act(self, observation: Observation) -> Action:
        me, view = observation.me, observation.view
        blobs = self._senses.blobs(observation)
        goal = _seen(blobs, view.geometry.goal(me.attacks).colour)
        my_goal = _seen(blobs, view.geometry.goal(me.defends).colour)
        ball = self.ball.see(blobs.get(view.ball.colour), observation.tick)
        ahead, left, right = self.ranges(observation)
        forward = safety_speed(ahead or None, self.full_speed_range, self.blind_speed)
        disperse = disperse_turn(left, right, self.disperse_range, self.disperse_gain)
        if ball is None:
            self.behaviour = "patrol"
            return wheels(forward, self.patrol(goal, my_goal) + disperse)
        north = math.pi if me.attacks == "left" else 0.0
        box = Box.of(ball)
        self.behaviour = orient(box, goal and Box.of(goal), my_goal and Box.of(my_goal),
                                heading_class(me.heading, north))
        row, column = grid_cell(ball.x, ball.y)
        kick = (self.kick and me.kick_ready and self.behaviour == "kick_ahead"
                and row == GRID - 1 and 0 < column < GRID - 1)
        return wheels(forward, BASIS_TABLES[self.behaviour][row][column] + disperse, kick)

    def ranges(self, observation: Observation
               ) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """(forward, left-side, right-side) sonar readings, metres: the world's sonar if it
        mounts one, else the carried ring's, else none."""
        if observation.sonar is not None:
            return split_beams(self.beams, observation.sonar)
        if self.carry_sonar is not None:
            return split_beams(self.carry_sonar.beams,
                               read_sonar(observation.view, observation.robot,
                                          self.carry_sonar))
        return (), (), ()

    def patrol(self, goal: BlobReading | None, my_goal: BlobReading | None) -> float:
        """Patrol's rotation (section 4.2): fixed, faster near either goal."""
        near = (my_goal is not None and Box.of(my_goal).top < self.home_top) or \
               (goal is not None and Box.of(goal).top < self.away_top)
        return self.patrol_turn * (self.territory_gain if near else 1.0)

    def __repr__(self) -> str:
        return self.name


HOME_TERRITORY = {"home_top": -0.6, "away_top": -0.15}
"""Patrol's territory ranges swapped (section 4.2: "in the reverse case, the player will
remain near home")."""


def home_player(**settings: object) -> Bolivia:
    """The fielder with the territory parameters swapped (:data:`HOME_TERRITORY`): a defensive
    profile, ``bolivia:home``. ``settings``: other :class:`Bolivia` parameters."""
    return Bolivia(**{**HOME_TERRITORY, "name": "bolivia:home", **settings})  # type: ignore[arg-type]


class BoliviaGoalie:
    """A simple goalie in seed 003's style: the paper's own goalie is only cited ([48, 49]:
    "much simpler though very effective and guided by the same principles"), so this one is
    our minimal reading of those principles, stateless but for the ball's afterimage.

    Seeing the ball (or its afterimage), it turns to centre it (Kick-Ahead's corrections) and
    stands; once the ball is in the image's bottom ``strike_rows`` rows (near, about 1 m with
    the default camera) it drives through it, which clears it, kicking when it is centred.
    Not seeing the ball, it heads home when its own goal's blob looks far (top edge below
    ``home_top``) and otherwise rotates in place to look for the ball. Safety (its sonars, if
    any) scales every forward motion.
    """

    def __init__(self, scan_turn: float = 0.5, strike_rows: int = 2, home_top: float = -0.45,
                 decay_ticks: int = 20, full_speed_range: float = 1.0) -> None:
        if not 1 <= strike_rows <= GRID:
            raise ValueError(f"strike_rows = {strike_rows}: must be 1 to {GRID}")
        self.scan_turn = scan_turn
        self.strike_rows = strike_rows
        self.home_top = home_top
        self.full_speed_range = full_speed_range
        self.ball = Afterimage(decay_ticks)
        self._senses = _Senses()

    def reset(self, rng: np.random.Generator) -> None:
        self.ball.reset()

    def act(self, observation: Observation) -> Action:
        me, view = observation.me, observation.view
        blobs = self._senses.blobs(observation)
        safety = safety_speed(observation.sonar, self.full_speed_range, 1.0)
        ball = self.ball.see(blobs.get(view.ball.colour), observation.tick)
        if ball is not None:
            row, column = grid_cell(ball.x, ball.y)
            turn = KICK_AHEAD_TABLE[0][column]
            if row >= GRID - self.strike_rows:
                return wheels(safety, turn, me.kick_ready and column == GRID // 2)
            return wheels(0.0, turn)
        home = _seen(blobs, view.geometry.goal(me.defends).colour)
        if home is not None and Box.of(home).top > self.home_top:
            return wheels(0.7 * safety, -0.6 * home.x)
        return wheels(0.0, self.scan_turn)

    def __repr__(self) -> str:
        return "bolivia:goalie"
