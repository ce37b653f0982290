"""Refine a player genome: a local search on its weights, judged on paired held-out scenarios.

    .venv/bin/python benchmarks/refine.py GENOME.json --out FOLDER [--rounds 40]
        [--candidates 6] [--trials 50] [--sigma 0.2] [--fraction 0.25] [--seed 1000]
        [--wall-goals] [--defender chase|GENOME.json] [--defender-target 0.67]
        [--confirm-trials N] [--rule shortfall|paired_test] [--z 1.5] [--safe-weight 0.25]
        [--connect] [--hidden K] [--encoder NAME] [--steps all|added]
        [--method mutants|es] [--es-step 1.0] [--nodes K ...] [--ticks 250]
        [--conditions all|alone|defender|static|track|active ...] [--workers 2] [--resume]
    .venv/bin/python benchmarks/refine.py GENOME.json --out FOLDER --pick [--trials 200]
        [--pick-seed 1] [--wall-goals] [--defender ...]
    .venv/bin/python benchmarks/refine.py GENOME.json --out FOLDER --summary

Each round makes ``--candidates`` copies of the incumbent with Gaussian steps (``--sigma``) on
a random ``--fraction`` of its weights and biases, and plays the incumbent and the copies on the
same ``--trials`` scenarios per condition of the learning curve (each goalie mode alone, and the
active goalie with ``--defender``). The copy that does best there against issue 8's targets is
played again with the incumbent on a second fresh batch (``--confirm-trials`` scenarios per
condition) and kept only if it wins there too: with ``--rule shortfall`` (the default) a
smaller summed shortfall from the targets (then a higher mean rate) on both batches; with
``--rule paired_test`` a higher weighted rate (1 for a condition the incumbent falls short in,
``--safe-weight`` for one it meets with room to spare) that on the second batch exceeds
``--z`` standard errors of the paired differences. See :mod:`neatsoccer.evolution.refine`.
``--connect`` searches from a copy with every input linked to every output (the links the
start lacks at weight 0, so the copy plays exactly as the start does), so the steps can also
move the weights of links the start never had. ``--hidden K`` searches from a copy with K
new hidden nodes, each fed by every input (random weights) and feeding every output at weight
0, so that copy too plays as the start does, and the steps can bring the new features in.
``--encoder NAME`` searches from a copy that reads a wider encoder (``blobs_edges_motion``
after ``blobs_edges``), its new inputs linked to every output at weight 0, so the steps can
bring new information in. ``--steps added`` moves only what such a copy added (its new
links, nodes or inputs), so the rest of the start stays as it was.
``--method es`` (whose rule is ``paired_test`` and ``--fraction`` 1) makes each round's one
candidate by an antithetic evolution strategy instead: ``--candidates`` random directions over
every weight and bias, each played as a step of ``+sigma`` and ``-sigma`` (``--sigma``) on the
first batch, estimate the gradient of the weighted rate from the pairs' differences; the
candidate is the incumbent moved ``--es-step`` sigmas along the mean of the estimates of every
round since it was kept, and is confirmed as above.
``--nodes K ...`` moves only those nodes' biases and incoming weights (an output alone, such
as the kick: node 2 of a player). ``--ticks T`` ends the searched trials after T control
ticks instead of ``evaluate``'s 250, so that copies are judged on how often they score early
(validation's ``--pick`` plays 250). ``--conditions`` names the conditions searched and picked
on (all four by default): ``alone``, the goalies alone, and ``defender``, the active goalie with
the defender, are the two halves of a switch (``benchmarks/switch.py``), which plays one player
in trials until it sees the defender and another after; ``static``, ``track`` and ``active``
are one goalie each (several names: their union). The defender target is
``--defender-target`` (default 0.67: about where the lower end of a 200-trial Wilson interval
reaches the issue's 0.6).

The scenarios are ``evaluate``'s held-out ones with evaluation seeds ``--seed + 2r`` and
``--seed + 2r + 1`` in round ``r`` (``--seed`` >= 2), never those of seed 1 (validation, as
``select_champion.py`` picks) or seed 0 (the report): judge the result with ``neatsoccer
evaluate FOLDER/incumbent.json --seed 0``. Each round prints a JSON line; ``FOLDER/refine.jsonl``
logs them, and ``--resume`` continues a stopped search with the same results. The log's rates
flatter the copies it kept (each was kept for winning), so pick with ``--pick``: the start and
every kept copy play the same ``--trials`` scenarios of evaluation seed ``--pick-seed`` (1,
validation), and the best by the same targets is copied to ``FOLDER/pick.json``; report that
one on seed 0. ``--summary`` plays nothing: it lists each incumbent of the search in turn with
its mean rates on the first batches of the rounds it was the incumbent in, which it was never
chosen on. A bad argument is one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import scored_on_same_scenarios
from neatsoccer.evolution.refine import (
    START,
    STEPS,
    Refiner,
    RefineSettings,
    best_of,
    rates_of,
    read_log,
    shortfall,
    tenures,
)

sys.path.insert(0, str(Path(__file__).resolve().parent))
import held_out  # noqa: E402
from learning_curve import CONDITIONS, WALL_CONDITIONS  # noqa: E402
from select_champion import TARGETS  # noqa: E402

DEFENDER_LABEL = "active goalie + defender"
CONDITION_SETS = ("all", "alone", "defender", "static", "track", "active")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("genome", type=Path, help="the player genome file to start from")
    parser.add_argument("--out", type=Path, required=True, help="the refinement's folder")
    parser.add_argument("--rounds", type=int, default=40)
    parser.add_argument("--candidates", type=int, default=6, help="copies per round")
    parser.add_argument("--trials", type=int, default=50,
                        help="scenarios per condition in each batch")
    parser.add_argument("--sigma", type=float, default=0.2, help="step standard deviation")
    parser.add_argument("--fraction", type=float, default=None,
                        help="share of the weights and biases each copy moves (default: 0.25; "
                        "1 with --method es, which moves them all)")
    parser.add_argument("--seed", type=int, default=1000,
                        help="first evaluation seed of the batches (>= 2)")
    parser.add_argument("--wall-goals", action="store_true",
                        help="in the study's geometry: the *_wall_v1 worlds")
    held_out.add_defender(parser)
    parser.add_argument("--defender-target", type=float, default=0.67)
    parser.add_argument("--confirm-trials", type=int, default=0,
                        help="scenarios per condition in the second batch (default: --trials)")
    parser.add_argument("--rule", default=None, choices=("shortfall", "paired_test"),
                        help="what winning a batch is (see neatsoccer.evolution.refine; "
                        "default: shortfall, paired_test with --method es)")
    parser.add_argument("--z", type=float, default=1.5,
                        help="paired_test: standard errors the second batch's gain must exceed")
    parser.add_argument("--safe-weight", type=float, default=0.25,
                        help="paired_test: the weight of a condition met with room to spare")
    parser.add_argument("--connect", action="store_true",
                        help="search from a copy with every input linked to every output (the "
                        "missing links at weight 0, so it plays as the start does)")
    parser.add_argument("--hidden", type=int, default=0,
                        help="search from a copy with this many new hidden nodes, their "
                        "outputs at weight 0 (so it plays as the start does)")
    parser.add_argument("--encoder", default="",
                        help="search from a copy that reads this wider encoder, its new "
                        "inputs at weight 0 (so it plays as the start does)")
    parser.add_argument("--steps", default="all", choices=STEPS,
                        help="which weights and biases a copy's steps move: all, or only "
                        "those --connect, --hidden or --encoder added")
    parser.add_argument("--method", default="mutants", choices=("mutants", "es"),
                        help="mutants: keep the best of --candidates random copies; es: step "
                        "along an evolution strategy's gradient from --candidates antithetic "
                        "pairs (see neatsoccer.evolution.refine)")
    parser.add_argument("--es-step", type=float, default=1.0,
                        help="--method es: the step's size, in sigmas")
    parser.add_argument("--nodes", type=int, nargs="+", default=[],
                        help="move only these nodes' biases and incoming weights (an output "
                        "alone, such as the kick)")
    parser.add_argument("--ticks", type=int, default=250,
                        help="control ticks a searched trial may last (default: evaluate's "
                        "250; --pick always plays 250)")
    parser.add_argument("--conditions", nargs="+", default=["all"], choices=CONDITION_SETS,
                        help="the conditions searched and picked on: all four, the goalies "
                        "alone, the active goalie with the defender, or one goalie alone "
                        "(several: their union)")
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--resume", action="store_true", help="continue the search in --out")
    parser.add_argument("--pick", action="store_true",
                        help="search no more: judge the start and every kept copy in --out on "
                        "the same --trials validation scenarios and pick one")
    parser.add_argument("--pick-seed", type=int, default=1,
                        help="--pick: the evaluation seed of the validation scenarios")
    parser.add_argument("--summary", action="store_true",
                        help="play nothing: each incumbent of the search in --out in turn, with "
                        "its mean rates on the batches of the rounds it was the incumbent in")
    args = parser.parse_args()
    if args.summary:
        summary(args.out)
        return
    for name in ("rounds", "trials", "workers"):
        if getattr(args, name) < 1:
            parser.error(f"--{name} {getattr(args, name)}: must be >= 1")
    if not 0 < args.defender_target <= 1:
        parser.error(f"--defender-target {args.defender_target}: must be in (0, 1]")
    conditions = [c for c in (WALL_CONDITIONS if args.wall_goals else CONDITIONS)
                  if any(_chosen(c, name) for name in args.conditions)]
    targets = {label: target for label, target in
               {**TARGETS, DEFENDER_LABEL: args.defender_target}.items()
               if label in {c.label for c in conditions}}
    if args.fraction is None:
        args.fraction = 1.0 if args.method == "es" else 0.25
    if args.rule is None:
        args.rule = "paired_test" if args.method == "es" else "shortfall"
    try:
        settings = RefineSettings(targets=targets, candidates=args.candidates,
                                  sigma=args.sigma, fraction=args.fraction, seed=args.seed,
                                  trials=args.trials, confirm_trials=args.confirm_trials,
                                  rule=args.rule, z=args.z, safe_weight=args.safe_weight,
                                  connect=args.connect, hidden=args.hidden,
                                  encoder=args.encoder, steps=args.steps,
                                  method=args.method,
                                  es_step=args.es_step, nodes=tuple(args.nodes),
                                  ticks=args.ticks)
    except ValueError as error:
        parser.error(str(error))
    try:
        held_out.check_players(conditions, [(str(args.genome), "GENOME")], args.defender)
    except NeatsoccerError as error:
        print(f"refine: {error}", file=sys.stderr)
        raise SystemExit(2) from None

    if args.pick:
        try:
            kept = [row["kept"] for row in read_log(args.out)[1] if row.get("kept")]
        except NeatsoccerError as error:
            print(f"refine: {error}", file=sys.stderr)
            raise SystemExit(2) from None
    started = time.perf_counter()
    with held_out.process_pool(args.workers) as pool:
        if args.pick:
            pick(args, kept, conditions, targets, pool, started)
        else:
            search(args, settings, conditions, pool, started)


def _chosen(condition, name: str) -> bool:
    """Whether ``--conditions name`` names this condition."""
    if name in ("all", "alone", "defender"):
        return name == "all" or condition.defender == (name == "defender")
    return not condition.defender and condition.goalie == name


def search(args, settings, conditions, pool, started) -> None:
    """The search: rounds of the refiner, a JSON line each, then a summary line."""

    def judge(paths, seed, trials):
        return scored_on_same_scenarios([str(p) for p in paths], conditions, trials, seed,
                                        defender=args.defender, ticks=settings.ticks,
                                        pool=pool)

    def progress(row):
        print(json.dumps({**row, "elapsed_s": round(time.perf_counter() - started, 1)}),
              flush=True)

    refiner = Refiner(args.genome, args.out, settings, judge)
    try:
        refiner.prepare(args.resume)
        rows = refiner.run(args.rounds, progress)
    except NeatsoccerError as error:
        print(f"refine: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    kept = [row["kept"] for row in rows if row.get("kept")]
    print(json.dumps({"benchmark": "refine", "rounds": len(rows), "kept": kept,
                      "incumbent": str(refiner.incumbent_path),
                      "seconds": round(time.perf_counter() - started, 1)}))


def summary(folder: Path) -> None:
    """``--summary``: each incumbent of the search in ``folder``, a JSON line each."""
    try:
        rows = read_log(folder)[1]
    except NeatsoccerError as error:
        print(f"refine: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    for tenure in tenures(rows):
        print(json.dumps(tenure))


def pick(args, kept, conditions, targets, pool, started) -> None:
    """``--pick``: the start and every copy the log says was kept (``kept``), on the same
    validation scenarios; the one of best :func:`~neatsoccer.evolution.refine.objective`
    (ties: the later) is copied to ``--out``/pick.json."""
    files = [args.out / START, *(args.out / name for name in kept)]
    played = scored_on_same_scenarios([str(f) for f in files], conditions, args.trials,
                                      args.pick_seed, defender=args.defender, pool=pool)
    rows = [{"genome": str(f), "rates": rates_of(o), "shortfall": shortfall(rates_of(o), targets)}
            for f, o in zip(files, played, strict=True)]
    for row in rows:
        print(json.dumps(row), flush=True)
    chosen = best_of([row["rates"] for row in rows], targets)
    shutil.copyfile(files[chosen], args.out / "pick.json")
    print(json.dumps({"benchmark": "refine", "pick": rows[chosen], "judged": len(rows),
                      "trials": args.trials, "seed": args.pick_seed,
                      "copied_to": str(args.out / "pick.json"),
                      "seconds": round(time.perf_counter() - started, 1)}))


if __name__ == "__main__":
    main()
