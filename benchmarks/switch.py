"""Join two players into one that plays the first until it sees the defender, the second after.

    .venv/bin/python benchmarks/switch.py BEFORE.json AFTER.json --out SWITCH.json

The players the refiner finds trade one condition for another: the refined player scores
more against the goalies alone, the early player more with the defender. A network without
hidden nodes cannot play two ways, but one that reads the ``blobs_edges_met`` encoder can: its
extra inputs are 0 until the player's camera first shows the defender in a trial, and then
repeat the usual ones. :func:`neatsoccer.evolution.refine.switched` gives those extra inputs
the differences between the two players' weights and biases, so the result plays exactly as
``BEFORE`` in a trial without a defender (or before it is seen) and as ``AFTER`` once it has
been. Both must read ``blobs_edges``, without hidden nodes, with the same outputs. The switch
keeps ``BEFORE``'s metadata and names the two in ``provenance.switch_of``. Judge it with
``neatsoccer compare SWITCH.json BEFORE.json AFTER.json``. A bad argument or genome file is
one line on stderr and exit status 2, before anything is written.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.evolution.refine import switched

sys.path.insert(0, str(Path(__file__).resolve().parent))
import held_out  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path, help="the player until the defender is seen")
    parser.add_argument("after", type=Path, help="the player once it has been seen")
    parser.add_argument("--out", type=Path, required=True, help="the switch's genome file")
    args = parser.parse_args()
    if any(args.out.resolve() == path.resolve() for path in (args.before, args.after)):
        parser.error(f"--out {args.out}: is one of the genomes; name a new file")
    held_out.save_made("switch", lambda: switched(load_genome_file(args.before),
                                                  load_genome_file(args.after)), args.out)
    print(json.dumps({"benchmark": "switch", "before": str(args.before),
                      "after": str(args.after), "out": str(args.out)}), flush=True)


if __name__ == "__main__":
    main()
