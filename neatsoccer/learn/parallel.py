"""SoccerParallelEnv: a PettingZoo ``ParallelEnv`` over any neatsoccer world.

One agent per robot a learner plays, keyed by robot name; every other robot is a script, part
of the environment. Each agent observes its own camera through an encoder (``Box`` of the
encoder's bounds, float32) or the raw blob table (``Box`` (colours, 6)); acts with
``Box(-1, 1, (3,))``: left and right wheel commands and a kick (fired above 0.5); and is
rewarded each tick by its fitness module's change on the trial so far
(:mod:`neatsoccer.learn.rewards`). A goal ends the episode for every agent (terminations);
running out of ticks truncates it. ``infos[agent]`` holds ``tick`` and, when rewarded,
``fitness`` (the module's value on the trial so far: the sum of the agent's rewards, exactly).

``reset(seed=s)`` plays the trial ``run_trial(spec, s, ...)`` plays: with scripted controllers
acting for the agents (reset from :func:`~neatsoccer.sim.trial.trial_streams`' agent streams,
acting on ``env.observation_of(agent)``), the env's ``trace()`` is run_trial's Trace bit for
bit, the cameras on the agents then on the scripted robots that :func:`~neatsoccer.learn.live.
sees_through_camera` (tested). Needs the ``env`` extra.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from neatsoccer.control.protocol import Observation
from neatsoccer.fitness.trace import Trace
from neatsoccer.learn.episode import Episode
from neatsoccer.learn.extra import require

_FACE = "the PettingZoo environment (neatsoccer.learn.SoccerParallelEnv)"
ParallelEnv = require("pettingzoo", _FACE).ParallelEnv
spaces = require("gymnasium.spaces", _FACE)


class SoccerParallelEnv(ParallelEnv):
    """See the module docstring; the arguments are :class:`~neatsoccer.learn.episode.
    Episode`'s (``world``, ``agents``, ``scripted``, ``encoder``, ``fitness``, ``ticks``,
    ``stop_on_goal``, ``camera``, ``act_every``)."""

    metadata = {"name": "neatsoccer_v1", "render_modes": [], "is_parallelizable": True}

    def __init__(self, world: Any, **settings: Any) -> None:
        self.episode = Episode(world, **settings)
        self.possible_agents: list[str] = list(self.episode.agents)
        self.agents: list[str] = []
        self.render_mode = None
        self._observation_spaces = {
            agent: spaces.Box(low, high, dtype=np.float32)
            for agent, (low, high) in self.episode.bounds.items()}
        self._action_space = spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        self._action_spaces = dict.fromkeys(self.possible_agents, self._action_space)

    def observation_space(self, agent: str) -> Any:
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> Any:
        return self._action_spaces[agent]

    def reset(self, seed: int | None = None, options: Mapping[str, Any] | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        """Start an episode; same seed, same observations and rewards, bit for bit."""
        observations = self.episode.reset(seed)
        self.agents = list(self.possible_agents)
        return observations, self._infos()

    def step(self, actions: Mapping[str, Any]) -> tuple[
            dict[str, np.ndarray], dict[str, float], dict[str, bool], dict[str, bool],
            dict[str, dict]]:
        """One control tick for every live agent (see the module docstring)."""
        if not self.agents:
            raise RuntimeError("the episode is over; call reset()")
        observations, rewards, goal, out_of_ticks = self.episode.step(actions)
        terminations = dict.fromkeys(self.agents, goal)
        truncations = dict.fromkeys(self.agents, out_of_ticks)
        infos = self._infos()
        if goal or out_of_ticks:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def observation_of(self, agent: str) -> Observation:
        """What ``agent`` senses now as a neatsoccer Observation (blobs, touch, stall and the
        global view): what a scripted controller acting for it would read."""
        return self.episode.trial.observation(agent)

    def trace(self) -> Trace:
        """The episode so far as a Trace, as run_trial records one."""
        return self.episode.trial.trace()

    def render(self) -> None:
        """Nothing to show: ``neatsoccer replay`` films a trial from its seed."""
        return None

    def close(self) -> None:
        pass

    def _infos(self) -> dict[str, dict]:
        return self.episode.infos(self.agents)


def parallel_env(world: Any = "phase2_wall_v1", **settings: Any) -> SoccerParallelEnv:
    """A :class:`SoccerParallelEnv` (PettingZoo's factory convention); ``world`` defaults to
    the study's phase-2 world."""
    return SoccerParallelEnv(world, **settings)
