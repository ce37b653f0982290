"""Seed 002's planner: UCT over high-level actions, planned on a model of the world.

Every ``macro_ticks`` control ticks the planner decides which *macro* its robot runs next, by
UCT (UCB1 applied to a tree of macro sequences). Each rollout rebuilds a model World from the
world file's spec and the current view (poses and velocities of the ball and every robot),
plays the tree's macros for its robot down to a new leaf, then the rollout policy up to the
horizon, and scores what happened. The tree's root child with the most visits is the
decision.

**The model.** ``Observation.view`` is read only and holds no pymunk Space, so the planner
is built with the world's ``WorldSpec`` (the controller resolver hands it over) and rebuilds
a fresh World from the view for every rollout (:func:`model_world`). A fresh World from
the same start state is exact (it is how every trial starts: tick 0 bit for bit, tested);
from a mid-trial view it is an *approximate* model: the warm-started impulses of the drive
joints and of touching bodies (pymunk's contact caches), the ball's spin, the stall counters,
the recovery reflex's progress and the exact kick cooldown are not in the view. Measured
(tested): where nothing touches, the model stays within 1e-12 m of the real world over 2 s
(rounding, not bits); once a robot pushes the ball it drifts by centimetres in 2 s.
``pymunk``'s ``Space.copy()`` (a pickle round trip) is no way out: a World's Space does not
pickle (its callbacks are bound to the World and its Chipmunk handles), and even a bare
Space's copy leaves the original's trajectory at the first contact (tested), as a copy does
not carry the contact caches. So the planner plans on the rebuilt, approximate model.

**Who does what in the model.** The planning robot runs its macros; its teammates play the
rollout policy (``Striker``), the opponents' field robots ``Chaser``, and every goalie the
scripted ``Goalie`` in its world file's mode. The model knows nothing of the real
opponents' controllers: against ``block`` it still predicts a chaser.

**Macros** (each drives the robot for ``macro_ticks`` control ticks, reading the model's
view every tick):

- ``shoot``: the scripted striker: get behind the ball on the line to the wider gap beside
  the goalie, push, kick once lined up and in range (also the rollout policy).
- ``dribble``: get behind the ball on the line to the attacked goal's centre and push it
  there without kicking.
- ``pass``: get behind the ball on the line to the nearest teammate and kick it there
  (only with a teammate).
- ``intercept``: drive to where the ball will be in 0.5 s (its velocity held).
- ``zone``: drive to the point 1 m toward the attacked goal from the ball and 1 m to the side
  of it away from the nearest opponent (a place to receive a pass or a rebound).

**Reward.** +1 if the planning robot's team scores within the horizon, -1 if the other team
does (the first goal ends the rollout); otherwise, at the horizon, the ball's progress toward
the attacked goal over the rollout in half field lengths, times 0.5 and clipped to
[-0.5, 0.5].

**Budget.** ``rollouts`` per decision (deterministic: the same seed and budget give the same
decisions, as the model is deterministic and the generator only breaks ties) or
``milliseconds`` per decision (wall clock; not reproducible across machines).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from time import perf_counter, process_time

import numpy as np

from neatsoccer.control.goalie import Goalie
from neatsoccer.control.protocol import Controller, Observation
from neatsoccer.control.scripted import Chaser, Striker
from neatsoccer.control.steering import drive_to, push_ball
from neatsoccer.errors import SpecError
from neatsoccer.sim.trial import observation
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import Action, WorldView
from neatsoccer.world.world import World

EXPLORATION = 1.0
"""UCB1's exploration constant c in mean + c * sqrt(ln N / n). Rewards lie in [-1, 1], a range
of 2; c = 1 is Auer's sqrt(2) scaled to that range by 1/sqrt(2), a milder exploration that
suits the few dozen rollouts a decision affords."""

DEFAULT_ROLLOUTS = 6
"""Rollouts per decision when the name gives none (``uct``): about 25 ms of CPU a decision,
where the measured goal ratio stops rising (docs/baselines.md)."""

MACRO_TICKS = 5
"""Control ticks a macro runs before the next decision (0.5 s at the shipped 0.1 s tick)."""

HORIZON_TICKS = 30
"""Control ticks a rollout looks ahead (3 s): the tree's macros, then the rollout policy."""

TREE_DEPTH = 2
"""Macros chosen by the tree in one rollout; the rest of the horizon plays the rollout policy."""

LEAD_SECONDS = 0.5
"""How far ahead ``intercept`` aims at the ball's path (seconds, its velocity held)."""

ZONE_AHEAD = 1.0
"""Metres toward the attacked goal from the ball of the ``zone`` macro's point."""

ZONE_ASIDE = 1.0
"""Metres to the side of the ball, away from the nearest opponent, of the ``zone`` point."""

ZONE_WALL_CLEARANCE = 0.3
"""Metres the ``zone`` point keeps from the side walls."""

PROGRESS_WEIGHT = 0.5
"""The horizon heuristic's bound: ball progress (half field lengths) times this, clipped."""


# -- the search ---------------------------------------------------------------------------


@dataclass
class Node:
    """A node of the UCT tree: a sequence of macros from the root. ``value``: the sum of
    the rewards of the rollouts through it; ``visits``: how many there were."""

    visits: int = 0
    value: float = 0.0
    children: dict[str, Node] = field(default_factory=dict)

    @property
    def mean(self) -> float:
        return self.value / self.visits if self.visits else 0.0


def ucb1(parent_visits: int, child: Node, exploration: float = EXPLORATION) -> float:
    """UCB1 of a child: its mean reward plus ``exploration * sqrt(ln N / n)``; infinite
    for an unvisited child."""
    if child.visits == 0:
        return math.inf
    return child.mean + exploration * math.sqrt(math.log(parent_visits) / child.visits)


class UCTSearch:
    """UCT over a tree of action sequences, for any problem.

    ``actions(path)``: the actions available after the sequence ``path`` (empty: a leaf of
    the problem); ``simulate(path)``: the reward, in [-1, 1], of playing ``path`` then the
    rollout policy. ``depth``: the longest path the tree grows. ``rng`` breaks ties between
    equal UCB1 values (untried children come in a shuffled order), so the search is a pure
    function of the generator's state, the problem and the budget.
    """

    def __init__(self, actions: Callable[[tuple[str, ...]], Sequence[str]],
                 simulate: Callable[[tuple[str, ...]], float], rng: np.random.Generator,
                 depth: int = TREE_DEPTH, exploration: float = EXPLORATION) -> None:
        if depth < 1:
            raise ValueError(f"depth = {depth}: must be >= 1")
        if not exploration >= 0.0:
            raise ValueError(f"exploration = {exploration}: must be >= 0")
        self.actions = actions
        self.simulate = simulate
        self.rng = rng
        self.depth = depth
        self.exploration = exploration
        self.root = Node()

    def rollout(self) -> float:
        """One rollout: select by UCB1 down the tree, expand one child, simulate, back up."""
        node, path, trail = self.root, (), [self.root]
        while len(path) < self.depth:
            options = self.actions(path)
            if not options:
                break
            for action in options:
                node.children.setdefault(action, Node())
            scores = np.array([ucb1(max(node.visits, 1), node.children[a], self.exploration)
                               for a in options])
            best = np.flatnonzero(scores == scores.max())
            action = options[int(best[self.rng.integers(len(best))])]
            expanding = node.children[action].visits == 0
            node, path = node.children[action], (*path, action)
            trail.append(node)
            if expanding:
                break
        reward = float(self.simulate(path))
        for visited in trail:
            visited.visits += 1
            visited.value += reward
        return reward

    def run(self, rollouts: int | None = None, milliseconds: float | None = None) -> str:
        """Search for ``rollouts`` rollouts or ``milliseconds`` of wall clock (at least one
        rollout either way); returns the root's most visited action (ties: the higher mean,
        then the first offered)."""
        if (rollouts is None) == (milliseconds is None):
            raise ValueError("give exactly one of rollouts and milliseconds")
        if rollouts is not None:
            for _ in range(max(1, rollouts)):
                self.rollout()
        else:
            deadline = perf_counter() + milliseconds / 1000.0
            self.rollout()
            while perf_counter() < deadline:
                self.rollout()
        return self.best()

    def best(self) -> str:
        """The root's most visited action (ties: higher mean, then the first offered)."""
        options = list(self.actions(()))
        return max(options, key=lambda a: (self.root.children[a].visits,
                                           self.root.children[a].mean, -options.index(a)))


# -- the model ----------------------------------------------------------------------------


def model_world(spec: WorldSpec, view: WorldView) -> World:
    """A fresh World (Python tick) in the state the view shows: poses, velocities and spins
    of the ball and every robot, the last touch, the tick; a robot whose kicker is not ready
    gets its full cooldown. Approximate where the view is silent (see the module notes)."""
    ball = view.ball
    scenario = Scenario(ball=(ball.x, ball.y),
                        robots={n: (r.x, r.y, r.heading) for n, r in view.robots.items()})
    world = World(spec, scenario, kernels="numpy")
    world.ball.velocity = (ball.vx, ball.vy)
    for name, state in view.robots.items():
        robot = world.robots[name]
        robot.body.velocity = (state.vx, state.vy)
        robot.body.angular_velocity = state.angular_velocity
        if robot.spec.kicker.enabled and not state.kick_ready:
            robot.kick_cooldown = robot.spec.kicker.cooldown_ticks
    world.last_touch = ball.last_touch
    world.tick = view.tick
    return world


def _toward(x: float, y: float, tx: float, ty: float) -> tuple[float, float]:
    dx, dy = tx - x, ty - y
    norm = math.hypot(dx, dy) or 1.0
    return dx / norm, dy / norm


class Macro:
    """A high-level action: wheel commands for the planning robot, one control tick at a
    time, from the view (see the module notes for each)."""

    def __init__(self, name: str) -> None:
        self.name = name
        self._striker = Striker()

    def start(self) -> None:
        """A new run of this macro begins (the striker picks its gap afresh)."""
        self._striker.reset(np.random.default_rng(0))

    def act(self, obs: Observation) -> Action:
        me, view = obs.me, obs.view
        ball = view.ball
        goal = view.geometry.goal(me.attacks)
        if self.name == "shoot":
            return self._striker.act(obs)
        if self.name == "dribble":
            gx, gy = goal.centre
            return push_ball(me, ball.x, ball.y, ball.radius, _toward(ball.x, ball.y, gx, gy))
        if self.name == "pass":
            mates = view.teammates(obs.robot)
            if not mates:
                return self._striker.act(obs)
            mate = min(mates, key=lambda r: math.hypot(r.x - ball.x, r.y - ball.y))
            return push_ball(me, ball.x, ball.y, ball.radius,
                             _toward(ball.x, ball.y, mate.x, mate.y), kick=me.kick_ready)
        if self.name == "intercept":
            return drive_to(me, ball.x + ball.vx * LEAD_SECONDS, ball.y + ball.vy * LEAD_SECONDS)
        if self.name == "zone":
            ux, _ = _toward(ball.x, 0.0, goal.line_x, 0.0)
            rivals = view.opponents(obs.robot)
            side = 1.0 if ball.y <= 0 else -1.0
            if rivals:
                near = min(rivals, key=lambda r: math.hypot(r.x - ball.x, r.y - ball.y))
                side = -1.0 if near.y > ball.y else 1.0
            half_w = view.geometry.half_width - ZONE_WALL_CLEARANCE
            y = max(-half_w, min(half_w, ball.y + side * ZONE_ASIDE))
            return drive_to(me, ball.x + ux * ZONE_AHEAD, y)
        raise ValueError(f"unknown macro {self.name!r}")


MACROS = ("shoot", "dribble", "pass", "intercept", "zone")
"""The planner's high-level actions, in the order the tree offers them."""


class UCTPlanner:
    """A controller that plans its robot's next macro by UCT on a model of the world.

    ``spec``: the world file's spec (the model is rebuilt from it); ``robot``: the robot it
    plays. ``rollouts`` or ``milliseconds``: the budget per decision (rollouts by default:
    deterministic). ``macro_ticks``, ``horizon``, ``depth``, ``exploration``: see the module
    constants. ``last_ms`` and ``decisions`` record the planning cost: wall milliseconds of the
    latest decision, and each decision of this trial as (tick, macro, wall ms, CPU ms of
    this process; on a busy machine the CPU figure is the one to compare).
    """

    def __init__(self, spec: WorldSpec, robot: str, rollouts: int | None = None,
                 milliseconds: float | None = None, macro_ticks: int = MACRO_TICKS,
                 horizon: int = HORIZON_TICKS, depth: int = TREE_DEPTH,
                 exploration: float = EXPLORATION) -> None:
        if rollouts is None and milliseconds is None:
            rollouts = DEFAULT_ROLLOUTS
        if rollouts is not None and milliseconds is not None:
            raise ValueError("give at most one of rollouts and milliseconds")
        if rollouts is not None and rollouts < 1:
            raise ValueError(f"rollouts = {rollouts}: must be >= 1")
        if milliseconds is not None and not milliseconds > 0:
            raise ValueError(f"milliseconds = {milliseconds}: must be > 0")
        if macro_ticks < 1 or horizon < macro_ticks:
            raise ValueError(f"macro_ticks = {macro_ticks}, horizon = {horizon}: need "
                             f"1 <= macro_ticks <= horizon")
        self.spec = spec
        self.robot = robot
        me = spec.robot(robot)
        self.team = me.attacks
        self.rollouts = rollouts
        self.milliseconds = milliseconds
        self.macro_ticks = macro_ticks
        self.horizon = horizon
        self.depth = depth
        self.exploration = exploration
        has_mates = bool(spec.teammates(robot))
        self.macros = tuple(m for m in MACROS if has_mates or m != "pass")
        self._macro: Macro | None = None
        self._left = 0
        self._rng = np.random.default_rng(0)
        self.last_ms = 0.0
        self.decisions: list[tuple[int, str, float, float]] = []

    def reset(self, rng: np.random.Generator) -> None:
        self._rng = rng
        self._macro = None
        self._left = 0
        self.decisions = []

    def _model_controllers(self) -> dict[str, Controller]:
        controllers: dict[str, Controller] = {}
        for robot in self.spec.robots:
            if robot.name == self.robot:
                continue
            if robot.role == "goalie":
                controllers[robot.name] = Goalie(robot.goalie_mode or "active")  # type: ignore[arg-type]
            elif robot.attacks == self.team:
                controllers[robot.name] = Striker()
            else:
                controllers[robot.name] = Chaser()
        rng = np.random.default_rng(0)
        for controller in controllers.values():
            controller.reset(rng)
        return controllers

    def simulate(self, view: WorldView, path: tuple[str, ...]) -> float:
        """The reward of playing ``path`` (macro names) then the rollout policy from the
        state ``view`` shows, on a fresh model (see the module notes)."""
        world = model_world(self.spec, view)
        others = self._model_controllers()
        goal_x = world.geometry.goal(self.team).line_x
        start = abs(goal_x - view.ball.x)
        plan = [Macro(name) for name in path] + [Macro("shoot")]
        for macro in plan:
            macro.start()
        state = view
        for tick in range(self.horizon):
            macro = plan[min(tick // self.macro_ticks, len(plan) - 1)]
            actions = {self.robot: macro.act(observation(state, self.robot))}
            for name, controller in others.items():
                actions[name] = controller.act(observation(state, name))
            for event in world.step(actions):
                if event.kind == "goal":
                    return 1.0 if event.scoring_team == self.team else -1.0
            state = world.view()
        progress = (start - abs(goal_x - state.ball.x)) / (self.spec.field.length / 2)
        return max(-PROGRESS_WEIGHT, min(PROGRESS_WEIGHT, PROGRESS_WEIGHT * progress))

    def decide(self, view: WorldView) -> str:
        """Search from the state ``view`` shows; the macro to run next."""
        search = UCTSearch(lambda path: self.macros if len(path) < self.depth else (),
                           lambda path: self.simulate(view, path), self._rng,
                           depth=self.depth, exploration=self.exploration)
        return search.run(self.rollouts, self.milliseconds)

    def act(self, obs: Observation) -> Action:
        if self._left == 0 or self._macro is None:
            started, cpu = perf_counter(), process_time()
            name = self.decide(obs.view)
            self.last_ms = (perf_counter() - started) * 1000.0
            self.decisions.append((obs.tick, name, self.last_ms,
                                   (process_time() - cpu) * 1000.0))
            self._macro = Macro(name)
            self._macro.start()
            self._left = self.macro_ticks
        self._left -= 1
        return self._macro.act(obs)

    def __repr__(self) -> str:
        budget = f"{self.milliseconds:g}ms" if self.milliseconds is not None \
            else str(self.rollouts)
        return f"uct:{budget}"


def uct_controller(name: str, spec: WorldSpec, robot: str, key: str = "controller"
                   ) -> UCTPlanner:
    """The planner a controller name stands for: ``uct`` (``DEFAULT_ROLLOUTS`` rollouts a
    decision), ``uct:N`` (N rollouts), ``uct:Tms`` (T milliseconds of wall clock)."""
    budget = name.partition(":")[2]
    try:
        if not budget:
            return UCTPlanner(spec, robot)
        if budget.endswith("ms"):
            return UCTPlanner(spec, robot, milliseconds=float(budget[:-2]))
        return UCTPlanner(spec, robot, rollouts=int(budget))
    except ValueError as exc:
        raise SpecError("command line", key, name,
                        f"uct's budget is a number of rollouts (uct:200) or milliseconds "
                        f"(uct:50ms), > 0 ({exc})") from None
