"""What the physics can hold: the bounds a world's values must keep, each with its reason.

A value can be well formed (a positive number of metres) and still make a world the
simulation cannot play: a 1e300 m field, a 1e30 kg ball, a wall 1e-9 m thick, a wheel at 1e6
m/s. pymunk runs them without a word, and the ball and robots leave the field. These bounds are
where the shipped worlds (a 6 x 4 m field, a 0.3 kg ball, 9 kg robots at 0.7 m/s, 0.1 m walls,
0.02 s steps) stay far inside and a typo does not. :func:`check_limits` raises
:class:`~neatsoccer.strict_toml.FieldCheckError` with the dotted key, the bound and the reason.

Two rules are about motion per physics step, since that is what tunnels:

- the fastest body (the ball at its top speed, or pushed by a robot at up to twice the robot's
  top speed) must move less than a wall's thickness in one physics step;
- a robot at its top speed must move less than half its own smaller side in one step.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

from neatsoccer.strict_toml import FieldCheckError

if TYPE_CHECKING:
    from neatsoccer.world.spec import WorldSpec


class Bound(NamedTuple):
    low: float | None
    high: float | None
    unit: str
    reason: str


ROBOT_FIELD = "far outside a robot-soccer field (the shipped worlds: 6 x 4 m)"

BOUNDS: dict[str, Bound] = {
    "physics.physics_dt": Bound(1e-4, 0.05, "s", "pymunk's contacts are tuned for steps of "
                                "0.1 to 50 ms (the shipped worlds: 20 ms)"),
    "physics.control_dt": Bound(None, 1.0, "s", "a robot that acts less than once a second "
                                "cannot play (the shipped worlds: 0.1 s)"),
    "physics.iterations": Bound(1, 100, "", "the solver converges in about 10 (the shipped "
                                "worlds' figure); each one costs a pass over every contact"),
    "field.length": Bound(1.0, 50.0, "m", ROBOT_FIELD),
    "field.width": Bound(1.0, 50.0, "m", ROBOT_FIELD),
    "field.wall_thickness": Bound(0.02, 1.0, "m", "thinner walls let a ball pressed into "
                                  "them by a robot through (pymunk resolves overlaps a little "
                                  "each step)"),
    "field.wall_friction": Bound(None, 10.0, "", "a friction coefficient; the shipped: 0.5"),
    "goals.depth": Bound(None, 5.0, "m", ROBOT_FIELD),
    "ball.radius": Bound(0.02, 0.5, "m", "a ball a robot can see, push and kick (the "
                         "shipped: 0.1 m)"),
    "ball.mass": Bound(0.01, 10.0, "kg", "a ball 9 kg robots can push and kick (the shipped: "
                       "0.3 kg); beyond, the contact solver cannot balance the masses"),
    "ball.friction": Bound(None, 10.0, "", "a friction coefficient; the shipped: 0.4"),
    "ball.rolling_damping": Bound(None, 50.0, "1/s", "at 50 the ball stops within 0.02 s"),
    "ball.max_speed": Bound(None, 20.0, "m/s", "a hard kick is 4 m/s in the shipped worlds"),
    "robots.length": Bound(0.05, 2.0, "m", "a soccer robot (the shipped: 0.44 m)"),
    "robots.width": Bound(0.05, 2.0, "m", "a soccer robot (the shipped: 0.38 m)"),
    "robots.mass": Bound(0.1, 1000.0, "kg", "a soccer robot (the shipped: 9 kg); beyond, the "
                         "contact solver cannot balance it against the ball"),
    "robots.max_wheel_speed": Bound(None, 10.0, "m/s", "a soccer robot (the shipped: 0.7 m/s)"),
    "robots.traction": Bound(None, 1e5, "N", "the shipped robots push with 70 N"),
    "robots.turn_torque": Bound(None, 1e5, "N m", "the shipped robots turn with 25 N m"),
    "robots.kicker.impulse": Bound(None, 100.0, "N s", "the shipped kicker gives 0.9 N s "
                                   "(the ball's top speed caps a kick anyway)"),
    "robots.kicker.zone_depth": Bound(None, 1.0, "m", "the kicker reaches the ball in front "
                                      "of the bumper (the shipped: 0.12 m)"),
    "robots.kicker.zone_width": Bound(None, 2.0, "m", "the shipped: 0.3 m"),
    "robots.kicker.cooldown_ticks": Bound(None, 10_000, "control ticks", "the shipped: 5"),
    "robots.gripper.paddle_length": Bound(None, 1.0, "m", "the shipped: 0.18 m"),
    "robots.recovery.blocked_ticks": Bound(None, 10_000, "control ticks", "the shipped: 10"),
    "robots.recovery.backoff_ticks": Bound(None, 10_000, "control ticks", "the shipped: 4"),
    "robots.recovery.turn_ticks": Bound(None, 10_000, "control ticks", "the shipped: 3"),
}
"""Dotted key (``robots`` and ``goals`` for each entry) -> its bound, unit and reason."""

MAX_SUBSTEPS = 1000
"""Physics steps per control tick: more makes one tick cost a thousand steps."""

MAX_CROWDING = 0.25
"""The most of the field's area the robots and the ball may cover, each counted as the disc
that holds it (a robot's: its corner radius). The shipped worlds cover at most 12% (3 vs 3 on
a 9 x 6 m field); beyond a quarter, start poses cannot be drawn clear of each other and play
is a jam."""


def _values(spec: WorldSpec) -> list[tuple[str, str, float]]:
    """(bound key, the value's own dotted key, value) for every bounded value of ``spec``."""
    found = []
    for key in BOUNDS:
        table, _, rest = key.partition(".")
        if table in ("robots", "goals"):
            for i, item in enumerate(getattr(spec, table)):
                value = item
                for part in rest.split("."):
                    value = getattr(value, part)
                found.append((key, f"{table}[{i}].{rest}", value))
        else:
            found.append((key, key, getattr(getattr(spec, table), rest)))
    return found


def _show(value: float) -> str:
    return f"{value:g}" if isinstance(value, float) else f"{value:,}"


def check_limits(spec: WorldSpec) -> None:
    """Raise FieldCheckError for the first value of ``spec`` the physics cannot hold."""
    for key, dotted, value in _values(spec):
        bound = BOUNDS[key]
        unit = f" {bound.unit}" if bound.unit else ""
        if bound.low is not None and value < bound.low:
            raise FieldCheckError(dotted, value, f"must be >= {_show(bound.low)}{unit}: "
                                  f"{bound.reason}")
        if bound.high is not None and value > bound.high:
            raise FieldCheckError(dotted, value, f"must be <= {_show(bound.high)}{unit}: "
                                  f"{bound.reason}")
    physics = spec.physics
    if physics.substeps > MAX_SUBSTEPS:
        raise FieldCheckError("physics.control_dt", physics.control_dt,
                              f"is {physics.substeps:,} physics steps of {physics.physics_dt} s; "
                              f"at most {MAX_SUBSTEPS:,} (each control tick would cost them all)")
    dt = physics.physics_dt
    wall = spec.field.wall_thickness
    for i, robot in enumerate(spec.robots):
        step = robot.max_wheel_speed * dt
        half_side = min(robot.length, robot.width) / 2
        if step >= half_side:
            raise FieldCheckError(
                f"robots[{i}].max_wheel_speed", robot.max_wheel_speed,
                f"the robot would move {step:.3g} m per physics step ({dt} s), more than half "
                f"its side ({half_side:.3g} m): it would tunnel through the ball and robots")
        if 2 * step >= wall:
            raise FieldCheckError(
                f"robots[{i}].max_wheel_speed", robot.max_wheel_speed,
                f"a ball pushed at twice the robot's top speed would move {2 * step:.3g} m per "
                f"physics step ({dt} s), more than the walls' thickness "
                f"(field.wall_thickness = {wall}): it would tunnel through them")
    step = spec.ball.max_speed * dt
    if step >= wall:
        raise FieldCheckError(
            "ball.max_speed", spec.ball.max_speed,
            f"the ball would move {step:.3g} m per physics step ({dt} s), more than the walls' "
            f"thickness (field.wall_thickness = {wall}): it would tunnel through them")


def check_crowding(spec: WorldSpec) -> None:
    """Raise FieldCheckError if the world has too many robots for its field (see
    :data:`MAX_CROWDING`). :func:`~neatsoccer.world.spec.validate_world` calls it before it
    checks the start regions, which a crowded field would fail less clearly. (The palette
    bounds the robots too: each needs a colour of its own, so a world has at most six.)"""
    field_area = spec.field.length * spec.field.width
    covered = math.pi * (spec.ball.radius ** 2 + sum(r.radius ** 2 for r in spec.robots))
    if covered > MAX_CROWDING * field_area:
        raise FieldCheckError(
            "robots", len(spec.robots),
            f"too many robots for the field: with the ball they cover {covered:.3g} m^2 of "
            f"its {field_area:.3g} m^2 ({spec.field.length} x {spec.field.width} m); at most "
            f"{MAX_CROWDING:.0%}, or start poses cannot be drawn clear of each other")
