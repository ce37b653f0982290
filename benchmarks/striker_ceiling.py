"""What can a scripted player that sees everything score in the shipped worlds?

    .venv/bin/python benchmarks/striker_ceiling.py [--trials 200] [--seed 0] [--workers 2]
        [--wall-goals] [--out PATH]

Plays ``neatsoccer evaluate``'s held-out scenarios against each goalie mode alone (the phase-1
worlds, or with ``--wall-goals`` their twins with goals across the end walls) with ``chase``
and with the scripted ``Striker`` under several rules: kick within ``kick_range`` metres of the
target whatever lies between, or within ``clear_range`` metres when the goalie is off the
shot's line, aiming ``aim`` of the way across the wider gap beside the goalie (0.5 its middle,
1 the post). Prints a Markdown table and writes JSON. These scores are a yardstick for the
evolved players, which see only their own camera: where no script gets near a target, the
target asks more than the world allows a simple rule.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from neatsoccer.control.scripted import Striker
from neatsoccer.evaluation.benchmark import MOUTH_CONDITIONS, WALL_CONDITIONS, evaluate

RULES: dict[str, tuple[float, float, float]] = {
    "Kick08": (0.8, 0.0, 0.5),
    "Kick12": (1.2, 0.0, 0.5),
    "Kick20": (2.0, 0.0, 0.5),
    "Kick35": (3.5, 0.0, 0.5),
    "Clear25": (0.0, 2.5, 0.5),
    "Kick12Clear25": (1.2, 2.5, 0.5),
    "Kick20Clear30": (2.0, 3.0, 0.5),
    "Kick12Clear25Aim85": (1.2, 2.5, 0.85),
    "Kick20Clear30Aim85": (2.0, 3.0, 0.85),
}
"""Variant name -> (kick_range, clear_range, aim); Kick12Clear25 is ``striker``'s default."""


def _variant(kick_range: float, clear_range: float, aim: float) -> type[Striker]:
    class Variant(Striker):
        def __init__(self) -> None:
            super().__init__(kick_range=kick_range, clear_range=clear_range, aim=aim)

    return Variant


for _name, _rule in RULES.items():
    globals()[_name] = _variant(*_rule)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--wall-goals", action="store_true",
                        help="in the study's geometry: the *_wall_v1 worlds")
    parser.add_argument("--out", default=None,
                        help="JSON file (default: benchmarks/results/striker_ceiling[_wall].json)")
    args = parser.parse_args()
    conditions = WALL_CONDITIONS if args.wall_goals else MOUTH_CONDITIONS
    alone = [c for c in conditions if not c.defender]
    players = {"chase": "chase", **{name: f"striker_ceiling:{name}" for name in RULES}}
    rows = {}
    started = time.perf_counter()
    print("| player | kick within (m) | clear shot within (m) | aim | "
          + " | ".join(c.goalie for c in alone) + " |")
    print("|---|---|---|---|" + "---|" * len(alone))
    for label, name in players.items():
        results = evaluate(name, alone, args.trials, args.seed, workers=args.workers)
        rows[label] = {r.condition.goalie: {"scored": r.scored, "trials": r.trials,
                                            "rate": r.rate, "wilson95": list(r.interval)}
                       for r in results}
        rule = " | ".join(str(v) for v in RULES[label]) if label in RULES else " | | "
        print(f"| {label} | {rule} | " + " | ".join(f"{r.rate:.1%}" for r in results) + " |",
              flush=True)
    out = Path(args.out or "benchmarks/results/striker_ceiling"
               + ("_wall" if args.wall_goals else "") + ".json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"trials": args.trials, "seed": args.seed, "rules": RULES,
                               "worlds": [c.world for c in alone],
                               "results": rows,
                               "seconds": round(time.perf_counter() - started, 1)}, indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
