"""Seed 002's goal ratio: how often the players' team scores, UCT planners against the
scripted striker, by budget, with the planners' milliseconds per decision. JSON on stdout.

Every robot of role ``player`` plays the controller under test (in team_2v1_wall_v1 both
attackers), the defender the named opponent, the goalie its world file's scripted mode. A
trial counts as scored when the players' team scores its first goal within ``--ticks``
(trials end at the first goal, as in the study). Trial i's seed is (``--seed``, i), the same
scenarios for every controller. Wilson 95% intervals.

    python benchmarks/uct_goal_ratio.py --trials 20 --budgets 2 6 12 --workers 2
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from multiprocessing import Pool
from time import perf_counter

from neatsoccer.control.resolve import resolve_controller
from neatsoccer.evaluation.wilson import wilson_interval
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.world.loading import load_world

WORLDS = ("team_2v1_wall_v1", "phase2_wall_v1")
OPPONENTS = ("chase", "block")


def play(job: tuple[str, str, str, int, int, int]) -> dict:
    """One trial: whether the players' team scored first, and the planners' decision costs."""
    world_id, player, opponent, seed, index, ticks = job
    spec = load_world(world_id)
    controllers = {}
    for robot in spec.robots:
        name = player if robot.role == "player" else opponent if robot.role == "defender" \
            else "goalie"
        controllers[robot.name] = resolve_controller(name, spec, robot.name)
    team = spec.robot("player").attacks
    started = perf_counter()
    trace = run_trial(spec, (seed, index), controllers, options=TrialOptions(ticks=ticks))
    goals = [e for e in trace.events if e.kind == "goal"]
    decisions = [d for c in controllers.values() for d in getattr(c, "decisions", ())]
    return {"scored": bool(goals) and goals[0].scoring_team == team,
            "conceded": bool(goals) and goals[0].scoring_team != team,
            "decision_ms": [d[2] for d in decisions], "decision_cpu_ms": [d[3] for d in decisions],
            "seconds": perf_counter() - started, "job": list(job)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=50)
    parser.add_argument("--budgets", nargs="+", default=["2", "6", "12"],
                        help="one uct:B per value: B rollouts, or Bms milliseconds, a decision")
    parser.add_argument("--worlds", nargs="+", default=list(WORLDS))
    parser.add_argument("--opponents", nargs="+", default=list(OPPONENTS))
    parser.add_argument("--seed", type=int, default=2002)
    parser.add_argument("--ticks", type=int, default=250)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--log", help="append each trial's result to this JSON-lines file")
    args = parser.parse_args()
    players = ["striker", *(f"uct:{b}" for b in args.budgets)]
    cells = [(w, p, o) for w in args.worlds for o in args.opponents for p in players]
    jobs = [(w, p, o, args.seed, i, args.ticks) for w, p, o in cells for i in range(args.trials)]
    results = []
    with Pool(args.workers) as pool:
        for result in pool.imap(play, jobs, chunksize=1):
            results.append(result)
            if args.log:
                with open(args.log, "a", encoding="utf-8") as log:
                    log.write(json.dumps(result) + "\n")
    rows = []
    for k, (world_id, player, opponent) in enumerate(cells):
        part = results[k * args.trials:(k + 1) * args.trials]
        scored = sum(r["scored"] for r in part)
        low, high = wilson_interval(scored, len(part))
        costs = [ms for r in part for ms in r["decision_ms"]]
        cpu = [ms for r in part for ms in r["decision_cpu_ms"]]
        rows.append({
            "world": world_id, "player": player, "opponent": opponent, "trials": len(part),
            "scored": scored, "conceded": sum(r["conceded"] for r in part),
            "goal_ratio": scored / len(part), "wilson_95": [low, high],
            "ms_per_decision_mean": statistics.fmean(costs) if costs else None,
            "ms_per_decision_p95": sorted(costs)[int(0.95 * (len(costs) - 1))] if costs
            else None,
            "cpu_ms_per_decision_mean": statistics.fmean(cpu) if cpu else None,
            "decisions": len(costs),
            "seconds_per_trial": statistics.fmean(r["seconds"] for r in part)})
    json.dump({"benchmark": "uct_goal_ratio", "seed": args.seed, "ticks": args.ticks,
               "rows": rows}, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
