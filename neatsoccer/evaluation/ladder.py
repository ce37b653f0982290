"""``ladder``: a player against every opponent of a documented ladder, and ``league``: a set of
controllers against each other, on held-out scenarios.

Seed 000 trained and judged its team up a ladder of opponents: the empty field, the stationary
"null" team, then scripted teams of growing strength. neatsoccer's ladder (:data:`LADDER`) is
the same idea over the opponents this project has: the study's three goalies alone (seed 004's
phase-1 worlds), then the active goalie with a defender in the phase-2 world: ``stop`` (the
null team), the scripted ``chase`` (a ball contester that pushes the ball at the player's
goal), seed 000's potential-field defender and team, and the shipped co-evolved defender.
Each rung is one line of the table; another system's opponent is one more line.

Held-out scenarios follow ``panel``'s numbering (``PANEL_CONDITIONS``): trial ``t`` of a rung
plays scenario seed ``(HELD_OUT, seed, n, t)`` with ``n`` its world's panel number, so every
rung in the phase-2 world plays the same scenarios as each other and as the panel's defender
columns (their differences are paired), and the player's rate against ``stop`` here is the
panel's ``player vs stop`` for the same seed and trials.

Each row gives the scoring rate (the share of trials in which the player's side scored) with
its Wilson 95% interval, the trials in which it conceded, and seed 000's score-rate (the mean
over trials of Equation 1, see :mod:`~neatsoccer.evaluation.score_rate`).
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from neatsoccer.control.resolve import names_genome_file, resolve_controller
from neatsoccer.evaluation.benchmark import Condition, EvaluationJob, play_held_out, setup_condition
from neatsoccer.evaluation.panel import PANEL_CONDITIONS, WITH_DEFENDER
from neatsoccer.evaluation.score_rate import score_rate
from neatsoccer.evaluation.wilson import ScoringRate
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world

SHIPPED_DEFENDER = "genomes/phase2-seed1-defender.json"
"""The shipped co-evolved defender, relative to a checkout (``make evolve`` makes it)."""


@dataclass(frozen=True)
class Rung:
    """One opponent of the ladder: a world, its goalie's mode, and the controller of its
    defending field players (None: the world has none, or they stand still unplayed)."""

    label: str
    world: str
    goalie: str
    defender: str | None
    scenarios: int
    """The held-out scenario set: the panel's number of this world's condition."""
    source: str
    """Where the opponent comes from (a source document, or neatsoccer itself)."""

    @property
    def condition(self) -> Condition:
        return Condition(self.world, self.goalie, self.defender is not None)


PHASE2 = PANEL_CONDITIONS[WITH_DEFENDER].world


def defender_rung(name: str, source: str = "named") -> Rung:
    """A rung in the phase-2 world: the active goalie and ``name`` as the defender."""
    shown = Path(name).name if names_genome_file(name) else name
    return Rung(f"active goalie + {shown}", PHASE2, "active", name, WITH_DEFENDER, source)


TEAM_WORLDS = {"team_2v2_wall_v1": ("2 vs 2", 20),
               "team_2v2_goalies_wall_v1": ("2 vs 2, goalies", 21),
               "team_2v1_wall_v1": ("2 vs 1", 22)}
"""The team worlds a team rung can be in (the ladder plays the two 2 vs 2 ones), with their
labels and held-out scenario numbers (past the panel's, so they share no scenario seed with a
one-player rung)."""


def team_rung(name: str, source: str = "named", world: str = "team_2v2_wall_v1") -> Rung:
    """A rung in a team world: the player plays every robot of role ``player`` (team left),
    ``name`` every robot of role ``defender`` (team right), goalies their active script."""
    label, number = TEAM_WORLDS[world]
    shown = Path(name).name if names_genome_file(name) else name
    return Rung(f"{label}: {shown} team", world, "active", name, number, source)


LADDER: tuple[Rung, ...] = (
    Rung("static goalie", "phase1_static_wall_v1", "static", None, 0, "seed 004"),
    Rung("tracking goalie", "phase1_track_wall_v1", "track", None, 1, "seed 004"),
    Rung("active goalie", "phase1_active_wall_v1", "active", None, 2, "seed 004"),
    defender_rung("stop", "seed 000 (null team)"),
    defender_rung("chase", "neatsoccer"),
    # no striker rung: as the defender here it is chase (the defender has no kicker and the
    # player's goal no goalie to aim beside, so both push the ball at the goal's middle)
    defender_rung("field:defend", "seed 000"),
    defender_rung("field:team", "seed 000"),
    defender_rung("bolivia", "seed 003"),
    defender_rung("block", "seed 001"),
    defender_rung("pressure", "seed 001"),
    defender_rung("mark", "seed 001"),
    defender_rung(SHIPPED_DEFENDER, "phase2 seed 1"),
    team_rung("stop", "seed 000 (null team)"),
    team_rung("chase", "neatsoccer"),
    team_rung("field:team", "seed 000"),
    team_rung("bolivia", "seed 003"),
    team_rung("chase", "neatsoccer", "team_2v2_goalies_wall_v1"),
    team_rung("field:team", "seed 000", "team_2v2_goalies_wall_v1"),
)
"""The documented ladder, weakest opponents first (the order is the study's and seed 000's:
goalies alone, then the null team, then scripted and evolved defenders), then the same kinds
of opponent as whole teams in the 2 vs 2 worlds."""


@dataclass(frozen=True)
class Tally(ScoringRate):
    """A pairing's outcome over its trials."""

    trials: int
    scored: int
    """Trials in which the player's side scored."""
    conceded: int
    """Trials in which it conceded (in the goal it defends)."""
    score_rate: float
    """Seed 000's score-rate, the mean over trials."""

    def to_json(self) -> dict[str, Any]:
        return {"trials": self.trials, "goals": self.scored, "scoring_rate": self.rate,
                "wilson95": list(self.interval), "conceded": self.conceded,
                "score_rate": self.score_rate}


def tally(outcomes: Sequence[tuple[int, int, int | None, int]]) -> Tally:
    """A Tally of :func:`~neatsoccer.evaluation.benchmark.play_held_out` outcomes."""
    rates = [score_rate(o[1], o[3]) for o in outcomes]
    return Tally(len(outcomes), sum(o[1] > 0 for o in outcomes),
                 sum(o[3] > 0 for o in outcomes), sum(rates) / len(rates))


@dataclass(frozen=True)
class RungResult:
    rung: Rung
    tally: Tally

    def to_json(self) -> dict[str, Any]:
        return {"rung": self.rung.label, "world": self.rung.world, "goalie": self.rung.goalie,
                "defender": self.rung.defender, "source": self.rung.source,
                **self.tally.to_json()}


def missing_opponent(rung: Rung) -> str | None:
    """Why a rung cannot be played here (its defender's genome file is not where it says),
    or None."""
    if rung.defender is not None and names_genome_file(rung.defender) \
            and not Path(rung.defender).is_file():
        return f"{rung.defender} not found (run from a checkout, or name the file)"
    return None


@dataclass(frozen=True)
class Settings:
    """How pairings are played: held-out scenario set, trial length, defender handicap,
    camera (None: the one the genome files record) and worker processes."""

    trials: int
    seed: int = 0
    ticks: int = 250
    defender_every: int = 1
    camera: CameraSpec | None = None
    workers: int = 1


def check_controllers(names: Sequence[str], key: str, roles: Sequence[str]) -> None:
    """Fail in this process, naming ``key``, if one of ``names`` is not a controller that can
    play each of ``roles`` in the phase-2 world."""
    spec = load_world(PHASE2)
    for name in names:
        for role in roles:
            robot = next(r.name for r in spec.robots if r.role == role)
            resolve_controller(name, spec, robot, key)


def _play(pairings: Sequence[tuple[str, str, Condition, int]], settings: Settings
          ) -> list[Tally]:
    """A Tally of each (player, defender, condition, scenario number), all trials in one map
    (a spawn pool with more than one worker; the numbers are the same)."""
    tasks, owners = [], []
    for k, (player, defender, condition, number) in enumerate(pairings):
        job = EvaluationJob.of(player, defender, settings.camera, settings.ticks,
                               settings.defender_every, settings.seed)
        setup_condition(job, condition)  # fail early, in this process, on a bad name or file
        for trial in range(settings.trials):
            tasks.append((job, number, condition, trial))
            owners.append(k)
    if settings.workers > 1:
        with multiprocessing.get_context("spawn").Pool(settings.workers) as pool:
            outcomes = pool.map(play_held_out, tasks,
                                chunksize=max(1, len(tasks) // (16 * settings.workers)))
    else:
        outcomes = [play_held_out(task) for task in tasks]
    found: list[list[tuple[int, int, int | None, int]]] = [[] for _ in pairings]
    for k, outcome in zip(owners, outcomes, strict=True):
        found[k].append(outcome)
    return [tally(mine) for mine in found]


def run_ladder(player: str, settings: Settings, rungs: Sequence[Rung] = LADDER
               ) -> list[RungResult]:
    """``player`` (a genome file, script name or ``package.module:Class``) against each rung,
    on ``settings.trials`` held-out scenarios per rung. Rungs that cannot be played here
    (:func:`missing_opponent`) must be left out by the caller."""
    if settings.trials < 1:
        raise ValueError(f"trials = {settings.trials}: must be >= 1")
    pairings = [(player, rung.defender or "stop", rung.condition, rung.scenarios)
                for rung in rungs]
    return [RungResult(rung, tally)
            for rung, tally in zip(rungs, _play(pairings, settings), strict=True)]


@dataclass(frozen=True)
class League:
    """Every controller as the player against every one as the defender, with the active
    goalie in the phase-2 world: ``cells[i][j]`` is ``names[i]`` attacking ``names[j]``."""

    names: tuple[str, ...]
    cells: tuple[tuple[Tally, ...], ...]

    def to_json(self) -> dict[str, Any]:
        return {"names": list(self.names), "world": PHASE2, "goalie": "active",
                "cells": [{"player": self.names[i], "defender": self.names[j],
                           **cell.to_json()}
                          for i, row in enumerate(self.cells) for j, cell in enumerate(row)]}


def run_league(names: Sequence[str], settings: Settings) -> League:
    """Each of ``names`` as the player against each as the defender (itself included), on the
    same held-out scenarios as the ladder's phase-2 rungs."""
    if len(names) < 2:
        raise ValueError(f"league of {list(names)}: needs two controllers or more")
    if settings.trials < 1:
        raise ValueError(f"trials = {settings.trials}: must be >= 1")
    condition = PANEL_CONDITIONS[WITH_DEFENDER]
    pairings = [(a, b, condition, WITH_DEFENDER) for a in names for b in names]
    tallies = _play(pairings, settings)
    n = len(names)
    return League(tuple(names), tuple(tuple(tallies[i * n:(i + 1) * n]) for i in range(n)))


def ladder_table(results: Sequence[RungResult]) -> list[str]:
    """Plain-text lines, one per rung."""
    width = max([30, *(len(r.rung.label) + 2 for r in results)])
    lines = [f"{'opponent':<{width}}{'trials':>7}{'goals':>7}{'rate':>8}  {'wilson 95%':<14}"
             f"{'conceded':>9}{'score-rate':>11}  source"]
    for result in results:
        tally = result.tally
        low, high = tally.interval
        lines.append(f"{result.rung.label:<{width}}{tally.trials:>7}{tally.scored:>7}"
                     f"{100 * tally.rate:>7.1f}%  [{low:.3f}, {high:.3f}]"
                     f"{tally.conceded:>9}{tally.score_rate:>+11.3f}  {result.rung.source}")
    return lines


def league_table(league: League) -> list[str]:
    """Plain-text lines: the scoring-rate cross table (rows attack, columns defend; each cell
    the rate and its Wilson 95% interval in %), then each row's mean score-rate, then the
    legend of letters."""
    letters = [chr(ord("A") + k) if k < 26 else f"#{k + 1}" for k in range(len(league.names))]
    lines = ["player \\ defender" + "".join(f"{f'vs {x}':>16}" for x in letters)
             + f"{'score-rate':>12}"]
    for letter, row in zip(letters, league.cells, strict=True):
        cells = "".join(f"{_cell(c):>16}" for c in row)
        mean = sum(c.score_rate for c in row) / len(row)
        lines.append(f"{letter:<17}{cells}{mean:>+12.3f}")
    lines += [f"  {x} = {name}" for x, name in zip(letters, league.names, strict=True)]
    return lines


def _cell(tally: Tally) -> str:
    low, high = tally.interval
    return f"{100 * tally.rate:.1f} [{100 * low:.0f}-{100 * high:.0f}]"
