"""The world's control tick in numba-compiled code, bit for bit :meth:`World.step
<neatsoccer.world.world.World.step>`'s.

Selected by :mod:`neatsoccer.kernels`; this module imports numba. :class:`CompiledTick` does a
tick in two compiled calls: :func:`command` (each robot's wheel commands through the stuck
reflex, its control body aimed along the commanded arc, and its kicker's cooldown) and
:func:`advance` (the ball's rolling friction, the physics steps and each robot's stall flag);
:func:`read` gives :meth:`World.view <neatsoccer.world.world.World.view>` the bodies' state.
The kicks themselves stay in Python between the two calls: they are rare, and the kick's
speed cap uses ``math.hypot``, which CPython computes its own way.

The compiled code calls Chipmunk itself: the very C functions that pymunk's properties and
:mod:`~neatsoccer.world.chipmunk` call, found in pymunk's own library and called through
their addresses (:mod:`neatsoccer.ccall`), so the physics is the same code on the same
bodies. Chipmunk's ``cpVect`` (two doubles) goes in as two doubles and comes back as a
two-double struct, which is how C passes it on x86-64 and on ARM64 (elsewhere the compiled
tick is not used); :func:`calls_problem` tries every call on a probe body against pymunk's
own before a world uses them. Collision callbacks run inside the steps as they do when
Python calls ``cpSpaceStep``.

What keeps the bits the same: every floating-point operation is the Python path's, in its
order (no fastmath, so nothing is fused into multiply-adds), and the cosines and sines are the
C library's ``cos`` and ``sin``, which Python's ``math`` calls, called by address too (a
compiled ``math.cos`` could be vectorized with other last bits).

The compiled functions take every address as an argument, so ``cache=True`` holds: the first
call in a checkout compiles (a few seconds), later processes load the machine code.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import math
import platform
import sys

import numba
import numpy as np
import pymunk
import pymunk._chipmunk as _chipmunk
from pymunk._chipmunk import ffi

from neatsoccer.ccall import get_double, get_vect, libm, of_double, set_double, set_vect
from neatsoccer.kernels import fresh_caches
from neatsoccer.world import chipmunk as cp
from neatsoccer.world.robot import Robot
from neatsoccer.world.spec import RobotSpec
from neatsoccer.world.state import STOP, Event

fresh_caches()  # before any kernel here loads its cache (see neatsoccer.kernels)

# Slots of the address table ``functions`` the compiled code takes.
GET_POSITION, GET_VELOCITY, GET_ROTATION, GET_ANGLE, GET_SPIN = 0, 1, 2, 3, 4
SET_POSITION, SET_VELOCITY, SET_ANGLE, SET_SPIN, SET_ANCHOR, STEP, COS, SIN = range(5, 13)
_NAMES = ("cpBodyGetPosition", "cpBodyGetVelocity", "cpBodyGetRotation", "cpBodyGetAngle",
          "cpBodyGetAngularVelocity", "cpBodySetPosition", "cpBodySetVelocity",
          "cpBodySetAngle", "cpBodySetAngularVelocity", "cpPivotJointSetAnchorA",
          "cpSpaceStep")


@functools.cache
def functions() -> np.ndarray:
    """The address table: pymunk's Chipmunk functions, then the C library's ``cos`` and
    ``sin`` (the ones Python's ``math`` calls), at the slots named above."""
    chipmunk = ctypes.CDLL(_chipmunk.__file__)
    found = [ctypes.cast(getattr(chipmunk, name), ctypes.c_void_p).value for name in _NAMES]
    table = np.array([*found, *libm("cos", "sin")], dtype=np.intp)
    table.setflags(write=False)
    return table


def address(handle) -> int:
    """The address of a Chipmunk handle (a cffi pointer), as the compiled code takes it."""
    return int(ffi.cast("uintptr_t", handle))


# -- the tick --------------------------------------------------------------------------------

# Columns of the robots' parameter, integer-state and float-state arrays.
TOP, WHEEL_BASE, HALF_WHEEL_BASE, MIN_COMMAND, SPEED_FRACTION = range(5)
RECOVERS, BLOCKED_TICKS, BACKOFF_TICKS, TURN_TICKS, KICKS, COOLDOWN_TICKS = range(6)
COOLDOWN, STALLED, STALLED_TICKS, RECOVERY_LEFT = range(4)
LEFT, RIGHT = range(2)
BODY, CONTROL, PIVOT = range(3)
STRAIGHT_RADIUS = 100.0  # robot.STRAIGHT_RADIUS (numba's cache sees this file alone)


@numba.njit(cache=True)
def _clip(value: float) -> float:
    """robot._clip: NaN is 0, the rest clipped to [-1, 1]."""
    if value != value:
        return 0.0
    return -1.0 if value < -1.0 else 1.0 if value > 1.0 else value


@numba.njit(cache=True)
def _larger(first: float, second: float) -> float:
    """Python's ``max(first, second)``, NaN and ties included: the first unless the second
    is greater."""
    return second if second > first else first


@numba.njit(cache=True)
def command(functions, handles, parameters, settings, counters, wheels, actions, kicks):
    """Each robot's share of World.step before its kick: Robot.command (the stuck reflex,
    then Robot._aim) and the kicker's cooldown. ``actions`` (R, 3): left, right, kick (0 or
    1); ``kicks`` (R,) gets 1 where the robot fires its kicker this tick (World.step then
    looks for the ball in its zone). Returns how many fire."""
    fired = 0
    for i in range(handles.shape[0]):
        left, right, kick = _clip(actions[i, 0]), _clip(actions[i, 1]), actions[i, 2] != 0.0
        if settings[i, RECOVERS]:
            turn_ticks = settings[i, TURN_TICKS]
            if counters[i, RECOVERY_LEFT] == 0 and \
                    counters[i, STALLED_TICKS] >= settings[i, BLOCKED_TICKS]:
                counters[i, RECOVERY_LEFT] = settings[i, BACKOFF_TICKS] + turn_ticks
                counters[i, STALLED_TICKS] = 0
            if counters[i, RECOVERY_LEFT] > 0:
                if counters[i, RECOVERY_LEFT] > turn_ticks:
                    left, right, kick = -1.0, -1.0, False
                else:
                    left, right, kick = 1.0, -1.0, False
                counters[i, RECOVERY_LEFT] -= 1
        wheels[i, LEFT] = left
        wheels[i, RIGHT] = right
        _aim(functions, handles[i, BODY], handles[i, CONTROL], handles[i, PIVOT],
             parameters[i, TOP], parameters[i, WHEEL_BASE], left, right)
        kicks[i] = 0
        if counters[i, COOLDOWN] > 0:
            counters[i, COOLDOWN] -= 1
        elif kick and settings[i, KICKS]:
            counters[i, COOLDOWN] = settings[i, COOLDOWN_TICKS]
            kicks[i] = 1
            fired += 1
    return fired


@numba.njit(cache=True)
def _aim(functions, body, control, pivot, top, wheel_base, left, right):
    """Robot._aim: the control body set up for this tick's arc."""
    forward = 0.5 * (left + right) * top
    turn = (right - left) * top / wheel_base
    x, y = get_vect(functions[GET_POSITION], body)
    angle = get_double(functions[GET_ANGLE], body)
    cos, sin = of_double(functions[COS], angle), of_double(functions[SIN], angle)
    set_double(functions[SET_ANGLE], control, angle)
    if abs(forward) >= STRAIGHT_RADIUS * abs(turn):
        set_vect(functions[SET_POSITION], control, x, y)
        set_vect(functions[SET_VELOCITY], control, forward * cos, forward * sin)
        set_double(functions[SET_SPIN], control, 0.0)
        set_vect(functions[SET_ANCHOR], pivot, 0.0, 0.0)
    else:
        radius = forward / turn
        set_vect(functions[SET_POSITION], control, x - radius * sin, y + radius * cos)
        set_vect(functions[SET_VELOCITY], control, 0.0, 0.0)
        set_double(functions[SET_SPIN], control, turn)
        set_vect(functions[SET_ANCHOR], pivot, 0.0, -radius)


@numba.njit(cache=True)
def _damp(functions, ball, decay):
    """World._damp_ball: half a tick's rolling friction."""
    vx, vy = get_vect(functions[GET_VELOCITY], ball)
    if vx != 0.0 or vy != 0.0:
        set_vect(functions[SET_VELOCITY], ball, vx * decay, vy * decay)
    spin = get_double(functions[GET_SPIN], ball)
    if spin != 0.0:
        set_double(functions[SET_SPIN], ball, spin * decay)


@numba.njit(cache=True)
def advance(functions, space, ball, decay, substeps, dt, handles, parameters, counters,
            wheels):
    """The rest of World.step: the ball's half-decays around the physics steps, then each
    robot's Robot.update_stall (flags in ``counters``). Returns how many robots stalled."""
    stalls = 0
    _damp(functions, ball, decay)
    for _ in range(substeps):
        set_double(functions[STEP], space, dt)
    _damp(functions, ball, decay)
    for i in range(handles.shape[0]):
        commanded = _larger(abs(wheels[i, LEFT]), abs(wheels[i, RIGHT]))
        if commanded <= parameters[i, MIN_COMMAND]:
            stalled = False
        else:
            body = handles[i, BODY]
            rx, ry = get_vect(functions[GET_ROTATION], body)
            vx, vy = get_vect(functions[GET_VELOCITY], body)
            forward = vx * rx + vy * ry
            spin = get_double(functions[GET_SPIN], body) * parameters[i, HALF_WHEEL_BASE]
            achieved = _larger(abs(forward - spin), abs(forward + spin)) / parameters[i, TOP]
            stalled = achieved < parameters[i, SPEED_FRACTION] * commanded
        counters[i, STALLED] = stalled
        counters[i, STALLED_TICKS] = counters[i, STALLED_TICKS] + 1 if stalled else 0
        stalls += stalled
    return stalls


@numba.njit(cache=True)
def read(functions, ball, handles, state):
    """(4 + 6R,) what the world's view reads of the bodies: the ball's x, y, vx and vy, then
    each robot's x, y, angle (unwrapped), vx, vy and angular velocity."""
    state[0], state[1] = get_vect(functions[GET_POSITION], ball)
    state[2], state[3] = get_vect(functions[GET_VELOCITY], ball)
    for i in range(handles.shape[0]):
        body, k = handles[i, BODY], 4 + 6 * i
        state[k], state[k + 1] = get_vect(functions[GET_POSITION], body)
        state[k + 2] = get_double(functions[GET_ANGLE], body)
        state[k + 3], state[k + 4] = get_vect(functions[GET_VELOCITY], body)
        state[k + 5] = get_double(functions[GET_SPIN], body)


@numba.njit(cache=True)
def _probe(functions, body, pivot, values, out):
    """Every call the tick makes, once, on a probe body and pivot (see check_calls)."""
    set_vect(functions[SET_POSITION], body, values[0], values[1])
    set_vect(functions[SET_VELOCITY], body, values[2], values[3])
    set_double(functions[SET_ANGLE], body, values[4])
    set_double(functions[SET_SPIN], body, values[5])
    set_vect(functions[SET_ANCHOR], pivot, values[6], values[7])
    out[0], out[1] = get_vect(functions[GET_POSITION], body)
    out[2], out[3] = get_vect(functions[GET_VELOCITY], body)
    out[4] = get_double(functions[GET_ANGLE], body)
    out[5] = get_double(functions[GET_SPIN], body)
    out[6], out[7] = get_vect(functions[GET_ROTATION], body)
    out[8] = of_double(functions[COS], values[4])
    out[9] = of_double(functions[SIN], values[4])


_ABI_MACHINES = ("x86_64", "amd64", "aarch64", "arm64")
"""Where C passes a two-double struct as two doubles and returns it in two registers (the
System V x86-64 and the ARM64 calling conventions; not Windows x64, which passes it by
address)."""


@functools.cache
def calls_problem() -> str | None:
    """None when the compiled calls read and write a probe body exactly as pymunk does, else
    what is wrong (found once a process). Off the platforms whose calling convention the
    calls assume, nothing is called."""
    machine = platform.machine().lower()
    if sys.platform == "win32" or machine not in _ABI_MACHINES:
        return (f"the compiled world's Chipmunk calls assume the x86-64 or ARM64 calling "
                f"convention of Linux and macOS, not {sys.platform} on {machine}")
    space = pymunk.Space()
    body = pymunk.Body(2.0, 3.0)
    anchor = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    pivot = pymunk.PivotJoint(anchor, body, (0, 0), (0, 0))
    space.add(body, anchor, pivot)
    values = np.array([0.3, -1.7, 2.25, -0.5, 0.9, -1.3, 0.125, -0.375])
    out = np.zeros(10)
    _probe(functions(), address(cp.handle(body)), address(cp.handle(pivot)), values, out)
    expected = [*body.position, *body.velocity, body.angle, body.angular_velocity,
                *body.rotation_vector, math.cos(values[4]), math.sin(values[4])]
    if out.tolist() != expected or tuple(pivot.anchor_a) != (0.125, -0.375):
        return ("the compiled world's Chipmunk calls disagree with pymunk's on this machine "
                f"({out.tolist()} against {expected})")
    return None


def check_calls() -> None:
    """Raise RuntimeError if :func:`calls_problem` finds one."""
    problem = calls_problem()
    if problem is not None:
        raise RuntimeError(f"{problem}; set NEATSOCCER_NUMBA=0")


# -- the world's side ------------------------------------------------------------------------


def robot_arrays(robots: int) -> tuple[np.ndarray, np.ndarray]:
    """Zeroed per-tick state of ``robots`` robots: (R, 4) integer counters (kick cooldown,
    stalled, stalled ticks, recovery ticks left) and (R, 2) wheel commands."""
    return np.zeros((robots, 4), dtype=np.int64), np.zeros((robots, 2))


class _Column:
    """A Robot attribute kept in one cell of the compiled tick's arrays."""

    def __init__(self, array: str, column: int, kind: type) -> None:
        self.array, self.column, self.kind = array, column, kind

    def __get__(self, robot, owner=None):
        if robot is None:
            return self
        return self.kind(getattr(robot, self.array)[self.column])

    def __set__(self, robot, value) -> None:
        getattr(robot, self.array)[self.column] = value


class ArrayRobot(Robot):
    """A Robot whose per-tick state (commands, kick cooldown, stall and recovery counters)
    lives in its row of the compiled tick's arrays, so that :class:`CompiledTick` and Python
    read and write the same values."""

    left = _Column("_wheels", LEFT, float)
    right = _Column("_wheels", RIGHT, float)
    kick_cooldown = _Column("_counters", COOLDOWN, int)
    stalled = _Column("_counters", STALLED, bool)
    stalled_ticks = _Column("_counters", STALLED_TICKS, int)
    recovery_left = _Column("_counters", RECOVERY_LEFT, int)

    def __init__(self, spec: RobotSpec, space: pymunk.Space, pose: tuple[float, float, float],
                 collision_type: int, arrays: tuple[np.ndarray, np.ndarray],
                 index: int) -> None:
        self._counters, self._wheels = arrays[0][index], arrays[1][index]
        super().__init__(spec, space, pose, collision_type)


class CompiledTick:
    """World.step and the bodies' reads for World.view, compiled, for one world."""

    def __init__(self, world, arrays: tuple[np.ndarray, np.ndarray]) -> None:
        check_calls()
        self.world = world
        robots = list(world.robots.values())
        self.robots = tuple(world.robots.items())
        self.functions = functions()
        self.space = address(world.space_handle)
        self.ball = address(world.ball_handle)
        self.handles = np.array([[address(handle) for handle in r.handles] for r in robots],
                                dtype=np.intp).reshape(len(robots), 3)
        self.parameters = np.array(
            [[r.spec.max_wheel_speed, r.spec.wheel_base, r.half_wheel_base,
              r.spec.stall.min_command, r.spec.stall.speed_fraction] for r in robots],
            dtype=float).reshape(len(robots), 5)
        self.settings = np.array(
            [[r.spec.recovery.enabled, r.spec.recovery.blocked_ticks,
              r.spec.recovery.backoff_ticks, r.spec.recovery.turn_ticks,
              r.spec.kicker.enabled, r.spec.kicker.cooldown_ticks] for r in robots],
            dtype=np.int64).reshape(len(robots), 6)
        self.counters, self.wheels = arrays
        self.actions = np.zeros((len(robots), 3))
        self.flat_actions = self.actions.reshape(-1)
        self.kicks = np.zeros(len(robots), dtype=np.int64)
        self.state = np.zeros(4 + 6 * len(robots))
        physics = world.spec.physics
        self.substeps, self.dt = physics.substeps, physics.physics_dt

    def step(self, actions) -> list:
        """World.step's tick (see there)."""
        events = self.begin()
        values: list[float] = []
        for name, _ in self.robots:
            action = actions.get(name, STOP)
            values += (action.left, action.right, 1.0 if action.kick else 0.0)
        self.flat_actions[:] = values
        if command(self.functions, self.handles, self.parameters, self.settings, self.counters,
                   self.wheels, self.actions, self.kicks):
            self.kick(events)
        self.end(events, advance(self.functions, self.space, self.ball,
                                 self.world.ball_half_decay, self.substeps, self.dt,
                                 self.handles, self.parameters, self.counters, self.wheels))
        return events

    # The tick's parts around its two compiled calls, for a trial runner that makes those
    # calls itself (neatsoccer.sim.compiled).

    def begin(self) -> list:
        """Start a tick: its (empty) event list, which the collision callbacks fill."""
        return self.world.begin_tick()

    def kick(self, events: list) -> None:
        """The kicks :func:`command` fired (``kicks``): World.step's, in robot order."""
        for (name, robot), fired in zip(self.robots, self.kicks.tolist(), strict=True):
            if fired:
                self.world.fire_kicker(name, robot, events)

    def end(self, events: list, stalls: int) -> None:
        """Finish a tick after :func:`advance` (which found ``stalls`` stalled robots)."""
        world = self.world
        if stalls:
            for name, robot in self.robots:
                if robot.stalled:
                    events.append(Event("stall", world.tick, robot=name))
        world.tick += 1

    def read(self) -> list[float]:
        """The bodies' state as World.view reads it (see :func:`read`)."""
        read(self.functions, self.ball, self.handles, self.state)
        return self.state.tolist()
