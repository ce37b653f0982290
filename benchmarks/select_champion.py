"""Pick a run's best generation champion on validation scenarios, not on the report's.

    .venv/bin/python benchmarks/select_champion.py RUN_DIR [RUN_DIR ...] [--every 10]
        [--trials 50] [--seed 1] [--workers 2] [--wall-goals]
        [--by mean|targets|static|track|active|defender] [--top K] [--top-trials 200]
        [--defender chase|GENOME.json] [--population] [--out PATH]

A run keeps every generation's player champion (``champions/player-genNNNN.json``), each
crowned on a dozen matches, so the last one is not reliably the best. This judges every
``--every``-th (and the last) on ``--trials`` held-out scenarios per condition of the
learning curve (each goalie mode alone, and the active goalie with a defender: the scripted
``chase``, or ``--defender``'s controller, acting every 4th tick), with evaluation seed
``--seed``, and picks the one with the highest mean scoring
rate over those conditions, or with ``--by static|track|active|defender`` the highest rate in
that one condition, or with ``--by targets`` the largest worst margin over issue 8's targets
(:data:`TARGETS`: the rate minus the target, in the condition where that is least; ties: the
later generation). Given several runs (say, one experiment on
several seeds), it judges the candidates of each and picks the best of them all (ties: the
later run on the command line). Picking the best of many 50-trial estimates flatters the pick,
so ``--top K`` judges the K best again on ``--top-trials`` scenarios (the same seed, so the
first ones are the same) and picks among them on those. Report the pick with another seed:
``neatsoccer evaluate PICK --seed 0`` plays scenarios disjoint from seed 1's, so the reported
figures are not the ones it was picked on. The champions play with their run's camera and
trial length. ``--wall-goals`` judges in the wall worlds instead. Prints JSON (every candidate's
rates, and the pick); ``--out`` also copies the picked genome file there. A bad argument is
one line on stderr and exit status 2.

``--population`` judges every genome of the player population that entered each judged
generation (its checkpoint, ``checkpoints/gen-NNNNN``), not only the one re-judging crowned:
a run's champions swing from one generation to the next, and its population may hold better
players than the one crowned. The genomes are written as genome files to
``RUN_DIR/population/`` (``player-genNNNN-keyK.json``), so that the pick can be evaluated and
replayed like any champion. It judges some fifty times as many candidates: use fewer
``--trials`` and a ``--top``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import evaluate
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.evolution.export import export_population
from neatsoccer.evolution.storage import list_checkpoints

sys.path.insert(0, str(Path(__file__).resolve().parent))
import held_out  # noqa: E402
from learning_curve import CONDITIONS, WALL_CONDITIONS  # noqa: E402


def candidates(run_dir: Path, every: int) -> list[Path]:
    """Every ``every``-th generation's player champion file of a run (by generation number),
    and the last one."""
    files = sorted((run_dir / "champions").glob("player-gen*.json"))
    if not files:
        print(f"select_champion: {run_dir}: no champions/player-genNNNN.json files",
              file=sys.stderr)
        raise SystemExit(2)
    chosen = [f for f in files if generation_of(f) % every == 0]
    if files[-1] not in chosen:
        chosen.append(files[-1])
    return chosen


def population_candidates(run_dir: Path, every: int) -> list[Path]:
    """Every genome of the player population at every ``every``-th checkpoint of a run (and
    the last), exported to ``run_dir/population``."""
    generations = list_checkpoints(run_dir / "checkpoints")
    if not generations:
        print(f"select_champion: {run_dir}: no checkpoints/gen-NNNNN.json files",
              file=sys.stderr)
        raise SystemExit(2)
    chosen = [g for g in generations if g % every == 0]
    if generations[-1] not in chosen:
        chosen.append(generations[-1])
    try:
        return [path for g in chosen
                for path in export_population(run_dir, g, "player", run_dir / "population")]
    except NeatsoccerError as error:
        print(f"select_champion: {error}", file=sys.stderr)
        raise SystemExit(2) from None


def generation_of(path: Path) -> int:
    """The generation in a champion's (``player-genNNNN``) or a population genome's
    (``player-genNNNN-keyK``) file name."""
    return int(path.stem.split("-")[1].removeprefix("gen"))


BY = {"static": "static goalie", "track": "track goalie", "active": "active goalie",
      "defender": "active goalie + defender"}
"""``--by`` choices: the label of the condition each names."""


TARGETS = {"static goalie": 0.9, "track goalie": 0.8, "active goalie": 0.7,
           "active goalie + defender": 0.6}
"""The scoring targets of issue 8 ("Evolution that works"), per condition label."""


def margin(rates: dict[str, float]) -> float:
    """The worst margin over :data:`TARGETS`: >= 0 when every target is met."""
    return min(rates[label] - target for label, target in TARGETS.items())


def score(row: dict, by: str) -> float:
    """What ``--by`` ranks a row on: its mean rate, its rate in condition ``by`` (a key of
    :data:`BY`), or (``by = "targets"``) its :func:`margin`."""
    if by == "targets":
        return margin(row["rates"])
    return row["mean"] if by == "mean" else row["rates"][BY[by]]


def best(rows: list[dict], by: str, k: int) -> list[dict]:
    """The ``k`` rows of highest :func:`score` (on a tie, the later ones), in their order."""
    ranked = sorted(range(len(rows)), key=lambda i: (score(rows[i], by), i), reverse=True)
    return [rows[i] for i in sorted(ranked[:k])]


def pick(rows: list[dict], by: str) -> dict:
    """The row with the highest :func:`score`; on a tie, the later one."""
    return max(reversed(rows), key=lambda row: score(row, by))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dirs", type=Path, nargs="+", metavar="run_dir",
                        help="a run directory (runs/NAME-seedS)")
    parser.add_argument("--every", type=int, default=10,
                        help="judge generations 0, K, 2K, ... and the last")
    parser.add_argument("--trials", type=int, default=50,
                        help="held-out scenarios per condition for each candidate")
    parser.add_argument("--seed", type=int, default=1,
                        help="evaluation seed of the validation scenarios (report on another)")
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--out", type=Path, help="copy the picked genome file here")
    parser.add_argument("--wall-goals", action="store_true",
                        help="judge in the study's geometry: the *_wall_v1 worlds")
    parser.add_argument("--by", default="mean", choices=("mean", "targets", *BY),
                        help="pick on the mean rate (default), on the worst margin over the "
                        "targets, or on one condition's rate")
    parser.add_argument("--top", type=int, default=0,
                        help="judge the K best again on --top-trials scenarios and pick on "
                        "those (default 0: pick on the first judging)")
    parser.add_argument("--top-trials", type=int, default=200,
                        help="scenarios per condition for the --top judging")
    parser.add_argument("--population", action="store_true",
                        help="judge every genome of the player population at each judged "
                        "generation's checkpoint, not only its champion")
    held_out.add_defender(parser)
    args = parser.parse_args()
    if args.top < 0:
        parser.error(f"--top {args.top}: must be >= 0")
    for name in ("every", "trials", "workers", "top_trials"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} {getattr(args, name)}: must be >= 1")
    condition = next(c for c in (WALL_CONDITIONS if args.wall_goals else CONDITIONS)
                     if c.defender)
    try:
        held_out.check(condition.world, [(args.defender, "defender", "--defender")], None)
    except NeatsoccerError as error:
        print(f"select_champion: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    checked = []
    for run_dir in args.run_dirs:  # every directory checked before any candidate plays
        experiment_file = run_dir / "experiment.json"
        if not experiment_file.is_file():
            print(f"select_champion: {run_dir}: not a run directory (no experiment.json)",
                  file=sys.stderr)
            raise SystemExit(2)
        try:
            config = load_experiment(experiment_file).config
        except NeatsoccerError as error:
            print(f"select_champion: {error}", file=sys.stderr)
            raise SystemExit(2) from None
        checked.append((run_dir, config))
    listed = population_candidates if args.population else candidates
    runs = [(run_dir, config, listed(run_dir, args.every)) for run_dir, config in checked]
    rows = [judge(path, run_dir, config, args.trials, args)
            for run_dir, config, paths in runs for path in paths]
    finalists = []
    if args.top:
        configs = {str(run_dir): config for run_dir, config, _ in runs}
        finalists = [judge(Path(r["genome"]), Path(r["run"]), configs[r["run"]],
                           args.top_trials, args) for r in best(rows, args.by, args.top)]
    chosen = pick(finalists or rows, args.by)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(chosen["genome"], args.out)
    print(json.dumps({"runs": [str(r) for r in args.run_dirs], "trials": args.trials,
                      "seed": args.seed, "defender": args.defender,
                      "population": args.population,
                      "every": args.every, "wall_goals": args.wall_goals, "by": args.by,
                      "candidates": rows, "top": args.top, "top_trials": args.top_trials,
                      "finalists": finalists, "pick": chosen["genome"]}, indent=1))


def judge(path: Path, run_dir: Path, config, trials: int, args: argparse.Namespace) -> dict:
    """One candidate's rates on ``trials`` validation scenarios per condition."""
    results = evaluate(str(path), WALL_CONDITIONS if args.wall_goals else CONDITIONS, trials,
                       args.seed, defender=args.defender, camera=config.camera,
                       ticks=config.ticks, workers=args.workers)
    rates = {r.condition.label: r.rate for r in results}
    row = {"genome": str(path), "run": str(run_dir), "trials": trials,
           "generation": generation_of(path), "rates": rates,
           "mean": sum(rates.values()) / len(rates)}
    print(f"{path} ({trials} trials): mean {row['mean']:.1%} "
          + ", ".join(f"{k} {v:.0%}" for k, v in rates.items()), file=sys.stderr)
    return row


if __name__ == "__main__":
    main()
