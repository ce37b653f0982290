"""Who plays whom each generation, on which scenarios.

Each generation draws its scenario seeds once and every genome plays the same ones (common
random numbers): trial t of generation g uses the scenario seed (run seed, g, t). The pairing
scheme decides the opponent of each match; a match that pairs two current genomes scores both.
"""

from __future__ import annotations

import bisect
import dataclasses
import math
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from neatsoccer.control.network import NetworkSpec

SCENARIO_STREAM = 7
PAIRING_STREAM = 11
CHAMPION_STREAM = 13
VALIDATION_STREAM = 17


@dataclass(frozen=True)
class Entrant:
    """A network in a match: its role, its genome key and its phenotype."""

    role: str
    key: int
    network: NetworkSpec
    generation: int


@dataclass(frozen=True)
class MatchJob:
    """One trial to play. ``score`` lists the roles whose genome this match evaluates."""

    index: int
    trial: int
    seed: tuple[int, ...]
    player: Entrant | None
    """None: a script plays the player (see ``scripted``)."""
    defender: Entrant | None
    score: tuple[str, ...]
    goalie_mode: str | None
    """The goalie's mode for this match; None: the experiment's ``goalie`` setting."""
    condition: int | None = None
    """The training condition (``[[conditions]]`` entry) this match plays; None: the trial
    index picks the world (``trial mod worlds``)."""
    world: int | None = None
    """Index of the match's world in ``[world, *more_worlds]`` of the evaluation context;
    None: ``trial mod worlds``."""
    scripted: tuple[tuple[str, str, int], ...] = ()
    """(role, controller name, act_every) of each evolved role that a fixed controller plays
    in this match instead of a genome (a condition's ``player``/``defender`` script)."""


COMBINE_TRIALS = ("sum", "worst_condition", "condition_rank")
"""The ways a genome's matches make its fitness (``combine_trials``; see :func:`combine`)."""


def condition_of(job: MatchJob, worlds: int) -> tuple[Any, ...]:
    """The condition a match plays under: its ``[[conditions]]`` entry if it has one, else its
    world's index in ``[world, *more_worlds]`` (``worlds`` of them) and its goalie mode (None:
    the experiment's ``goalie``)."""
    if job.condition is not None:
        return ("condition", job.condition)
    return job.trial % worlds, job.goalie_mode


def combine(played: Sequence[tuple[Hashable, float]], trials: int, rule: str) -> float:
    """A genome's fitness from its matches' (condition, fitness) pairs, on the scale of
    ``trials`` matches. ``sum``: the sum, rescaled to ``trials`` matches where a pairing gave
    the genome more or fewer. ``worst_condition``: ``trials`` times the lowest of the
    conditions' mean fitness. ``condition_rank`` ranks a genome against the rest of its
    population (:func:`rank_by_condition`); alone, as here, it is ``sum``."""
    if not played:
        raise ValueError("no matches to combine")
    if rule in ("sum", "condition_rank"):
        scale = trials / len(played)
        return math.fsum(value for _, value in played) * scale
    if rule != "worst_condition":
        raise ValueError(f"combine_trials = {rule!r}: must be one of {', '.join(COMBINE_TRIALS)}")
    groups: dict[Hashable, list[float]] = {}
    for condition, value in played:
        groups.setdefault(condition, []).append(value)
    return trials * min(math.fsum(values) / len(values) for values in groups.values())


def rank_by_condition(played: Mapping[Hashable, Sequence[tuple[Hashable, float]]],
                      trials: int) -> dict[Hashable, float]:
    """Each genome's fitness as its standing in the conditions it played (``condition_rank``).

    Per condition, the genomes' mean fitness there is ranked: a genome's standing is the
    share of the other genomes that did worse, ties counting half (0: the worst, 1: the best;
    1 for a genome alone). Its fitness is ``trials`` times the mean of its standings,
    each weighted by its matches in the condition. Every condition then counts by its
    trials, whatever the scale of its fitness: a goal where goals are rare lifts a genome as
    much as the whole range of an easy condition."""
    means: dict[Hashable, dict[Hashable, tuple[float, int]]] = {}
    for key, matches in played.items():
        if not matches:
            raise ValueError(f"genome {key} played no match")
        groups: dict[Hashable, list[float]] = {}
        for condition, value in matches:
            groups.setdefault(condition, []).append(value)
        means[key] = {c: (math.fsum(v) / len(v), len(v)) for c, v in groups.items()}
    standing: dict[tuple[Hashable, Hashable], float] = {}
    for condition in {c for per_key in means.values() for c in per_key}:
        values = sorted(per_key[condition][0] for per_key in means.values()
                        if condition in per_key)
        others = len(values) - 1
        for key, per_key in means.items():
            if condition in per_key:
                mean = per_key[condition][0]
                below = bisect.bisect_left(values, mean)
                ties = bisect.bisect_right(values, mean) - below - 1
                standing[key, condition] = (below + 0.5 * ties) / others if others else 1.0
    return {key: trials * math.fsum(n * standing[key, c] for c, (_, n) in per_key.items())
            / sum(n for _, n in per_key.values())
            for key, per_key in means.items()}


def scenario_seed(run_seed: int, generation: int, trial: int,
                  stream: int = SCENARIO_STREAM) -> tuple[int, ...]:
    return (run_seed, generation, stream, trial)


def goalie_for(goalie_modes: Sequence[str], trial: int) -> str | None:
    """Trial ``trial``'s goalie mode when a generation mixes ``goalie_modes`` (None: no mix)."""
    return goalie_modes[trial % len(goalie_modes)] if goalie_modes else None


def plan_matches(scheme: str, generation: int, run_seed: int, trials: int,
                 players: Sequence[Entrant], defenders: Sequence[Entrant],
                 champions: dict[str, Entrant], hall_of_fame: dict[str, Sequence[Entrant]],
                 goalie_modes: Sequence[str] = ()) -> list[MatchJob]:
    """The generation's matches, in a fixed order (results are assigned by this index).

    Trial t plays against the goalie mode ``goalie_modes[t % len]`` (see :func:`goalie_for`).

    - phase 1 (no defenders): each player plays ``trials`` matches, one per scenario.
    - ``rotation``: player i meets defender (i + t) mod D in trial t; the match scores both
      (with equal population sizes every genome plays exactly ``trials`` matches).
    - ``champion``: each player meets the defenders' champion of the previous generation and
      each defender the players' champion (in generation 0, the first genome of the other
      population).
    - ``hall_of_fame``: as ``champion``, but each match's opponent is drawn (with a generator
      seeded from the run seed and generation) from the other role's hall of fame.
    """
    jobs: list[MatchJob] = []

    def add(trial: int, player: Entrant, defender: Entrant | None, score: tuple[str, ...]):
        jobs.append(MatchJob(len(jobs), trial, scenario_seed(run_seed, generation, trial),
                             player, defender, score, goalie_for(goalie_modes, trial)))

    if not defenders:
        for player in players:
            for trial in range(trials):
                add(trial, player, None, ("player",))
        return jobs
    if scheme == "rotation":
        for i, player in enumerate(players):
            for trial in range(trials):
                add(trial, player, defenders[(i + trial) % len(defenders)],
                    ("player", "defender"))
        return jobs
    rng = np.random.default_rng([run_seed, generation, PAIRING_STREAM])

    def opponent(role: str, fallback: Entrant) -> Entrant:
        if scheme == "hall_of_fame" and hall_of_fame.get(role):
            pool = hall_of_fame[role]
            return pool[int(rng.integers(len(pool)))]
        return champions.get(role, fallback)

    for player in players:
        for trial in range(trials):
            add(trial, player, opponent("defender", defenders[0]), ("player",))
    for defender in defenders:
        for trial in range(trials):
            add(trial, opponent("player", players[0]), defender, ("defender",))
    return jobs


def plan_rejudging(generation: int, run_seed: int, trials: int,
                   candidates: dict[str, Sequence[Entrant]], opponents: dict[str, Entrant],
                   goalie_modes: Sequence[str] = ()) -> list[MatchJob]:
    """Extra matches that re-judge each role's champion candidates: ``trials`` each, on the
    scenarios (run seed, generation, CHAMPION_STREAM, t), every candidate against the other
    role's ``opponents`` entry (if that role is evolved). Each match scores only the candidate.
    """
    jobs: list[MatchJob] = []
    for role, entrants in candidates.items():
        for entrant in entrants:
            for trial in range(trials):
                if role == "player":
                    player, defender = entrant, opponents.get("defender")
                else:
                    player, defender = opponents["player"], entrant
                jobs.append(MatchJob(len(jobs), trial,
                                     scenario_seed(run_seed, generation, trial, CHAMPION_STREAM),
                                     player, defender, (role,), goalie_for(goalie_modes, trial)))
    return jobs


@dataclass(frozen=True)
class PlannedCondition:
    """A training condition as the match planner needs it (see
    :class:`~neatsoccer.evolution.experiment.TrainingCondition`): its world's index in the
    evaluation context, its goalie mode, its trials per genome, and per role ``evolved``,
    ``champion``, ``hall_of_fame``, a controller name, or ``absent`` (the world has no such
    robot), with the act_every of a scripted role."""

    world: int
    goalie: str | None
    trials: int
    player: str
    defender: str
    player_every: int = 1
    defender_every: int = 1


POOL_OPPONENTS = ("champion", "hall_of_fame")
"""Opponent kinds drawn from the other population's past champions."""


def plan_condition_matches(conditions: Sequence[PlannedCondition], generation: int,
                           run_seed: int, players: Sequence[Entrant],
                           defenders: Sequence[Entrant], champions: dict[str, Entrant],
                           hall_of_fame: dict[str, Sequence[Entrant]],
                           stream: int = SCENARIO_STREAM, fixed_seeds: bool = False
                           ) -> list[MatchJob]:
    """The generation's matches when the experiment lists ``[[conditions]]``, in a fixed
    order. Trials are numbered across the conditions (condition 0's first, then condition
    1's ...), and trial k of the generation uses the scenario seed (run seed, generation,
    ``stream``, k) for every genome that plays it (common random numbers); with
    ``fixed_seeds`` the generation is left out, (run seed, ``stream``, k), so the same
    scenarios come back every generation (validation).

    Per condition of ``trials`` n:

    - both roles ``evolved``: player i meets defender (i + t) mod D in its trial t, and the
      match scores both (the rotation pairing);
    - one role ``evolved`` and the other a controller name: each genome of the evolved role
      plays n matches against that script, scored for it alone;
    - the other role ``champion`` / ``hall_of_fame``: against the other population's latest
      champion / one drawn from its hall of fame (seeded by run seed and generation; before
      the first champion, the other population's first genome);
    - the other role ``absent`` (a world without its robot): the evolved role plays alone.
    """
    jobs: list[MatchJob] = []
    rng = np.random.default_rng([run_seed, generation, PAIRING_STREAM])
    populations = {"player": players, "defender": defenders}

    def opponent(role: str, kind: str, every: int
                 ) -> tuple[Entrant | None, tuple[tuple[str, str, int], ...]]:
        """Who plays ``role`` against the other role's genome: an entrant, or a script."""
        if kind == "absent":
            return None, ()
        if kind in POOL_OPPONENTS:
            pool = hall_of_fame.get(role) if kind == "hall_of_fame" else None
            if pool:
                return pool[int(rng.integers(len(pool)))], ()
            fallback = populations[role][0] if populations[role] else None
            return champions.get(role, fallback), ()
        return None, ((role, kind, every),)

    first = 0  # the condition's first trial number in the generation
    for index, condition in enumerate(conditions):
        for trial, player, defender, score, scripted in _condition_pairings(
                condition, populations, opponent):
            k = first + trial
            seed = (run_seed, stream, k) if fixed_seeds else \
                scenario_seed(run_seed, generation, k, stream)
            jobs.append(MatchJob(len(jobs), k, seed, player, defender, score,
                                 condition.goalie, index, condition.world, scripted))
        first += condition.trials
    return jobs


def _condition_pairings(condition: PlannedCondition,
                        populations: dict[str, Sequence[Entrant]], opponent: Any
                        ) -> list[tuple[int, Entrant | None, Entrant | None, tuple[str, ...],
                                        tuple[tuple[str, str, int], ...]]]:
    """(trial, player, defender, scored roles, scripts) of one condition's matches, in
    order; ``opponent(role, kind, every)`` gives who plays a role that is not evolved."""
    roles = {"player": condition.player, "defender": condition.defender}
    every = {"player": condition.player_every, "defender": condition.defender_every}
    found = []
    if roles["player"] == "evolved" and roles["defender"] == "evolved":
        defenders = populations["defender"]
        for i, player in enumerate(populations["player"]):
            for trial in range(condition.trials):
                found.append((trial, player, defenders[(i + trial) % len(defenders)],
                              ("player", "defender"), ()))
        return found
    for role, other in (("player", "defender"), ("defender", "player")):
        if roles[role] != "evolved":
            continue
        for entrant in populations[role]:
            for trial in range(condition.trials):
                rival, scripted = opponent(other, roles[other], every[other])
                pair = {role: entrant, other: rival}
                found.append((trial, pair["player"], pair["defender"], (role,), scripted))
    return found


def plan_candidate_matches(conditions: Sequence[PlannedCondition],
                           candidates: dict[str, Sequence[Entrant]],
                           opponents: dict[str, Entrant], trials: int, run_seed: int,
                           generation: int, stream: int, fixed_seeds: bool = False
                           ) -> list[MatchJob]:
    """Matches that judge each role's ``candidates``: ``trials`` per condition in which the
    role is evolved, every candidate on the same scenarios, against the condition's scripts
    and, where the other role is evolved, against ``opponents[other role]``. Each match
    scores only its candidate. Scenario seeds as :func:`plan_condition_matches` with
    ``stream`` (and ``fixed_seeds``), the trials numbered over the role's own conditions;
    ``job.condition`` is the condition's index in the full list."""
    jobs: list[MatchJob] = []
    for role, entrants in candidates.items():
        other = "defender" if role == "player" else "player"
        mine = [dataclasses.replace(
            condition, trials=trials if getattr(condition, role) == "evolved" else 0,
            **{other: "champion" if getattr(condition, other) == "evolved"
               else getattr(condition, other)})
            for condition in conditions]
        populations = {role: entrants, other: ()}
        jobs.extend(plan_condition_matches(
            mine, generation, run_seed, populations["player"], populations["defender"],
            {other: opponents[other]} if other in opponents else {}, {}, stream, fixed_seeds))
    return [dataclasses.replace(job, index=i) for i, job in enumerate(jobs)]
