"""The ``neatsoccer`` command line: argument parsing and wiring only.

Every command calls library functions a user could call themselves. User-facing errors
(:class:`~neatsoccer.errors.NeatsoccerError`) become one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from neatsoccer import __version__
from neatsoccer.errors import NeatsoccerError, os_error_text
from neatsoccer.evolution.experiment_file import DEFAULT_EXPERIMENT

EXIT_USAGE = 2
DEFAULT_CONTROLLERS = {"player": "chase", "defender": "chase", "goalie": "goalie"}
CAMERA_HELP = "the camera's mode (default: the one the player's genome file records, else analytic)"


class _HelpFormatter(argparse.HelpFormatter):
    """argparse's help, each option's default shown after its help where it has one (an
    option that defaults to nothing says what happens then in its own words)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if "default" in text or any(action.default is none for none in
                                    (None, False, argparse.SUPPRESS)) \
                or not (action.option_strings or action.nargs in ("?", "*")):
            return text
        return f"{text} (default: %(default)s)"


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr (exit 2), not usage plus error; help
    shows every option's default."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)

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


def _backend_overrides(args: argparse.Namespace) -> dict:
    options = {}
    if args.backend is not None:
        options["kind"] = args.backend
    if args.workers is not None:
        options["workers"] = args.workers
    if args.ray_address is not None:
        options["kind"] = options.get("kind", "ray")
        options["address"] = args.ray_address
    return options


def _export(run, folder: str) -> None:
    from neatsoccer.evolution.export import export_champions

    evolving = sum(line["wall_time_s"] for line in run.state.stats)
    for exported in export_champions(run, folder, command=" ".join(sys.argv),
                                     wall_time_s=evolving):
        if exported.written:
            print(f"exported {exported.path}")
        else:
            print(f"unchanged {exported.path} (it holds the same champion; only its time "
                  "stamps would differ)")


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled as Ctrl-C: the run checkpoints, its workers stop, the command exits."""


_SIGTERM_SEEN: list[bool] = [False]
"""Set by the SIGTERM handler. Ray's ``ray.get`` runs Python's signal handlers itself and
turns whatever they raise into a plain KeyboardInterrupt, so the exception alone cannot tell
SIGTERM from Ctrl-C."""


@contextlib.contextmanager
def _terminate_as_interrupt() -> Iterator[None]:
    """While a run runs, SIGTERM (``kill``, a batch system's time limit) raises
    :class:`Terminated`, so it ends like Ctrl-C instead of leaving worker processes behind."""
    def handler(signum: int, frame: Any) -> None:
        signal.signal(signal.SIGTERM, signal.SIG_IGN)  # a second one must not cut the cleanup
        _SIGTERM_SEEN[0] = True
        raise Terminated()

    try:
        previous = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        if previous is not None:  # None: a handler not installed from Python
            signal.signal(signal.SIGTERM, previous)


def _cmd_evolve(args: argparse.Namespace) -> int:
    from neatsoccer.evolution.experiment import load_experiment, with_overrides
    from neatsoccer.evolution.guards import check_resume
    from neatsoccer.evolution.loop import RUN_CONFIG, Coevolution
    from neatsoccer.evolution.reporting import ConsoleReporter

    experiment = with_overrides(
        load_experiment(args.experiment), generations=args.generations, seed=args.seed,
        ticks=args.ticks, trials=args.trials, camera_mode=args.camera,
        player_from=args.player_from, defender_from=args.defender_from)
    config = experiment.config
    run_dir = Path(args.run_dir or f"runs/{config.name}-seed{config.seed}")
    reporter = [ConsoleReporter(quiet=args.quiet)]
    backend = _backend_overrides(args)
    if args.resume and (run_dir / RUN_CONFIG).exists():
        for role in ("player", "defender"):
            if getattr(args, f"{role}_from") is not None:
                raise NeatsoccerError(f"{run_dir}: --{role}-from starts a new run, and a run "
                                      f"exists here; resume it without --{role}-from, or "
                                      "choose another --run-dir")
        check_resume(experiment, load_experiment(run_dir / RUN_CONFIG), run_dir)
        run = Coevolution.resume(run_dir, reporter, backend, generations=args.generations)
    else:
        run = Coevolution.start(experiment, run_dir, reporter, backend)
    return _run(run, args)


def _cmd_resume(args: argparse.Namespace) -> int:
    from neatsoccer.evolution.loop import Coevolution
    from neatsoccer.evolution.reporting import ConsoleReporter

    run = Coevolution.resume(args.run_dir, [ConsoleReporter(quiet=args.quiet)],
                             _backend_overrides(args), generations=args.generations)
    return _run(run, args)


def _run(run, args: argparse.Namespace) -> int:
    """Evolve a started or resumed run to its end, then export its champions if asked."""
    with _terminate_as_interrupt():
        run.run()
    print(f"run directory: {run.run_dir}")
    if args.export:
        _export(run, args.export_dir)
    return 0


def _camera_spec(args: argparse.Namespace, player: str | None = None,
                 defender: str | None = None):
    """The trial's camera for ``player`` and ``defender`` (the one their genome files record,
    see :func:`~neatsoccer.evaluation.benchmark.recorded_camera`; the default camera, noise on
    as in training, without a player), in ``--camera``'s mode if given, with the default
    camera's noise with ``--default-noise`` (a player trained with more noise, judged with the
    sensor's), and noise-free with ``--no-noise``."""
    import dataclasses

    from neatsoccer.evaluation.benchmark import recorded_camera
    from neatsoccer.vision.spec import DEFAULT_NOISE, NOISE_OFF, CameraSpec

    camera = recorded_camera(player, defender) if player else CameraSpec()
    if args.camera is not None:
        camera = dataclasses.replace(camera, mode=args.camera)
    if getattr(args, "default_noise", False):
        camera = dataclasses.replace(camera, noise=DEFAULT_NOISE)
    return dataclasses.replace(camera, noise=NOISE_OFF) if args.no_noise else camera


def _camera_note(camera) -> str:
    """What a camera sets beyond its mode and noise that the default camera does not, as
    words for a header ("" for none): a genome file's recorded camera shows there."""
    import dataclasses

    from neatsoccer.vision.spec import CameraSpec

    default = CameraSpec()
    changed = [f"{f.name} {getattr(camera, f.name)}" for f in dataclasses.fields(camera)
               if f.name not in ("mode", "noise")
               and getattr(camera, f.name) != getattr(default, f.name)]
    if not camera.noise.enabled:
        changed.append("no noise")
    else:
        changed += [f"{f.name} {getattr(camera.noise, f.name)}"
                    for f in dataclasses.fields(camera.noise)
                    if getattr(camera.noise, f.name) != getattr(default.noise, f.name)]
    return f" ({', '.join(changed)})" if changed else ""


def _genome_world(name: str) -> str | None:
    """The world a genome file was evolved in (None for scripted controllers)."""
    if not name.endswith(".json"):
        return None
    from neatsoccer.control.genome_file import load_genome_file
    from neatsoccer.control.qpolicy import load_policy_file, policy_kind

    if policy_kind(name) is not None:
        return load_policy_file(name).world
    return load_genome_file(name).world


def _trial_setup(args: argparse.Namespace):
    """World, controllers and cameras from the shared controller options: ``--player``,
    ``--defender`` and ``--goalie`` for every robot of that role, ``--robot NAME=CONTROLLER``
    for one robot (see :mod:`neatsoccer.control.lineup`). Every robot but a goalie has a
    camera, and so has a goalie played by a network."""
    from neatsoccer.control.lineup import build_lineup, parse_assignment
    from neatsoccer.control.neat_controller import NetworkController
    from neatsoccer.vision.camera import Camera
    from neatsoccer.world.loading import load_world

    spec = load_world(args.world)
    named = {role: getattr(args, role, None) or default
             for role, default in DEFAULT_CONTROLLERS.items()}
    by_robot = [parse_assignment(text) for text in getattr(args, "robot", None) or ()]
    camera = _camera_spec(args, named["player"], named["defender"])
    controllers = build_lineup(spec, named, by_robot)
    cameras = {robot.name: Camera(camera, robot.name) for robot in spec.robots
               if robot.role != "goalie"
               or isinstance(controllers[robot.name], NetworkController)}
    return spec, controllers, cameras


def _cmd_trial(args: argparse.Namespace) -> int:
    from neatsoccer.sim.report import trial_lines
    from neatsoccer.sim.trial import TrialOptions, run_trial
    from neatsoccer.vision.snapshot import write_trial_frame

    if args.png and not args.png.lower().endswith(".png"):
        raise NeatsoccerError(f"--png {args.png}: give a .png file name")
    spec, controllers, cameras = _trial_setup(args)
    act_every = {r.name: args.defender_every for r in spec.robots if r.role == "defender"}
    trace = run_trial(spec, args.seed, controllers, cameras,
                      TrialOptions(ticks=args.ticks, act_every=act_every))
    for line in trial_lines(trace):
        print(line)
    if args.png:
        written = write_trial_frame(trace, spec, Path(args.png), camera=cameras, option="--png")
        print(f"wrote {written}")
    return 0


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from neatsoccer.evaluation.benchmark import conditions_for, evaluate, results_table

    camera = _camera_spec(args, args.genome, args.defender)
    conditions = conditions_for(args.world, args.mouth_goals)
    results = evaluate(args.genome, conditions, args.trials, args.seed,
                       defender=args.defender or "chase", camera=camera, ticks=args.ticks,
                       defender_every=args.defender_every, workers=args.workers or 1)
    if args.json:
        import json

        from neatsoccer.strict_toml import to_plain

        print(json.dumps({"genome": args.genome, "defender": args.defender or "chase",
                          "seed": args.seed, "trials": args.trials, "camera": camera.mode,
                          "camera_spec": to_plain(camera),
                          "goals": _goals_name(args),
                          "noise": not args.no_noise,
                          "conditions": [r.to_json() for r in results]}, indent=1))
    else:
        where = _goals_note(args)
        print(f"{args.genome} on {args.trials} held-out scenarios per condition (seed "
              f"{args.seed}, defender {args.defender or 'chase'}, {camera.mode} camera"
              f"{_camera_note(camera)}{where}):")
        for line in results_table(results):
            print(line)
    return 0


def _cmd_panel(args: argparse.Namespace) -> int:
    import json

    from neatsoccer.atomic import atomic_write_text
    from neatsoccer.evaluation.panel import aims_met, panel_table, run_panel, summary

    results = run_panel(args.runs, args.trials, args.seed, args.defender_every, args.ticks,
                        workers=args.workers or 1)
    print(f"panel: {args.trials} held-out scenarios per condition (seed {args.seed}), goals "
          f"across the end walls, defenders acting every {args.defender_every} tick(s); "
          "rates in %, striker- and player-: points the run's defender takes off the "
          "striker's and the player's rate against stop")
    for line in panel_table(results):
        print(line)
    if args.json:
        found = summary(results)
        atomic_write_text(Path(args.json), json.dumps(
            {"trials": args.trials, "seed": args.seed, "defender_every": args.defender_every,
             "ticks": args.ticks, "runs": [r.to_json() for r in results], "summary": found,
             "aims_met": aims_met(found)}, indent=1) + "\n")
    return 0


def _cmd_ladder(args: argparse.Namespace) -> int:
    import json

    from neatsoccer.atomic import atomic_write_text
    from neatsoccer.evaluation import ladder

    settings = ladder.Settings(args.trials, args.seed, args.ticks, args.defender_every,
                               workers=args.workers or 1)
    header = (f"{args.trials} held-out scenarios per pairing (seed {args.seed}), goals across "
              f"the end walls, defenders acting every {args.defender_every} tick(s); rate: "
              "trials in which the player's side scored; score-rate: seed 000's, the mean "
              "over trials of (for - against) / max(for, against)")
    if args.league:
        names = [args.player, *args.league] if args.player else list(args.league)
        if len(names) < 2:
            raise NeatsoccerError(f"--league {' '.join(args.league)}: give two controllers "
                                  "or more (PLAYER, if given, joins them)")
        ladder.check_controllers(names, "--league", ("player", "defender"))
        league = ladder.run_league(names, settings)
        print(f"league of {len(names)}: {header}; the active goalie with each row's player "
              "against each column's defender")
        for line in ladder.league_table(league):
            print(line)
        record = {"league": league.to_json()}
    else:
        if not args.player:
            raise NeatsoccerError("give a PLAYER to climb the ladder, or --league with two "
                                  "controllers or more")
        ladder.check_controllers([args.player], "PLAYER", ("player",))
        ladder.check_controllers(args.opponent or [], "--opponent", ("defender",))
        rungs = [*ladder.LADDER, *(ladder.defender_rung(name) for name in args.opponent or ())]
        why_not = [(r, ladder.missing_opponent(r)) for r in rungs]
        skipped = [(r, why) for r, why in why_not if why]
        played = [r for r, why in why_not if not why]
        results = ladder.run_ladder(args.player, settings, played)
        print(f"ladder: {args.player} on {header}")
        for line in ladder.ladder_table(results):
            print(line)
        for rung, why in skipped:
            print(f"skipped {rung.label}: {why}")
        record = {"player": args.player, "rows": [r.to_json() for r in results],
                  "skipped": [{"rung": r.label, "why": why} for r, why in skipped]}
    if args.json:
        atomic_write_text(Path(args.json), json.dumps(
            {"trials": args.trials, "seed": args.seed, "ticks": args.ticks,
             "defender_every": args.defender_every, **record}, indent=1) + "\n")
    return 0


def _goals_name(args: argparse.Namespace) -> str:
    """Which world set the default conditions came from: ``wall`` (the default), ``mouth``
    (``--mouth-goals``), or ``named`` (``--world``)."""
    return "named" if args.world else "mouth" if args.mouth_goals else "wall"


def _goals_note(args: argparse.Namespace) -> str:
    """The header's words for the world set."""
    return {"wall": ", goals across the end walls", "mouth": ", 1.2 m goal mouths",
            "named": ""}[_goals_name(args)]


def _cmd_compare(args: argparse.Namespace) -> int:
    from neatsoccer.evaluation.benchmark import conditions_for
    from neatsoccer.evaluation.compare import compare, comparison_table, letter

    if len(args.players) < 2:
        raise NeatsoccerError(f"player {args.players[0]}: give two players or more, each "
                              f"compared with the first")
    defender = args.defender or "chase"
    cameras = [_camera_spec(args, player, args.defender) for player in args.players]
    conditions = conditions_for(args.world, args.mouth_goals)
    comparison = compare(args.players, conditions, args.trials, args.seed, defender=defender,
                         cameras=cameras, ticks=args.ticks, defender_every=args.defender_every,
                         workers=args.workers or 1)
    if args.json:
        import json

        from neatsoccer.strict_toml import to_plain

        print(json.dumps({"defender": defender, "seed": args.seed, "trials": args.trials,
                          "ticks": args.ticks, "defender_every": args.defender_every,
                          "goals": _goals_name(args), "noise": not args.no_noise,
                          "camera_specs": [to_plain(c) for c in cameras],
                          **comparison.to_json()}, indent=1))
        return 0
    where = _goals_note(args)
    if all(c == cameras[0] for c in cameras):
        seen = f"{cameras[0].mode} camera{_camera_note(cameras[0])}"
    else:
        seen = "cameras " + ", ".join(f"{letter(k)} {c.mode}{_camera_note(c)}"
                                      for k, c in enumerate(cameras))
    print(f"{len(args.players)} players on the same {args.trials} held-out scenarios per "
          f"condition (seed {args.seed}, defender {defender}, {seen}{where}):")
    for line in comparison_table(comparison):
        print(line)
    return 0


def _cmd_plot(args: argparse.Namespace) -> int:
    from neatsoccer.report.plots import plot_run, plot_tournament

    written = plot_run(args.run_dir, args.out)
    if args.tournament:
        from neatsoccer.report.tournament import ciao_matrix

        matrix, generations = ciao_matrix(Path(args.run_dir), trials=args.trials,
                                          every=args.every)
        written.append(plot_tournament(
            matrix, generations, written[0].parent / "tournament.png",
            f"CIAO: player vs ancestral defenders ({args.trials} trials per cell)"))
    for path in written:
        print(f"wrote {path}")
    return 0


def _cmd_show(args: argparse.Namespace) -> int:
    from neatsoccer.control.genome_file import load_genome_file
    from neatsoccer.report.network_diagram import draw_network

    diagram = draw_network(load_genome_file(args.genome), args.out, engine=args.engine)
    print(f"wrote {diagram.path}: {diagram.inputs} inputs, {diagram.hidden} hidden, "
          f"{diagram.outputs} outputs, {diagram.edges} connections")
    return 0


def _cmd_replay(args: argparse.Namespace) -> int:
    from neatsoccer.replay.video import ReplayOptions, check_output, play_and_film, write_video
    from neatsoccer.sim.report import trial_lines

    if args.out:
        check_output(Path(args.out))
    args.player = args.genome
    if args.world is None:
        args.world = _genome_world(args.genome) or "phase2_wall_v1"
    spec, controllers, cameras = _trial_setup(args)
    gif = bool(args.out) and args.out.lower().endswith(".gif")
    options = ReplayOptions(
        trials=args.trials, seed=args.seed, ticks=args.ticks,
        act_every={r.name: args.defender_every for r in spec.robots if r.role == "defender"},
        frame_every=args.frame_every or (2 if gif else 1),
        scale=args.scale if args.scale is not None else (0.6 if gif else 1.0))
    traces, frames = play_and_film(spec, controllers, cameras, options, film=bool(args.out))
    for trace in traces:
        for line in trial_lines(trace):
            print(line)
    if args.out:
        fps = 1.0 / spec.physics.control_dt / options.frame_every
        path = write_video(frames, Path(args.out), fps)
        print(f"wrote {path}: {len(frames)} frames")
    return 0


def _cmd_snapshot(args: argparse.Namespace) -> int:
    from neatsoccer.vision.snapshot import write_snapshot
    from neatsoccer.world.loading import load_world

    path = write_snapshot(load_world(args.world), args.seed, Path(args.out), robot=args.robot,
                          camera=_camera_spec(args))
    print(f"wrote {path}")
    return 0


def _cmd_learn_qlambda(args: argparse.Namespace) -> int:
    from neatsoccer.control.qpolicy import save_policy_file
    from neatsoccer.learn.qlambda import QLambdaSettings
    from neatsoccer.learn.qlambda_run import RunSettings, train

    settings = None
    fixed = {"--opponent": args.opponent, "--team": args.team, "--seed": args.seed,
             "--ticks": args.ticks, "--decision-ticks": args.decision_ticks,
             "--set": " ".join(args.set) if args.set else None}
    if args.world is None and args.resume:
        given = next((flag for flag, value in fixed.items() if value is not None), None)
        if given is not None:
            raise NeatsoccerError(f"{given} {fixed[given]}: a resumed run keeps the settings it "
                                  f"started with; drop it, or give --world too to check them")
    else:
        if args.world is None:
            raise NeatsoccerError("--world: required for a new run (give --resume to continue "
                                  "one)")
        spec = _learn_world(args.world)
        team = args.team or "left"
        _learn_opponent(args.opponent or "stop", spec)
        if team not in spec.teams:
            raise NeatsoccerError(f"--team {team}: world {spec.id} has no such team; "
                                  f"teams: {', '.join(spec.teams)}")
        defaults = QLambdaSettings()
        learner = QLambdaSettings(
            ticks=defaults.ticks if args.ticks is None else args.ticks,
            decision_ticks=(defaults.decision_ticks if args.decision_ticks is None
                            else args.decision_ticks),
            **_learner_settings(args.set or []))
        settings = RunSettings(world=args.world, opponent=args.opponent or "stop", team=team,
                               seed=args.seed or 0, learner=learner)
    if args.export and not args.export.lower().endswith(".json"):
        raise NeatsoccerError(f"--export {args.export}: give a .json file name")
    policy = train(args.run_dir, args.episodes, settings, resume=args.resume,
                   checkpoint_every=args.checkpoint_every,
                   progress=None if args.quiet else print)
    print(f"wrote {Path(args.run_dir) / 'policy.json'} ({policy.episodes} episodes)")
    if args.export:
        print(f"wrote {save_policy_file(policy, args.export)}")
    return 0


FLAGGED_SETTINGS = {"ticks": "--ticks", "decision_ticks": "--decision-ticks"}
"""Learner settings that have a flag of their own (not ``--set``)."""


def _learner_settings(items: list[str]) -> dict[str, int | float]:
    """``--set NAME=VALUE`` items as Q(lambda) settings by name; a bad one is an error naming
    it (the values are checked by :class:`~neatsoccer.learn.qlambda.QLambdaSettings`)."""
    from dataclasses import fields

    from neatsoccer.errors import SpecError
    from neatsoccer.learn.qlambda import QLambdaSettings

    known = [f.name for f in fields(QLambdaSettings) if f.name not in FLAGGED_SETTINGS]
    found: dict[str, int | float] = {}
    for item in items:
        name, equals, raw = item.partition("=")
        name = name.strip()
        if name in FLAGGED_SETTINGS:
            raise NeatsoccerError(f"--set {item}: give {FLAGGED_SETTINGS[name]} instead")
        if not equals or name not in known:
            raise NeatsoccerError(f"--set {item}: expected NAME=VALUE, NAME one of "
                                  f"{', '.join(known)}")
        try:
            value: int | float = int(raw)
        except ValueError:
            try:
                value = float(raw)
            except ValueError:
                raise NeatsoccerError(f"--set {item}: {raw!r} is not a number") from None
        found[name] = value
    try:
        QLambdaSettings(**found)
    except SpecError as exc:
        raise NeatsoccerError(f"--set {exc.key}={exc.value}: {exc.expected}") from None
    return found


def _cmd_learn_score(args: argparse.Namespace) -> int:
    from neatsoccer.learn.qlambda_run import play_games

    spec = _learn_world(args.world)
    _learn_opponent(args.opponent, spec)
    result = play_games(args.player, spec.id, args.opponent, args.games, args.seed,
                        args.team, args.ticks)
    low, high = result.win_interval
    print(f"{args.player} for team {args.team} in {spec.id} against {args.opponent}: "
          f"{result.games} held-out games (seed {args.seed}), won {result.won}, lost "
          f"{result.lost}, score-rate {result.score_rate:+.3f}, won {result.won / result.games:.1%}"
          f" (Wilson 95% {low:.1%}-{high:.1%})")
    return 0


def _learn_world(name: str):
    from neatsoccer.errors import SpecError
    from neatsoccer.world.loading import load_world

    try:
        return load_world(name)
    except SpecError as exc:
        raise NeatsoccerError(f"--world {name}: {exc}") from None


def _learn_opponent(name: str, spec) -> None:
    from neatsoccer.control.resolve import resolve_controller
    from neatsoccer.errors import SpecError
    from neatsoccer.learn.qlambda import training_opponents

    robot = next((r.name for r in spec.robots if r.role != "goalie"), spec.robot_names[0])
    try:
        names = training_opponents(name)
    except SpecError as exc:
        raise NeatsoccerError(f"--opponent {name}: {exc}") from None
    for one in names:
        resolve_controller(one, spec, robot, "--opponent")


def _cmd_kernels(args: argparse.Namespace) -> int:
    from neatsoccer.kernels import status

    if args.player is not None:
        from neatsoccer.sim.trial import TrialOptions, run_trial

        spec, controllers, cameras = _trial_setup(args)
        act_every = {r.name: args.defender_every for r in spec.robots if r.role == "defender"}
        run_trial(spec, args.seed, controllers, cameras,
                  TrialOptions(ticks=args.ticks, act_every=act_every))
    for entry in status().values():
        print(entry.line())
    return 0


MAX_TICKS = 100_000
"""Control ticks a trial may ask for: 10,000 s of play at the 0.1 s tick, forty times the
study's 250. More is a typo, and would run for hours and hold a Trace of that length."""
MAX_COUNT = 100_000
"""Trials, scenarios and generations one command may ask for (evaluate's largest shipped
figure uses 2,000 scenarios per condition); more is taken for a typo, not queued for days."""
MAX_SEED = 2**63 - 1
"""Seeds are numpy SeedSequence entropy; beyond 63 bits they would only be truncated."""
MAX_WORKERS = 1024
"""Worker processes: far more than any machine's cores (0: one per core)."""
MAX_SCALE = 4.0
"""Replay frame scale: at 4 a frame is about 2,400 pixels wide already."""


def _whole_number(minimum: int, maximum: int, reason: str = "") -> Callable[[str], int]:
    """An argparse type: a whole number from ``minimum`` to ``maximum``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} must be >= {minimum}")
        if value > maximum:
            raise argparse.ArgumentTypeError(f"{value} must be <= {maximum:,}{reason}")
        return value

    return parse


def _scale(text: str) -> float:
    """An argparse type: a replay frame scale, a finite number in (0, MAX_SCALE]."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0 < value <= MAX_SCALE:  # also false for nan
        raise argparse.ArgumentTypeError(f"{text} must be > 0 and <= {MAX_SCALE:g} (1: full "
                                         "size, 0.5: half)")
    return value


_positive_int = _whole_number(1, MAX_COUNT, " (a larger count is taken for a typo)")
_non_negative_int = _whole_number(0, MAX_SEED)
_tick_count = _whole_number(1, MAX_TICKS, " control ticks (10,000 s of play)")
_worker_count = _whole_number(0, MAX_WORKERS, " workers")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="neatsoccer", description="Evolve robot-soccer controllers with NEAT.")
    parser.add_argument("--version", action="version", version=f"neatsoccer {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    commands.required = True

    worlds = commands.add_parser("worlds", help="list the world files, one line each")
    worlds.set_defaults(run=_cmd_worlds)

    check = commands.add_parser("check-world", help="validate a world file and play it")
    check.add_argument("world", help="a world file (.toml) or a world id")
    check.add_argument("--scenarios", type=_positive_int, default=20,
                       help="scenarios of random play")
    check.add_argument("--ticks", type=_tick_count, default=200,
                       help="control ticks per scenario")
    check.add_argument("--seed", type=_non_negative_int, default=0,
                       help="seed of the scenarios and the random play")
    check.set_defaults(run=_cmd_check_world)


    trial = commands.add_parser("trial", help="play one trial with named controllers and print "
                                              "its events")
    trial.add_argument("world", nargs="?", default="phase2_wall_v1",
                       help="world id or file (default: phase2_wall_v1)")
    _controller_options(trial)
    trial.add_argument("--seed", type=_non_negative_int, default=0, help="scenario seed")
    trial.add_argument("--ticks", type=_tick_count, default=250, help="control ticks")
    trial.add_argument("--png", help="save the last frame (top-down view) to this PNG "
                                     "(default: none saved)")
    trial.set_defaults(run=_cmd_trial)

    evaluate = commands.add_parser("evaluate", help="score a player genome on held-out "
                                                    "scenarios (the benchmark)")
    evaluate.add_argument("genome", help="the player: a genome file, chase, striker, "
                                         "or module:Class")
    _held_out_options(evaluate)
    evaluate.set_defaults(run=_cmd_evaluate)

    compared = commands.add_parser("compare", help="several players on the same held-out "
                                   "scenarios: rates and paired differences")
    compared.add_argument("players", nargs="+", metavar="player",
                          help="two players or more: genome files, chase, striker, or "
                          "module:Class; each is compared with the first")
    _held_out_options(compared)
    compared.set_defaults(run=_cmd_compare)

    panel = commands.add_parser(
        "panel", help="runs' player and defender champions judged on held-out scenarios "
                      "against opponents neither trained with, with median, quartiles and "
                      "worst over the runs")
    panel.add_argument("runs", nargs="+", metavar="RUN",
                       help="run directories, or exported NAME-player.json files (with "
                            "NAME-defender.json beside them)")
    panel.add_argument("--trials", type=_positive_int, default=400,
                       help="held-out scenarios per condition (default: 400)")
    panel.add_argument("--seed", type=_non_negative_int, default=0,
                       help="held-out scenario set (default: 0); report on one that no "
                            "choice between players has used")
    panel.add_argument("--defender-every", type=_positive_int, default=1,
                       help="defenders act every k-th tick (default: 1, every tick)")
    panel.add_argument("--ticks", type=_tick_count, default=250,
                       help="control ticks per trial (default: 250)")
    panel.add_argument("--workers", type=_worker_count, default=1,
                       help="worker processes (default: 1)")
    panel.add_argument("--json", metavar="FILE",
                       help="also write the results as JSON to FILE (default: none)")
    panel.set_defaults(run=_cmd_panel)

    ladder = commands.add_parser(
        "ladder", help="a player against every opponent of the ladder (goalies alone, then "
                       "the active goalie with each scripted and shipped defender), or "
                       "--league: controllers against each other, on held-out scenarios")
    ladder.add_argument("player", nargs="?", metavar="PLAYER",
                        help="a genome file, a script name (striker, field:attack, ...) or "
                             "package.module:Class")
    ladder.add_argument("--league", nargs="+", metavar="CONTROLLER",
                        help="play these controllers (and PLAYER, if given) each as the "
                             "player against each as the defender, and print the cross table "
                             "(default: climb the ladder instead)")
    ladder.add_argument("--opponent", action="append", metavar="DEFENDER",
                        help="one more rung: the active goalie and this defender (repeat; "
                             "default: the documented ladder only)")
    ladder.add_argument("--trials", type=_positive_int, default=200,
                        help="held-out scenarios per rung or pairing (default: 200)")
    ladder.add_argument("--seed", type=_non_negative_int, default=0,
                        help="held-out scenario set (default: 0)")
    ladder.add_argument("--defender-every", type=_positive_int, default=1,
                        help="defenders act every k-th tick (default: 1, every tick)")
    ladder.add_argument("--ticks", type=_tick_count, default=250,
                        help="control ticks per trial (default: 250)")
    ladder.add_argument("--workers", type=_worker_count, default=1,
                        help="worker processes (default: 1; the numbers are the same)")
    ladder.add_argument("--json", metavar="FILE",
                        help="also write the results as JSON to FILE (default: none)")
    ladder.set_defaults(run=_cmd_ladder)

    plot = commands.add_parser("plot", help="PNG plots of a run (fitness, species, terms)")
    plot.add_argument("run_dir", help="the run directory")
    plot.add_argument("--out", help="folder for the PNGs (default: RUN_DIR/plots)")
    plot.add_argument("--tournament", action="store_true",
                      help="add the CIAO matrix: each player champion vs earlier defenders")
    plot.add_argument("--trials", type=_positive_int, default=5, help="trials per CIAO cell")
    plot.add_argument("--every", type=_positive_int, default=1,
                      help="use every k-th generation in the CIAO matrix")
    plot.set_defaults(run=_cmd_plot)

    show = commands.add_parser("show", help="draw a genome's network (PNG or SVG)")
    show.add_argument("genome", help="a genome file (.json)")
    show.add_argument("--out", required=True, help="net.png or net.svg")
    show.add_argument("--engine", choices=("auto", "matplotlib", "graphviz"), default="auto",
                      help="who draws it (auto: graphviz where it is installed, else "
                           "matplotlib)")
    show.set_defaults(run=_cmd_show)

    replay = commands.add_parser("replay", help="replay trials of a genome as MP4/GIF, or print "
                                                "their events")
    replay.add_argument("genome", help="the player: a genome file, chase, striker, "
                                       "or module:Class")
    replay.add_argument("--world", help="world id or file (default: the genome's world; "
                                        "phase2_wall_v1 for a scripted player)")
    for role in ("defender", "goalie"):
        replay.add_argument(f"--{role}", help="a genome file, goalie[:mode], chase, striker, "
                                              f"stop or module:Class (default: "
                                              f"{DEFAULT_CONTROLLERS[role]})")
    _robot_option(replay)
    replay.add_argument("--defender-every", type=_positive_int, default=1,
                        help="the defender acts every k-th tick (default: 1, every tick; "
                             "the study's handicap: 4)")
    replay.add_argument("--camera", choices=("analytic", "image"),
                        help=CAMERA_HELP)
    _noise_options(replay)
    replay.add_argument("--seed", type=_non_negative_int, default=0,
                        help="scenario seed of the first trial (trial t uses seed + t)")
    replay.add_argument("--trials", type=_positive_int, default=1, help="trials to play")
    replay.add_argument("--ticks", type=_tick_count, default=250,
                        help="control ticks per trial")
    replay.add_argument("--out", help="demo.mp4 or demo.gif (default: none; the events are "
                                      "printed)")
    replay.add_argument("--frame-every", type=_positive_int,
                        help="keep every k-th frame (default: 1 for MP4, 2 for GIF)")
    replay.add_argument("--scale", type=_scale, help="frame scale (default: 1 for MP4, 0.6 "
                                                    "for GIF)")
    replay.set_defaults(run=_cmd_replay)

    snapshot = commands.add_parser("snapshot", help="draw a scenario from above with what each "
                                                    "robot's camera sees")
    snapshot.add_argument("world", help="world id or file")
    snapshot.add_argument("--seed", type=_non_negative_int, default=0, help="scenario seed")
    snapshot.add_argument("--out", required=True, help="scene.png")
    snapshot.add_argument("--robot", help="show only this robot's camera panel (default: every "
                                          "robot's)")
    snapshot.add_argument("--camera", choices=("analytic", "image"), default="image",
                          help="the camera's mode")
    snapshot.add_argument("--no-noise", action="store_true", help="turn the camera noise off")
    snapshot.set_defaults(run=_cmd_snapshot)

    learn = commands.add_parser("learn", help="train a learner that is not NEAT (seed 000's "
                                              "Q(lambda)), or score what it learned")
    learners = learn.add_subparsers(dest="learner", metavar="LEARNER", parser_class=_Parser,
                                    help="qlambda: train seed 000's learner; score: play "
                                         "held-out games")
    learners.required = True
    qlambda = learners.add_parser(
        "qlambda", help="seed 000's Q(lambda) behaviour selection: train in a run directory, "
                        "checkpoint, resume, write a policy file")
    qlambda.add_argument("--world", help="the world to train in (a world id or file; required "
                                         "for a new run)")
    qlambda.add_argument("--episodes", type=_positive_int, required=True,
                         help="train up to this many episodes in all")
    qlambda.add_argument("--seed", type=_non_negative_int, help="the run's seed (default 0)")
    qlambda.add_argument("--run-dir", required=True, help="the run directory")
    qlambda.add_argument("--resume", action="store_true",
                         help="continue the run in --run-dir with the settings it started "
                              "with (with --world, the settings given must be those)")
    qlambda.add_argument("--export", metavar="FILE",
                         help="also write the policy file here (.json)")
    qlambda.add_argument("--opponent", help="the other team's field players (any controller "
                                            "name, or several separated by commas, which take "
                                            "turns by episode: stop,chase; default: stop, "
                                            "the null team)")
    qlambda.add_argument("--team", choices=("left", "right"),
                         help="the team that learns (default left)")
    qlambda.add_argument("--ticks", type=_tick_count,
                         help="control ticks an episode (a goal ends it sooner; default 250)")
    qlambda.add_argument("--decision-ticks", type=_positive_int,
                         help="control ticks between two choices of behaviour (default 5)")
    qlambda.add_argument("--set", action="append", metavar="NAME=VALUE",
                         help="a learner setting (repeatable): alpha, gamma, lam, epsilon, "
                              "epsilon_decay, epsilon_min, immediate, delayed, history, "
                              "progress, grid_columns, grid_rows (docs/guide.md; default: the "
                              "module's)")
    qlambda.add_argument("--checkpoint-every", type=_positive_int, default=10,
                         help="episodes between checkpoints")
    qlambda.add_argument("--quiet", action="store_true", help="no progress output")
    qlambda.set_defaults(run=_cmd_learn_qlambda)
    score = learners.add_parser("score", help="held-out games of a policy file (or any "
                                              "controller) for a team: score-rate and Wilson "
                                              "interval")
    score.add_argument("player", help="a policy file, genome file or controller name, for "
                                      "every field player of --team")
    score.add_argument("--world", required=True, help="the world")
    score.add_argument("--opponent", default="stop", help="the other team's field players")
    score.add_argument("--team", choices=("left", "right"), default="left",
                       help="the team the player plays")
    score.add_argument("--games", type=_positive_int, default=200, help="held-out games")
    score.add_argument("--seed", type=_non_negative_int, default=0,
                       help="evaluation seed: which held-out scenarios")
    score.add_argument("--ticks", type=_tick_count, default=250, help="control ticks a game")
    score.set_defaults(run=_cmd_learn_score)

    kernels = commands.add_parser("kernels", help="say which compiled (numba) paths are used "
                                                  "here, and why not")
    kernels.add_argument("world", nargs="?", default="phase2_v1",
                         help="the world of the trial --player plays")
    _controller_options(kernels)
    kernels.add_argument("--seed", type=_non_negative_int, default=0,
                         help="scenario seed of the trial --player plays")
    kernels.add_argument("--ticks", type=_tick_count, default=5,
                         help="control ticks of the trial --player plays")
    kernels.epilog = ("With --player, first plays one short trial with these controllers, and "
                      "says whether it ran as compiled calls and if not, why.")
    kernels.set_defaults(run=_cmd_kernels)

    evolve = commands.add_parser("evolve", help="co-evolve the player (and defender) with NEAT")
    evolve.add_argument("experiment", nargs="?", default=DEFAULT_EXPERIMENT,
                        help="an experiment TOML file, or the name of a shipped experiment or "
                             "one in $NEATSOCCER_PATH/configs or ./configs (default: "
                             f"{DEFAULT_EXPERIMENT})")
    evolve.add_argument("--run-dir", help="where the run is written (default: runs/NAME-seedS)")
    evolve.add_argument("--generations", type=_positive_int,
                        help="generations to evolve (default: the experiment's)")
    evolve.add_argument("--seed", type=_non_negative_int,
                        help="the run's seed (default: the experiment's)")
    evolve.add_argument("--ticks", type=_tick_count,
                        help="control ticks per trial (default: the experiment's)")
    evolve.add_argument("--trials", type=_positive_int,
                        help="matches per genome per generation (default: the experiment's)")
    evolve.add_argument("--camera", choices=("analytic", "image"),
                        help="the camera's mode (default: the experiment's)")
    evolve.add_argument("--resume", action="store_true",
                        help="continue the run in --run-dir if there is one")
    for role in ("player", "defender"):
        evolve.add_argument(f"--{role}-from", metavar="START",
                            help=f"start the {role}s from another run's population: a "
                            "checkpoint (RUN/checkpoints/gen-NNNNN.json) or a run directory "
                            "(its newest checkpoint), or from a genome file (it and mutated "
                            "copies of it); default: the experiment's start_from, else a new "
                            "population")
    _run_options(evolve, "the experiment's")
    evolve.set_defaults(run=_cmd_evolve)

    resume = commands.add_parser("resume", help="continue an interrupted run")
    resume.add_argument("run_dir", help="the run directory")
    resume.add_argument("--generations", type=_positive_int,
                        help="evolve up to this many generations in all (default: the run's)")
    _run_options(resume, "the run's")
    resume.set_defaults(run=_cmd_resume)
    return parser


def _controller_options(parser: argparse.ArgumentParser) -> None:
    help_text = ("a genome file (.json), goalie[:static|track|active], chase, striker, stop, "
                 "bolivia[:home|:goalie] (seed 003), block, pressure, mark (seed 001), "
                 "field:attack|defend|support|pass|pass-forward|team (seed 000), or "
                 "package.module:Class, for every robot of role {} (default: {})")
    for role, default in DEFAULT_CONTROLLERS.items():
        parser.add_argument(f"--{role}", help=help_text.format(role, default))
    _robot_option(parser)
    parser.add_argument("--defender-every", type=_positive_int, default=1,
                        help="the defender acts every k-th tick (default: 1, every tick; "
                             "the study's handicap: 4)")
    parser.add_argument("--camera", choices=("analytic", "image"),
                        help=CAMERA_HELP)
    _noise_options(parser)


def _robot_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", action="append", metavar="NAME=CONTROLLER",
                        help="the controller of one robot, by name (repeat; wins over its "
                             "role's option); robots no option names play their role's "
                             "default: a goalie the scripted goalie, any other robot chase")


def _held_out_options(parser: argparse.ArgumentParser) -> None:
    """What ``evaluate`` and ``compare`` share: the defender, the conditions, the scenarios,
    the camera and the workers."""
    parser.add_argument("--defender", help="the defender: a genome file, chase, striker, stop, "
                                           "bolivia[:home], block, pressure, mark or "
                                           "module:Class (default: chase, the scripted "
                                           "reference)")
    worlds = parser.add_mutually_exclusive_group()
    worlds.add_argument("--world", action="append", help="a world to evaluate in (repeat); "
                        "default: the three goalie modes, without and with a defender, in "
                        "the study's geometry (the *_wall_v1 worlds, each goal across its end "
                        "wall)")
    worlds.add_argument("--mouth-goals", action="store_true",
                        help="the default conditions in the 1.2 m-mouth worlds (the *_v1 "
                             "worlds without _wall), the harder variant")
    worlds.add_argument("--wall-goals", action="store_true",
                        help="the default already; accepted for old scripts")
    parser.add_argument("--trials", type=_positive_int, default=200,
                        help="held-out scenarios per condition")
    parser.add_argument("--seed", type=_non_negative_int, default=0,
                        help="evaluation seed: which held-out scenarios")
    parser.add_argument("--ticks", type=_tick_count, default=250,
                        help="control ticks per trial")
    parser.add_argument("--defender-every", type=_positive_int, default=1,
                        help="the defender acts every k-th tick (default: 1, every tick; "
                             "the study's handicap: 4)")
    parser.add_argument("--camera", choices=("analytic", "image"), help=CAMERA_HELP)
    _noise_options(parser)
    parser.add_argument("--workers", type=_worker_count, default=1,
                        help="worker processes (0: one per core; the numbers are the same)")
    parser.add_argument("--json", action="store_true", help="print JSON")


def _noise_options(parser: argparse.ArgumentParser) -> None:
    noise = parser.add_mutually_exclusive_group()
    noise.add_argument("--no-noise", action="store_true",
                       help="turn the camera noise off (it is on in training)")
    noise.add_argument("--default-noise", action="store_true",
                       help="the default camera noise, whatever noise the genome file records "
                            "(its other camera settings stay)")


def _run_options(parser: argparse.ArgumentParser, source: str) -> None:
    """What ``evolve`` and ``resume`` share; ``source`` names where the backend comes from
    when not given ("the experiment's", "the run's"). Backend choices given here are kept in
    the run directory, so that a later ``resume`` uses them too."""
    parser.add_argument("--backend", choices=("serial", "process", "ray"),
                        help="where the matches are played: in this process, in a pool of "
                             f"worker processes, or on Ray (default: {source} [backend] "
                             "kind; the results are the same)")
    parser.add_argument("--workers", type=_worker_count,
                        help=f"worker processes, 0: one per core (default: {source})")
    parser.add_argument("--ray-address", help="an existing Ray cluster (implies --backend ray; "
                                              "default: a local one)")
    parser.add_argument("--export", action="store_true",
                        help="copy the final champions into --export-dir")
    parser.add_argument("--export-dir", default="genomes",
                        help="where --export writes the champions' genome files")
    parser.add_argument("--quiet", action="store_true", help="no progress output")


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    run: Callable[[argparse.Namespace], int] = args.run
    _SIGTERM_SEEN[0] = False
    try:
        return run(args)
    except NeatsoccerError as exc:
        print(f"neatsoccer {args.command}: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt as interrupt:
        if isinstance(interrupt, Terminated) or _SIGTERM_SEEN[0]:
            print(f"neatsoccer {args.command}: terminated (SIGTERM); every finished generation "
                  "is checkpointed, resume the run to go on", file=sys.stderr)
            return 128 + signal.SIGTERM
        print(f"neatsoccer {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader went away (`| head`): stop quietly, as a shell tool does on SIGPIPE, and
        # point stdout at nothing so that the interpreter's last flush cannot fail again.
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 128 + getattr(signal, "SIGPIPE", 13)  # 141; Windows has no SIGPIPE
    except OSError as exc:
        # A fault no check foresaw (a full disk, a folder made read-only mid-run): every
        # write is atomic, so what was saved before is intact; say so in one line.
        after = " (what was saved before is intact; resume the run once this is fixed)" \
            if args.command in ("evolve", "resume") else ""
        print(f"neatsoccer {args.command}: {os_error_text(exc)}{after}", file=sys.stderr)
        return EXIT_USAGE


if __name__ == "__main__":
    raise SystemExit(main())
