"""``compare``: several players on the same held-out scenarios, with paired differences.

Every player plays ``evaluate``'s held-out scenarios of each condition, the same ones, so the
outcomes pair up trial by trial: each player's rate with its Wilson interval, and each player
after the first against the first, the difference and McNemar's exact test on the trials only
one of the two scored in (see :mod:`neatsoccer.evaluation.paired`), per condition and pooled
over the conditions.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from neatsoccer.evaluation.benchmark import Condition, EvaluationJob, scored_jobs
from neatsoccer.evaluation.paired import PairedResult
from neatsoccer.evaluation.wilson import wilson_interval
from neatsoccer.vision.spec import CameraSpec


@dataclass(frozen=True)
class Comparison:
    players: tuple[str, ...]
    conditions: tuple[Condition, ...]
    scored: tuple[tuple[tuple[bool, ...], ...], ...]
    """``[player][condition][trial]``: whether the player scored in that held-out trial."""

    def rate(self, player: int, condition: int) -> tuple[int, int]:
        """(goals, trials) of a player in a condition."""
        outcomes = self.scored[player][condition]
        return sum(outcomes), len(outcomes)

    def paired(self, player: int, condition: int | None = None) -> PairedResult:
        """Player ``player`` (B) against the first (A) in a condition, or over all of them."""
        chosen = range(len(self.conditions)) if condition is None else [condition]
        first = [x for c in chosen for x in self.scored[0][c]]
        other = [x for c in chosen for x in self.scored[player][c]]
        return PairedResult.of(other, first)

    def against_first(self, player: int, condition: int | None = None) -> dict[str, Any]:
        """:meth:`paired` as JSON, each count named for whose it is."""
        result = self.paired(player, condition)
        return {"trials": result.trials, "scored": result.scored_a,
                "scored_first": result.scored_b, "only": result.only_a,
                "only_first": result.only_b, "difference": result.difference,
                "mcnemar_p": result.p_value}

    def to_json(self) -> dict[str, Any]:
        """Per condition each player's rate, and each later player against the first
        (:meth:`against_first`: its ``difference`` is that player's rate minus the
        first's); then the same pooled over the conditions."""
        rows = []
        for c, condition in enumerate(self.conditions):
            rates = []
            for p in range(len(self.players)):
                goals, trials = self.rate(p, c)
                rates.append({"goals": goals, "trials": trials, "scoring_rate": goals / trials,
                              "wilson95": list(wilson_interval(goals, trials))})
            rows.append({"condition": condition.label, "world": condition.world,
                         "rates": rates,
                         "against_first": [self.against_first(p, c)
                                           for p in range(1, len(self.players))]})
        return {"players": list(self.players), "conditions": rows,
                "pooled_against_first": [self.against_first(p)
                                         for p in range(1, len(self.players))]}


def compare(players: Sequence[str], conditions: Sequence[Condition], trials: int, seed: int,
            defender: str = "chase", cameras: Sequence[CameraSpec | None] | None = None,
            ticks: int = 250, defender_every: int = 4, workers: int = 1) -> Comparison:
    """Play ``trials`` held-out scenarios per condition with each player (each through its
    camera in ``cameras``, or the one its genome file records). With ``workers`` > 1 the
    trials run in a process pool; the numbers are the same."""
    if len(players) < 2:
        raise ValueError(f"compare needs two players or more, got {len(players)}")
    cameras = list(cameras) if cameras is not None else [None] * len(players)
    if len(cameras) != len(players):
        raise ValueError(f"{len(cameras)} cameras for {len(players)} players")
    jobs = [EvaluationJob.of(player, defender, camera, ticks, defender_every, seed)
            for player, camera in zip(players, cameras, strict=True)]
    if workers > 1:
        with multiprocessing.get_context("spawn").Pool(workers) as pool:
            scored = scored_jobs(jobs, conditions, trials, pool)
    else:
        scored = scored_jobs(jobs, conditions, trials)
    return Comparison(tuple(players), tuple(conditions),
                      tuple(tuple(tuple(c) for c in p) for p in scored))


def letter(k: int) -> str:
    """The table's name for player number ``k``: A, B, ..., Z, then P27, P28..."""
    return chr(ord("A") + k) if k < 26 else f"P{k + 1}"


def comparison_table(comparison: Comparison) -> list[str]:
    """Plain-text lines: who is who, each player's rate and Wilson interval per condition,
    then each player after the first against the first, per condition and pooled."""
    names = [letter(k) for k in range(len(comparison.players))]
    lines = [f"{name} = {player}" for name, player in zip(names, comparison.players,
                                                          strict=True)]
    lines.append(f"{'condition':<26}" + "".join(f"{name:<21}" for name in names).rstrip())
    for c, condition in enumerate(comparison.conditions):
        cells = []
        for p in range(len(names)):
            goals, trials = comparison.rate(p, c)
            low, high = wilson_interval(goals, trials)
            cells.append(f"{goals / trials:.1%} [{low:.2f}, {high:.2f}]".ljust(21))
        lines.append(f"{condition.label:<26}" + "".join(cells).rstrip())
    labels = [c.label for c in comparison.conditions] + ["pooled"]
    for p in range(1, len(names)):
        lines.append("")
        lines.append(f"{names[p] + ' against A':<26}{names[p] + ' - A':>9}{'only A':>9}"
                     f"{'only ' + names[p]:>9}{'McNemar p':>11}")
        for c, label in enumerate(labels):
            result = comparison.paired(p, None if label == "pooled" else c)
            lines.append(f"{label:<26}{100 * result.difference:>+9.1f}{result.only_b:>9}"
                         f"{result.only_a:>9}{result.p_value:>11.3f}")
    return lines
