"""Learners beside NEAT, and the environment faces they train through.

- :class:`SoccerParallelEnv` (``parallel``): a PettingZoo ``ParallelEnv`` over any world, one
  agent per robot a learner plays; :func:`parallel_env` builds one.
- :class:`SoccerEnv` (``gym``): a Gymnasium ``Env`` for one learner, the other robots scripted.
- :class:`QLambdaTrainer`, :class:`QLambdaSettings` (``qlambda``): seed 000's Q(lambda)
  behaviour selection; ``qlambda_run`` keeps a training run on disk (``neatsoccer learn``).
- :class:`Episode` (``episode``), :class:`LiveTrial` (``live``), :class:`TickRewards`
  (``rewards``): what both faces run on, with no reinforcement-learning library.

The two faces need the ``env`` extra (``pip install 'neatsoccer[env]'``: pettingzoo and
gymnasium); the rest of the room, and of the package, imports without it. Names are imported on
first use, so ``import neatsoccer.learn`` loads none of them; asking for a face without its
library is one error naming the extra. This room is imported by no lower one.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "SoccerParallelEnv": "neatsoccer.learn.parallel",
    "parallel_env": "neatsoccer.learn.parallel",
    "SoccerEnv": "neatsoccer.learn.gym",
    "Episode": "neatsoccer.learn.episode",
    "KICK_THRESHOLD": "neatsoccer.learn.episode",
    "LiveTrial": "neatsoccer.learn.live",
    "TickRewards": "neatsoccer.learn.rewards",
    "BLOB_TABLE": "neatsoccer.learn.bounds",
    "QLambdaTrainer": "neatsoccer.learn.qlambda",
    "QLambdaSettings": "neatsoccer.learn.qlambda",
}

__all__ = ["BLOB_TABLE", "Episode", "KICK_THRESHOLD", "LiveTrial", "QLambdaSettings",
           "QLambdaTrainer", "SoccerEnv", "SoccerParallelEnv", "TickRewards", "parallel_env"]
"""The names above (exactly ``_EXPORTS``'s keys)."""


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'neatsoccer.learn' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


if TYPE_CHECKING:
    from neatsoccer.learn.bounds import BLOB_TABLE
    from neatsoccer.learn.episode import KICK_THRESHOLD, Episode
    from neatsoccer.learn.gym import SoccerEnv
    from neatsoccer.learn.live import LiveTrial
    from neatsoccer.learn.parallel import SoccerParallelEnv, parallel_env
    from neatsoccer.learn.qlambda import QLambdaSettings, QLambdaTrainer
    from neatsoccer.learn.rewards import TickRewards
