"""``panel``: a run's player and defender judged together on held-out scenarios, against
opponents neither trained with, in the study's geometry.

For each run (its ``champions/player.json`` and ``champions/defender.json``, or an exported
``NAME-player.json`` with its ``NAME-defender.json`` beside it) the panel plays:

- the player alone against each goalie mode (``phase1_{static,track,active}_wall_v1``);
- the player with the active goalie and a defender acting every ``defender_every``-th tick
  (``phase2_wall_v1``): the run's own defender, and the scripted ``chase``;
- the scripted ``striker`` and the run's player against the run's defender and against
  ``stop`` (a defender that stands still), in the same world: how much the defender lowers
  each one's scoring rate.

Every pairing in ``phase2_wall_v1`` plays the same held-out scenarios (the ``evaluate``
scenarios of condition number 3 for ``seed``), so the defender effects are paired
differences. :func:`summary` gives the median, interquartile range and worst over runs, and
:data:`AIMS` the learning-engine issue's aims.
"""

from __future__ import annotations

import multiprocessing
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import Condition, EvaluationJob, play_held_out
from neatsoccer.evaluation.wilson import wilson_interval
from neatsoccer.vision.spec import CameraSpec

PANEL_CONDITIONS = (
    Condition("phase1_static_wall_v1", "static", False),
    Condition("phase1_track_wall_v1", "track", False),
    Condition("phase1_active_wall_v1", "active", False),
    Condition("phase2_wall_v1", "active", True),
)
"""Held-out conditions by number (the number picks the scenarios): the three goalies alone,
then the active goalie with a defender."""

WITH_DEFENDER = 3

COLUMNS = ("static", "tracking", "active", "own defender", "chase",
           "striker vs stop", "striker vs own defender", "player vs stop")
"""The panel's scoring rates: the player against each goalie alone, with the active goalie and
its own defender, with the active goalie and ``chase``; the striker against ``stop`` and the
run's defender; the run's player against ``stop``."""

AIMS: dict[str, float] = {
    "static": 0.95,
    "tracking": 0.80,
    "active": 0.85,
    "own defender": 0.70,
    "chase": 0.50,
    "striker lowered by": 0.30,
    "player lowered by": 0.20,
}
"""The learning-engine issue's aims for the median run: at least this (rates as fractions),
one per summary column."""


@dataclass(frozen=True)
class PanelResult:
    """One run's panel: per column, (trials scored in, trials)."""

    name: str
    player: str
    defender: str
    counts: dict[str, tuple[int, int]]

    def rate(self, column: str) -> float:
        if column == "striker lowered by":
            return self.rate("striker vs stop") - self.rate("striker vs own defender")
        if column == "player lowered by":
            return self.rate("player vs stop") - self.rate("own defender")
        scored, trials = self.counts[column]
        return scored / trials

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "player": self.player, "defender": self.defender,
                "rates": {c: {"scored": k, "trials": n, "rate": k / n,
                              "wilson95": list(wilson_interval(k, n))}
                          for c, (k, n) in self.counts.items()},
                "striker_lowered_by": self.rate("striker lowered by"),
                "player_lowered_by": self.rate("player lowered by")}


def champions_of(source: str | Path) -> tuple[str, str]:
    """(player file, defender file) of a run directory or of an exported player file."""
    path = Path(source)
    if path.is_dir():
        player, defender = path / "champions" / "player.json", path / "champions" / \
            "defender.json"
    elif path.name.endswith("-player.json"):
        player, defender = path, path.with_name(path.name.removesuffix("-player.json")
                                                + "-defender.json")
    else:
        raise NeatsoccerError(f"{source}: give a run directory or an exported "
                              "NAME-player.json (with NAME-defender.json beside it)")
    for role, file in (("player", player), ("defender", defender)):
        if not file.is_file():
            raise NeatsoccerError(f"{source}: no {role} champion ({file} does not exist)")
    return str(player), str(defender)


def _pairings(player: str, defender: str) -> list[tuple[str, str, str, tuple[int, ...]]]:
    """(column, player, defender, condition numbers) of one run's panel."""
    return [("goalies", player, defender, (0, 1, 2, WITH_DEFENDER)),
            ("chase", player, "chase", (WITH_DEFENDER,)),
            ("player vs stop", player, "stop", (WITH_DEFENDER,)),
            ("striker vs own defender", "striker", defender, (WITH_DEFENDER,)),
            ("striker vs stop", "striker", "stop", (WITH_DEFENDER,))]


def run_panel(sources: Sequence[str | Path], trials: int, seed: int, defender_every: int = 1,
              ticks: int = 250, camera: CameraSpec | None = None, workers: int = 1
              ) -> list[PanelResult]:
    """The panel of each source (see :func:`champions_of`) on ``trials`` held-out scenarios
    per condition. The numbers are the same for any ``workers``."""
    return run_pairs([(str(source), *champions_of(source)) for source in sources], trials,
                     seed, defender_every, ticks, camera, workers)


def run_pairs(runs: Sequence[tuple[str, str, str]], trials: int, seed: int,
              defender_every: int = 1, ticks: int = 250, camera: CameraSpec | None = None,
              workers: int = 1) -> list[PanelResult]:
    """The panel of each (name, player file, defender file), as :func:`run_panel`."""
    tasks, owners = [], []
    for r, (_, player, defender) in enumerate(runs):
        for column, attacker, rival, played in _pairings(player, defender):
            job = EvaluationJob.of(attacker, rival, camera, ticks, defender_every, seed)
            for index in played:
                for trial in range(trials):
                    tasks.append((job, index, PANEL_CONDITIONS[index], trial))
                    owners.append((r, column, index))
    if workers > 1:
        with multiprocessing.get_context("spawn").Pool(workers) as pool:
            outcomes = pool.map(play_held_out, tasks,
                                chunksize=max(1, len(tasks) // (16 * workers)))
    else:
        outcomes = [play_held_out(task) for task in tasks]
    tallies: list[dict[str, list[int]]] = [{} for _ in runs]
    names = dict(zip(range(3), COLUMNS[:3], strict=True))
    for (r, column, index), outcome in zip(owners, outcomes, strict=True):
        if column == "goalies":
            column = names.get(index, "own defender")
        tally = tallies[r].setdefault(column, [0, 0])
        tally[0] += outcome[1] > 0
        tally[1] += 1
    return [PanelResult(name, player, defender,
                        {c: (tallies[r][c][0], tallies[r][c][1]) for c in COLUMNS})
            for r, (name, player, defender) in enumerate(runs)]


SUMMARY_COLUMNS = (*COLUMNS[:5], "striker lowered by", "player lowered by")


def summary(results: Sequence[PanelResult]) -> dict[str, dict[str, float]]:
    """Per summary column: median, lower and upper quartile, and worst over the runs."""
    found = {}
    for column in SUMMARY_COLUMNS:
        values = sorted(r.rate(column) for r in results)
        if len(values) > 1:
            low, _, high = statistics.quantiles(values, n=4, method="inclusive")
        else:
            low = high = values[0]
        found[column] = {"median": statistics.median(values), "q1": low, "q3": high,
                         "worst": values[0]}
    return found


def aims_met(found: dict[str, dict[str, float]]) -> dict[str, bool]:
    """Which aims the median meets, and whether every column's worst is within 15 points of
    its median (``worst within 15``)."""
    met = {column: found[column]["median"] >= bound - 1e-12
           for column, bound in AIMS.items()}
    met["worst within 15"] = all(found[c]["median"] - found[c]["worst"] <= 0.15 + 1e-12
                                 for c in SUMMARY_COLUMNS)
    return met


def panel_table(results: Sequence[PanelResult]) -> list[str]:
    """Plain-text lines: one row per run, then median, quartiles and worst, then the aims."""
    heads = ("static", "track", "active", "own def", "chase", "striker-", "player-")
    lines = [f"{'run':<34}" + "".join(f"{h:>9}" for h in heads)]
    for result in results:
        name = result.name if len(result.name) <= 33 else "..." + result.name[-30:]
        lines.append(f"{name:<34}" + "".join(f"{100 * result.rate(c):>9.1f}"
                                              for c in SUMMARY_COLUMNS))
    found = summary(results)
    for key, label in (("median", "median"), ("q1", "lower quartile"),
                       ("q3", "upper quartile"), ("worst", "worst")):
        lines.append(f"{label:<34}" + "".join(f"{100 * found[c][key]:>9.1f}"
                                               for c in SUMMARY_COLUMNS))
    lines.append(f"{'aim (median)':<34}" + "".join(f"{100 * AIMS[c]:>9.0f}"
                                                    for c in SUMMARY_COLUMNS))
    met = aims_met(found)
    lines.append("aims met: " + ", ".join(f"{k} {'yes' if v else 'no'}" for k, v in met.items()))
    return lines
