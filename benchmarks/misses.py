"""Why a player misses: its held-out trials in one panel condition, each sorted into what
happened, from the trial's record. JSON on stdout, a summary on stderr.

The trials are the panel's (``neatsoccer panel``, ``evaluate``): condition ``--condition``
(0 static, 1 tracking, 2 active goalie alone, 3 active goalie + ``--defender``), scenario
seed ``--seed``. Each trial is the first of:

- ``scored``: the player's side scored;
- ``conceded``: the other side scored and the player's did not;
- ``never reached``: the player's centre never came within ``--reach`` metres of the ball's;
- ``stopped short``: the ball ended within 1 m of the attacked goal's line;
- ``still``: the ball ended within 0.5 m of where it started;
- ``other``.

Each trial also gives the player's fired kicks, its closest approach to the ball, the ball's
end, and how far the player drove backwards (the sum of its reverse wheel travel, metres)
after its first kick.

    python benchmarks/misses.py genomes/phase2-seed1-player.json --condition 0 --trials 200
"""

from __future__ import annotations

import argparse
import collections
import json
import math
import sys

import numpy as np

from neatsoccer.evaluation.benchmark import EvaluationJob, held_out_trial
from neatsoccer.evaluation.panel import PANEL_CONDITIONS
from neatsoccer.fitness.goals import goal_record
from neatsoccer.fitness.trace import Trace
from neatsoccer.world.loading import load_world

KINDS = ("scored", "conceded", "never reached", "stopped short", "still", "other")


def classify(trace: Trace, player: str, reach: float, top_speed: float) -> dict:
    """One trial's kind (see the module docstring) and its figures; ``top_speed``: the
    player's wheel speed at command 1 (m/s)."""
    record = goal_record(trace, player)
    r = trace.robots.index(player)
    pose, ball = trace.poses[:, r, :2], trace.ball[:, :2]
    closest = float(np.hypot(*(pose - ball).T).min())
    line_x = trace.geometry.goals[trace.attacks[player]].line_x
    kicks = [e.tick for e in trace.events if e.kind == "kick" and e.robot == player]
    backwards = 0.0
    if kicks:
        wheels = trace.actions[kicks[0]:, r, :2].mean(axis=1)
        backwards = float(-np.minimum(wheels, 0.0).sum() * trace.control_dt * top_speed)
    if record.goals_for:
        kind = "scored"
    elif record.goals_against:
        kind = "conceded"
    elif closest > reach:
        kind = "never reached"
    elif abs(ball[-1, 0] - line_x) < 1.0:
        kind = "stopped short"
    elif math.hypot(*(ball[-1] - ball[0])) < 0.5:
        kind = "still"
    else:
        kind = "other"
    return {"kind": kind, "kicks": len(kicks), "closest_m": round(closest, 3),
            "ball_end": [round(float(v), 3) for v in ball[-1]],
            "backwards_m": round(backwards, 3)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("player", help="a genome file or controller name")
    parser.add_argument("--condition", type=int, choices=range(len(PANEL_CONDITIONS)),
                        default=1, help="panel condition: 0 static, 1 tracking, 2 active, "
                                        "3 active + defender")
    parser.add_argument("--defender", default="chase", help="the defender of condition 3")
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0, help="the held-out scenario set")
    parser.add_argument("--reach", type=float, default=0.35,
                        help="metres between centres that count as reaching the ball")
    args = parser.parse_args(argv)
    if args.trials < 1:
        parser.error(f"--trials {args.trials}: must be >= 1")
    if not args.reach > 0:
        parser.error(f"--reach {args.reach}: must be > 0")
    condition = PANEL_CONDITIONS[args.condition]
    job = EvaluationJob.of(args.player, args.defender, None, 250, 1, args.seed)
    spec = load_world(condition.world)
    trials = []
    for t in range(args.trials):
        trace, player = held_out_trial(job, args.condition, condition, t)
        speed = spec.robot(player).max_wheel_speed
        trials.append({"trial": t, **classify(trace, player, args.reach, speed)})
    counts = collections.Counter(t["kind"] for t in trials)
    summary = {kind: counts.get(kind, 0) for kind in KINDS}
    json.dump({"benchmark": "misses", "player": args.player, "condition": condition.label,
               "defender": args.defender if condition.defender else None, "seed": args.seed,
               "counts": summary, "trials": trials}, sys.stdout, indent=1)
    print(file=sys.stdout)
    print(f"{args.player}, {condition.label}, seed {args.seed}: "
          + ", ".join(f"{k} {v}" for k, v in summary.items()), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
