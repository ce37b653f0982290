"""LiveTrial: one trial played a control tick at a time, some robots' actions given from outside.

:func:`neatsoccer.sim.trial.run_trial` owns its loop: it asks every controller for an action
and returns the Trace at the end. A learner needs the loop turned inside out: it is handed each
tick's observations, answers with actions, and wants the trial so far to score them. A
LiveTrial is that loop, with no reinforcement-learning library behind it; the PettingZoo and
Gymnasium faces (:mod:`neatsoccer.learn.parallel`, :mod:`neatsoccer.learn.gym`) are thin
wrappers over it.

It makes run_trial's draws in run_trial's order, so that with the same seed, the same cameras
and the same controllers acting for the agents (reset with the agents' own streams of
:func:`~neatsoccer.sim.trial.trial_streams`) it records run_trial's Trace bit for bit (tested).
Every tick it looks, then the scripted robots act, then the world steps: the agents' actions
for tick ``t`` answer the observations of tick ``t``. One difference of schedule is not one of
results: after the last tick it looks once more, so that a learner gets the final observation;
that draws camera noise after every recorded tick and changes nothing recorded.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from neatsoccer.control.neat_controller import NetworkController
from neatsoccer.control.protocol import Controller, Observation
from neatsoccer.control.resolve import BUILT_IN, resolve_controller
from neatsoccer.errors import SpecError
from neatsoccer.fitness.trace import Trace
from neatsoccer.sim.trial import (  # what a Trace records
    _BALL,
    _BEAM,
    _POSE,
    _STALLED,
    TrialOptions,
    observation,
    trial_streams,
)
from neatsoccer.vision.blobs import Blobs
from neatsoccer.vision.camera import CameraRig
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import STOP, Action, Event, WorldView
from neatsoccer.world.world import World

SOURCE = "learn environment"
"""What errors about the environment's arguments name as their source."""


def default_scripts(spec: WorldSpec, agents: Sequence[str]) -> dict[str, str]:
    """Who plays the robots that are not agents, when the caller does not say: a goalie plays
    ``goalie`` (its world file's mode); any other robot ``stop``."""
    return {r.name: "goalie" if r.role == "goalie" else "stop"
            for r in spec.robots if r.name not in agents}


def sees_through_camera(script: str) -> bool:
    """Whether a scripted robot carries a camera: the built-in scripts (``goalie``, ``stop``,
    ``chase``, ``striker``) play from the global view and do not; a genome file or a user's
    ``package.module:Class`` may read blobs, so it does."""
    return not (script in BUILT_IN or script.startswith("goalie:"))


class LiveTrial:
    """A trial whose ``agents`` act from outside, tick by tick; every other robot of the world
    is played by the script ``scripted`` names for it (a name
    :func:`~neatsoccer.control.resolve.resolve_controller` takes; see :func:`default_scripts`
    for the default).

    ``camera``: the spec of every camera (default :class:`CameraSpec`, noise on). The agents
    carry one, then each scripted robot whose script :func:`sees_through_camera`, in that order
    (the order decides the noise draws). ``options``: ticks (control ticks per trial), whether a
    goal ends it, camera noise, and ``act_every`` for scripted robots (an agent acts every
    tick). ``agent_cameras``: False gives the agents no camera (a learner that reads only the
    global view; what the world does is unchanged, as no camera draw touches it).
    """

    def __init__(self, spec: WorldSpec, agents: Sequence[str],
                 scripted: Mapping[str, str] | None = None, camera: CameraSpec | None = None,
                 options: TrialOptions | None = None, agent_cameras: bool = True) -> None:
        options = options or TrialOptions()
        names = spec.robot_names
        agents = tuple(agents)
        if not agents:
            raise SpecError(SOURCE, "agents", list(agents),
                            f"name at least one robot; robots: {', '.join(names)}")
        for agent in agents:
            if agent not in names:
                raise SpecError(SOURCE, "agents", agent, f"no such robot in world {spec.id}; "
                                                         f"robots: {', '.join(names)}")
        if len(set(agents)) != len(agents):
            raise SpecError(SOURCE, "agents", list(agents), "names a robot twice")
        scripts = default_scripts(spec, agents)
        for robot, script in dict(scripted or {}).items():
            if robot in agents:
                raise SpecError(SOURCE, f"scripted[{robot!r}]", script,
                                "this robot is an agent; a robot is one or the other")
            if robot not in names:
                raise SpecError(SOURCE, "scripted", robot,
                                f"no such robot in world {spec.id}; robots: {', '.join(names)}")
            scripts[robot] = script
        for robot in options.act_every:
            if robot not in scripts:
                raise SpecError(SOURCE, f"act_every[{robot!r}]", options.act_every[robot],
                                "only a scripted robot acts every k-th tick; an agent acts "
                                "every tick")
        self.spec = spec
        self.robot_names = names
        """Every robot of the world, in its order (the Trace's)."""
        self.agents = agents
        self.scripts = {n: scripts[n] for n in names if n in scripts}
        """Scripted robot -> its controller's name, in the world's robot order."""
        self.controllers: dict[str, Controller] = {
            n: resolve_controller(s, spec, n, f"scripted[{n!r}]") for n, s in self.scripts.items()}
        self.options = options
        seeing = (*(agents if agent_cameras else ()),
                  *(n for n, s in self.scripts.items() if sees_through_camera(s)))
        self.rig = CameraRig(camera or CameraSpec(), seeing) if seeing else None
        """The cameras, or None where no robot carries one."""
        self.colours = (camera or CameraSpec()).colours
        self.seeing: tuple[str, ...] = tuple(seeing)
        """The robots that carry a camera, in the rig's order."""
        self._act_every = {n: options.act_every.get(n, 1) for n in self.controllers}
        self._networks = {n: c for n, c in self.controllers.items()
                          if isinstance(c, NetworkController)}
        self.world: World | None = None
        self.seed: int | tuple[int, ...] = 0
        self.tick = 0
        """Control ticks played."""
        self.goal = False
        """Whether a goal has been scored (with ``stop_on_goal``, the trial is over)."""

    # -- playing --------------------------------------------------------------------------

    def reset(self, seed: int | Sequence[int]) -> None:
        """Start a trial from ``seed`` (an int or a tuple, as run_trial's): a fresh world, the
        scripted controllers and cameras reset from the trial's streams, and the first look."""
        self.seed = int(seed) if isinstance(seed, (int, np.integer)) else tuple(map(int, seed))
        names = self.robot_names
        streams = trial_streams(self.seed, names)
        self.world = World(self.spec, draw_scenario(self.spec, streams["scenario"]))
        for name, controller in self.controllers.items():
            controller.reset(streams[name])
        if self.rig is not None:
            self.rig.reset()
        self._noise = streams["camera"] if self.options.noise else None
        self.tick = 0
        self.goal = False
        # Recorded flat, as run_trial records, and shaped when a Trace is asked for.
        self._poses: list[float] = []
        self._ball: list[float] = []
        self._beams: list[bool] = []
        self._stalls: list[bool] = []
        self._actions: list[float] = []
        self._blobs: dict[str, list[np.ndarray]] = {n: [] for n in self.seeing}
        self._outputs: dict[str, list[list[float]]] = {n: [] for n in self._networks}
        self._events: list[Event] = []
        self._trace: Trace | None = None
        self._observations: dict[str, Observation] = {}
        self._view = self.world.view()
        self._record_state()
        self._look()

    @property
    def over(self) -> bool:
        """Whether the trial has ended: on a goal (with ``stop_on_goal``) or after its ticks."""
        return (self.goal and self.options.stop_on_goal) or self.tick >= self.options.ticks

    @property
    def view(self) -> WorldView:
        """The world's state now (after ``tick`` ticks)."""
        return self._view

    def observation(self, robot: str) -> Observation:
        """What ``robot`` senses now: the Observation a controller acting for it would get."""
        made = self._observations.get(robot)
        if made is None:
            made = self._observations[robot] = observation(self._view, robot,
                                                           self._seen.get(robot))
        return made

    def blobs(self, robot: str) -> Blobs:
        """``robot``'s camera blobs now (agents, and scripted robots with a camera)."""
        return self._seen[robot]

    def step(self, actions: Mapping[str, Action]) -> list[Event]:
        """Play one control tick: the agents do ``actions`` (an agent missing from it stands
        still), the scripted robots act on their observations. Returns the tick's events."""
        if self.world is None:
            raise RuntimeError("call reset(seed) before step()")
        if self.over:
            raise RuntimeError(f"the trial is over (tick {self.tick}); call reset(seed)")
        tick = self.tick
        for name, rows in self._seen.items():
            self._blobs[name].append(rows.as_array(self.colours))
        chosen = dict(actions)
        every = self._act_every
        for name, controller in self.controllers.items():
            if tick % every[name] == 0:
                chosen[name] = controller.act(self.observation(name))
        for name, network in self._networks.items():
            self._outputs[name].append(list(network.last_outputs))
        log = self._actions
        for name in self.robot_names:
            action = chosen.get(name, STOP)
            log += (action.left, action.right, 1.0 if action.kick else 0.0)
        events = self.world.step(chosen)
        self._events.extend(events)
        self.tick = tick + 1
        self._view = self.world.view()
        self._record_state()
        if any(e.kind == "goal" for e in events):
            self.goal = True
        self._look()
        return events

    def _look(self) -> None:
        self._seen = {} if self.rig is None else self.rig.observe(self._view, self._noise)
        self._observations = {}
        self._trace = None

    def _record_state(self) -> None:
        robots = list(map(self._view.robots.__getitem__, self.robot_names))
        for robot in robots:
            self._poses.extend(_POSE(robot))
        self._ball.extend(_BALL(self._view.ball))
        self._beams.extend(map(_BEAM, robots))
        self._stalls.extend(map(_STALLED, robots))

    # -- the record -----------------------------------------------------------------------

    def trace(self) -> Trace:
        """The trial so far as a Trace (``tick`` ticks played), as run_trial would record it:
        built once per tick, on the first call."""
        if self.world is None:
            raise RuntimeError("call reset(seed) before trace()")
        if self._trace is None:
            self._trace = self._make_trace()
        return self._trace

    def _make_trace(self) -> Trace:
        t, spec, seed = self.tick, self.spec, self.seed
        robots, colours = len(spec.robot_names), len(self.colours)
        return Trace(
            world_id=spec.id,
            scenario_seed=seed if isinstance(seed, int) else int(
                np.random.SeedSequence(list(seed)).generate_state(1)[0]),
            control_dt=spec.physics.control_dt,
            max_ticks=self.options.ticks,
            ball_colour=spec.ball.colour,
            robots=spec.robot_names,
            roles={r.name: r.role for r in spec.robots},
            attacks={r.name: r.attacks for r in spec.robots},
            geometry=self.world.geometry,
            poses=np.array(self._poses, dtype=float).reshape(t + 1, robots, 3),
            ball=np.array(self._ball, dtype=float).reshape(t + 1, 4),
            actions=np.array(self._actions, dtype=float).reshape(t, robots, 3),
            breakbeam=np.array(self._beams, dtype=bool).reshape(t + 1, robots),
            stalled=np.array(self._stalls, dtype=bool).reshape(t + 1, robots),
            events=tuple(self._events),
            blob_colours=self.colours,
            blobs={n: np.asarray(rows, dtype=float).reshape(t, colours, 6)
                   for n, rows in self._blobs.items()},
            outputs={n: np.asarray(rows, dtype=float) for n, rows in self._outputs.items()},
            controllers={**{n: "agent" for n in self.agents},
                         **{n: repr(c) for n, c in self.controllers.items()}},
            metadata={"seed": list(seed) if not isinstance(seed, int) else seed,
                      "scenario": self.world.scenario.to_json()},
        )

    # -- what the trial has recorded, tick by tick (for scorers that keep up with it) ------

    @property
    def events(self) -> list[Event]:
        """Every event so far, in order (read only)."""
        return self._events

    def ball_state(self, state: int) -> tuple[float, float, float, float]:
        """The ball's x, y (m), vx, vy (m/s) at state ``state`` (0 the start)."""
        return tuple(self._ball[4 * state:4 * state + 4])  # type: ignore[return-value]

    def robot_state(self, state: int, robot: int) -> tuple[float, float, float, bool]:
        """Robot number ``robot``'s x, y (m), heading (rad) and breakbeam at state ``state``."""
        at = (state * len(self.robot_names) + robot)
        return (*self._poses[3 * at:3 * at + 3], self._beams[at])  # type: ignore[return-value]

    def blob_row(self, robot: str, tick: int) -> np.ndarray:
        """(C, 6) what ``robot``'s camera saw when tick ``tick`` was chosen."""
        return self._blobs[robot][tick]


