"""SoccerEnv: a Gymnasium ``Env`` for one learner, every other robot scripted.

The one-agent case of :class:`~neatsoccer.learn.parallel.SoccerParallelEnv`, on the same
:class:`~neatsoccer.learn.episode.Episode`: the learner plays ``agent`` (default ``player``);
observation, action, reward, termination (a goal) and truncation (out of ticks) are that
agent's. ``info`` holds ``fitness`` (the module's value on the trial so far) and ``tick``.
``reset(seed=s)`` plays run_trial's trial ``s`` and seeds ``np_random`` as Gymnasium asks.
Needs the ``env`` extra.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from neatsoccer.control.protocol import Observation
from neatsoccer.fitness.trace import Trace
from neatsoccer.learn.episode import Episode
from neatsoccer.learn.extra import require

_FACE = "the Gymnasium environment (neatsoccer.learn.SoccerEnv)"
gymnasium = require("gymnasium", _FACE)
spaces = require("gymnasium.spaces", _FACE)


class SoccerEnv(gymnasium.Env):
    """See the module docstring; ``agent`` is the learner's robot, the other arguments are
    :class:`~neatsoccer.learn.episode.Episode`'s (``scripted``, ``encoder``, ``fitness``,
    ``ticks``, ``stop_on_goal``, ``camera``, ``act_every``)."""

    metadata = {"render_modes": []}

    def __init__(self, world: Any = "phase2_wall_v1", agent: str = "player",
                 **settings: Any) -> None:
        if "agents" in settings:
            raise TypeError("SoccerEnv has one learner: name it with agent=, not agents=")
        self.episode = Episode(world, agents=(agent,), **settings)
        self.agent = agent
        low, high = self.episode.bounds[agent]
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (3,), dtype=np.float32)
        self.render_mode = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        observations = self.episode.reset(seed)
        return observations[self.agent], self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self.episode.trial.world is None or self.episode.trial.over:
            raise RuntimeError("the episode is over (or never began); call reset()")
        observations, rewards, goal, out_of_ticks = self.episode.step({self.agent: action})
        return observations[self.agent], rewards[self.agent], goal, out_of_ticks, self._info()

    def observation_of(self) -> Observation:
        """What the learner's robot senses now, as a neatsoccer Observation."""
        return self.episode.trial.observation(self.agent)

    def trace(self) -> Trace:
        """The episode so far as a Trace, as run_trial records one."""
        return self.episode.trial.trace()

    def _info(self) -> dict[str, Any]:
        return self.episode.info(self.agent)
