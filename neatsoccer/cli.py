"""The ``neatsoccer`` command line: argument parsing and wiring only.

Every command calls library functions a user could call themselves. User-facing errors
(:class:`~neatsoccer.errors.NeatsoccerError`) become one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from neatsoccer import __version__
from neatsoccer.errors import NeatsoccerError

EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr (exit 2), not usage plus error."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see --help)\n")


def _cmd_worlds(args: argparse.Namespace) -> int:
    from neatsoccer.world.loading import list_worlds

    entries = list_worlds()
    width = max((len(e.id) for e in entries), default=0)
    for entry in entries:
        print(f"{entry.id:<{width}}  {entry.description}")
    return 0


def _cmd_check_world(args: argparse.Namespace) -> int:
    from neatsoccer.world.check import check_world
    from neatsoccer.world.loading import load_world

    spec = load_world(args.world)
    result = check_world(spec, scenarios=args.scenarios, ticks=args.ticks, seed=args.seed)
    if not result.ok:
        for problem in result.problems:
            print(f"{args.world}: {problem}", file=sys.stderr)
        return 1
    print(f"{args.world}: ok (world {result.world_id}: {len(spec.robots)} robots, "
          f"{result.scenarios} scenarios x {result.ticks} ticks of random play, "
          f"{result.goals} goals, deterministic)")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from neatsoccer.world.demo import run_demo

    summary = run_demo(args.world, seed=args.seed, ticks=args.ticks)
    for line in summary:
        print(line)
    return 0


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} must be >= 1")
    return value


def _non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value} must be >= 0")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="neatsoccer", description="Evolve robot-soccer controllers with NEAT.")
    parser.add_argument("--version", action="version", version=f"neatsoccer {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    commands.required = True

    worlds = commands.add_parser("worlds", help="list the world files, one line each")
    worlds.set_defaults(run=_cmd_worlds)

    check = commands.add_parser("check-world", help="validate a world file and play it")
    check.add_argument("world", help="a world file (.toml) or a world id")
    check.add_argument("--scenarios", type=_positive_int, default=20)
    check.add_argument("--ticks", type=_positive_int, default=200)
    check.add_argument("--seed", type=_non_negative_int, default=0)
    check.set_defaults(run=_cmd_check_world)

    demo = commands.add_parser("demo", help="play one trial of scripted random play and print "
                                            "its events")
    demo.add_argument("world", nargs="?", default="phase2_v1", help="world id or file")
    demo.add_argument("--seed", type=_non_negative_int, default=1)
    demo.add_argument("--ticks", type=_positive_int, default=250)
    demo.set_defaults(run=_cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    run: Callable[[argparse.Namespace], int] = args.run
    try:
        return run(args)
    except NeatsoccerError as exc:
        print(f"neatsoccer {args.command}: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"neatsoccer {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
