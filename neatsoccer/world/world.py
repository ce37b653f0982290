"""The World: one trial's pymunk Space with field, goals, ball and robots.

Build a fresh World for every trial (restoring positions into an old Space does not reproduce
pymunk's contact caches). ``step`` advances one control tick: it takes each robot's Action,
runs ``spec.physics.substeps`` physics steps, and returns the tick's events. With the ``numba``
kernels (the default when numba imports; see :mod:`neatsoccer.kernels`) the tick runs in
compiled code (:mod:`neatsoccer.world.compiled`) with the same bits.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping

import numpy as np
import pymunk

from neatsoccer.kernels import Kernels, check_kernels, default_kernels
from neatsoccer.world import chipmunk as cp
from neatsoccer.world.geometry import FieldGeometry, field_geometry
from neatsoccer.world.robot import Robot
from neatsoccer.world.scenario import Scenario, draw_scenario
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import STOP, Action, BallState, Event, RobotState, WorldView

WALL, BALL, ROBOT, GOAL_SENSOR = 1, 2, 3, 4
COLLISION_SLOP = 0.002
"""Metres of allowed overlap. pymunk's default (0.1) assumes pixels; in metres it is a hand."""


def _robot_state(fields: tuple) -> RobotState:
    """A RobotState from its fields in order, without keyword parsing (the view builds one
    per robot every tick)."""
    return tuple.__new__(RobotState, fields)


class World:
    """A soccer world built from a WorldSpec and a Scenario (start poses).

    ``kernels``: what ``step`` and ``view`` compute with (default: :func:`default_kernels
    <neatsoccer.kernels.default_kernels>`); ``numpy`` is the Python reference. By default, where
    the compiled tick cannot call Chipmunk (see :func:`~neatsoccer.world.compiled.calls_problem`)
    the world warns and ticks in Python; asked for ``numba`` by name, it raises."""

    def __init__(self, spec: WorldSpec, scenario: Scenario,
                 kernels: Kernels | None = None) -> None:
        self.kernels = default_kernels() if kernels is None else check_kernels(kernels)
        compiled = None
        if self.kernels == "numba":
            from neatsoccer.world import compiled

            problem = compiled.calls_problem()
            if problem is not None:
                if kernels is not None:
                    compiled.check_calls()  # asked for by name: an error
                warnings.warn(f"{problem}: the world ticks in Python", RuntimeWarning,
                              stacklevel=2)
                self.kernels, compiled = "numpy", None
        self.spec = spec
        self.scenario = scenario
        self.geometry: FieldGeometry = field_geometry(spec)
        self.tick = 0
        self._substeps = spec.physics.substeps
        self._physics_dt = spec.physics.physics_dt

        space = pymunk.Space()
        space.iterations = spec.physics.iterations
        space.collision_slop = COLLISION_SLOP
        space.damping = 1.0
        self.space = space
        self._add_walls()
        self._add_goal_sensors()
        self._add_ball(scenario.ball)

        self.robots: dict[str, Robot] = {}
        self._robot_of_shape: dict[pymunk.Shape, str] = {}
        missing = [r.name for r in spec.robots if r.name not in scenario.robots]
        if missing:
            raise ValueError(f"scenario has no pose for robots {missing}")
        # The compiled tick keeps the robots' per-tick state in arrays, one row per robot.
        arrays = compiled.robot_arrays(len(spec.robots)) if compiled else None
        for index, robot_spec in enumerate(spec.robots):
            pose = scenario.robots[robot_spec.name]
            robot = Robot(robot_spec, space, pose, ROBOT) if compiled is None else \
                compiled.ArrayRobot(robot_spec, space, pose, ROBOT, arrays, index)
            self.robots[robot.name] = robot
            for shape in robot.shapes:
                self._robot_of_shape[shape] = robot.name

        self.last_touch: str | None = None
        self._events: list[Event] = []
        self._seen_this_tick: set[tuple] = set()
        self._goal_scored = False
        self._view: WorldView | None = None
        space.on_collision(BALL, ROBOT, begin=self._ball_robot_begin,
                           separate=self._ball_robot_separate)
        space.on_collision(ROBOT, ROBOT, begin=self._robot_robot_begin)
        space.on_collision(ROBOT, WALL, begin=self._robot_wall_begin)
        space.on_collision(BALL, GOAL_SENSOR, begin=self._ball_goal_begin)
        # A zero step lets pymunk run its own checks once; the hot path then calls Chipmunk.
        space.step(0.0)
        self._space = cp.handle(space)
        self._ball = cp.handle(self.ball)
        self._compiled = None if compiled is None else compiled.CompiledTick(self, arrays)

    @classmethod
    def from_rng(cls, spec: WorldSpec, rng: np.random.Generator) -> World:
        """A world whose start poses are drawn from the world file's distributions with rng."""
        return cls(spec, draw_scenario(spec, rng))

    # -- construction ---------------------------------------------------------------------

    def _add_walls(self) -> None:
        fld = self.spec.field
        static = self.space.static_body
        for wall in self.geometry.walls:
            shape = pymunk.Segment(static, (wall.x0, wall.y0), (wall.x1, wall.y1),
                                   wall.thickness / 2)
            shape.elasticity = fld.wall_elasticity if wall.goal is None else \
                self.spec.goal(wall.goal).net_elasticity
            shape.friction = fld.wall_friction
            shape.collision_type = WALL
            self.space.add(shape)

    def _add_goal_sensors(self) -> None:
        """A sensor inside each goal recess that the ball touches only once wholly past the
        line, so the begin callback is the goal."""
        radius = self.spec.ball.radius
        self._goal_of_sensor: dict[pymunk.Shape, str] = {}
        for side, goal in self.geometry.goals.items():
            near = goal.line_x - goal.inward * 2 * radius
            far = goal.back_x
            m = goal.mouth_half_width
            sensor = pymunk.Poly(self.space.static_body,
                                 [(near, -m), (far, -m), (far, m), (near, m)])
            sensor.sensor = True
            sensor.collision_type = GOAL_SENSOR
            self.space.add(sensor)
            self._goal_of_sensor[sensor] = side

    def _add_ball(self, position: tuple[float, float]) -> None:
        spec = self.spec.ball
        body = pymunk.Body(spec.mass, pymunk.moment_for_circle(spec.mass, 0, spec.radius))
        body.position = position
        shape = pymunk.Circle(body, spec.radius)
        shape.elasticity = spec.elasticity
        shape.friction = spec.friction
        shape.collision_type = BALL
        # Rolling friction is a per-body damping of the ball (the Space's damping stays 1). It is
        # applied as two half-decays around each control tick's physics steps (Strang
        # splitting): exact velocity at tick boundaries, distance within 0.02% of the smooth
        # decay, and no Python callback inside pymunk's step (a velocity_func costs more than
        # the physics step itself).
        control_dt = self.spec.physics.control_dt
        self._ball_half_decay = math.exp(-0.5 * spec.rolling_damping * control_dt)
        self.space.add(body, shape)
        self.ball = body
        self.ball_shape = shape

    # -- collision callbacks (run inside space.step) ---------------------------------------

    def _once(self, key: tuple, event: Event) -> None:
        if key not in self._seen_this_tick:
            self._seen_this_tick.add(key)
            self._events.append(event)

    def _ball_robot_begin(self, arbiter: pymunk.Arbiter, _space, _data) -> None:
        name = self._robot_of_shape[arbiter.shapes[1]]
        self.robots[name].ball_contacts += 1
        self.last_touch = name
        self._once(("touch", name), Event("touch", self.tick, robot=name))

    def _ball_robot_separate(self, arbiter: pymunk.Arbiter, _space, _data) -> None:
        name = self._robot_of_shape.get(arbiter.shapes[1])
        if name is not None:
            robot = self.robots[name]
            robot.ball_contacts = max(0, robot.ball_contacts - 1)

    def _robot_robot_begin(self, arbiter: pymunk.Arbiter, _space, _data) -> None:
        a, b = (self._robot_of_shape[s] for s in arbiter.shapes)
        if a == b:
            return
        first, second = sorted((a, b))
        self._once(("collision", first, second),
                   Event("collision", self.tick, robot=first, other=second))

    def _robot_wall_begin(self, arbiter: pymunk.Arbiter, _space, _data) -> None:
        name = self._robot_of_shape[arbiter.shapes[0]]
        self._once(("collision", name, "wall"),
                   Event("collision", self.tick, robot=name, other="wall"))

    def _ball_goal_begin(self, arbiter: pymunk.Arbiter, _space, _data) -> None:
        side = self._goal_of_sensor[arbiter.shapes[1]]
        self._once(("goal", side), Event("goal", self.tick, robot=self.last_touch, goal=side))

    # -- stepping -------------------------------------------------------------------------

    def step(self, actions: Mapping[str, Action]) -> list[Event]:
        """Advance one control tick. Robots missing from ``actions`` stand still.

        Returns the events of this tick, in the order they happened.
        """
        if self._compiled is not None:
            return self._compiled.step(actions)
        events = self.begin_tick()
        for name, robot in self.robots.items():
            kick = robot.command(actions.get(name, STOP))
            if robot.kick_cooldown > 0:
                robot.kick_cooldown -= 1
            elif kick and robot.spec.kicker.enabled:
                robot.kick_cooldown = robot.spec.kicker.cooldown_ticks
                self.fire_kicker(name, robot, events)

        self._damp_ball()
        step, space, dt = cp.space_step, self._space, self._physics_dt
        for _ in range(self._substeps):
            step(space, dt)
        self._damp_ball()

        for name, robot in self.robots.items():
            if robot.update_stall():
                events.append(Event("stall", self.tick, robot=name))
        self.tick += 1
        return events

    def begin_tick(self) -> list[Event]:
        """Start a control tick: its (empty) event list, which the collision callbacks and
        the kicks fill. ``step`` calls this; so does compiled code that makes a tick's calls
        itself (:mod:`neatsoccer.world.compiled`, :mod:`neatsoccer.sim.compiled`)."""
        self._events = events = []
        self._seen_this_tick = set()
        self._view = None
        return events

    def fire_kicker(self, name: str, robot: Robot, events: list[Event]) -> None:
        """``robot``'s kicker fires: the ball, if in its zone, gets the kick's impulse along
        the robot's heading; a ``kick`` event either way (appended to ``events``). Part of
        ``step``; compiled ticks call it between their calls."""
        position = self.ball.position
        hit = robot.ball_in_kick_zone(position.x, position.y, self.spec.ball.radius)
        if hit:
            self.last_touch = name
            rotation = robot.body.rotation_vector
            impulse = robot.spec.kicker.impulse
            self.kick_ball(rotation.x * impulse, rotation.y * impulse)
        events.append(Event("kick", self.tick, robot=name, hit=hit))

    def _damp_ball(self) -> None:
        ball, decay = self._ball, self._ball_half_decay
        velocity = cp.get_velocity(ball)
        if velocity.x or velocity.y:
            cp.set_velocity(ball, (velocity.x * decay, velocity.y * decay))
        spin = cp.get_angular_velocity(ball)
        if spin:
            cp.set_angular_velocity(ball, spin * decay)

    def kick_ball(self, impulse_x: float, impulse_y: float) -> None:
        """Give the ball an impulse (newton-seconds, world frame), capped at its top speed.

        The cap must be applied here, at the impulse: pymunk moves bodies with their current
        velocity at the start of a step, so an uncapped kick would carry the ball one physics
        step at full speed, far enough to tunnel a wall.
        """
        self.ball.apply_impulse_at_world_point((impulse_x, impulse_y), self.ball.position)
        vx, vy = self.ball.velocity
        speed = math.hypot(vx, vy)
        top = self.spec.ball.max_speed
        if speed > top:
            self.ball.velocity = (vx * top / speed, vy * top / speed)

    # -- reading --------------------------------------------------------------------------

    @property
    def compiled_tick(self):
        """The compiled tick (:class:`neatsoccer.world.compiled.CompiledTick`) that ``step``
        and ``view`` use, or None where the world ticks in Python (see :attr:`kernels`)."""
        return self._compiled

    @property
    def ball_half_decay(self) -> float:
        """The factor the ball's velocity and spin are multiplied by before and after a
        tick's physics steps (half a control tick of rolling friction)."""
        return self._ball_half_decay

    @property
    def space_handle(self):
        """Chipmunk's handle of the Space (see :func:`neatsoccer.world.chipmunk.handle`)."""
        return self._space

    @property
    def ball_handle(self):
        """Chipmunk's handle of the ball's body."""
        return self._ball

    @property
    def time(self) -> float:
        """Seconds since the start of the trial."""
        return self.tick * self.spec.physics.control_dt

    def view(self) -> WorldView:
        """A read-only snapshot of the current state (cached until the next ``step``)."""
        if self._view is not None:
            return self._view
        # The ball's x, y, vx, vy, then each robot's x, y, angle, vx, vy, angular velocity.
        if self._compiled is not None:
            bodies = self._compiled.read()
        else:
            position, velocity = cp.get_position(self._ball), cp.get_velocity(self._ball)
            bodies = [position.x, position.y, velocity.x, velocity.y]
            get_position, get_velocity = cp.get_position, cp.get_velocity
            get_angle, get_spin = cp.get_angle, cp.get_angular_velocity
            for robot in self.robots.values():
                body = robot.handles.body
                position, velocity = get_position(body), get_velocity(body)
                bodies += (position.x, position.y, get_angle(body), velocity.x, velocity.y,
                           get_spin(body))
        bx, by, bvx, bvy = bodies[:4]
        radius = self.spec.ball.radius
        pi, tau, make = math.pi, math.tau, _robot_state
        robots = {}
        k = 4
        for name, robot in self.robots.items():
            x, y, angle, vx, vy, spin = bodies[k:k + 6]
            k += 6
            role, colour, length, width, attacks, kicks = robot.constants
            # RobotState's fields, in order (see world.state).
            robots[name] = make((
                name, role, colour, x, y, (angle + pi) % tau - pi, vx, vy, spin,
                length, width, attacks,
                robot.gripper and robot.breakbeam(bx, by, radius), robot.stalled,
                robot.ball_contacts > 0, kicks and robot.kick_cooldown == 0))
        self._view = WorldView(
            tick=self.tick, time=self.time,
            ball=BallState(x=bx, y=by, vx=bvx, vy=bvy, radius=radius,
                           colour=self.spec.ball.colour, last_touch=self.last_touch),
            robots=robots, geometry=self.geometry,
        )
        return self._view
