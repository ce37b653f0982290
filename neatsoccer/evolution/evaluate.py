"""Playing matches: what a worker needs (built once) and what one match returns.

A worker receives an :class:`EvaluationContext` once, builds its cameras, encoders and fitness
modules from it, and then plays :class:`~neatsoccer.evolution.matches.MatchJob` after job. Jobs
carry phenotypes as plain :class:`~neatsoccer.control.network.NetworkSpec` data (never a neat
``Config``); the worker compiles each network once and keeps it while the genome lives.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from time import perf_counter
from typing import Any

from neatsoccer.control.encoders import make_encoder
from neatsoccer.control.neat_controller import NetworkController, OutputMap
from neatsoccer.control.network import CompiledNetwork
from neatsoccer.control.protocol import Controller
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.evolution.matches import Entrant, MatchJob
from neatsoccer.fitness.goals import goal_record
from neatsoccer.fitness.registry import Fitness, fitness_from_config
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import CameraRig
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.spec import WorldSpec

NETWORK_CACHE = 512


@dataclass(frozen=True)
class RoleSetup:
    """What a worker needs to drive and score one evolved role."""

    robot: str
    """The role's first robot in the main world (the one a genome file names). The genome
    plays every robot of its role, each with its own encoder and network instance."""
    encoder: str
    outputs: OutputMap
    act_every: int
    fitness: dict[str, Any]
    """The resolved fitness table (``Fitness.to_config()``)."""


@dataclass(frozen=True)
class EvaluationContext:
    """Everything constant over a run that a worker needs. Plain, picklable data."""

    world: WorldSpec
    camera: CameraSpec
    roles: dict[str, RoleSetup]
    goalie: str
    """Controller name of the scripted goalie (``goalie`` or ``goalie:<mode>``)."""
    ticks: int
    stop_on_goal: bool = False
    more_worlds: tuple[WorldSpec, ...] = ()
    """Worlds mixed in with ``world``: trial t plays in ``worlds[t % len]`` (see
    :attr:`worlds`)."""

    opponents: dict[str, tuple[str, int]] = field(default_factory=dict)
    """Role -> (controller name, act_every) of its fixed opponent (roles not evolved)."""

    @property
    def worlds(self) -> tuple[WorldSpec, ...]:
        """``world`` and then ``more_worlds``."""
        return (self.world, *self.more_worlds)


@dataclass(frozen=True)
class MatchResult:
    """One match's outcome: fitness (primary, terms) and goals per scored role. A role with
    several robots (a team) gets the mean of its robots' fitness, primary and terms alike;
    its goals are its team's (every robot of a team shares them)."""

    index: int
    fitness: dict[str, tuple[float, dict[str, float]]]
    goals: dict[str, tuple[int, int, int | None]]
    """Role -> (goals for, goals against, first goal tick) for every evolved role present."""
    ticks: int
    timings: dict[str, float] = field(default_factory=dict)


class _WorldSetup:
    """What a worker keeps per world of its context: each present role's robots and their
    encoders, the goalie's robot and its controllers by name, and the fixed opponents."""

    def __init__(self, spec: WorldSpec, roles: dict[str, RoleSetup], main: bool,
                 opponents: dict[str, tuple[str, int]]) -> None:
        self.spec = spec
        self.robots: dict[str, tuple[str, ...]] = {}
        """Role -> every robot of that role, in world-file order (a team of one or more)."""
        for role, setup in roles.items():
            found = tuple(r.name for r in spec.robots if r.role == role)
            if main:  # the main world's first robot of the role is the role's own
                found = (setup.robot, *(name for name in found if name != setup.robot))
            if found:
                self.robots[role] = found
        self.encoders = {robot: make_encoder(roles[role].encoder, spec, robot)
                         for role, robots in self.robots.items() for robot in robots}
        """Robot -> its encoder (each robot of a role has its own)."""
        goalies = [r.name for r in spec.robots if r.role == "goalie"]
        self.goalie_robot = goalies[0] if goalies else None
        self.goalies: dict[str, Controller] = {}
        self.opponents: dict[str, tuple[Controller, int]] = {
            robot.name: (resolve_controller(opponents[robot.role][0], spec, robot.name,
                                            f"opponents.{robot.role}"), opponents[robot.role][1])
            for robot in spec.robots if robot.role in opponents}
        """Robot -> (its fixed opponent's controller, act_every)."""
        self._scripts: dict[tuple[str, str], Controller] = {}

    def of_role(self, role: str) -> tuple[str, ...]:
        """Every robot of ``role`` in the world, in world-file order."""
        return tuple(r.name for r in self.spec.robots if r.role == role)

    def script(self, name: str, robot: str, role: str) -> Controller:
        """The controller ``name`` for ``robot`` (built once; reset at every trial)."""
        key = (name, robot)
        if key not in self._scripts:
            self._scripts[key] = resolve_controller(name, self.spec, robot,
                                                    f"conditions.{role}")
        return self._scripts[key]


class MatchWorker:
    """Plays matches for one context; build one per process (or Ray actor)."""

    def __init__(self, context: EvaluationContext) -> None:
        self.context = context
        self._rigs: dict[tuple[str, ...], CameraRig] = {}
        self._worlds = [_WorldSetup(spec, context.roles, i == 0, context.opponents)
                        for i, spec in enumerate(context.worlds)]
        self.fitness: dict[str, Fitness] = {
            role: fitness_from_config(setup.fitness, None, f"roles.{role}.fitness")
            for role, setup in context.roles.items()}
        self._networks: OrderedDict[tuple[str, int, int], CompiledNetwork] = OrderedDict()

    def _network(self, entrant: Entrant, copy: int = 0) -> CompiledNetwork:
        """The entrant's compiled network; ``copy`` > 0: another instance of it for a
        teammate (a recurrent network keeps its node values, so teammates must not share)."""
        key = (entrant.role, entrant.key, copy)
        compiled = self._networks.get(key)
        if compiled is None or compiled.spec != entrant.network:
            compiled = entrant.network.compile()
            self._networks[key] = compiled
            if len(self._networks) > NETWORK_CACHE:
                self._networks.popitem(last=False)
        else:
            self._networks.move_to_end(key)
        return compiled

    def _rig(self, robots: tuple[str, ...]) -> CameraRig:
        """One rig per set of camera-carrying robots (player alone, or player and defender)."""
        if robots not in self._rigs:
            self._rigs[robots] = CameraRig(self.context.camera, robots)
        return self._rigs[robots]

    def _goalie(self, world: _WorldSetup, mode: str | None) -> Controller:
        name = f"goalie:{mode}" if mode else self.context.goalie
        if name not in world.goalies:
            world.goalies[name] = resolve_controller(name, world.spec,
                                                     world.goalie_robot or "goalie", "goalie")
        return world.goalies[name]

    def play(self, job: MatchJob) -> MatchResult:
        """Play one match, in the world its trial index picks; a role whose robot that world
        lacks sits the match out (it is neither played nor scored), and a match that would
        score no role present is not played at all."""
        context = self.context
        world = self._worlds[job.trial % len(self._worlds) if job.world is None else job.world]
        timings: dict[str, float] = {}
        playing = {role: entrant for role, entrant in
                   (("player", job.player), ("defender", job.defender))
                   if entrant is not None and role in world.robots}
        score = [role for role in job.score if role in playing]
        if not score:
            return MatchResult(job.index, {}, {}, 0, timings)
        robots = {role: world.robots[role] for role in playing}
        controllers: dict[str, Controller] = {
            robot: NetworkController(self._network(entrant, i), world.encoders[robot],
                                     context.roles[role].outputs,
                                     label=f"{role}:{entrant.key}")
            for role, entrant in playing.items() for i, robot in enumerate(robots[role])}
        if world.goalie_robot is not None:
            controllers[world.goalie_robot] = self._goalie(world, job.goalie_mode)
        act_every = {robot: context.roles[r].act_every for r in playing for robot in robots[r]}
        fixed = dict(world.opponents)
        for role, name, every in job.scripted:  # a condition's script for an evolved role
            if role not in playing:  # every robot of the role plays the script, whether
                # the role is evolved here or not
                for robot in world.robots.get(role, world.of_role(role)):
                    fixed[robot] = (world.script(name, robot, role), every)
        for robot, (controller, every) in fixed.items():
            controllers[robot] = controller
            act_every[robot] = every
        options = TrialOptions(ticks=context.ticks, stop_on_goal=context.stop_on_goal,
                               act_every=act_every)
        # Opponents see through cameras too, after the evolved robots (as in `evaluate`).
        trace = run_trial(world.spec, job.seed, controllers,
                          self._rig((*(r for team in robots.values() for r in team), *fixed)),
                          options, timings)
        started = perf_counter()
        fitness = {}
        for role in score:
            fitness[role] = team_fitness(self.fitness[role], trace, robots[role])
        timings["fitness"] = perf_counter() - started
        goals = {}
        for role in playing:  # teammates share their goals: the first robot's are the team's
            record = goal_record(trace, robots[role][0])
            goals[role] = (record.goals_for, record.goals_against, record.first_goal_tick)
        return MatchResult(job.index, fitness, goals, trace.ticks, timings)


def team_fitness(fitness: Fitness, trace: Any, robots: tuple[str, ...]
                 ) -> tuple[float, dict[str, float]]:
    """The role's fitness over its robots: the mean of each robot's primary value and of each
    term (one robot: its own, unchanged). A mean, not a sum, keeps a team's fitness on one
    robot's scale, and a goal (which every robot of the team is paid for) counts once."""
    results = [fitness.evaluate(trace, robot) for robot in robots]
    if len(results) == 1:
        return results[0].primary, dict(results[0].terms)
    n = len(results)
    terms = {name: sum(r.terms[name] for r in results) / n for name in results[0].terms}
    return sum(r.primary for r in results) / n, terms
