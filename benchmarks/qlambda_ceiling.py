"""What seed 000's learner could reach at best: fixed policies in its own state and action space,
played against an opponent. JSON on stdout, progress on stderr.

Seed 000's Q(lambda) learner (``neatsoccer learn qlambda``) can only ever play a table: one
behaviour per state (the ball's cell, who is closest to the ball, who dominates the ball's
cell). So the best table against an opponent bounds what any amount of training could give.
This benchmark looks for it two ways, and judges what it finds on games nothing chose on:

- **rules**: a few hand-written tables (``RULES``: every robot attacks; the robot closest to
  the ball attacks and the other defends; ...);
- **search**: coordinate ascent over slots (``--keys``: the state parts a slot stands for; by
  default who is closest and the ball's column, 9 slots), from the best rule those slots can
  express: each sweep tries every other behaviour of ``--actions`` in each slot in turn and keeps a
  change that raises the score-rate on the tuning games.

Tuning games are held-out games of scenario seed ``--seed`` (``--games`` each); the rules and
the search's pick are then played on ``--report-games`` games of seed ``--report-seed``, with
any ``--policy`` files (say, trained policies) beside them. Score-rate and games as
``neatsoccer learn score`` gives them (the learning team's every field player plays the table).

    python benchmarks/qlambda_ceiling.py --opponent chase --games 200 --seed 77 \\
        --report-games 400 --report-seed 9500 --sweeps 2 --policy ql-0.json
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from neatsoccer.control.field_play import BEHAVIOURS
from neatsoccer.control.qpolicy import (
    Grid,
    QPolicy,
    describe_state,
    load_policy_file,
    save_policy_file,
)
from neatsoccer.errors import NeatsoccerError
from neatsoccer.learn.qlambda_run import play_games

Rule = Callable[[dict[str, Any]], str]

RULES: dict[str, Rule] = {
    "attack": lambda s: "attack",
    "closest attacks, others defend": lambda s: "attack" if s["closest"] == "me" else "defend",
    "closest attacks, others support": lambda s: "attack" if s["closest"] == "me" else "support",
    "defend when a teammate is closest": lambda s: "defend" if s["closest"] == "teammate"
    else "attack",
    "support when a teammate is closest": lambda s: "support" if s["closest"] == "teammate"
    else "attack",
    "attack unless we dominate": lambda s: "attack" if s["closest"] == "me"
    or s["dominance"] == "opponents" else "defend",
    "pass forward from the back two thirds": lambda s: (
        "pass-forward" if s["column"] < 2 else "attack") if s["closest"] == "me"
    else "support" if s["closest"] == "teammate" else "attack",
}
"""Hand-written tables, by name: a behaviour for each state (described as
:func:`~neatsoccer.control.qpolicy.describe_state` does)."""

KEYS = ("closest", "column", "row", "dominance")
GRID = Grid()  # the paper's 3 x 3, as the learner's default


def table_of(rule: Rule, grid: Grid = GRID) -> np.ndarray:
    """A Q table that plays ``rule`` greedily: 1 for the rule's behaviour, 0 elsewhere."""
    table = np.zeros((grid.states, len(BEHAVIOURS)))
    for state in range(grid.states):
        table[state, BEHAVIOURS.index(rule(describe_state(state, grid)))] = 1.0
    return table


def slot_rule(slots: dict[tuple, str], keys: tuple[str, ...]) -> Rule:
    """The rule that plays ``slots[(state's parts named by keys)]``."""
    return lambda s: slots[tuple(s[k] for k in keys)]


def slots_of(rule: Rule, keys: tuple[str, ...], grid: Grid = GRID) -> dict[tuple, str] | None:
    """``rule`` as slots over ``keys``, or None if it reads a state part that ``keys`` leave
    out (two states of one slot get different behaviours)."""
    slots: dict[tuple, str] = {}
    for state in range(grid.states):
        described = describe_state(state, grid)
        behaviour = rule(described)
        if slots.setdefault(tuple(described[k] for k in keys), behaviour) != behaviour:
            return None
    return slots


class Judge:
    """Plays tables against one opponent on one set of games, writing each as a policy file."""

    def __init__(self, world: str, opponent: str, folder: Path) -> None:
        self.world, self.opponent, self.folder = world, opponent, folder
        self.played = 0

    def score(self, table: np.ndarray, games: int, seed: int) -> dict[str, Any]:
        path = self.folder / f"table-{self.played}.json"
        self.played += 1
        save_policy_file(QPolicy(table=table, actions=BEHAVIOURS), path)
        return self.score_file(str(path), games, seed)

    def score_file(self, path: str, games: int, seed: int) -> dict[str, Any]:
        result = play_games(path, self.world, self.opponent, games=games, seed=seed)
        return {"score_rate": result.score_rate, "won": result.won, "lost": result.lost,
                "games": result.games}


def search(judge: Judge, start: dict[tuple, str], start_rate: float, keys: tuple[str, ...],
           actions: tuple[str, ...], sweeps: int, games: int, seed: int,
           say: Callable[[str], None]) -> tuple[dict[tuple, str], float, int]:
    """Coordinate ascent over ``start``'s slots from its tuning score-rate ``start_rate``
    (played already, as a rule); returns the slots kept, their tuning score-rate and how many
    tables were played, the start's one among them."""
    best, slots, tried = start_rate, dict(start), 1
    for sweep in range(sweeps):
        changed = False
        for number, key in enumerate(sorted(slots, key=str), 1):
            say(f"sweep {sweep + 1}, slot {number}/{len(slots)}: best {best:+.3f}, "
                f"{tried} tables played")
            for action in actions:
                if action == slots[key]:
                    continue
                trial = {**slots, key: action}
                rate = judge.score(table_of(slot_rule(trial, keys)), games, seed)["score_rate"]
                tried += 1
                if rate > best:
                    best, slots, changed = rate, trial, True
                    slot = dict(zip(keys, key, strict=True))
                    say(f"sweep {sweep + 1}: {slot} -> {action}: {rate:+.3f}")
        if not changed:
            break
    return slots, best, tried


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="team_2v2_wall_v1")
    parser.add_argument("--opponent", default="chase", help="the other team's field players")
    parser.add_argument("--games", type=int, default=200, help="tuning games a table")
    parser.add_argument("--seed", type=int, default=77, help="the tuning games' scenario set")
    parser.add_argument("--report-games", type=int, default=400)
    parser.add_argument("--report-seed", type=int, default=9500,
                        help="the report games' scenario set (not --seed)")
    parser.add_argument("--sweeps", type=int, default=2, help="coordinate-ascent sweeps (0: "
                                                              "rules only)")
    parser.add_argument("--keys", default="closest,column",
                        help=f"the state parts a slot stands for ({', '.join(KEYS)})")
    parser.add_argument("--actions", default="attack,defend,support,pass-forward",
                        help="the behaviours the search tries")
    parser.add_argument("--policy", action="append", default=[],
                        help="a policy file to report beside the rules (repeatable)")
    args = parser.parse_args(argv)
    for name in ("games", "report_games"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} {getattr(args, name)}: must be >= 1")
    if args.sweeps < 0:
        parser.error(f"--sweeps {args.sweeps}: must be >= 0")
    if args.report_seed == args.seed:
        parser.error(f"--report-seed {args.report_seed}: must not be the tuning --seed")
    keys = tuple(k.strip() for k in args.keys.split(","))
    if not keys or any(k not in KEYS for k in keys) or len(set(keys)) != len(keys):
        parser.error(f"--keys {args.keys}: name some of {', '.join(KEYS)}, each once")
    actions = tuple(a.strip() for a in args.actions.split(","))
    if not actions or any(a not in BEHAVIOURS for a in actions):
        parser.error(f"--actions {args.actions}: name some of {', '.join(BEHAVIOURS)}")

    def say(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    try:
        for path in args.policy:
            load_policy_file(path)  # a bad file fails now, not after the search
    except NeatsoccerError as exc:
        print(f"qlambda_ceiling: {exc}", file=sys.stderr)
        return 2

    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        judge = Judge(args.world, args.opponent, Path(folder))
        try:
            tuning = {name: judge.score(table_of(rule), args.games, args.seed)
                      for name, rule in RULES.items()}
            for name, result in tuning.items():
                say(f"tuning, {name}: {result['score_rate']:+.3f}")
            # the search starts from the best rule its slots can express
            start = max((n for n in RULES if slots_of(RULES[n], keys) is not None),
                        key=lambda n: tuning[n]["score_rate"])
            slots, best, tried = search(judge, slots_of(RULES[start], keys),
                                        tuning[start]["score_rate"], keys, actions,
                                        args.sweeps, args.games, args.seed, say)
            report = {name: judge.score(table_of(rule), args.report_games, args.report_seed)
                      for name, rule in RULES.items()}
            report["search's pick"] = judge.score(table_of(slot_rule(slots, keys)),
                                                  args.report_games, args.report_seed)
            for path in args.policy:
                report[path] = judge.score_file(path, args.report_games, args.report_seed)
        except NeatsoccerError as exc:
            print(f"qlambda_ceiling: {exc}", file=sys.stderr)
            return 2
    for name, result in report.items():
        say(f"report, {name}: {result['score_rate']:+.3f} (won {result['won']}, lost "
            f"{result['lost']} of {result['games']})")
    json.dump({"benchmark": "qlambda_ceiling", "world": args.world, "opponent": args.opponent,
               "tuning": {"seed": args.seed, "games": args.games, "rules": tuning,
                          "search": {"start": start, "keys": list(keys),
                                     "actions": list(actions), "sweeps": args.sweeps,
                                     "tables_played": tried, "score_rate": best,
                                     "pick": [{**dict(zip(keys, k, strict=True)), "behaviour": v}
                                              for k, v in sorted(slots.items(), key=str)]}},
               "report": {"seed": args.report_seed, "games": args.report_games,
                          "results": report},
               "wall_s": round(time.perf_counter() - started, 1)}, sys.stdout, indent=1)
    print(file=sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
