"""Pick a run's best generation champion on validation scenarios, not on the report's.

    .venv/bin/python benchmarks/select_champion.py RUN_DIR [--every 10] [--trials 50]
        [--seed 1] [--workers 2] [--out PATH]

A run keeps every generation's player champion (``champions/player-genNNNN.json``), each
crowned on a dozen matches, so the last one is not reliably the best. This judges every
``--every``-th (and the last) on ``--trials`` held-out scenarios per condition of the
learning curve (each goalie mode alone, and the active goalie with the scripted ``chase``
defender), with evaluation seed ``--seed``, and picks the one with the highest mean scoring
rate over those conditions (ties: the later generation). Report the pick with another seed:
``neatsoccer evaluate PICK --seed 0`` plays scenarios disjoint from seed 1's, so the reported
figures are not the ones it was picked on. Prints JSON (every candidate's rates, and the
pick); ``--out`` also copies the picked genome file there.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

from neatsoccer.evaluation.benchmark import evaluate

sys.path.insert(0, str(Path(__file__).resolve().parent))
from learning_curve import CONDITIONS, WALL_CONDITIONS  # noqa: E402


def candidates(run_dir: Path, every: int) -> list[Path]:
    files = sorted((run_dir / "champions").glob("player-gen*.json"))
    if not files:
        raise SystemExit(f"{run_dir}: no champions/player-genNNNN.json files")
    chosen = files[::every]
    if files[-1] not in chosen:
        chosen.append(files[-1])
    return chosen


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--every", type=int, default=10)
    parser.add_argument("--trials", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, help="copy the picked genome file here")
    parser.add_argument("--wall-goals", action="store_true",
                        help="judge in the study's geometry: the *_wall_v1 worlds")
    args = parser.parse_args()
    if args.every < 1 or args.trials < 1:
        parser.error("--every and --trials must be >= 1")
    rows = []
    for path in candidates(args.run_dir, args.every):
        results = evaluate(str(path), WALL_CONDITIONS if args.wall_goals else CONDITIONS,
                           args.trials, args.seed,
                           workers=args.workers)
        rates = {r.condition.label: r.rate for r in results}
        rows.append({"genome": str(path), "rates": rates,
                     "mean": sum(rates.values()) / len(rates)})
        print(f"{path.name}: mean {rows[-1]['mean']:.1%} "
              + ", ".join(f"{k} {v:.0%}" for k, v in rates.items()), file=sys.stderr)
    pick = max(reversed(rows), key=lambda row: row["mean"])
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(pick["genome"], args.out)
    print(json.dumps({"run": str(args.run_dir), "trials": args.trials, "seed": args.seed,
                      "wall_goals": args.wall_goals,
                      "candidates": rows, "pick": pick["genome"]}, indent=1))


if __name__ == "__main__":
    main()
