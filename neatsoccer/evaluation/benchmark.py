"""``evaluate``: the benchmark. A player genome plays N held-out scenarios per condition.

Held-out scenarios: trial i of condition c uses the scenario seed (HELD_OUT, seed, c, i). Every
training scenario seed is (run seed, generation, 7, trial) (see ``evolution.matches``), so the
two never coincide: the first entry of a held-out seed, ``HELD_OUT``, is larger than any run
seed the CLI accepts. The same command and seed always give the same numbers.

The default conditions are the study's three goalie modes, each without a defender (a phase-1
world) and with one (the phase-2 world, the goalie mode overridden), in the study's geometry:
the ``*_wall_v1`` worlds, whose goals span their end walls as the study's coloured walls did.
The mouth conditions are the same in the ``*_v1`` worlds, whose goals are 1.2 m mouths, the
harder variant.
"""

from __future__ import annotations

import functools
import math
import multiprocessing
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.control.protocol import Controller
from neatsoccer.control.qpolicy import policy_kind
from neatsoccer.control.resolve import names_genome_file, resolve_controller
from neatsoccer.errors import SpecError, missing
from neatsoccer.evaluation.wilson import ScoringRate
from neatsoccer.fitness.goals import goal_record
from neatsoccer.fitness.trace import Trace
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import CameraRig
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world

HELD_OUT = 2**32 + 17
"""First entropy word of every held-out scenario seed (run seeds are below 2**32)."""


@dataclass(frozen=True)
class Condition:
    """One evaluation setting: a world, the goalie's mode, and whether a defender plays."""

    world: str
    goalie: str
    defender: bool

    @property
    def label(self) -> str:
        return f"{self.goalie} goalie" + (" + defender" if self.defender else "")


MOUTH_CONDITIONS = (
    Condition("phase1_static_v1", "static", False),
    Condition("phase1_track_v1", "track", False),
    Condition("phase1_active_v1", "active", False),
    Condition("phase2_v1", "static", True),
    Condition("phase2_v1", "track", True),
    Condition("phase2_v1", "active", True),
)
"""The goalie modes without and with a defender in the 1.2 m-mouth worlds (``--mouth-goals``),
the harder variant of the study's geometry."""


def with_wall_goals(condition: Condition) -> Condition:
    """The same condition in its world's wall twin (``phase2_v1`` -> ``phase2_wall_v1``)."""
    world = condition.world
    if not world.endswith("_v1") or world.endswith("_wall_v1"):
        raise ValueError(f"world {world!r} has no wall twin (only a *_v1 world that is not "
                         f"itself a wall world has one)")
    return Condition(world.removesuffix("_v1") + "_wall_v1", condition.goalie,
                     condition.defender)


WALL_CONDITIONS = tuple(with_wall_goals(c) for c in MOUTH_CONDITIONS)
"""The mouth conditions in the wall worlds (goals across the end walls, as in the study)."""

DEFAULT_CONDITIONS = WALL_CONDITIONS
"""What ``evaluate`` and ``compare`` judge in unless told otherwise: the study's geometry."""


def conditions_for(worlds: Sequence[str] | None,
                   mouth_goals: bool = False) -> tuple[Condition, ...]:
    """The default conditions (the wall worlds; the 1.2 m-mouth worlds with ``mouth_goals``),
    or one per named world (its own goalie mode, a defender if the world has one)."""
    if worlds and mouth_goals:
        raise ValueError(f"worlds {', '.join(worlds)} named with mouth_goals: name worlds or "
                         f"ask for the mouth goals, not both")
    if not worlds:
        return MOUTH_CONDITIONS if mouth_goals else DEFAULT_CONDITIONS
    chosen = []
    for world in worlds:
        spec = load_world(world)
        chosen.append(Condition(world, spec.goalie_mode,
                                any(r.role == "defender" for r in spec.robots)))
    return tuple(chosen)


@dataclass(frozen=True)
class ConditionResult(ScoringRate):
    condition: Condition
    trials: int
    scored: int
    """Trials in which the player scored (in the goal it attacks)."""
    conceded: int
    """Goals in the player's own goal."""
    mean_time_to_goal_s: float | None
    """Mean seconds to the first goal, over the scoring trials."""

    def to_json(self) -> dict[str, Any]:
        low, high = self.interval
        return {"world": self.condition.world, "goalie": self.condition.goalie,
                "defender": self.condition.defender, "trials": self.trials,
                "goals": self.scored, "scoring_rate": self.rate, "wilson95": [low, high],
                "mean_time_to_goal_s": self.mean_time_to_goal_s, "conceded": self.conceded}


def recorded_camera(player: str, defender: str | None = None) -> CameraSpec:
    """The camera held-out play judges ``player`` through when none is given. A trial has one
    camera for all its robots, and it is the player's: the one the player's genome file
    records (the camera it was evolved with), or the default camera for a genome file that
    records none. A scripted player has no camera of its own and gets the one the
    ``defender``'s genome file records, if any. A defender file that records a camera other
    than a genome player's is a SpecError naming it; one that records none plays through the
    player's camera (as the shipped defender does)."""
    theirs = _recorded(defender) if defender else None
    if not names_genome_file(player):
        return theirs or CameraSpec()
    mine = _recorded(player) or CameraSpec()
    if theirs is not None and theirs != mine:
        raise SpecError(defender, "camera", missing(),
                        f"the defender was evolved with another camera than the player "
                        f"{player}; a held-out trial has one camera for both")
    return mine


def _recorded(name: str) -> CameraSpec | None:
    """The camera a genome file records (None for scripted controllers and files without)."""
    if not names_genome_file(name) or policy_kind(name) is not None:
        return None  # a policy file plays from the global view: no camera of its own
    return load_genome_file(name).camera


@dataclass(frozen=True)
class EvaluationJob:
    player: str
    defender: str
    camera: CameraSpec
    ticks: int
    defender_every: int
    seed: int

    @classmethod
    def of(cls, player: str, defender: str, camera: CameraSpec | None, ticks: int,
           defender_every: int, seed: int) -> EvaluationJob:
        """A job with ``camera``, or with :func:`recorded_camera` when it is None."""
        return cls(player, defender, camera or recorded_camera(player, defender), ticks,
                   defender_every, seed)


@functools.lru_cache(maxsize=16)
def setup_condition(job: EvaluationJob, condition: Condition) -> tuple[Any, dict, dict, dict, str]:
    """World, controllers, cameras and handicaps for a condition, built once per process
    (controllers and cameras are reset at the start of every trial)."""
    spec = load_world(condition.world)
    controllers, seeing = {}, []
    for robot in spec.robots:
        if robot.role == "player":
            controllers[robot.name] = resolve_controller(job.player, spec, robot.name, "GENOME")
            seeing.append(robot.name)
        elif robot.role == "goalie":
            controllers[robot.name] = resolve_controller(f"goalie:{condition.goalie}", spec,
                                                         robot.name, "goalie")
        elif robot.role == "defender" and condition.defender:
            controllers[robot.name] = resolve_controller(job.defender, spec, robot.name,
                                                         "--defender")
            seeing.append(robot.name)
    cameras = CameraRig(job.camera, seeing)
    act_every = {r.name: job.defender_every for r in spec.robots if r.role == "defender"}
    player = next(r.name for r in spec.robots if r.role == "player")
    return spec, controllers, cameras, act_every, player


def held_out_trial(job: EvaluationJob, index: int, condition: Condition, trial: int,
                   wrap_player: Callable[[Controller], Controller] | None = None
                   ) -> tuple[Trace, str]:
    """Trial ``trial`` of condition number ``index``, exactly as ``evaluate`` plays it: its
    Trace and the player's robot name. ``wrap_player``, if given, is called with the
    controller of each robot of role ``player`` and the trial plays what it returns (a
    benchmark times their decisions so)."""
    spec, controllers, cameras, act_every, player = setup_condition(job, condition)
    if wrap_player is not None:
        controllers = {name: wrap_player(c) if spec.robot(name).role == "player" else c
                       for name, c in controllers.items()}
    trace = run_trial(spec, (HELD_OUT, job.seed, index, trial), controllers, cameras,
                      TrialOptions(ticks=job.ticks, act_every=act_every))
    return trace, player


def held_out_outcome(job: EvaluationJob, index: int, condition: Condition, trial: int,
                     wrap_player: Callable[[Controller], Controller] | None = None
                     ) -> tuple[int, int, int | None, int]:
    """:func:`held_out_trial`'s outcome: (condition number, goals for, first goal tick, goals
    against) of the player's side."""
    trace, player = held_out_trial(job, index, condition, trial, wrap_player)
    record = goal_record(trace, player)
    return index, record.goals_for, record.first_goal_tick, record.goals_against


def play_held_out(args: tuple[EvaluationJob, int, Condition, int]
                  ) -> tuple[int, int, int | None, int]:
    """One held-out trial, ``(job, condition number, condition, trial)``: its
    :func:`held_out_outcome`. A pool can map it."""
    return held_out_outcome(*args)


_play = play_held_out


def _outcomes(job: EvaluationJob, conditions: Sequence[Condition], trials: int,
              workers: int, played: Sequence[int] | None = None
              ) -> list[tuple[int, int, int | None, int]]:
    """:func:`_play`'s outcome of every trial of the conditions numbered ``played`` (default:
    all), condition by condition, trial by trial. A condition's number picks its scenarios."""
    chosen = list(range(len(conditions)) if played is None else played)
    if len(set(chosen)) != len(chosen) or not all(0 <= i < len(conditions) for i in chosen):
        raise ValueError(f"played = {chosen}: condition numbers must be distinct, from 0 to "
                         f"{len(conditions) - 1}")
    for i in chosen:  # fail early, in this process, on a bad name or file
        setup_condition(job, conditions[i])
    tasks = [(job, i, conditions[i], t) for i in chosen for t in range(trials)]
    if workers > 1:
        with multiprocessing.get_context("spawn").Pool(workers) as pool:
            return pool.map(_play, tasks, chunksize=max(1, len(tasks) // (8 * workers)))
    return [_play(task) for task in tasks]


def scored_by_trial(player: str, conditions: Sequence[Condition], trials: int, seed: int,
                    defender: str = "chase", camera: CameraSpec | None = None,
                    ticks: int = 250, defender_every: int = 4, workers: int = 1,
                    played: Sequence[int] | None = None) -> dict[int, list[bool]]:
    """Whether the player scored in each held-out trial, by condition number: the trials
    :func:`evaluate` plays with these ``conditions``, in order (``played``, if given, names
    the condition numbers to play; the others are skipped, not renumbered). Two players or
    two defenders compared on the same scenarios give paired outcomes (see
    :class:`~neatsoccer.evaluation.paired.PairedResult`)."""
    job = EvaluationJob.of(player, defender, camera, ticks, defender_every, seed)
    found: dict[int, list[bool]] = {}
    for index, goals_for, _, _ in _outcomes(job, conditions, trials, workers, played):
        found.setdefault(index, []).append(goals_for > 0)
    return found


def scored_on_same_scenarios(players: Sequence[str], conditions: Sequence[Condition],
                             trials: int, seed: int, defender: str = "chase",
                             camera: CameraSpec | None = None, ticks: int = 250,
                             defender_every: int = 4, pool: Any = None
                             ) -> list[dict[str, list[bool]]]:
    """Whether each player scored in each held-out trial, by condition label: every player on
    the same scenarios (the ones :func:`evaluate` plays with ``seed``), so that their
    differences are paired. ``pool``, if given, is a process pool (``spawn`` context) that plays
    the trials of all the players in one map; without it they are played here."""
    jobs = [EvaluationJob.of(str(p), defender, camera, ticks, defender_every, seed)
            for p in players]
    scored: list[dict[str, list[bool]]] = [{c.label: [] for c in conditions} for _ in jobs]
    for k, played in enumerate(scored_jobs(jobs, conditions, trials, pool)):
        for condition, outcomes in zip(conditions, played, strict=True):
            scored[k][condition.label] += outcomes
    return scored


def scored_jobs(jobs: Sequence[EvaluationJob], conditions: Sequence[Condition], trials: int,
                pool: Any = None) -> list[list[list[bool]]]:
    """Whether each job's player scored in each held-out trial of each condition
    (``[job][condition][trial]``), as :func:`scored_on_same_scenarios` plays them; each job
    has its own player and camera, and jobs of the same seed, ticks, defender and
    ``defender_every`` play the same scenarios."""
    tasks = [(k, job, i, condition, t) for k, job in enumerate(jobs)
             for i, condition in enumerate(conditions) for t in range(trials)]
    for job in jobs:  # fail early, in this process, on a bad name or file
        for condition in conditions:
            setup_condition(job, condition)
    outcomes = pool.map(_play_numbered, tasks, chunksize=max(1, len(tasks) // 32)) \
        if pool is not None else [_play_numbered(task) for task in tasks]
    scored: list[list[list[bool]]] = [[[] for _ in conditions] for _ in jobs]
    for k, index, goals_for in outcomes:  # in task order: trial by trial
        scored[k][index].append(goals_for > 0)
    return scored


def _play_numbered(args: tuple[int, EvaluationJob, int, Condition, int]) -> tuple[int, int, int]:
    """:func:`_play` for player number ``k``: (k, condition index, goals for)."""
    k, *task = args
    index, goals_for, _, _ = _play(tuple(task))
    return k, index, goals_for


def evaluate(player: str, conditions: Sequence[Condition], trials: int, seed: int,
             defender: str = "chase", camera: CameraSpec | None = None, ticks: int = 250,
             defender_every: int = 4, workers: int = 1) -> list[ConditionResult]:
    """Play ``trials`` held-out scenarios per condition; results per condition, in order.

    ``player`` and ``defender`` are controller names (genome files, ``chase``, ...). With
    ``workers`` > 1 the trials run in a process pool; the numbers are the same.
    """
    job = EvaluationJob.of(player, defender, camera, ticks, defender_every, seed)
    outcomes = _outcomes(job, conditions, trials, workers)
    control_dt = {c.world: load_world(c.world).physics.control_dt for c in conditions}
    results = []
    for index, condition in enumerate(conditions):
        mine = [o for o in outcomes if o[0] == index]
        scored = [o for o in mine if o[1] > 0]
        times = [(o[2] + 1) * control_dt[condition.world] for o in scored if o[2] is not None]
        results.append(ConditionResult(
            condition, len(mine), len(scored), sum(o[3] for o in mine),
            math.fsum(times) / len(times) if times else None))
    return results


def results_table(results: Sequence[ConditionResult]) -> list[str]:
    """A plain-text table, one line per condition."""
    lines = [f"{'condition':<26}{'trials':>7}{'goals':>7}{'rate':>7}  {'wilson 95%':<15}"
             f"{'to goal':>8}{'conceded':>9}"]
    for result in results:
        low, high = result.interval
        to_goal = f"{result.mean_time_to_goal_s:.1f} s" if result.mean_time_to_goal_s else "-"
        lines.append(f"{result.condition.label:<26}{result.trials:>7}{result.scored:>7}"
                     f"{result.rate:>7.0%}  [{low:.2f}, {high:.2f}]   {to_goal:>8}"
                     f"{result.conceded:>9}")
    return lines
