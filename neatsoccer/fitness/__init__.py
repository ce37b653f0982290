"""Fitness: pure functions of a Trace. Never imports pymunk, cv2 or neat.

- :class:`Trace` (``trace``): the per-tick record of one trial.
- :class:`FitnessResult`, :class:`FitnessModule`, :func:`aggregate` (``module``): what a module
  returns, what a module is, and the sum over trials.
- Built-in modules: ``player_composite`` and ``defender_composite`` (``composite``, seed 004's
  Fig. 3), ``goal_only`` (``goals``), ``shaped`` (``shaped``, seed 001).
- :func:`get_module`, :func:`make_fitness`, :func:`fitness_for_roles` (``registry``): choosing
  modules and weights from an experiment config; ``package.module:function`` plug-ins.
- :func:`goal_record` (``goals``): goals for and against, and the first goal's tick, per trial.
- :class:`~neatsoccer.fitness.testing.TraceBuilder` (``testing``): Traces built by hand.
"""

from neatsoccer.fitness.composite import defender_composite, player_composite
from neatsoccer.fitness.goals import GoalRecord, goal_only, goal_record, total_goals
from neatsoccer.fitness.module import (
    ConfigLocation,
    FitnessError,
    FitnessModule,
    FitnessResult,
    aggregate,
    weighted,
)
from neatsoccer.fitness.registry import (
    BUILTIN_MODULES,
    DEFAULT_MODULES,
    Fitness,
    fitness_for_roles,
    fitness_from_config,
    get_module,
    make_fitness,
    module_names,
)
from neatsoccer.fitness.shaped import shaped
from neatsoccer.fitness.trace import BLOB_FIELDS, Trace

__all__ = [
    "BLOB_FIELDS",
    "BUILTIN_MODULES",
    "ConfigLocation",
    "DEFAULT_MODULES",
    "Fitness",
    "FitnessError",
    "FitnessModule",
    "FitnessResult",
    "GoalRecord",
    "Trace",
    "aggregate",
    "defender_composite",
    "fitness_for_roles",
    "fitness_from_config",
    "get_module",
    "goal_only",
    "goal_record",
    "make_fitness",
    "module_names",
    "player_composite",
    "shaped",
    "total_goals",
    "weighted",
]
