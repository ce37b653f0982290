"""What the benchmark scripts that replay ``evaluate``'s held-out trials share: their
command-line arguments, and the checks made before any trial is played (so that a bad name or
``--out`` is one line on stderr, exit status 2, before minutes of work rather than after)."""

from __future__ import annotations

import argparse
import contextlib
import multiprocessing
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path

from neatsoccer.control.genome_file import GenomeRecord, save_genome_file
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import (
    MOUTH_CONDITIONS,
    WALL_CONDITIONS,
    Condition,
    recorded_camera,
)
from neatsoccer.world.loading import load_world


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """``--trials``, ``--seed``, ``--wall-goals`` and ``--out`` (a JSON file)."""
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--wall-goals", action="store_true",
                        help="in the study's geometry: the *_wall_v1 worlds")
    parser.add_argument("--out", default=None, help="JSON file (default: print only)")


def add_defender(parser: argparse.ArgumentParser) -> None:
    """``--defender``: the defender of the condition that has one (default ``chase``)."""
    parser.add_argument("--defender", default="chase",
                        help="the defender condition's defender: chase (default), a genome "
                        "file, or any controller name evaluate takes")


def conditions(parser: argparse.ArgumentParser, args: argparse.Namespace
               ) -> tuple[Condition, ...]:
    """``evaluate``'s default conditions, or their wall twins; a bad ``--trials`` is a usage
    error."""
    if args.trials < 1:
        parser.error(f"--trials {args.trials}: must be >= 1")
    return WALL_CONDITIONS if args.wall_goals else MOUTH_CONDITIONS


def check(world: str, controllers: Iterable[tuple[str, str, str]], out: str | None) -> None:
    """Raise NeatsoccerError unless every (name, robot, option) resolves to a controller in
    ``world``, each player's camera agrees with each defender's
    (:func:`~neatsoccer.evaluation.benchmark.recorded_camera`; robots ``player`` and
    ``defender``), and ``out``'s folder exists or can be made."""
    spec = load_world(world)
    controllers = list(controllers)
    for name, robot, option in controllers:
        resolve_controller(name, spec, robot, option)
    defenders = [name for name, robot, _ in controllers if robot == "defender"] or [None]
    for player in (name for name, robot, _ in controllers if robot == "player"):
        for defender in defenders:
            recorded_camera(player, defender)
    if out:
        try:
            Path(out).parent.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise NeatsoccerError(f"--out {out}: {error.strerror}") from None


def check_players(conditions: Sequence[Condition], players: Iterable[tuple[str, str]],
                  defender: str) -> None:
    """:func:`check` in every condition: each ``(name, option)`` player, and ``defender`` where
    the condition has one."""
    players = list(players)
    for condition in conditions:
        robots = [(name, "player", option) for name, option in players]
        if condition.defender:
            robots.append((defender, "defender", "--defender"))
        check(condition.world, robots, None)


@contextlib.contextmanager
def process_pool(workers: int) -> Iterator[multiprocessing.pool.Pool | None]:
    """A ``spawn`` pool of ``workers`` processes (None for one worker: play in this process),
    closed and joined on the way out."""
    pool = multiprocessing.get_context("spawn").Pool(workers) if workers > 1 else None
    try:
        yield pool
    finally:
        if pool is not None:
            pool.close()
            pool.join()


def save_made(program: str, make: Callable[[], GenomeRecord], out: Path) -> None:
    """Save the genome ``make`` makes (from genome files it reads) to ``out``, its folder made
    if need be. A bad genome file or argument (``NeatsoccerError`` or ``ValueError`` from
    ``make``), or an ``out`` that cannot be written, is one line on stderr naming ``program``
    and exit status 2; nothing is written then."""
    try:
        made = make()
        out.parent.mkdir(parents=True, exist_ok=True)
        save_genome_file(made, out)
    except (NeatsoccerError, ValueError) as error:
        print(f"{program}: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    except OSError as error:
        print(f"{program}: --out {out}: {error.strerror}", file=sys.stderr)
        raise SystemExit(2) from None
