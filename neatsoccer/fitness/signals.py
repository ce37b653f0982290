"""Per-tick signals read off a Trace: what the robot saw, who has the ball, who made progress.

Every function here is vectorised over the trial and documents its time axis:

- **observation rows** (length ``T``): row ``t`` is what the robot saw or sensed when it chose
  action ``t`` (camera blobs row ``t``, breakbeam state ``t``);
- **progress rows** (length ``T``): row ``t`` compares state ``t + 1`` (after tick ``t``) with
  state ``t``;
- **state rows** (length ``T + 1``): state ``s``, 0 the start.
"""

from __future__ import annotations

import numpy as np

from neatsoccer.fitness.module import FitnessError
from neatsoccer.fitness.trace import BLOB_FIELDS, Trace
from neatsoccer.world.geometry import GoalGeometry, segment_distance
from neatsoccer.world.state import Event

SEEN, X, AREA = (BLOB_FIELDS.index(name) for name in ("seen", "x", "area"))

PYROBOT_IMAGE_PIXELS = 60 * 40
"""The study's camera, assumed: Pyrobot's simulator worlds give a Pioneer a 60 x 40 pixel
camera (``Camera(60, 40, ...)`` in its world files), so a blob of ``n`` pixels is an area
fraction of ``n / 2400``. The study's "goal area seen > 10 / > 100" thresholds become
10/2400 = 0.0042 and 100/2400 = 0.042 of the image."""


# -- who is who ------------------------------------------------------------------------------


def defends(trace: Trace, robot: str) -> str:
    """The side of the goal a robot defends: the other end from the one it attacks."""
    return "left" if trace.attacks[robot] == "right" else "right"


def opponents(trace: Trace, robot: str) -> list[str]:
    """Robots that attack the other goal (the goalie is the defender's team-mate)."""
    return [r for r in trace.robots if trace.attacks[r] != trace.attacks[robot]]


def require_robot(trace: Trace, robot: str, module: str) -> None:
    if robot not in trace.robots:
        raise FitnessError(f"fitness module {module!r}: no robot {robot!r} in this trace "
                           f"(world {trace.world_id}); robots: {', '.join(trace.robots)}")


def camera_rows(trace: Trace, robot: str, colour: str, module: str, what: str) -> np.ndarray:
    """(T, 6) blob rows of ``colour`` in ``robot``'s camera; a FitnessError that says what the
    trial runner must record if the trace lacks them."""
    if robot not in trace.blobs:
        raise FitnessError(
            f"fitness module {module!r} reads the camera blobs of robot {robot!r}, but this "
            f"trace (world {trace.world_id}, seed {trace.scenario_seed}) records blobs only for "
            f"{sorted(trace.blobs) or 'no robot'}; the trial runner must record the blobs of "
            "every evaluated robot")
    if colour not in trace.blob_colours:
        raise FitnessError(
            f"fitness module {module!r} reads the {colour!r} blob ({what}) of robot {robot!r}, "
            f"but this trace records blob colours {list(trace.blob_colours)}")
    return trace.blob(robot, colour)


# -- camera ----------------------------------------------------------------------------------


def ball_regions(rows: np.ndarray, middle_half_width: float
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Boolean (T,) arrays: the blob seen in the middle (|x| <= middle_half_width), on the left
    (x < -middle_half_width) or on the right (x > middle_half_width) of the image. The three are
    exclusive, as the study's ``if / else if / else if`` made them; an unseen blob is none."""
    seen = rows[:, SEEN] > 0.5
    x = rows[:, X]
    middle = seen & (np.abs(x) <= middle_half_width)
    left = seen & (x < -middle_half_width)
    right = seen & (x > middle_half_width)
    return middle, left, right


def seen_area(rows: np.ndarray) -> np.ndarray:
    """(T,) area fraction of a blob, 0 where it was not seen."""
    return np.where(rows[:, SEEN] > 0.5, rows[:, AREA], 0.0)


def ball_proximity(distance: np.ndarray, field_width: float, floor: float) -> np.ndarray:
    """The study's "ratio of the field's width to the ball-to-robot distance", bounded.

    ``field_width / max(distance, floor)``: it grows as the robot nears the ball but stops at
    ``field_width / floor`` once the ball is within ``floor`` metres (about touching the robot's
    front), instead of growing without bound. Dimensionless; ``floor`` in metres, > 0."""
    return field_width / np.maximum(np.asarray(distance, dtype=float), floor)


def normalised_proximity(distance: np.ndarray, floor: float) -> np.ndarray:
    """:func:`ball_proximity` divided by its cap: ``min(1, floor / distance)``, in (0, 1]."""
    return floor / np.maximum(np.asarray(distance, dtype=float), floor)


# -- progress --------------------------------------------------------------------------------


def decreased(series: np.ndarray, min_progress: float) -> np.ndarray:
    """(T,) from a (T+1,) series: True where ``series[t+1] < series[t] - min_progress``.

    ``min_progress`` (the series' units, metres for distances) keeps standing still, and the
    jitter of a ball pushed along, from counting as progress."""
    return series[1:] < series[:-1] - min_progress


def increased(series: np.ndarray, min_progress: float) -> np.ndarray:
    """(T,): True where ``series[t+1] > series[t] + min_progress``."""
    return series[1:] > series[:-1] + min_progress


def ball_goal_distance(trace: Trace, side: str) -> np.ndarray:
    """(T+1,) metres from the ball's centre to the middle of the ``side`` goal mouth."""
    return trace.goal_distance(side, trace.ball[:, :2])


def robot_goal_distance(trace: Trace, robot: str, side: str) -> np.ndarray:
    """(T+1,) metres from the robot's centre to the middle of the ``side`` goal mouth."""
    return trace.goal_distance(side, trace.pose(robot)[:, :2])


def betweenness(a: np.ndarray, middle: np.ndarray, b: np.ndarray) -> np.ndarray:
    """How squarely ``middle`` lies between ``a`` and ``b``, per row of (N, 2) points:
    ``-cos`` of the angle a-middle-b, so +1 on the segment from a to b, 0 at right angles and -1
    beyond either end. 0 where ``middle`` coincides with ``a`` or ``b``."""
    u = a - middle
    v = b - middle
    nu = np.hypot(u[:, 0], u[:, 1])
    nv = np.hypot(v[:, 0], v[:, 1])
    denominator = nu * nv
    dot = u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1]
    ok = denominator > 1e-12
    out = np.zeros(len(middle))
    out[ok] = -dot[ok] / denominator[ok]
    return np.clip(out, -1.0, 1.0)


# -- possession ------------------------------------------------------------------------------


def ball_holder(trace: Trace, possession_radius: float) -> np.ndarray:
    """(T+1,) index into ``trace.robots`` of the robot in possession at each state, -1 if none.

    A robot whose gripper breakbeam is broken has the ball (the nearest such robot, if several);
    otherwise the robot nearest the ball has it if its centre is within ``possession_radius``
    metres of the ball's centre; otherwise nobody does."""
    robots = trace.poses[:, :, :2]
    dx = robots[:, :, 0] - trace.ball[:, None, 0]
    dy = robots[:, :, 1] - trace.ball[:, None, 1]
    distance = np.hypot(dx, dy)
    beam = trace.breakbeam.astype(bool)
    nearest = np.argmin(distance, axis=1)
    near = distance[np.arange(len(distance)), nearest] <= possession_radius
    holder = np.where(near, nearest, -1)
    if beam.any():
        beam_distance = np.where(beam, distance, np.inf)
        beam_nearest = np.argmin(beam_distance, axis=1)
        holder = np.where(beam.any(axis=1), beam_nearest, holder)
    return holder


def last_holder(holder: np.ndarray) -> np.ndarray:
    """(T+1,) the most recent robot to have had the ball (-1 until someone has): possession
    carries over the states where nobody is near the ball, e.g. after a kick."""
    out = holder.copy()
    for s in range(1, len(out)):
        if out[s] < 0:
            out[s] = out[s - 1]
    return out


def wall_pinned(trace: Trace, margin: float) -> np.ndarray:
    """(T+1,) True where the ball's centre is within ``margin`` metres of a side wall, or of an
    end wall away from its goal mouth (in a corner it is near two walls)."""
    geometry = trace.geometry
    x, y = trace.ball[:, 0], trace.ball[:, 1]
    side = np.abs(y) >= geometry.half_width - margin
    end = np.zeros(len(x), dtype=bool)
    for name, sign in (("left", -1.0), ("right", 1.0)):
        at_end = sign * x >= geometry.half_length - margin
        goal = geometry.goals.get(name)
        if goal is not None:
            at_end &= np.abs(y) >= goal.mouth_half_width
            at_end &= sign * x <= geometry.half_length
        end |= at_end
    return side | end


def runs_reaching(flags: np.ndarray, length: int) -> list[int]:
    """Indices where a run of consecutive True values reaches ``length`` (once per run); each
    returned index ``i`` has ``flags[i - length + 1 : i + 1]`` all True."""
    hits = []
    run = 0
    for i, flag in enumerate(flags):
        run = run + 1 if flag else 0
        if run == length:
            hits.append(i)
    return hits


def state_after(trace: Trace, event: Event) -> int:
    """The Trace row just after an event's tick (row ``t`` is the state before tick ``t``'s
    actions), at most the last row."""
    return min(event.tick + 1, trace.ticks)


def shot_line(trace: Trace, event: Event, goal: GoalGeometry
              ) -> tuple[float, float, float] | None:
    """Where a kick that hit the ball in tick ``t`` sends it: the ball's straight line from its
    state ``t + 1`` (position and velocity) to ``goal``'s line, as (x, y, y at the line), or
    None if that line does not reach the line inside the mouth (wide, or away from the goal).
    Where the ball then went (a bounce, a goalie that moved) does not count."""
    x, y, vx, vy = (float(v) for v in trace.ball[state_after(trace, event)])
    if (goal.line_x - x) * vx <= 0.0:
        return None  # not heading for the goal line
    end_y = y + vy * (goal.line_x - x) / vx
    if abs(end_y) >= goal.mouth_half_width:
        return None
    return x, y, end_y


def _hits(trace: Trace, robot: str) -> list[Event]:
    return [e for e in trace.events_of("kick", robot) if e.hit]


def clear_shots(trace: Trace, robot: str, clearance: float) -> int:
    """Kicks by ``robot`` that sent the ball at the mouth of the goal it attacks
    (:func:`shot_line`), clear of every opponent: the line passes no opponent's centre (at
    state ``t + 1``) nearer than ``clearance`` metres. This scores the shot, not its
    outcome."""
    goal = trace.geometry.goal(trace.attacks[robot])
    others = [trace.index(name) for name in opponents(trace, robot)]
    shots = 0
    for event in _hits(trace, robot):
        line = shot_line(trace, event, goal)
        if line is None:
            continue
        x, y, end_y = line
        state = state_after(trace, event)
        if all(segment_distance(x, y, goal.line_x, end_y, *trace.poses[state, i, :2])
               > clearance for i in others):
            shots += 1
    return shots


def wild_kicks(trace: Trace, robot: str) -> int:
    """Kicks by ``robot`` that hit the ball and did not send it at the mouth of the goal it
    attacks (:func:`shot_line` is None): shots wide, sideways or back toward its own goal."""
    goal = trace.geometry.goal(trace.attacks[robot])
    return sum(shot_line(trace, e, goal) is None for e in _hits(trace, robot))


def first_to_ball(trace: Trace) -> str | None:
    """The robot that reached the ball first in the trial: the first touch, or kick that hit
    the ball, in event order (None if no robot did)."""
    for event in trace.events:
        if event.kind == "touch" or (event.kind == "kick" and event.hit):
            return event.robot
    return None
