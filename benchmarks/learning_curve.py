"""The learning curve: how good is the player champion, generation by generation, on held-out
scenarios? (Issue: "Evolution that works".)

For each of ``--seeds`` seeds it runs the experiment (default: the study's phase 2), and after
every generation evaluates that generation's player champion on ``--trials`` held-out scenarios
against fixed opponents: each goalie mode alone (the phase-1 worlds) and the active goalie with
a fixed reference defender (the phase-2 world; ``--defender``, by default the scripted
``chase``). It writes, in ``--out``:

- ``learning_curve.json``: every seed's per-generation scoring rates with Wilson 95% intervals,
  wall time and evaluations so far, and per condition and seed the first generation (with its
  wall time and evaluations) at which each scoring level in ``--levels`` was reached;
- ``learning_curve.md``: the median over seeds with the interquartile range, per generation;
- ``learning_curve.png``: the same as a plot, with each seed's Wilson interval.

Run: ``python benchmarks/learning_curve.py --seeds 5 --trials 200`` (hours on 2 cores);
``--seeds 2 --generations 5 --trials 40`` gives a quick look. ``--every K`` judges only every
K-th generation (and the last), for long runs; ``--experiment`` picks another experiment;
``--wall-goals`` judges in the study's geometry (the ``*_wall_v1`` worlds, goals across the
end walls) instead of the v1 worlds.
``--runs DIR [DIR ...]`` judges finished run directories instead of running evolution (the
champion of every generation is kept in ``champions/player-genNNNN.json``, and wall time and
evaluations come from ``statistics.jsonl``); one run per seed.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
from pathlib import Path

from neatsoccer.evaluation.benchmark import Condition, evaluate, with_wall_goals
from neatsoccer.evaluation.wilson import wilson_interval
from neatsoccer.evolution.experiment import load_experiment, with_overrides
from neatsoccer.evolution.loop import STATS_FILE, Coevolution

ROOT = Path(__file__).resolve().parents[1]
CONDITIONS = (Condition("phase1_static_v1", "static", False),
              Condition("phase1_track_v1", "track", False),
              Condition("phase1_active_v1", "active", False),
              Condition("phase2_v1", "active", True))
WALL_CONDITIONS = tuple(with_wall_goals(c) for c in CONDITIONS)
"""The same in the study's geometry (``--wall-goals``): goals across the end walls."""


class ChampionJudge:
    """A loop subscriber: after each generation, evaluate the player champion."""

    def __init__(self, trials: int, defender: str, workers: int, seed: int, every: int = 1,
                 generations: int = 0, conditions: tuple[Condition, ...] = CONDITIONS) -> None:
        self.trials, self.defender, self.workers, self.seed = trials, defender, workers, seed
        self.conditions = conditions
        self.every, self.generations = every, generations
        self.rows: list[dict] = []
        self.wall = 0.0
        self.evaluations = 0

    def on_generation(self, run, line) -> None:
        self.wall += line["wall_time_s"]
        self.evaluations += line["evaluations"]
        generation = line["generation"]
        last = generation == self.generations - 1 or line.get("stopped_early")
        if generation % self.every and not last:
            return
        champion = run.run_dir / "champions" / f"player-gen{line['generation']:04d}.json"
        results = evaluate(str(champion), self.conditions, self.trials, self.seed,
                           defender=self.defender, camera=run.config.camera,
                           ticks=run.config.ticks, workers=self.workers)
        self.rows.append({
            "generation": line["generation"], "wall_time_s": round(self.wall, 2),
            "evaluations": self.evaluations,
            "conditions": {r.condition.label: {"goals": r.scored, "trials": r.trials,
                                               "rate": r.rate, "wilson95": list(r.interval)}
                           for r in results}})
        rates = ", ".join(f"{r.condition.label} {r.rate:.0%}" for r in results)
        print(f"  seed {run.config.seed} gen {line['generation']}: {rates}", flush=True)


class FinishedRun:
    """A run directory, with what :class:`ChampionJudge` reads of a live run."""

    def __init__(self, run_dir: Path) -> None:
        self.run_dir = run_dir
        self.config = load_experiment(run_dir / "experiment.json").config

    def replay_to(self, judge: ChampionJudge) -> None:
        lines = (self.run_dir / STATS_FILE).read_text().splitlines()
        judge.generations = len(lines)
        for text in lines:
            judge.on_generation(self, json.loads(text))


def first_reaching(rows: list[dict], label: str, level: float) -> dict | None:
    for row in rows:
        if row["conditions"][label]["rate"] >= level:
            return {"generation": row["generation"], "wall_time_s": row["wall_time_s"],
                    "evaluations": row["evaluations"]}
    return None


def quartiles(values: list[float]) -> tuple[float, float, float]:
    if len(values) == 1:
        return values[0], values[0], values[0]
    q1, q2, q3 = statistics.quantiles(values, n=4, method="inclusive")
    return q1, q2, q3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiment", default=str(ROOT / "configs" / "phase2.toml"))
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--generations", type=int)
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--every", type=int, default=1,
                        help="judge every K-th generation (and the last)")
    parser.add_argument("--defender", default="chase")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--levels", type=float, nargs="+", default=[0.25, 0.5, 0.6, 0.7, 0.8,
                                                                   0.9])
    parser.add_argument("--runs", type=Path, nargs="+",
                        help="judge these finished run directories instead of evolving")
    parser.add_argument("--out", default="benchmarks/results")
    parser.add_argument("--wall-goals", action="store_true",
                        help="judge in the study's geometry: the *_wall_v1 worlds")
    parser.add_argument("--replot", action="store_true",
                        help="only redraw the plot from --out's learning_curve.json")
    args = parser.parse_args()
    if args.every < 1:
        parser.error(f"--every {args.every}: must be >= 1")
    out = Path(args.out)
    conditions = WALL_CONDITIONS if args.wall_goals else CONDITIONS
    if args.replot:
        report = json.loads((out / "learning_curve.json").read_text())
        labels = [c.label for c in conditions]
        plot(report["per_seed"], report["median_iqr"], labels, out / "learning_curve.png",
             report["trials"])
        print(json.dumps({"written": [str(out / "learning_curve.png")]}))
        return
    out.mkdir(parents=True, exist_ok=True)
    base = load_experiment(args.runs[0] / "experiment.json" if args.runs else args.experiment)
    per_seed = {}
    for run_dir in args.runs or ():
        run = FinishedRun(run_dir)
        judge = ChampionJudge(args.trials, args.defender, args.workers,
                              seed=10_000 + run.config.seed, every=args.every,
                              conditions=conditions)
        run.replay_to(judge)
        if run.config.seed in per_seed:
            parser.error(f"--runs {run_dir}: a second run with seed {run.config.seed}")
        per_seed[run.config.seed] = judge.rows
    for seed in range(1, args.seeds + 1) if not args.runs else ():
        experiment = with_overrides(base, seed=seed, generations=args.generations,
                                    backend="process", workers=args.workers)
        judge = ChampionJudge(args.trials, args.defender, args.workers, seed=10_000 + seed,
                              every=args.every, generations=experiment.config.generations,
                              conditions=conditions)
        with tempfile.TemporaryDirectory() as folder:
            Coevolution.start(experiment, Path(folder) / "run", [judge]).run()
        per_seed[seed] = judge.rows
    labels = [c.label for c in conditions]
    # The generations every seed judged (runs of different lengths judge different last ones).
    by_generation = {s: {row["generation"]: row for row in rows} for s, rows in per_seed.items()}
    common = sorted(set.intersection(*(set(rows) for rows in by_generation.values())))
    summary = []
    for generation in common:
        entry = {"generation": generation}
        for label in labels:
            rates = [by_generation[s][generation]["conditions"][label]["rate"]
                     for s in per_seed]
            entry[label] = dict(zip(("q1", "median", "q3"), quartiles(rates), strict=True))
        summary.append(entry)
    reached = {label: {str(level): {str(s): first_reaching(rows, label, level)
                                    for s, rows in per_seed.items()}
                       for level in args.levels} for label in labels}
    report = {"experiment": base.config.name,
              "worlds": [c.world for c in conditions],
              "runs": [str(r) for r in args.runs] if args.runs else None,
              "seeds": list(per_seed), "trials": args.trials,
              "defender": args.defender, "per_seed": per_seed, "median_iqr": summary,
              "first_reaching": reached}
    (out / "learning_curve.json").write_text(json.dumps(report, indent=1) + "\n")
    lines = ["| generation | " + " | ".join(labels) + " |",
             "|---|" + "---|" * len(labels)]
    for entry in summary:
        cells = [f"{entry[label]['median']:.0%} ({entry[label]['q1']:.0%}-"
                 f"{entry[label]['q3']:.0%})" for label in labels]
        lines.append(f"| {entry['generation']} | " + " | ".join(cells) + " |")
    (out / "learning_curve.md").write_text(
        f"Player champion scoring rate on {args.trials} held-out scenarios, median over "
        f"{len(per_seed)} seeds (interquartile range).\n\n" + "\n".join(lines) + "\n")
    plot(per_seed, summary, labels, out / "learning_curve.png", args.trials)
    print(json.dumps({"written": [str(out / n) for n in ("learning_curve.json",
                                                        "learning_curve.md",
                                                        "learning_curve.png")]}))


def plot(per_seed, summary, labels, path: Path, trials: int) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    gens = [e["generation"] for e in summary]
    spacing = (gens[-1] - gens[0]) / max(1, len(gens) - 1) if len(gens) > 1 else 1
    figure, axes = plt.subplots(1, len(labels), figsize=(4 * len(labels), 3.6), sharey=True)
    for axis, label in zip(axes, labels, strict=True):
        gens = [e["generation"] for e in summary]
        axis.plot(gens, [e[label]["median"] for e in summary], color="black", label="median")
        axis.fill_between(gens, [e[label]["q1"] for e in summary],
                          [e[label]["q3"] for e in summary], color="grey", alpha=0.3,
                          label="IQR")
        for position, (seed, rows) in enumerate(per_seed.items()):
            xs = [r["generation"] + 0.08 * spacing * position for r in rows]
            cells = [r["conditions"][label] for r in rows]
            # max(0, ...): at a rate of 0 or 1 the interval's end is the rate, give or take an ulp
            low = [max(0.0, c["rate"] - wilson_interval(c["goals"], c["trials"])[0])
                   for c in cells]
            high = [max(0.0, wilson_interval(c["goals"], c["trials"])[1] - c["rate"])
                    for c in cells]
            axis.errorbar(xs, [c["rate"] for c in cells], yerr=[low, high], fmt=".",
                          alpha=0.5, label=f"seed {seed}")
        axis.set_title(label)
        axis.set_xlabel("generation")
        axis.set_ylim(0, 1)
    axes[0].set_ylabel(f"scoring rate ({trials} held-out trials)")
    axes[0].legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


if __name__ == "__main__":
    main()
