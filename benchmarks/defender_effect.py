"""Does a defender lower a player's scoring rate? The same held-out scenarios, paired.

    .venv/bin/python benchmarks/defender_effect.py PLAYER [--defender D] [--baseline stop]
        [--trials 200] [--seed 0] [--workers 2] [--wall-goals] [--out PATH]

Plays ``neatsoccer evaluate``'s defender conditions (the phase-2 world with each goalie mode;
``--wall-goals`` its twin with goals across the end walls) twice on the same scenarios: with
the defender ``--defender`` (default: the shipped one) and with ``--baseline`` (default
``stop``, a defender that stands where it starts, so the field and its crowding are the same).
Because the scenarios are shared, the outcomes pair up trial by trial; the table gives both
rates, their difference, the discordant trials (scored only without the defender, only with
it) and McNemar's exact two-sided p-value, per condition and pooled over conditions. The
numbers are those ``neatsoccer evaluate PLAYER --defender D`` reports, trial for trial.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import scored_by_trial
from neatsoccer.evaluation.paired import PairedResult

sys.path.insert(0, str(Path(__file__).resolve().parent))
import held_out  # noqa: E402

SHIPPED_DEFENDER = "genomes/phase2-seed1-defender.json"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("player")
    parser.add_argument("--defender", default=SHIPPED_DEFENDER)
    parser.add_argument("--baseline", default="stop")
    parser.add_argument("--workers", type=int, default=2)
    held_out.add_arguments(parser)
    args = parser.parse_args()
    conditions = held_out.conditions(parser, args)
    played = [i for i, c in enumerate(conditions) if c.defender]
    started = time.perf_counter()
    try:
        held_out.check(conditions[played[0]].world,
                       ((args.player, "player", "PLAYER"),
                        (args.defender, "defender", "--defender"),
                        (args.baseline, "defender", "--baseline")), args.out)
        runs = {name: scored_by_trial(args.player, conditions, args.trials, args.seed,
                                      defender=name, workers=args.workers, played=played)
                for name in (args.defender, args.baseline)}
    except (NeatsoccerError, OSError, ValueError) as error:
        print(f"defender_effect: {error}", file=sys.stderr)
        return 2
    a, b = runs[args.baseline], runs[args.defender]
    rows = {conditions[i].label: PairedResult.of(a[i], b[i]) for i in played}
    pooled = PairedResult.of([x for i in played for x in a[i]],
                             [x for i in played for x in b[i]])
    print(f"{args.player}: A = {args.baseline}, B = {args.defender}; {args.trials} held-out "
          f"scenarios per condition (seed {args.seed})")
    print("| condition | scored with A | scored with B | A - B | only with A | only with B | "
          "McNemar p |")
    print("|---|---|---|---|---|---|---|")
    for label, r in [*rows.items(), ("pooled", pooled)]:
        print(f"| {label} | {r.scored_a / r.trials:.1%} | {r.scored_b / r.trials:.1%} | "
              f"{r.difference * 100:+.1f} points | {r.only_a} | {r.only_b} | "
              f"{r.p_value:.3f} |")
    if args.out:
        Path(args.out).write_text(json.dumps({
            "player": args.player, "a": args.baseline, "b": args.defender,
            "trials": args.trials, "seed": args.seed, "wall_goals": args.wall_goals,
            "conditions": {k: r.to_json() for k, r in rows.items()},
            "pooled": pooled.to_json(), "seconds": time.perf_counter() - started},
            indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
