"""Seed 000's primitive behaviours (attack, defend, support, pass) and its scripted team.

Seed 000, section III (Fig. 2), builds every behaviour from two primitives, "moving towards a
point" and "moving away from a point", on the fields of :mod:`neatsoccer.control.fields`:

- **attack**: toward the ball and toward the opponent goal: the circular approach field brings
  the robot behind the ball on the ball-to-goal line, then it drives through the ball; it kicks
  "as soon as the point [it aims at] falls within a certain orientation threshold";
- **defend**: toward the ball and toward the home goal: it rests between them;
- **support**: away from the ball and toward the opponent goal: it waits up the field, clear of
  the ball;
- **pass**: as attack, with a teammate as the point aimed at (the paper's two passes: to the
  closest teammate, and to the teammate closest to the opponent goal).

Every behaviour adds the repulsion of the other robots and of the walls. All of them read the
global view (they are scripted), are stateless, and drive through
:func:`~neatsoccer.control.fields.braitenberg_wheels`. A team is the robots that attack the
same goal; goalies (role ``goalie``) are never passed to and never take a field role.

:class:`FieldTeam` is the fixed rule that, for each robot, picks the behaviour it plays (seed
000 learns that choice with Q(lambda); the rule is the scripted team a learner is judged
against). It is written over however many robots the world holds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from neatsoccer.control.fields import (
    ZERO,
    FieldGains,
    Vector,
    add,
    braitenberg_wheels,
    orbit,
    pull,
    repulsion,
    scale,
    spring,
    unit,
    wall_repulsion,
)
from neatsoccer.control.protocol import Observation
from neatsoccer.control.steering import to_local, wrap_angle
from neatsoccer.world.state import Action, RobotState, WorldView

Behaviour = Literal["attack", "defend", "support", "pass", "pass-forward"]
BEHAVIOURS: tuple[str, ...] = ("attack", "defend", "support", "pass", "pass-forward")


def teammates(view: WorldView, me: RobotState) -> list[RobotState]:
    """The other field players (not goalies) of ``me``'s team, in name order."""
    return sorted((r for r in view.robots.values()
                   if r.attacks == me.attacks and r.name != me.name and r.role != "goalie"),
                  key=lambda r: r.name)


def obstacles(view: WorldView, me: RobotState, gains: FieldGains) -> Vector:
    """The repulsion of every other robot (teammates and opponents) and of the walls."""
    here = (me.x, me.y)
    pushes = [repulsion(here, (r.x, r.y), gains.robot_gain, gains.robot_radius)
              for r in view.robots.values() if r.name != me.name]
    pushes.append(wall_repulsion(here, view.geometry.walls, gains.wall_gain, gains.wall_radius))
    return add(*pushes)


def approach_field(view: WorldView, me: RobotState, aim: Vector, gains: FieldGains) -> Vector:
    """Seed 000's Fig. 1: the field that brings the robot to the ball facing ``aim`` (a point).

    Off the line through the ball toward ``aim``, the robot is pulled to the point behind the
    ball on that line, a bumper's ``ball_clearance`` away (moved into the field where that point
    lies beyond a wall, the line turned to pass through it); the pull fades as the square of
    the distance to the ball within ``orbit_radius``, where the circular field carries it round
    the ball and the ball's repulsion keeps it off. On the line and behind the ball (within
    ``lined_up`` metres of it) it is pulled through the ball toward ``aim``; between
    ``lined_up`` and ``approach`` metres the two blend linearly.
    """
    ball = view.ball
    here, centre = (me.x, me.y), (ball.x, ball.y)
    direction = unit((aim[0] - ball.x, aim[1] - ball.y))
    if direction == ZERO:
        direction = (math.cos(me.heading), math.sin(me.heading))
    contact = me.length / 2 + ball.radius + gains.ball_clearance
    # Where the robot would stand behind the ball, kept where its body fits: against a wall
    # the ball is pushed from the nearest place it can be pushed from (along the wall).
    geometry = view.geometry
    room_x = geometry.half_length - me.width / 2 - 0.02
    room_y = geometry.half_width - me.width / 2 - 0.02
    stand = (min(room_x, max(-room_x, ball.x - contact * direction[0])),
             min(room_y, max(-room_y, ball.y - contact * direction[1])))
    pushed = unit((ball.x - stand[0], ball.y - stand[1]))
    if pushed != ZERO:
        direction = pushed
    rx, ry = me.x - ball.x, me.y - ball.y
    behind = -(rx * direction[0] + ry * direction[1])  # metres behind the ball along the line
    lateral = abs(rx * direction[1] - ry * direction[0])
    through_weight = min(1.0, max(0.0, (gains.approach - lateral)
                                  / (gains.approach - gains.lined_up)))
    through_weight *= min(1.0, max(0.0, behind / contact))
    through = pull(here, (ball.x + 0.5 * direction[0], ball.y + 0.5 * direction[1]))
    # near the ball the circular field leads and the pull to the point behind it fades, so
    # that a robot in front of the ball goes round it instead of into it; a robot already on
    # the ball's far side from the aim keeps the pull (as the cosine of its angle off the
    # "behind" direction), so it does not crawl the last metre while an opponent runs in
    distance = math.hypot(rx, ry)
    nearness = min(1.0, distance / gains.orbit_radius) ** 2
    if gains.keep_pull_behind and distance > 0.0:
        nearness = max(nearness, min(1.0, behind / distance))
    round_ball = add(
        pull(here, (ball.x - contact * direction[0], ball.y - contact * direction[1]),
             nearness),
        orbit(here, centre, direction, gains.orbit_gain, gains.orbit_radius),
        repulsion(here, centre, gains.ball_gain, contact),
    )
    return add(scale(through, through_weight), scale(round_ball, 1.0 - through_weight))


def goal_side_field(view: WorldView, me: RobotState, home: Vector, gains: FieldGains
                    ) -> Vector:
    """What keeps a defender from pushing the ball toward its own goal: the circular field
    round the ball toward the side of ``home`` (vanishing there), and the ball's repulsion
    within a bumper's ``ball_clearance``, as strong as the robot is on the ball's far side
    from ``home`` (none on the home side, where it may block the ball)."""
    ball = view.ball
    here, centre = (me.x, me.y), (ball.x, ball.y)
    away = unit((ball.x - home[0], ball.y - home[1]))
    if away == ZERO:
        return ZERO
    rx, ry = me.x - ball.x, me.y - ball.y
    distance = math.hypot(rx, ry)
    if distance == 0.0:
        return ZERO
    beyond = max(0.0, (rx * away[0] + ry * away[1]) / distance)  # cos off the far side
    contact = me.length / 2 + ball.radius + gains.ball_clearance
    return add(orbit(here, centre, away, gains.orbit_gain, gains.orbit_radius),
               scale(repulsion(here, centre, gains.ball_gain, contact), beyond))


def at_kicker(me: RobotState, view: WorldView) -> bool:
    """Whether the ball is just ahead of the robot's front, within its width."""
    ball = view.ball
    ahead, across = to_local(me, ball.x, ball.y)
    return 0.0 < ahead < me.length / 2 + ball.radius + 0.1 and abs(across) < me.width / 2


def facing(me: RobotState, point: Vector, angle: float) -> bool:
    """Whether ``point`` lies within ``angle`` radians of the robot's heading."""
    return abs(wrap_angle(math.atan2(point[1] - me.y, point[0] - me.x) - me.heading)) <= angle


def shot_on_goal(me: RobotState, view: WorldView, side: str, margin: float) -> bool:
    """Whether the robot's heading line crosses ``side``'s goal line ahead of it, within the
    mouth and ``margin`` metres inside each post."""
    goal = view.geometry.goal(side)
    ahead_x = math.cos(me.heading)
    if ahead_x * goal.inward >= 0.0:  # facing away from the goal line, or along it
        return False
    along = (goal.line_x - me.x) / ahead_x
    return abs(me.y + along * math.sin(me.heading)) <= goal.mouth_half_width - margin


def goal_point(view: WorldView, side: str, depth: float = 0.0) -> Vector:
    """The middle of ``side``'s goal mouth, ``depth`` metres into the field."""
    goal = view.geometry.goal(side)
    return (goal.line_x + goal.inward * depth, 0.0)


def behaviour_field(behaviour: str, view: WorldView, me: RobotState, gains: FieldGains
                    ) -> tuple[Vector, Vector | None]:
    """The field vector at ``me`` for ``behaviour``, and the point it kicks toward (None for
    the behaviours that never kick). A pass with no teammate to pass to is an attack."""
    here, ball = (me.x, me.y), (view.ball.x, view.ball.y)
    if behaviour == "defend":
        home = goal_point(view, me.defends, gains.defend_depth)
        share = gains.defend_ball_share
        field = add(spring(here, ball, 2.0 * share * gains.spring_gain),
                    spring(here, home, 2.0 * (1.0 - share) * gains.spring_gain))
        if gains.defend_goal_side:
            field = add(field, goal_side_field(view, me, home, gains))
        return add(field, obstacles(view, me, gains)), None
    if behaviour == "support":
        ahead = goal_point(view, me.attacks, gains.support_depth)
        field = add(spring(here, ahead, gains.spring_gain),
                    repulsion(here, ball, gains.support_ball_gain, gains.support_radius))
        return add(field, obstacles(view, me, gains)), None
    aim = goal_point(view, me.attacks)
    if behaviour in ("pass", "pass-forward"):
        mates = teammates(view, me)
        if mates:
            if behaviour == "pass":
                mate = min(mates, key=lambda r: math.hypot(r.x - me.x, r.y - me.y))
            else:
                mate = min(mates, key=lambda r: math.hypot(r.x - aim[0], r.y - aim[1]))
            aim = (mate.x, mate.y)
    elif behaviour != "attack":
        raise ValueError(f"behaviour {behaviour!r}: must be one of {', '.join(BEHAVIOURS)}")
    return add(approach_field(view, me, aim, gains), obstacles(view, me, gains)), aim


def behaviour_action(behaviour: str, observation: Observation, gains: FieldGains) -> Action:
    """One tick of ``behaviour`` for the observing robot: wheels from the field, and a kick once
    the point it aims at is within ``kick_angle`` of its heading with the ball at its kicker."""
    me, view = observation.me, observation.view
    field, aim = behaviour_field(behaviour, view, me, gains)
    left, right = braitenberg_wheels(me, field, gains.full_speed_field, gains.turn_gain)
    kick = aim is not None and me.kick_ready and at_kicker(me, view)
    if kick:
        if behaviour == "attack" and gains.shot_margin is not None:
            kick = shot_on_goal(me, view, me.attacks, gains.shot_margin)
        else:
            kick = facing(me, aim, gains.kick_angle)
    return Action(left, right, kick)


class FieldBehaviour:
    """A robot that always plays one of seed 000's behaviours (``field:attack``,
    ``field:defend``, ``field:support``, ``field:pass``, ``field:pass-forward``)."""

    def __init__(self, behaviour: Behaviour = "attack", gains: FieldGains | None = None) -> None:
        if behaviour not in BEHAVIOURS:
            raise ValueError(f"behaviour {behaviour!r}: must be one of {', '.join(BEHAVIOURS)}")
        self.behaviour = behaviour
        self.gains = gains or FieldGains()

    def reset(self, rng: np.random.Generator) -> None:
        pass  # stateless, as the paper's vehicles

    def act(self, observation: Observation) -> Action:
        return behaviour_action(self.behaviour, observation, self.gains)

    def __repr__(self) -> str:
        return f"field:{self.behaviour}"


@dataclass(frozen=True)
class TeamRule:
    """The fixed rule of :class:`FieldTeam`. Metres."""

    lane_width: float = 0.5
    """Half-width of the shooting lane (ball to the opponent goal's middle) in which an
    opponent field player makes the attacker pass instead."""
    pass_gain: float = 1.0
    """How much nearer the opponent goal than the ball a teammate must be to be passed to."""


def assign(view: WorldView, me: RobotState, rule: TeamRule = TeamRule()) -> str:
    """The behaviour the team rule gives ``me``, from the global view alone (every teammate
    computes the same assignment, with no messages, as the paper's robots share nothing):

    1. the team's field player nearest the ball attacks (ties: the first name) — unless an
       opponent field player stands in the shooting lane and a teammate is at least
       ``pass_gain`` metres nearer the opponent goal than the ball: then it passes forward;
    2. of the others, the one nearest the home goal defends, and the rest support; a team of
       two field players keeps its second back (defend) while the ball is in its own half and
       sends it up (support) in the other half.
    """
    squad = sorted([me, *teammates(view, me)], key=lambda r: r.name)
    ball = view.ball
    attacker = min(squad, key=lambda r: math.hypot(r.x - ball.x, r.y - ball.y))
    home, target = goal_point(view, me.defends), goal_point(view, me.attacks)
    if me.name == attacker.name:
        ahead = [r for r in squad if r.name != me.name
                 and abs(r.x - target[0]) + rule.pass_gain <= abs(ball.x - target[0])]
        return "pass-forward" if ahead and _lane_blocked(view, me, target, rule) else "attack"
    others = [r for r in squad if r.name != attacker.name]
    back = min(others, key=lambda r: math.hypot(r.x - home[0], r.y - home[1]))
    if len(others) == 1:
        own_half = (ball.x - home[0]) * view.geometry.goal(me.defends).inward \
            < view.geometry.half_length
        return "defend" if own_half else "support"
    return "defend" if me.name == back.name else "support"


def _lane_blocked(view: WorldView, me: RobotState, target: Vector, rule: TeamRule) -> bool:
    """Whether an opponent field player stands within ``lane_width`` of the segment from the
    ball to ``target``."""
    ball = view.ball
    dx, dy = target[0] - ball.x, target[1] - ball.y
    length2 = dx * dx + dy * dy or 1.0
    for robot in view.robots.values():
        if robot.attacks == me.attacks or robot.role == "goalie":
            continue
        along = ((robot.x - ball.x) * dx + (robot.y - ball.y) * dy) / length2
        if 0.0 < along < 1.0:
            off = abs((robot.x - ball.x) * dy - (robot.y - ball.y) * dx) / math.sqrt(length2)
            if off < rule.lane_width:
                return True
    return False


class FieldTeam:
    """``field:team``: seed 000's scripted team, one controller per robot. Each tick it picks
    its robot's behaviour by :func:`assign` (nearest the ball attacks or passes, the rest
    defend or support) and plays it. Alone on its side (today's one-player worlds) a robot
    always attacks."""

    def __init__(self, gains: FieldGains | None = None, rule: TeamRule | None = None) -> None:
        self.gains = gains or FieldGains()
        self.rule = rule or TeamRule()
        self.playing = "attack"
        """The behaviour chosen at the last tick (for reports; the rule keeps no state)."""

    def reset(self, rng: np.random.Generator) -> None:
        self.playing = "attack"

    def act(self, observation: Observation) -> Action:
        self.playing = assign(observation.view, observation.me, self.rule)
        return behaviour_action(self.playing, observation, self.gains)

    def __repr__(self) -> str:
        return "field:team"


FIELD_CONTROLLERS = {
    **{f"field:{b}": (lambda b=b: FieldBehaviour(b)) for b in BEHAVIOURS},  # type: ignore
    "field:team": FieldTeam,
}
"""Seed 000's controllers by the names the command line and configs give them."""
