"""Who plays whom each generation, on which scenarios.

Each generation draws its scenario seeds once and every genome plays the same ones (common
random numbers): trial t of generation g uses the scenario seed (run seed, g, t). The pairing
scheme decides the opponent of each match; a match that pairs two current genomes scores both.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from dataclasses import dataclass

import numpy as np

from neatsoccer.control.network import NetworkSpec

SCENARIO_STREAM = 7
PAIRING_STREAM = 11
CHAMPION_STREAM = 13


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
    player: Entrant
    defender: Entrant | None
    score: tuple[str, ...]
    goalie_mode: str | None
    """The goalie's mode for this match; None: the experiment's ``goalie`` setting."""


COMBINE_TRIALS = ("sum", "worst_condition")
"""The ways a genome's matches make its fitness (``combine_trials``; see :func:`combine`)."""


def condition_of(job: MatchJob, worlds: int) -> tuple[int, str | None]:
    """The condition a match plays under: its world's index in ``[world, *more_worlds]``
    (``worlds`` of them) and its goalie mode (None: the experiment's ``goalie``)."""
    return job.trial % worlds, job.goalie_mode


def combine(played: Sequence[tuple[Hashable, float]], trials: int, rule: str) -> float:
    """A genome's fitness from its matches' (condition, fitness) pairs, on the scale of
    ``trials`` matches. ``sum``: the sum, rescaled to ``trials`` matches where a pairing gave
    the genome more or fewer. ``worst_condition``: ``trials`` times the lowest of the
    conditions' mean fitness."""
    if not played:
        raise ValueError("no matches to combine")
    if rule == "sum":
        scale = trials / len(played)
        return math.fsum(value for _, value in played) * scale
    if rule != "worst_condition":
        raise ValueError(f"combine_trials = {rule!r}: must be one of {', '.join(COMBINE_TRIALS)}")
    groups: dict[Hashable, list[float]] = {}
    for condition, value in played:
        groups.setdefault(condition, []).append(value)
    return trials * min(math.fsum(values) / len(values) for values in groups.values())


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
