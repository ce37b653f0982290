"""Average players' weights (a "model soup"), and judge the soup against its ingredients.

    .venv/bin/python benchmarks/soup.py GENOME.json [GENOME.json ...] --out SOUP.json
        [--judge] [--against GENOME.json ...] [--trials 200] [--seed 1] [--wall-goals]
        [--defender chase|GENOME.json] [--workers 2]

The refiner's searches (``benchmarks/refine.py``) keep copies of one player that differ by
small steps, most of them no better than chance. Averaging such copies weight by weight
(:func:`neatsoccer.evolution.refine.soup`: each is first linked input to every output, a
missing link at weight 0) gives one player between them, which is often better than each
(Wortsman et al., "Model soups", 2022). The players must share their network once connected;
the soup keeps the first one's metadata and names its ingredients in ``provenance.soup_of``.

With ``--judge``, the soup and every ingredient (or the ``--against`` files instead) play the
same ``--trials`` held-out scenarios per condition of the learning curve and ``refine.py``
(each goalie mode alone, and the active goalie with ``--defender``), evaluation seed
``--seed`` (default 1, validation; report on seed 0 with ``neatsoccer evaluate``). Each file's
rates are a JSON line, then the soup against each of the others per condition: the rate
difference, the trials only the soup scored in and only the other scored in, and McNemar's
exact two-sided p-value. A bad argument or genome file is one line on stderr and exit
status 2, before anything is written or played.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.evaluation.benchmark import scored_on_same_scenarios
from neatsoccer.evaluation.paired import PairedResult
from neatsoccer.evolution.refine import rates_of, soup

sys.path.insert(0, str(Path(__file__).resolve().parent))
import held_out  # noqa: E402
from learning_curve import CONDITIONS, WALL_CONDITIONS  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("genomes", nargs="+", type=Path, help="the player genome files")
    parser.add_argument("--out", type=Path, required=True, help="the soup's genome file")
    parser.add_argument("--judge", action="store_true",
                        help="play the soup and its ingredients on the same scenarios")
    parser.add_argument("--against", nargs="+", type=Path, default=None,
                        help="--judge: play the soup against these genome files instead")
    parser.add_argument("--trials", type=int, default=200,
                        help="--judge: scenarios per condition")
    parser.add_argument("--seed", type=int, default=1,
                        help="--judge: the evaluation seed (1: validation)")
    parser.add_argument("--wall-goals", action="store_true",
                        help="--judge: in the study's geometry, the *_wall_v1 worlds")
    held_out.add_defender(parser)
    parser.add_argument("--workers", type=int, default=2, help="--judge: worker processes")
    args = parser.parse_args()
    for name in ("trials", "workers"):
        if getattr(args, name) < 1:
            parser.error(f"--{name} {getattr(args, name)}: must be >= 1")
    if any(args.out.resolve() == path.resolve() for path in args.genomes + (args.against or [])):
        parser.error(f"--out {args.out}: is one of the genomes; name a new file")
    conditions = WALL_CONDITIONS if args.wall_goals else CONDITIONS
    others = args.against or args.genomes
    def make():
        made = soup([load_genome_file(path) for path in args.genomes])
        if args.judge:
            held_out.check_players(conditions, ((str(path), "GENOME") for path in others),
                                   args.defender)
        return made

    held_out.save_made("soup", make, args.out)
    print(json.dumps({"benchmark": "soup", "ingredients": [str(p) for p in args.genomes],
                      "out": str(args.out)}), flush=True)
    if args.judge:
        judge(args, conditions, others)


def judge(args: argparse.Namespace, conditions, others) -> None:
    """``--judge``: the soup and the ``others`` on the same scenarios, then the soup against
    each of them, paired trial by trial."""
    started = time.perf_counter()
    files = [str(args.out), *(str(path) for path in others)]
    with held_out.process_pool(args.workers) as pool:
        played = scored_on_same_scenarios(files, conditions, args.trials, args.seed,
                                          defender=args.defender, pool=pool)
    for name, outcomes in zip(files, played, strict=True):
        print(json.dumps({"genome": name, "rates": rates_of(outcomes)}), flush=True)
    mine = played[0]
    for name, theirs in zip(files[1:], played[1:], strict=True):
        paired = {label: PairedResult.of(mine[label], theirs[label]).to_json()
                  for label in mine}
        print(json.dumps({"soup_against": name, "paired": paired}), flush=True)
    print(json.dumps({"benchmark": "soup", "judged": len(files), "trials": args.trials,
                      "seed": args.seed, "seconds": round(time.perf_counter() - started, 1)}))


if __name__ == "__main__":
    main()
