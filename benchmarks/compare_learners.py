"""Issue 29's one comparison: NEAT champions, seed 000's Q(lambda) learner, seed 002's UCT
planner, seed 003's team and the scripted baselines on the same held-out scenarios of the same
worlds, each with what it took to train and to act. JSON on stdout, progress on stderr.

Cells (:data:`CELLS`, the ladder's rungs, :mod:`neatsoccer.evaluation.ladder`): the contender
plays every robot of role ``player`` (in the team worlds both robots of team left), the
opponent every robot of role ``defender``, goalies their active script, every robot acting
every tick, a goal ends the game:

- ``team_2v2_wall_v1`` against ``stop``, ``chase`` and ``field:team``;
- ``phase2_wall_v1``, the one player against ``chase`` and the active goalie;
- ``team_2v1_wall_v1``, both attackers against ``chase`` and the active goalie.

Trial t of a cell plays held-out scenario (HELD_OUT, ``--seed``, n, t), n the world's
held-out number: every contender plays the same scenarios of a world. Reported per cell: the
share of games in which the contender's side scored, its Wilson 95% interval, and seed 000's
score-rate (share won less share lost).

Acting: each of the contender's controllers is wrapped in a timer that sums the process's CPU
time of its ``act`` calls (``time.process_time_ns``); ``act_us`` is that sum over the calls.
One call a control tick; ``uct`` plans on every 5th call (the others run its macro), the
Q(lambda) policy chooses a behaviour every 5th. The camera's frames are not in it (the trial
computes them before the robots act). Each worker plays the start of a cell's first game
once untimed before the timed ones, so one-off costs (compiling, caches) are not in it. A
timed trial runs in Python, not compiled, as the compiled trial calls no ``act``; it plays
the same game (tested bit for bit). Each figure holds about one clock read (``clock_pair_ns``
in the output is the cost of two).

Training: the NEAT genomes' wall seconds and control ticks are their run directories' records
(statistics lines and final selection, :func:`neatsoccer.evolution.cost.evolution_cost`),
used only if the run's kept champion is the genome file's network; without the run, the genome
file's recorded wall seconds (generations only) and no ticks. The Q(lambda) policy's are its
run's checkpoint (:func:`neatsoccer.learn.qlambda_run.training_cost`). Scripts and the planner
train nothing (0).

    python benchmarks/compare_learners.py --trials 200 --uct-trials 50 --seed 9000 \\
        --workers 2 --qlambda-run RUN > compare.json
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import multiprocessing
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.control.protocol import Controller, Observation
from neatsoccer.evaluation.benchmark import Condition, EvaluationJob, held_out_outcome
from neatsoccer.evaluation.ladder import Rung, defender_rung, tally, team_rung
from neatsoccer.evolution.cost import evolution_cost
from neatsoccer.learn.qlambda_run import training_cost
from neatsoccer.world.state import Action

CELLS: tuple[Rung, ...] = (
    team_rung("stop", "seed 000 (null team)"),
    team_rung("chase", "neatsoccer"),
    team_rung("field:team", "seed 000"),
    defender_rung("chase", "neatsoccer"),
    team_rung("chase", "neatsoccer", "team_2v1_wall_v1"),
)
"""The worlds and opponents, each a ladder rung (its held-out scenario number included)."""

ONE_PLAYER = {"field:team": "field:attack"}
"""Contenders that play under another name in the one-player world (``field:team`` alone on
its side plays as ``field:attack``; docs/baselines.md)."""


@dataclass(frozen=True)
class Contender:
    """A row of the table: a controller name and where its training figures come from."""

    label: str
    controller: str
    kind: str
    """``neat``, ``qlambda``, ``planner`` or ``script``."""
    run_dir: str | None = None
    """The run that trained it (NEAT and Q(lambda))."""

    def name_in(self, rung: Rung) -> str:
        """The controller name it plays under in ``rung``'s world."""
        team_world = rung.world.startswith("team_")
        return self.controller if team_world else ONE_PLAYER.get(self.controller,
                                                                 self.controller)


def contenders(phase2_genome: str, phase2_run: str, team_genome: str, team_run: str,
               qlambda_run: str | None) -> list[Contender]:
    """The contenders, NEAT first; the Q(lambda) policy only with its run."""
    chosen = [Contender(Path(phase2_genome).stem, phase2_genome, "neat", phase2_run),
              Contender(Path(team_genome).stem, team_genome, "neat", team_run)]
    if qlambda_run is not None:
        chosen.append(Contender("qlambda", str(Path(qlambda_run) / "policy.json"), "qlambda",
                                qlambda_run))
    chosen.append(Contender("uct", "uct", "planner"))
    chosen += [Contender(n, n, "script") for n in ("bolivia", "field:team", "striker",
                                                    "chase")]
    return chosen


def training(contender: Contender) -> dict[str, Any]:
    """What training ``contender`` took: wall seconds, control ticks and where they come
    from (None: not recorded)."""
    if contender.kind in ("script", "planner"):
        return {"wall_s": 0.0, "ticks": 0, "source": "trains nothing"}
    if contender.kind == "qlambda":
        cost = training_cost(contender.run_dir)
        return {"wall_s": cost.wall_time_s, "ticks": cost.ticks,
                "source": f"{contender.run_dir}: {cost.episodes} episodes"}
    genome = load_genome_file(contender.controller)
    run = Path(contender.run_dir)
    kept = run / "champions" / f"{genome.role}.json"
    if kept.is_file() and load_genome_file(kept).network == genome.network:
        cost = evolution_cost(run)
        return {"wall_s": cost.wall_time_s, "ticks": cost.ticks,
                "generations_ticks": cost.generations_ticks,
                "source": f"{run}: {cost.generations} generations and the final selection"}
    recorded = genome.provenance.get("wall_time_s")
    why = "no such run" if not kept.is_file() else "its kept champion is another network"
    return {"wall_s": recorded, "ticks": None,
            "source": f"the genome file's provenance, generations only ({run}: {why})"}


class ActTimer:
    """A controller that plays ``inner`` and counts its ``act`` calls and their CPU time."""

    def __init__(self, inner: Controller) -> None:
        self.inner = inner
        self.calls = 0
        self.cpu_ns = 0

    def reset(self, rng) -> None:
        self.inner.reset(rng)

    def act(self, observation: Observation) -> Action:
        started = time.process_time_ns()
        action = self.inner.act(observation)
        self.cpu_ns += time.process_time_ns() - started
        self.calls += 1
        return action

    def __repr__(self) -> str:
        return repr(self.inner)


WARM_UP_TICKS = 25
"""Control ticks of the untimed game a worker plays first in each cell."""


@functools.lru_cache(maxsize=64)
def warmed_up(job: EvaluationJob, number: int, condition: Condition) -> bool:
    """Play the start of a cell's first game once in this process, untimed and uncounted, so
    that one-off costs (compiling, filling caches) fall outside the timed games."""
    held_out_outcome(dataclasses.replace(job, ticks=min(job.ticks, WARM_UP_TICKS)), number,
                     condition, 0, ActTimer)
    return True


def play(task: tuple[int, int, EvaluationJob, int, Condition, int]) -> tuple:
    """One timed held-out game: (contender, cell, trial, outcome, act calls, act CPU ns)."""
    k, c, job, number, condition, trial = task
    warmed_up(job, number, condition)
    timers: list[ActTimer] = []

    def timed(controller: Controller) -> Controller:
        timers.append(ActTimer(controller))
        return timers[-1]

    outcome = held_out_outcome(job, number, condition, trial, timed)
    return (k, c, trial, outcome, sum(t.calls for t in timers),
            sum(t.cpu_ns for t in timers))


def clock_pair_ns(repeats: int = 20000) -> float:
    """What one act timing adds by itself: the mean of two clock reads, nanoseconds."""
    started = time.process_time_ns()
    for _ in range(repeats):
        time.process_time_ns()
        time.process_time_ns()
    return (time.process_time_ns() - started) / repeats


def tasks_for(chosen: Sequence[Contender], cells: Sequence[Rung], trials: int,
              uct_trials: int, seed: int, ticks: int) -> list[tuple]:
    """Every game to play, the planner's first (the longest, so the pool ends level)."""
    tasks = []
    for k, contender in enumerate(chosen):
        for c, rung in enumerate(cells):
            job = EvaluationJob.of(contender.name_in(rung), rung.defender or "stop", None,
                                   ticks, 1, seed)
            n = uct_trials if contender.kind == "planner" else trials
            tasks += [(k, c, job, rung.scenarios, rung.condition, t) for t in range(n)]
    return sorted(tasks, key=lambda task: chosen[task[0]].kind != "planner")


def rows_of(chosen: Sequence[Contender], cells: Sequence[Rung], results: Sequence[tuple]
            ) -> list[dict[str, Any]]:
    """One row per contender and cell, games in trial order."""
    games: dict[tuple[int, int], list[tuple]] = {}
    for result in sorted(results, key=lambda r: r[:3]):
        games.setdefault(result[:2], []).append(result)
    rows = []
    for (k, c), played in sorted(games.items()):
        found = tally([r[3] for r in played])
        calls, cpu_ns = sum(r[4] for r in played), sum(r[5] for r in played)
        rows.append({"contender": chosen[k].label, "controller": chosen[k].name_in(cells[c]),
                     "world": cells[c].world, "opponent": cells[c].defender,
                     "cell": cells[c].label, **found.to_json(),
                     "act_calls": calls, "act_us": cpu_ns / calls / 1000 if calls else None})
    return rows


def table(rows: Sequence[dict[str, Any]], train: dict[str, dict[str, Any]]) -> list[str]:
    """Plain-text lines of the rows, with each contender's training figures."""
    lines = [f"{'contender':<22}{'cell':<28}{'n':>5}{'rate':>7}  {'wilson 95%':<13}"
             f"{'score-rate':>11}{'train s':>9}{'train ticks':>13}{'act us':>9}"]
    for row in rows:
        low, high = row["wilson95"]
        cost = train[row["contender"]]
        wall = "-" if cost["wall_s"] is None else f"{cost['wall_s']:.0f}"
        ticks = "-" if cost["ticks"] is None else f"{cost['ticks']:,}"
        lines.append(f"{row['contender']:<22}{row['cell']:<28}{row['trials']:>5}"
                     f"{100 * row['scoring_rate']:>6.1f}%  [{100 * low:.0f}, {100 * high:.0f}]"
                     f"{'':<4}{row['score_rate']:>+9.2f}{wall:>9}{ticks:>13}"
                     f"{row['act_us']:>9.1f}")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200, help="games a cell (not uct)")
    parser.add_argument("--uct-trials", type=int, default=50, help="games a cell for uct")
    parser.add_argument("--seed", type=int, default=9000, help="the held-out scenario set")
    parser.add_argument("--ticks", type=int, default=250, help="control ticks a game at most")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--phase2-genome", default="genomes/phase2-seed1-player.json")
    parser.add_argument("--phase2-run", default="runs/phase2-seed1",
                        help="the run that made --phase2-genome (for its training figures)")
    parser.add_argument("--team-genome", default="genomes/team2v2-seed1-player.json")
    parser.add_argument("--team-run", default="runs/team2v2-seed1")
    parser.add_argument("--qlambda-run", help="a `neatsoccer learn qlambda` run directory "
                                              "(its policy.json plays; without it, no row)")
    parser.add_argument("--only", nargs="+", metavar="LABEL",
                        help="play only these contenders (labels), for a quick look")
    parser.add_argument("--cells", nargs="+", type=int, metavar="I",
                        help=f"play only these cells (0-{len(CELLS) - 1}), for a quick look")
    args = parser.parse_args()
    for name in ("trials", "uct_trials", "workers"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} {getattr(args, name)}: must be >= 1 "
                         f"(see --help)")
    chosen = contenders(args.phase2_genome, args.phase2_run, args.team_genome, args.team_run,
                        args.qlambda_run)
    if args.only:
        unknown = set(args.only) - {c.label for c in chosen}
        if unknown:
            parser.error(f"--only {', '.join(sorted(unknown))}: no such contender; give some "
                         f"of {', '.join(c.label for c in chosen)} (see --help)")
        chosen = [c for c in chosen if c.label in args.only]
    if args.cells and not all(0 <= i < len(CELLS) for i in args.cells):
        parser.error(f"--cells {args.cells}: each must be 0-{len(CELLS) - 1} (see --help)")
    cells = [CELLS[i] for i in args.cells] if args.cells else list(CELLS)
    train = {c.label: training(c) for c in chosen}
    tasks = tasks_for(chosen, cells, args.trials, args.uct_trials, args.seed, args.ticks)
    print(f"{len(tasks)} games on {args.workers} worker(s)", file=sys.stderr)
    started = time.perf_counter()
    results = []
    context = multiprocessing.get_context("spawn")
    with context.Pool(args.workers) as pool:
        for result in pool.imap_unordered(play, tasks, chunksize=4):
            results.append(result)
            if len(results) % max(1, len(tasks) // 20) == 0 or len(results) == len(tasks):
                print(f"{len(results)}/{len(tasks)} games, "
                      f"{time.perf_counter() - started:.0f} s", file=sys.stderr)
    rows = rows_of(chosen, cells, results)
    for line in table(rows, train):
        print(line, file=sys.stderr)
    json.dump({"benchmark": "compare_learners", "seed": args.seed, "ticks": args.ticks,
               "trials": args.trials, "uct_trials": args.uct_trials,
               "clock_pair_ns": clock_pair_ns(), "wall_s": time.perf_counter() - started,
               "contenders": [{"label": c.label, "controller": c.controller, "kind": c.kind,
                               "train": train[c.label]} for c in chosen],
               "rows": rows}, sys.stdout, indent=1, allow_nan=False)
    print()


if __name__ == "__main__":
    main()
