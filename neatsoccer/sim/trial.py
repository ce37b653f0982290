"""run_trial: build a world from a spec and a scenario seed, tick its controllers, record a Trace.

It knows nothing of populations. Every random draw of a trial comes from one
``numpy.random.SeedSequence`` built from the trial's seed (an int or a tuple such as
(run seed, generation, match, trial)), split into independent streams: the scenario (start
poses), the camera noise, and one per robot for its controller's ``reset``. So a trial is a pure
function of its seed and its controllers.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from operator import itemgetter
from time import perf_counter
from typing import Any

import numpy as np

from neatsoccer.control.neat_controller import NetworkController
from neatsoccer.control.protocol import Controller, Observation
from neatsoccer.fitness.trace import Trace
from neatsoccer.frozen import frozen
from neatsoccer.kernels import note_compiled, note_fallback
from neatsoccer.vision.camera import Camera, CameraRig
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.sonar import SonarSpec, read_sonar, sonar_generator
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import STOP, Action, BallState, Event, RobotState, WorldView
from neatsoccer.world.world import World

_POSE = itemgetter(*(RobotState._fields.index(f) for f in ("x", "y", "heading")))
_BEAM = itemgetter(RobotState._fields.index("breakbeam"))
_STALLED = itemgetter(RobotState._fields.index("stalled"))
_BALL = itemgetter(*(BallState._fields.index(f) for f in ("x", "y", "vx", "vy")))
"""What the trace records of each robot and the ball every tick, read from their NamedTuples."""


def _no_clock() -> float:
    return 0.0


DEFAULT_TICKS = 250
"""The study's trial length: 250 control ticks (25 s at 0.1 s per tick)."""


@dataclass(frozen=True)
class TrialOptions:
    """How a trial is run.

    ``act_every``: robot name -> k; that robot's controller acts only on every k-th tick
    (ticks 0, k, 2k, ...) and stands still in between: the study's defender handicap (k = 4).
    ``stop_on_goal``: end the trial at the first goal (the study's trials end there).
    """

    ticks: int = DEFAULT_TICKS
    stop_on_goal: bool = True
    act_every: Mapping[str, int] = field(default_factory=dict)
    noise: bool = True
    """Apply the cameras' noise corruptors (off for noise-free checks)."""

    def __post_init__(self) -> None:
        if self.ticks < 1:
            raise ValueError(f"ticks = {self.ticks}: must be >= 1")
        for name, every in self.act_every.items():
            if every < 1:
                raise ValueError(f"act_every[{name!r}] = {every}: must be >= 1")


def _entropy(seed: int | Sequence[int]) -> list[int]:
    return [int(seed)] if isinstance(seed, (int, np.integer)) else [int(s) for s in seed]


def trial_streams(seed: int | Sequence[int],
                  robots: Sequence[str]) -> dict[str, np.random.Generator]:
    """The independent generators of one trial, by purpose: 'scenario', 'camera', and one per
    robot name. Derived with SeedSequence, so they never depend on any global state."""
    entropy = _entropy(seed)
    children = np.random.SeedSequence(entropy).spawn(2 + len(robots))
    streams = {"scenario": np.random.default_rng(children[0]),
               "camera": np.random.default_rng(children[1])}
    for name, child in zip(robots, children[2:], strict=True):
        streams[name] = np.random.default_rng(child)
    return streams


def observation(view: WorldView, name: str, blobs: Any = None,
                sonar: tuple[float, ...] | None = None) -> Observation:
    """The Observation a robot gets from a world view (and its camera's blobs and sonar
    readings, if any)."""
    me = view.robots[name]
    return frozen(Observation, {"robot": name, "tick": view.tick, "blobs": blobs,
                                "breakbeam": me.breakbeam, "touching_ball": me.touching_ball,
                                "stalled": me.stalled, "view": view, "sonar": sonar})


def sonar_sensors(spec: WorldSpec, seed: int | Sequence[int], robots: Sequence[str]
                  ) -> dict[str, tuple[SonarSpec, np.random.Generator]]:
    """The robots among ``robots`` whose world file gives them sonar beams, each with its
    spec and its own noise generator for this trial (see
    :func:`neatsoccer.world.sonar.sonar_generator`). Empty for the shipped worlds."""
    entropy = _entropy(seed)
    return {r.name: (r.sonar, sonar_generator(entropy, i)) for i, r in enumerate(spec.robots)
            if r.sonar.enabled and r.name in robots}


def run_trial(spec: WorldSpec, seed: int | Sequence[int],
              controllers: Mapping[str, Controller],
              cameras: Mapping[str, Camera] | CameraRig | None = None,
              options: TrialOptions = TrialOptions(),
              timings: dict[str, float] | None = None,
              observer: Callable[[WorldView, Mapping[str, Any] | None], None] | None = None
              ) -> Trace:
    """Play one trial and return its Trace.

    ``controllers`` maps robot names to controllers (a robot without one stands still);
    ``cameras`` maps robot names to cameras (or is a CameraRig, which computes several robots'
    cameras at once with the same results): those robots get blobs in their observations and
    have them recorded in the Trace. All cameras must share one colour list. ``timings``, if
    given, accumulates seconds spent in ``camera``, ``controllers`` and ``simulation``.
    ``observer``, if given, is called at every tick with the view and the cameras' blobs (before
    the controllers act) and once more with the final view and None (replay films with it).
    """
    rig = cameras if isinstance(cameras, CameraRig) else None
    cameras = dict(rig.cameras if rig is not None else cameras or {})
    unknown = [n for n in [*controllers, *cameras] if n not in spec.robot_names]
    if unknown:
        raise ValueError(f"no robot {unknown[0]!r} in world {spec.id}; "
                         f"robots: {', '.join(spec.robot_names)}")
    names = spec.robot_names
    streams = trial_streams(seed, names)
    world = World(spec, draw_scenario(spec, streams["scenario"]))
    for name, controller in controllers.items():
        controller.reset(streams[name])
    colours: tuple[str, ...] = ()
    for camera in cameras.values():
        camera.reset()
        if colours and camera.colours != colours:
            raise ValueError("all cameras of a trial must share one colour list")
        colours = camera.colours
    noise_rng = streams["camera"] if options.noise else None
    act_every = {n: options.act_every.get(n, 1) for n in controllers}

    clock = perf_counter if timings is not None else _no_clock
    spent = {"camera": 0.0, "controllers": 0.0, "simulation": 0.0}
    sonars = sonar_sensors(spec, seed, list(controllers))
    plan = None
    if observer is not None:
        fallback = "an observer watches every tick (replay films with one)"
    elif sonars:
        fallback = (f"robot {next(iter(sonars))!r} has sonar beams, which the compiled trial "
                    f"does not read")
    elif world.compiled_tick is None:
        fallback = "the world ticks in Python"
    else:
        # Every part compiled: the ticks run as compiled calls (neatsoccer.sim.compiled).
        from neatsoccer.sim import compiled

        found = compiled.plan_or_reason(world, cameras, controllers, act_every,
                                        noise_rng is not None)
        plan, fallback = (found, "") if isinstance(found, compiled.Plan) else (None, found)
    if plan is not None:
        note_compiled("trial")
    elif world.kernels == "numba":
        note_fallback("trial", fallback)
    if plan is not None:
        recorded = compiled.play(plan, options.ticks, options.stop_on_goal, noise_rng, clock,
                                 spent)
    else:
        recorded = _play(world, controllers, cameras, rig, colours, act_every, noise_rng,
                         options, observer, clock, spent, sonars)
    if timings is not None:
        for key, seconds in spent.items():
            timings[key] = timings.get(key, 0.0) + seconds

    return Trace(
        world_id=spec.id,
        scenario_seed=seed if isinstance(seed, int) else int(
            np.random.SeedSequence([int(s) for s in seed]).generate_state(1)[0]),
        control_dt=spec.physics.control_dt,
        max_ticks=options.ticks,
        ball_colour=spec.ball.colour,
        robots=names,
        roles={r.name: r.role for r in spec.robots},
        attacks={r.name: r.attacks for r in spec.robots},
        geometry=world.geometry,
        poses=recorded["poses"],
        ball=recorded["ball"],
        actions=recorded["actions"],
        breakbeam=recorded["breakbeam"],
        stalled=recorded["stalled"],
        events=tuple(recorded["events"]),
        blob_colours=colours,
        blobs=recorded["blobs"],
        outputs=recorded["outputs"],
        controllers={n: repr(c) for n, c in controllers.items()},
        metadata={"seed": list(seed) if not isinstance(seed, int) else seed,
                  "scenario": world.scenario.to_json()},
    )


def _play(world: World, controllers: Mapping[str, Controller], cameras: dict[str, Camera],
          rig: CameraRig | None, colours: tuple[str, ...], act_every: Mapping[str, int],
          noise_rng: np.random.Generator | None, options: TrialOptions,
          observer: Callable[[WorldView, Mapping[str, Any] | None], None] | None,
          clock: Callable[[], float], spent: dict[str, float],
          sonars: Mapping[str, tuple[SonarSpec, np.random.Generator]] | None = None) -> dict:
    """run_trial's ticks in Python; returns the record as neatsoccer.sim.compiled.play
    does. ``sonars``: the robots with range sensors (read every tick, before they act)."""
    names = world.spec.robot_names
    networks = {n: c for n, c in controllers.items() if isinstance(c, NetworkController)}
    # Recorded flat, in the Trace's array order, and shaped once at the end.
    poses: list[float] = []
    balls: list[float] = []
    beams: list[bool] = []
    stalls: list[bool] = []
    actions_log: list[float] = []
    blob_log: dict[str, list[np.ndarray]] = {n: [] for n in cameras}
    output_log: dict[str, list[list[float]]] = {n: [] for n in networks}
    events: list[Event] = []

    def record_state(view: WorldView) -> None:
        robots = list(map(view.robots.__getitem__, names))
        for robot in robots:
            poses.extend(_POSE(robot))
        balls.extend(_BALL(view.ball))
        beams.extend(map(_BEAM, robots))
        stalls.extend(map(_STALLED, robots))

    view = world.view()
    record_state(view)
    for tick in range(options.ticks):
        started = clock()
        if rig is not None:
            seen = rig.observe(view, noise_rng)
        else:
            seen = {name: camera.observe(view, noise_rng) for name, camera in cameras.items()}
        for name, blobs in seen.items():
            blob_log[name].append(blobs.as_array(colours))
        looked = clock()
        if observer is not None:
            observer(view, seen)
        ranges = {name: read_sonar(view, name, sensor, sonar_rng)
                  for name, (sensor, sonar_rng) in sonars.items()} if sonars else {}
        actions: dict[str, Action] = {}
        for name, controller in controllers.items():
            if tick % act_every[name] == 0:
                actions[name] = controller.act(observation(view, name, seen.get(name),
                                                           ranges.get(name)))
        for name, network in networks.items():
            output_log[name].append(list(network.last_outputs))
        for name in names:
            action = actions.get(name, STOP)
            actions_log += (action.left, action.right, 1.0 if action.kick else 0.0)
        decided = clock()
        tick_events = world.step(actions)
        events.extend(tick_events)
        view = world.view()
        record_state(view)
        stepped = clock()
        spent["camera"] += looked - started
        spent["controllers"] += decided - looked
        spent["simulation"] += stepped - decided
        if options.stop_on_goal and any(e.kind == "goal" for e in tick_events):
            break
    if observer is not None:
        observer(view, None)
    played, robots = len(balls) // 4 - 1, len(names)  # ticks played; a state before each
    return {
        "poses": np.array(poses, dtype=float).reshape(played + 1, robots, 3),
        "ball": np.array(balls, dtype=float).reshape(played + 1, 4),
        "actions": np.array(actions_log, dtype=float).reshape(played, robots, 3),
        "breakbeam": np.array(beams, dtype=bool).reshape(played + 1, robots),
        "stalled": np.array(stalls, dtype=bool).reshape(played + 1, robots),
        "events": events,
        "blobs": {n: np.asarray(rows, dtype=float).reshape(played, len(colours), 6)
                  for n, rows in blob_log.items()},
        "outputs": {n: np.asarray(rows, dtype=float) for n, rows in output_log.items()},
    }

