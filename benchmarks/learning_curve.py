"""The learning curve of the default experiment: how good are a run's champions, generation
by generation, against opponents they never trained with, over several seeds?

For each seed it runs the experiment (default: the shipped default, ``phase2``) with
``neatsoccer evolve``'s loop into ``OUT/runs/seed-S`` (kept, so that ``neatsoccer panel``
can judge them again), or takes finished runs (``--runs``). Then it judges, with ``neatsoccer
panel``'s pairings (:mod:`neatsoccer.evaluation.panel`), every ``--every``-th generation's
champions on ``--trials`` held-out scenarios per condition, and the run's kept champions
(after the final selection) on ``--final-trials``. It writes, in ``OUT``:

- ``learning_curve.json``: per seed and judged generation every panel rate, the wall time
  the run had taken to reach that generation, and per aim the wall time at which each seed
  first met it; per judged generation the median, quartiles and worst over seeds;
- ``learning_curve.md``: the same as tables (the last row is the kept champions).

The held-out set (``--seed``) must be one that no choice between players or settings has
looked at: the figures are then fresh. Run:
``python benchmarks/learning_curve.py --seeds 1 2 3 4 5 --workers 2`` (each run takes
minutes); ``--seeds 1 --generations 4 --every 2 --trials 20 --final-trials 20`` is a quick
look.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

from neatsoccer.evaluation.panel import (
    AIMS,
    SUMMARY_COLUMNS,
    aims_met,
    run_pairs,
    summary,
)
from neatsoccer.evolution.experiment import load_experiment, with_overrides
from neatsoccer.evolution.final_record import FinalSelection
from neatsoccer.evolution.loop import FINAL_FILE, RUN_CONFIG, Coevolution
from neatsoccer.evolution.reporting import ConsoleReporter
from neatsoccer.evolution.stats import read_statistics


def evolve(experiment: str, seed: int, generations: int | None, workers: int,
           run_dir: Path) -> Path:
    """Run (or finish) seed ``seed`` of the experiment in ``run_dir``."""
    if (run_dir / RUN_CONFIG).exists():
        run = Coevolution.resume(run_dir, [ConsoleReporter()],
                                 {"kind": "process", "workers": workers})
    else:
        base = load_experiment(experiment)
        chosen = with_overrides(base, seed=seed, generations=generations, backend="process",
                                workers=workers)
        run = Coevolution.start(chosen, run_dir, [ConsoleReporter()])
    run.run()
    return run_dir


def judged_points(run_dir: Path, every: int) -> list[tuple[str, float, str, str]]:
    """(label, wall seconds so far, player file, defender file) of the judged generations and
    of the kept champions (label ``final``)."""
    lines = read_statistics(run_dir)
    champions = run_dir / "champions"
    points, wall = [], 0.0
    for line in lines:
        wall += line.wall_time_s
        generation = line.generation
        if (generation + 1) % every == 0 or generation == len(lines) - 1:
            points.append((f"gen {generation + 1}", wall,
                           str(champions / f"player-gen{generation:04d}.json"),
                           str(champions / f"defender-gen{generation:04d}.json")))
    final = run_dir / FINAL_FILE
    if final.exists():
        wall += FinalSelection.from_json(json.loads(final.read_text())).wall_time_s
    points.append(("final", wall, str(champions / "player.json"),
                   str(champions / "defender.json")))
    return points


def first_meeting(rows: list[dict]) -> dict[str, float | None]:
    """Per aim, the wall seconds of the first judged point that met it (None: never)."""
    found: dict[str, float | None] = {}
    for column, bound in AIMS.items():
        found[column] = next((row["wall_time_s"] for row in rows
                              if row["rates"][column] >= bound - 1e-12), None)
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiment", default="phase2",
                        help="experiment file or shipped name (default: phase2)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    parser.add_argument("--generations", type=int, help="default: the experiment's")
    parser.add_argument("--runs", type=Path, nargs="+",
                        help="judge these finished run directories instead of evolving")
    parser.add_argument("--every", type=int, default=10,
                        help="judge every K-th generation (and the last)")
    parser.add_argument("--trials", type=int, default=100,
                        help="held-out scenarios per condition for each judged generation")
    parser.add_argument("--final-trials", type=int, default=400,
                        help="held-out scenarios per condition for the kept champions")
    parser.add_argument("--seed", type=int, default=5000,
                        help="the held-out scenario set: one no choice has looked at")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/results/learning_curve"))
    args = parser.parse_args()
    if args.every < 1:
        parser.error(f"--every {args.every}: must be >= 1")
    args.out.mkdir(parents=True, exist_ok=True)
    runs = list(args.runs or [evolve(args.experiment, seed, args.generations, args.workers,
                                     args.out / "runs" / f"seed-{seed}")
                              for seed in args.seeds])
    per_run: dict[str, list[dict]] = {}
    for run_dir in runs:
        rows = []
        for label, wall, player, defender in judged_points(run_dir, args.every):
            trials = args.final_trials if label == "final" else args.trials
            [result] = run_pairs([(label, player, defender)], trials, args.seed,
                                 workers=args.workers)
            rows.append({"point": label, "wall_time_s": round(wall, 1), "trials": trials,
                         "rates": {c: result.rate(c) for c in SUMMARY_COLUMNS},
                         "panel": result.to_json()})
            print(f"{run_dir} {label} ({wall:.0f} s): " + ", ".join(
                f"{c} {100 * result.rate(c):.1f}" for c in SUMMARY_COLUMNS), flush=True)
        per_run[str(run_dir)] = rows
    points = [row["point"] for row in next(iter(per_run.values()))]
    curve = []
    for k, point in enumerate(points):
        judged = [rows[k] for rows in per_run.values() if len(rows) > k and
                  rows[k]["point"] == point]
        found = summary([_Rates(row["rates"]) for row in judged])
        walls = [row["wall_time_s"] for row in judged]
        curve.append({"point": point, "runs": len(judged), "summary": found,
                      "median_wall_time_s": statistics.median(walls),
                      "aims_met": aims_met(found)})
    reaching = {str(run): first_meeting(rows) for run, rows in per_run.items()}
    report = {"experiment": args.experiment, "runs": [str(r) for r in runs],
              "held_out_seed": args.seed, "trials": args.trials,
              "final_trials": args.final_trials, "per_run": per_run, "curve": curve,
              "first_meeting_aim_s": reaching}
    (args.out / "learning_curve.json").write_text(json.dumps(report, indent=1) + "\n")
    (args.out / "learning_curve.md").write_text("\n".join(markdown(report)) + "\n")
    print("\n".join(markdown(report)))


class _Rates:
    """A stored row's rates, read like a PanelResult by :func:`summary`."""

    def __init__(self, rates: dict[str, float]) -> None:
        self.rates = rates

    def rate(self, column: str) -> float:
        return self.rates[column]


def markdown(report: dict) -> list[str]:
    heads = ["static", "tracking", "active", "own defender", "chase", "striker lowered",
             "player lowered"]
    lines = [f"Median over {len(report['runs'])} runs (quartiles; worst) of each panel rate, "
             f"in %, on {report['trials']} held-out scenarios per condition per judged "
             f"generation and {report['final_trials']} for the kept champions (held-out "
             f"seed {report['held_out_seed']}).", "",
             "| point | wall s | " + " | ".join(heads) + " |",
             "|---|---|" + "---|" * len(heads)]
    for entry in report["curve"]:
        cells = []
        for column in SUMMARY_COLUMNS:
            s = entry["summary"][column]
            cells.append(f"{100 * s['median']:.1f} ({100 * s['q1']:.0f}-{100 * s['q3']:.0f}; "
                         f"{100 * s['worst']:.0f})")
        lines.append(f"| {entry['point']} | {entry['median_wall_time_s']:.0f} | "
                     + " | ".join(cells) + " |")
    lines += ["", "Wall seconds until each run's judged champions first met each aim "
              "(- : not met):", "",
              "| run | " + " | ".join(AIMS) + " |", "|---|" + "---|" * len(AIMS)]
    for run, found in report["first_meeting_aim_s"].items():
        lines.append(f"| {Path(run).name} | " + " | ".join(
            "-" if found[c] is None else f"{found[c]:.0f}" for c in AIMS) + " |")
    return lines


if __name__ == "__main__":
    main()
