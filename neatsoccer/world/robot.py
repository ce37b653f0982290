"""A differential-drive robot in pymunk: body, bumper, kicker, gripper and stuck reflex.

Driving follows pymunk's ``tank.py`` example: a kinematic *control body* carries the commanded
motion, and a pivot joint and a gear joint with ``max_bias = 0`` tie the robot's real body to it
in velocity only. Their ``max_force`` is the wheels' traction, so the robot accelerates
physically, pushes the ball, and stops against a wall or another robot instead of passing
through it. Nothing ever sets the robot body's velocity directly.

Unlike the tank example, the control body is not re-aimed every physics step. A differential
drive with wheel speeds (l, r) turns about its instantaneous centre of rotation (ICR), a point on
the wheel axis at R = v / w from the centre. Each control tick the control body is placed at the
ICR, spinning at w, and the pivot's anchor on it is put where the robot's centre is; a point of a
spinning body moves along the arc a differential drive follows, so the commanded velocity turns
with the robot by itself and the physics steps run without any Python in between. Driving
(nearly) straight, the control body simply translates along the heading.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import pymunk

from neatsoccer.world import chipmunk as cp
from neatsoccer.world.spec import RobotSpec
from neatsoccer.world.state import Action

ROBOT_FRICTION = 0.7
ROBOT_ELASTICITY = 0.2
STRAIGHT_RADIUS = 100.0
"""Metres: beyond this turning radius the robot drives straight (its heading would change by
less than a milliradian per control tick)."""


_get_position, _set_position = cp.get_position, cp.set_position
_get_velocity, _set_velocity = cp.get_velocity, cp.set_velocity
_get_angle, _set_angle = cp.get_angle, cp.set_angle
_get_rotation, _get_angular_velocity = cp.get_rotation, cp.get_angular_velocity
_set_angular_velocity, _set_pivot_anchor_a = cp.set_angular_velocity, cp.set_pivot_anchor_a
_cos, _sin = math.cos, math.sin
_ORIGIN = (0.0, 0.0)


class RobotHandles(NamedTuple):
    """A robot's Chipmunk handles (cffi pointers; see :func:`neatsoccer.world.chipmunk.handle`)."""

    body: Any
    control: Any
    """The kinematic body that drives ``body`` through the pivot and gear joints."""
    pivot: Any


def _clip(value: float) -> float:
    if value != value:  # NaN
        return 0.0
    return -1.0 if value < -1.0 else 1.0 if value > 1.0 else float(value)


class Robot:
    """One robot's pymunk bodies and the state its devices keep between control ticks."""

    def __init__(self, spec: RobotSpec, space: pymunk.Space, pose: tuple[float, float, float],
                 collision_type: int) -> None:
        self.spec = spec
        self.name = spec.name
        x, y, heading = pose
        body = pymunk.Body(spec.mass, pymunk.moment_for_box(spec.mass, (spec.length, spec.width)))
        body.position = (x, y)
        body.angle = heading
        half_l = spec.length / 2
        shapes = [pymunk.Poly.create_box(body, (spec.length, spec.width), radius=0.0)]
        gripper = spec.gripper
        if gripper.enabled:
            reach = half_l + gripper.paddle_length
            inner = gripper.opening / 2
            outer = inner + gripper.paddle_thickness
            for sign in (-1.0, 1.0):
                ys = (sign * inner, sign * outer)
                shapes.append(pymunk.Poly(body, [(half_l, ys[0]), (reach, ys[0]),
                                                 (reach, ys[1]), (half_l, ys[1])]))
        for shape in shapes:
            shape.friction = ROBOT_FRICTION
            shape.elasticity = ROBOT_ELASTICITY
            shape.collision_type = collision_type
        self.shapes = shapes

        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        control.position = (x, y)
        control.angle = heading
        pivot = pymunk.PivotJoint(control, body, (0, 0), (0, 0))
        pivot.max_bias = 0.0
        pivot.max_force = spec.traction
        gear = pymunk.GearJoint(control, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = spec.turn_torque
        space.add(body, *shapes, control, pivot, gear)
        self.body = body
        self.control = control
        self._body = cp.handle(body)
        self._control = cp.handle(control)
        self._pivot = cp.handle(pivot)
        self.handles = RobotHandles(self._body, self._control, self._pivot)
        """Chipmunk's handles of the robot's body, its control body and their pivot joint:
        what compiled code (:mod:`neatsoccer.world.compiled`) calls Chipmunk with. Read only."""

        self.front = half_l
        self.gripper = gripper.enabled
        self.constants = (spec.role, spec.colour, spec.length, spec.width, spec.attacks,
                          spec.kicker.enabled)
        """What the world's view reports of this robot that never changes: role, colour,
        length, width, the goal it attacks, and whether it has a kicker."""
        self.half_wheel_base = spec.wheel_base / 2
        # What the per-tick methods read of the spec, kept at hand.
        self._top = spec.max_wheel_speed
        self._wheel_base = spec.wheel_base
        self._recovery = spec.recovery if spec.recovery.enabled else None
        self._stall = spec.stall
        self.left = 0.0
        self.right = 0.0
        self.kick_cooldown = 0
        self.stalled = False
        self.stalled_ticks = 0
        self.recovery_left = 0
        self.ball_contacts = 0

    # -- commands -------------------------------------------------------------------------

    def command(self, action: Action) -> bool:
        """Take this tick's wheel commands (through the stuck reflex); returns the kick flag."""
        left, right, kick = _clip(action.left), _clip(action.right), bool(action.kick)
        recovery = self._recovery
        if recovery is not None:
            if self.recovery_left == 0 and self.stalled_ticks >= recovery.blocked_ticks:
                self.recovery_left = recovery.backoff_ticks + recovery.turn_ticks
                self.stalled_ticks = 0
            if self.recovery_left > 0:
                backing = self.recovery_left > recovery.turn_ticks
                left, right, kick = (-1.0, -1.0, False) if backing else (1.0, -1.0, False)
                self.recovery_left -= 1
        self.left, self.right = left, right
        self._aim(left, right)
        return kick

    def _aim(self, left: float, right: float) -> None:
        """Set the control body up for this tick's arc (see the module docstring)."""
        top = self._top
        forward = 0.5 * (left + right) * top
        turn = (right - left) * top / self._wheel_base
        body, control = self._body, self._control
        position = _get_position(body)
        angle = _get_angle(body)
        cos, sin = _cos(angle), _sin(angle)
        _set_angle(control, angle)
        if abs(forward) >= STRAIGHT_RADIUS * abs(turn):
            _set_position(control, position)
            _set_velocity(control, (forward * cos, forward * sin))
            _set_angular_velocity(control, 0.0)
            _set_pivot_anchor_a(self._pivot, _ORIGIN)
        else:
            radius = forward / turn  # > 0: the ICR lies to the robot's left
            _set_position(control, (position.x - radius * sin, position.y + radius * cos))
            _set_velocity(control, _ORIGIN)
            _set_angular_velocity(control, turn)
            _set_pivot_anchor_a(self._pivot, (0.0, -radius))

    # -- sensing --------------------------------------------------------------------------

    def to_local(self, x: float, y: float) -> tuple[float, float]:
        """A world point in this robot's frame: +x forward from its centre, +y to its left."""
        position = cp.get_position(self._body)
        rotation = cp.get_rotation(self._body)
        dx, dy = x - position.x, y - position.y
        return dx * rotation.x + dy * rotation.y, -dx * rotation.y + dy * rotation.x

    def ball_in_kick_zone(self, ball_x: float, ball_y: float, radius: float) -> bool:
        kicker = self.spec.kicker
        lx, ly = self.to_local(ball_x, ball_y)
        return (lx > self.front and lx - radius <= self.front + kicker.zone_depth
                and abs(ly) <= kicker.zone_width / 2)

    def breakbeam(self, ball_x: float, ball_y: float, radius: float) -> bool:
        gripper = self.spec.gripper
        if not gripper.enabled:
            return False
        lx, ly = self.to_local(ball_x, ball_y)
        half = gripper.opening / 2
        nearest_y = -half if ly < -half else half if ly > half else ly
        return math.hypot(lx - (self.front + gripper.beam_depth), ly - nearest_y) < radius

    def update_stall(self) -> bool:
        """Update the stall flag at the end of a control tick; returns it."""
        stall = self._stall
        commanded = max(abs(self.left), abs(self.right))
        if commanded <= stall.min_command:
            self.stalled = False
        else:
            body = self._body
            rotation = _get_rotation(body)
            velocity = _get_velocity(body)
            forward = velocity.x * rotation.x + velocity.y * rotation.y
            spin = _get_angular_velocity(body) * self.half_wheel_base
            achieved = max(abs(forward - spin), abs(forward + spin)) / self._top
            self.stalled = achieved < stall.speed_fraction * commanded
        self.stalled_ticks = self.stalled_ticks + 1 if self.stalled else 0
        return self.stalled
