"""How do players score, and how do they miss? Shots on ``evaluate``'s held-out scenarios.

    .venv/bin/python benchmarks/shots.py PLAYER [PLAYER ...] [--goalie MODE] [--trials 200]
        [--seed 0] [--wall-goals] [--defender CONTROLLER] [--fitness EXPERIMENT] [--out PATH]

Each player (a genome file or a scripted controller name, as for ``neatsoccer evaluate``)
plays the held-out scenarios of one goalie condition (``--goalie``, default ``track``) without
a defender, or with ``--defender`` that goalie (default ``active``) and that defender (acting
every 4th tick), the very trials ``evaluate`` plays. For every trial it reads the Trace: how
the trial's first goal came (the player's own kick, or the ball pushed or deflected in
without one), how far from the goal line the ball was at the player's last kick before it,
how many kicks hit the ball, whether the goalie (and the defender) touched the ball, and
whether the player ever reached it (touched it or hit it with the kicker), how near it came,
and when it first reached it (with how often the trials it reached only after ``LATE_S``
seconds, or never, were scored). ``--fitness EXPERIMENT`` also scores every trial with that
experiment's player fitness, to show what the fitness pays for a goal and for a miss (the
trials stop at their first goal, as ``evaluate``'s do; training trials may not). Prints a
Markdown table and writes JSON. A yardstick for what separates a striker that scores from an
evolved player that does not.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import EvaluationJob, held_out_trial
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.fitness.signals import shot_line, state_after
from neatsoccer.fitness.trace import Trace
from neatsoccer.world.geometry import segment_distance

sys.path.insert(0, str(Path(__file__).resolve().parent))
import held_out  # noqa: E402

LATE_S = 10.0
"""Seconds after which a trial's first reach of the ball counts as late."""


def trial_shots(trace: Trace, player: str) -> dict:
    """One trial's first goal and the player's kicks before it."""
    attacks = trace.attacks[player]
    defends = "left" if attacks == "right" else "right"
    goals = trace.events_of("goal")
    first = goals[0] if goals else None
    end = first.tick if first is not None else trace.ticks
    kicks = [e for e in trace.events_of("kick", player) if e.hit and e.tick <= end]
    goalie = trace.robot_of_role("goalie") if trace.has_role("goalie") else None
    blocked = goalie is not None and any(e.tick <= end for e in trace.events_of("touch", goalie))
    defender = trace.robot_of_role("defender") if trace.has_role("defender") else None
    defended = defender is not None and any(
        e.tick <= end for e in trace.events_of("touch", defender))
    # Touched or hit with the kicker (a kick needs no contact: the ball is in the kick zone).
    touched = bool(kicks) or any(e.tick <= end for e in trace.events_of("touch", player))
    reaches = [e.tick for e in trace.events_of("touch", player) if e.tick <= end] + [
        e.tick for e in kicks]
    goal = trace.geometry.goal(attacks)
    keeper = trace.index(goalie) if goalie is not None else None
    # A kick is judged as the fitness terms judge it (signals.shot_line): by the ball's state
    # just after it, its line to the goal line inside the mouth or not.
    distances, on_target, clearances, aims = [], [], [], []
    for kick in kicks:
        state = state_after(trace, kick)
        distances.append(abs(float(trace.ball[state, 0]) - goal.line_x))
        line = shot_line(trace, kick, goal)
        on_target.append(line is not None)
        if line is None or keeper is None:
            clearances.append(None)
            aims.append(None)
            continue
        x, y, at_line = line
        gx, gy = float(trace.poses[state, keeper, 0]), float(trace.poses[state, keeper, 1])
        # The goalie's centre from the shot's path, the ball to the goal line.
        clearances.append(segment_distance(x, y, goal.line_x, at_line, gx, gy))
        # Where the shot crosses the line, as a fraction of the way from the goalie's centre
        # to the post on that side (the scripted striker's ``aim``).
        m = goal.mouth_half_width
        post_gap = (m - gy) if at_line >= gy else (gy + m)
        aims.append(min(1.0, abs(at_line - gy) / post_gap) if post_gap > 0 else None)
    outcome = ("none" if first is None else "scored" if first.goal == attacks
               else "own" if first.goal == defends else "none")
    return {"outcome": outcome, "kicks": len(kicks), "goalie_touched": blocked,
            "defender_touched": defended,
            "player_touched": touched,
            "closest_m": float(trace.ball_distance(player).min()),
            "reached_s": (min(reaches) + 1) * trace.control_dt if reaches else None,
            "last_kick_m": distances[-1] if distances else None,
            "last_on_target": on_target[-1] if on_target else None,
            "last_clearance_m": clearances[-1] if clearances else None,
            "last_aim": aims[-1] if aims else None,
            "kick_m": distances}


def summary(rows: list[dict]) -> dict:
    scored = [r for r in rows if r["outcome"] == "scored"]
    kicked = [r for r in scored if r["last_kick_m"] is not None]
    missed = [r for r in rows if r["outcome"] != "scored"]
    untouched = [r for r in missed if not r["player_touched"]]
    every_kick = [d for r in rows for d in r["kick_m"]]
    late = [r for r in rows if r["reached_s"] is None or r["reached_s"] > LATE_S]

    def median(values: list[float]) -> float | None:
        return statistics.median(values) if values else None

    return {
        "trials": len(rows), "scored": len(scored),
        "own_goals": sum(r["outcome"] == "own" for r in rows),
        "goals_after_a_kick": len(kicked),
        "scoring_kick_m_median": median([r["last_kick_m"] for r in kicked]),
        "kicks_per_trial": sum(r["kicks"] for r in rows) / len(rows),
        "kick_m_median": median(every_kick),
        "missed_with_goalie_touch": sum(r["goalie_touched"] for r in missed),
        "missed_with_defender_touch": sum(r["defender_touched"] for r in missed),
        "missed_without_a_kick": sum(r["kicks"] == 0 for r in missed),
        "missed_without_a_touch": len(untouched),
        "untouched_closest_m_median": median([r["closest_m"] for r in untouched]),
        "reached_s_median": median([r["reached_s"] for r in rows if r["reached_s"] is not None]),
        "reached_late": len(late),
        "reached_late_scored": sum(r["outcome"] == "scored" for r in late),
        "missed_last_kick_on_target": sum(bool(r["last_on_target"]) for r in missed),
        "scoring_clearance_m_median": median([r["last_clearance_m"] for r in kicked
                                              if r["last_clearance_m"] is not None]),
        "missed_clearance_m_median": median([r["last_clearance_m"] for r in missed
                                             if r["last_clearance_m"] is not None]),
        "aim_median": median([r["last_aim"] for r in rows if r["last_aim"] is not None]),
        **({"fitness_scored_median": median([r["fitness"] for r in scored]),
            "fitness_untouched_median": median([r["fitness"] for r in untouched])}
           if rows and "fitness" in rows[0] else {}),
    }


COLUMNS = (
    ("scored", "scored"), ("own goals", "own_goals"),
    ("goals after a kick", "goals_after_a_kick"),
    ("scoring kick, m from the line (median)", "scoring_kick_m_median"),
    ("hitting kicks per trial", "kicks_per_trial"),
    ("misses the goalie touched", "missed_with_goalie_touch"),
    ("misses the defender touched", "missed_with_defender_touch"),
    ("misses without a kick", "missed_without_a_kick"),
    ("misses, ball never touched", "missed_without_a_touch"),
    ("closest approach in those misses, centre to centre, m (median)",
     "untouched_closest_m_median"),
    ("first reached the ball, s (median)", "reached_s_median"),
    (f"trials reaching it after {LATE_S:.0f} s or never", "reached_late"),
    ("of those, scored", "reached_late_scored"),
    ("misses whose last kick was on target", "missed_last_kick_on_target"),
    ("goalie from a scoring shot's path, m (median)", "scoring_clearance_m_median"),
    ("goalie from a missing shot's path, m (median)", "missed_clearance_m_median"),
    ("aim, goalie 0 to post 1 (median)", "aim_median"),
)
"""(table header, summary key): the printed columns (the JSON has every key)."""
FITNESS_COLUMNS = (
    ("fitness of a scored trial (median)", "fitness_scored_median"),
    ("fitness of a miss, ball never touched (median)", "fitness_untouched_median"),
)
"""The columns ``--fitness`` adds."""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("players", nargs="+")
    parser.add_argument("--goalie", choices=("static", "track", "active"),
                        help="the goalie's mode (default: track, or active with --defender)")
    parser.add_argument("--defender", help="play with this defender (chase, a genome file, "
                        "...) in the phase-2 world")
    parser.add_argument("--fitness", metavar="EXPERIMENT",
                        help="score every trial with this experiment's player fitness")
    held_out.add_arguments(parser)
    args = parser.parse_args()
    conditions = held_out.conditions(parser, args)
    goalie = args.goalie or ("active" if args.defender else "track")
    index, condition = next((i, c) for i, c in enumerate(conditions)
                            if c.goalie == goalie and c.defender == bool(args.defender))
    defender = args.defender or "chase"
    started = time.perf_counter()
    try:
        held_out.check(condition.world, [*((p, "player", "PLAYER") for p in args.players),
                                         *([(defender, "defender", "--defender")]
                                           if args.defender else [])], args.out)
        fitness = load_experiment(args.fitness).fitness["player"] if args.fitness else None
    except NeatsoccerError as error:
        print(f"shots: {error}", file=sys.stderr)
        return 2
    columns = COLUMNS + (FITNESS_COLUMNS if fitness is not None else ())
    results = {}
    print("| player | " + " | ".join(header for header, _ in columns) + " |")
    print("|---|" + "---|" * len(columns))
    for player in args.players:
        job = EvaluationJob.of(player, defender, None, 250, 4, args.seed)
        rows = []
        for t in range(args.trials):
            trace, robot = held_out_trial(job, index, condition, t)
            rows.append(trial_shots(trace, robot))
            if fitness is not None:
                rows[-1]["fitness"] = fitness.evaluate(trace, robot).primary
        results[player] = found = summary(rows)
        cells = ("-" if found[key] is None else f"{found[key]:.2f}"
                 if isinstance(found[key], float) else str(found[key]) for _, key in columns)
        print(f"| {player} | " + " | ".join(cells) + " |", flush=True)
    if args.out:
        Path(args.out).write_text(json.dumps({
            "condition": condition.label, "world": condition.world, "trials": args.trials,
            "defender": args.defender,
            "seed": args.seed, "fitness": args.fitness, "results": results,
            "seconds": time.perf_counter() - started}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
