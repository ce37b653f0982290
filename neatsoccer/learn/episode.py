"""Episode: what both environment faces share, with no reinforcement-learning library.

An Episode is a :class:`~neatsoccer.learn.live.LiveTrial` with what a learner needs around it:
each agent's observation as a float32 array (through an encoder, or the raw blob table), its
action read from three numbers, its reward per tick (:class:`~neatsoccer.learn.rewards.
TickRewards`), and the seeds of successive episodes. The PettingZoo and Gymnasium faces add
only their libraries' spaces and return conventions.

Seeds: ``reset(seed)`` plays the trial that :func:`~neatsoccer.sim.trial.run_trial` plays with
that seed; a reset without one plays trial ``(seed, k)`` for the k-th reset since the last
seeded one, so a seeded run of episodes is reproducible. The first reset of all, if given no
seed, takes one from the operating system's entropy (``episode.seed`` says which).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from neatsoccer.control.encoders import Encoder, encoder_names, make_encoder
from neatsoccer.errors import SpecError
from neatsoccer.frozen import frozen
from neatsoccer.layout import BLOB_FIELDS
from neatsoccer.learn.bounds import BLOB_TABLE, blob_table_bounds, encoder_bounds
from neatsoccer.learn.composite_ticks import AgentTicks, CompiledCounts
from neatsoccer.learn.fast_blobs import compiled_rows_encoder, rows_encoder
from neatsoccer.learn.live import SOURCE, LiveTrial
from neatsoccer.learn.rewards import FitnessChoice, TickRewards, fitness_for_agents
from neatsoccer.sim.trial import DEFAULT_TICKS, TrialOptions
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import Action

_finite = math.isfinite

KICK_THRESHOLD = 0.5
"""An action's third number fires the kicker above this: the network's rule (its third output
above 0.5), so a policy and an evolved network read alike."""


class Episode:
    """Episodes of one world for learners. See the module docstring.

    ``world``: a world id, a world file or a WorldSpec. ``agents``: the robots a learner plays
    (default: every robot that is not a goalie); ``scripted``: robot -> controller name for
    the others (default: a goalie plays ``goalie``, any other robot ``stop``). ``encoder``: an
    encoder name (``blobs``, ``blobs_edges``, ...), ``"blob_table"`` for the camera's rows as
    they are, or None for no camera on the agents and empty observations (a learner that
    reads only ``trial.observation``'s global view, as seed 000's does). ``fitness``: a module
    name, a Fitness, or agent -> either (default: the role's module). ``rewards``: False
    turns the rewards off (every one 0, no module scored each tick) for a learner that
    computes its own from ``trial.observation`` or the trace, as seed 000's does.
    ``ticks``: control ticks per episode (0.1 s each in the shipped worlds).
    ``stop_on_goal``: a goal ends the episode. ``camera``: the cameras' spec (default: the
    experiments' camera, noise on). ``act_every``: scripted robot -> k, to act every k-th tick.
    """

    def __init__(self, world: str | Path | WorldSpec, agents: Sequence[str] | None = None,
                 scripted: Mapping[str, str] | None = None, encoder: str | None = "blobs",
                 fitness: FitnessChoice = None, rewards: bool = True,
                 ticks: int = DEFAULT_TICKS,
                 stop_on_goal: bool = True, camera: CameraSpec | None = None,
                 act_every: Mapping[str, int] | None = None) -> None:
        spec = world if isinstance(world, WorldSpec) else load_world(world)
        if agents is None:
            agents = tuple(r.name for r in spec.robots if r.role != "goalie")
        if isinstance(agents, str):
            agents = (agents,)
        if isinstance(ticks, bool) or not isinstance(ticks, int) or ticks < 1:
            raise SpecError(SOURCE, "ticks", ticks, "must be a whole number of control ticks "
                                                    ">= 1")
        valid = (*encoder_names(), BLOB_TABLE)
        if encoder is not None and encoder not in valid:
            raise SpecError(SOURCE, "encoder", encoder,
                            f"unknown encoder; valid: {', '.join(valid)}")
        if encoder is None and rewards:
            raise SpecError(SOURCE, "encoder", encoder, "no camera on the agents: the fitness "
                            "modules that reward a tick read their blobs; give rewards=False "
                            "or an encoder")
        options = TrialOptions(ticks=ticks, stop_on_goal=stop_on_goal,
                               act_every=dict(act_every or {}))
        self.trial = LiveTrial(spec, agents, scripted, camera, options,
                               agent_cameras=encoder is not None)
        self.spec = spec
        self.agents: tuple[str, ...] = self.trial.agents
        self.encoder_name = encoder
        self.encoders: dict[str, Encoder] = {} if encoder in (BLOB_TABLE, None) else {
            agent: make_encoder(encoder, spec, agent) for agent in self.agents}
        self._encode = {a: rows_encoder(e, self.trial.colours) or e.encode
                        for a, e in self.encoders.items()}
        compiled = {a: compiled_rows_encoder(e, self.trial.colours)
                    for a, e in self.encoders.items()}
        self._compiled_encode = compiled if all(compiled.values()) and compiled else {}
        """Agent -> its encoder's compiled twin, where every agent's has one (else empty)."""
        if encoder is None:
            empty = np.zeros(0, dtype=np.float32)
            self.bounds = dict.fromkeys(self.agents, (empty, empty))
        elif encoder == BLOB_TABLE:
            bounds = blob_table_bounds(self.trial.colours)
            self.bounds = dict.fromkeys(self.agents, bounds)
        else:
            self.bounds = {a: encoder_bounds(e) for a, e in self.encoders.items()}
        """Agent -> (low, high) float32 arrays of its observation."""
        self.rewards = TickRewards(fitness_for_agents(fitness, spec, self.agents, SOURCE)
                                   if rewards else {}, self.trial)
        self._agent_set = frozenset(self.agents)
        twins = self.rewards.counts
        self._agent_ticks = AgentTicks(
            tuple((twins[agent], self._compiled_encode[agent]) for agent in self.agents),
            self.trial) if self._compiled_encode and rewards and all(
            type(twins[agent]) is CompiledCounts for agent in self.agents) else None
        """Where every agent has compiled counts and a compiled encoder: the tick's reward
        and observation in one compiled call each."""
        self.seed: int | tuple[int, ...] | None = None
        """The trial seed of the current episode."""
        self._base: int | None = None
        self._resets = 0

    @property
    def input_names(self) -> dict[str, tuple[str, ...]]:
        """Agent -> the names of its observation's entries (its encoder's inputs), or, for the
        blob table, ``colour.field`` per entry, row by row."""
        if self.encoders:
            return {a: tuple(e.input_names) for a, e in self.encoders.items()}
        if self.encoder_name is None:
            return dict.fromkeys(self.agents, ())
        names = tuple(f"{c}.{f}" for c in self.trial.colours for f in BLOB_FIELDS)
        return dict.fromkeys(self.agents, names)

    def reset(self, seed: int | None = None) -> dict[str, np.ndarray]:
        """Start an episode (see the module docstring for seeds); each agent's observation."""
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
                raise SpecError(SOURCE, "seed", seed, "must be a whole number >= 0")
            self._base, self._resets = int(seed), 0
            trial_seed: int | tuple[int, ...] = int(seed)
        else:
            if self._base is None:
                self._base = int(np.random.SeedSequence().entropy % (2 ** 63))
                trial_seed = self._base
            else:
                trial_seed = (self._base, self._resets)
        self._resets += 1
        self.seed = trial_seed
        for encoder in self.encoders.values():
            encoder.reset()
        self.trial.reset(trial_seed)
        self.rewards.reset()
        return self.observations()

    def observations(self) -> dict[str, np.ndarray]:
        """Each agent's observation now, a float32 array within its bounds."""
        trial = self.trial
        if self.encoder_name is None:
            return {a: np.zeros(0, dtype=np.float32) for a in self.agents}
        if not self.encoders:
            return {a: trial.blobs(a).as_array(trial.colours).astype(np.float32)
                    for a in self.agents}
        if self._compiled_encode:
            robots, blobs = trial.view.robots, trial.blobs
            observations = {}
            for agent, encode in self._compiled_encode.items():
                me = robots[agent]
                observations[agent] = encode(blobs(agent).rows, me.breakbeam, me.stalled)
            return observations
        return {a: np.array(encode(trial.observation(a)), dtype=np.float32)
                for a, encode in self._encode.items()}

    def info(self, agent: str) -> dict[str, Any]:
        """What the faces report of ``agent`` beside its reward: ``tick`` (control ticks
        played) and, when rewarded, ``fitness`` (its module's value on the trial so far)."""
        return self.infos((agent,))[agent]

    def infos(self, agents: Sequence[str]) -> dict[str, dict[str, Any]]:
        """:meth:`info` of each of ``agents``, each a new dict."""
        tick, value = self.trial.tick, self.rewards.value
        return {agent: {"tick": tick, "fitness": value[agent]} if agent in value else
                {"tick": tick} for agent in agents}

    def step(self, actions: Mapping[str, Any]) -> tuple[dict[str, np.ndarray],
                                                        dict[str, float], bool, bool]:
        """Play one tick with each agent's action (three numbers: left and right wheel
        commands in [-1, 1], kick above :data:`KICK_THRESHOLD`). Returns the observations, the
        rewards, whether a goal ended the episode and whether its ticks ran out."""
        if actions.keys() != self._agent_set:
            unknown = [a for a in actions if a not in self.agents]
            if unknown:
                raise SpecError(SOURCE, "actions", unknown[0],
                                f"not an agent; agents: {', '.join(self.agents)}")
            missing = [a for a in self.agents if a not in actions]
            raise SpecError(SOURCE, "actions", missing[0], "missing: every agent acts every "
                                                           "tick")
        chosen = {a: to_action(actions[a], a) for a in self.agents}
        trial = self.trial
        trial.step(chosen)
        if self._agent_ticks is not None:
            observations, rewards = self._agent_ticks.step(self.rewards.value)
        else:
            rewards = self.rewards.step() if self.rewards.fitness else \
                dict.fromkeys(self.agents, 0.0)
            observations = self.observations()
        ended_by_goal = trial.goal and trial.options.stop_on_goal
        return observations, rewards, ended_by_goal, not ended_by_goal and trial.over


def to_action(value: Any, agent: str) -> Action:
    """An Action from three numbers (left, right, kick): wheel commands clipped to [-1, 1],
    kick when the third exceeds :data:`KICK_THRESHOLD`. Anything else is a SpecError naming
    ``actions[agent]`` and the value."""
    if isinstance(value, Action):
        return value
    if type(value) is np.ndarray and value.shape == (3,) and value.dtype.kind == "f":
        numbers = value  # what a policy hands in: no conversion to make
    else:
        try:
            numbers = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise SpecError(SOURCE, f"actions[{agent!r}]", value,
                            "must be 3 numbers: left, right, kick") from None
        if numbers.shape != (3,):
            raise SpecError(SOURCE, f"actions[{agent!r}]", value,
                            f"must have shape (3,) (left, right, kick), not {numbers.shape}")
    left, right, kick = numbers.tolist()
    if not _finite(left + right + kick) and not all(map(_finite, (left, right, kick))):
        raise SpecError(SOURCE, f"actions[{agent!r}]", value, "must be finite numbers")
    return frozen(Action, {"left": -1.0 if left < -1.0 else 1.0 if left > 1.0 else left,
                           "right": -1.0 if right < -1.0 else 1.0 if right > 1.0 else right,
                           "kick": kick > KICK_THRESHOLD})
