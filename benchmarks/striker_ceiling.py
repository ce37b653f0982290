"""What can a scripted player that sees everything score in the shipped worlds?

    .venv/bin/python benchmarks/striker_ceiling.py [--trials 200] [--seed 0] [--workers 2]
        [--out benchmarks/results/striker_ceiling.json]

Plays ``neatsoccer evaluate``'s held-out scenarios against each goalie mode alone (the phase-1
worlds) with ``chase`` and with the scripted ``Striker`` under several kick rules: kick within
``kick_range`` metres of the target whatever lies between, or within ``clear_range`` metres
when the goalie is off the shot's line. Prints a Markdown table and writes JSON. These scores
are a yardstick for the evolved players, which see only their own camera: where no script gets
near a target, the target asks more than the world allows a simple rule.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from neatsoccer.control.scripted import Striker
from neatsoccer.evaluation.benchmark import DEFAULT_CONDITIONS, evaluate

RULES: dict[str, tuple[float, float]] = {
    "Kick08": (0.8, 0.0),
    "Kick12": (1.2, 0.0),
    "Kick20": (2.0, 0.0),
    "Kick35": (3.5, 0.0),
    "Clear25": (0.0, 2.5),
    "Kick12Clear25": (1.2, 2.5),
}
"""Variant name -> (kick_range, clear_range) in metres; Kick12Clear25 is ``striker``'s default."""


def _variant(kick_range: float, clear_range: float) -> type[Striker]:
    class Variant(Striker):
        def __init__(self) -> None:
            super().__init__(kick_range=kick_range, clear_range=clear_range)

    return Variant


for _name, (_kick, _clear) in RULES.items():
    globals()[_name] = _variant(_kick, _clear)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default="benchmarks/results/striker_ceiling.json")
    args = parser.parse_args()
    alone = [c for c in DEFAULT_CONDITIONS if not c.defender]
    players = {"chase": "chase", **{name: f"striker_ceiling:{name}" for name in RULES}}
    rows = {}
    started = time.perf_counter()
    print("| player | kick within (m) | clear shot within (m) | "
          + " | ".join(c.goalie for c in alone) + " |")
    print("|---|---|---|" + "---|" * len(alone))
    for label, name in players.items():
        results = evaluate(name, alone, args.trials, args.seed, workers=args.workers)
        rows[label] = {r.condition.goalie: {"scored": r.scored, "trials": r.trials,
                                            "rate": r.rate, "wilson95": list(r.interval)}
                       for r in results}
        print(f"| {label} | {RULES.get(label, ('', ''))[0]} | {RULES.get(label, ('', ''))[1]} | "
              + " | ".join(f"{r.rate:.1%}" for r in results) + " |", flush=True)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"trials": args.trials, "seed": args.seed, "rules": RULES,
                               "results": rows,
                               "seconds": round(time.perf_counter() - started, 1)}, indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
