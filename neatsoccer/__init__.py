"""neatsoccer: evolve robot-soccer controllers with NEAT.

The names a script needs, from one import::

    import neatsoccer

    spec = neatsoccer.load_world("phase2_v1")
    trace = neatsoccer.run_trial(spec, seed=0, controllers={...})

- worlds: :func:`load_world`, :func:`list_worlds`, :func:`check_world`, :class:`WorldSpec`,
  :class:`World`, :class:`Action`, :class:`WorldView`, :class:`Event`;
- the camera: :class:`CameraSpec`, :class:`Camera`, :class:`CameraRig`;
- controllers: :class:`Controller`, :class:`Observation`, :class:`NetworkController`,
  :func:`resolve_controller`;
- a trial: :func:`run_trial`, :class:`TrialOptions`;
- evolving: :func:`load_experiment`, :class:`Experiment`, :class:`Coevolution`;
- judging: :func:`evaluate`, :func:`compare`, :class:`Condition`, :data:`DEFAULT_CONDITIONS`;
- genome files: :func:`load_genome_file`, :func:`save_genome_file`, :class:`GenomeRecord`;
- fitness: :class:`Trace`, :class:`FitnessResult`, :class:`FitnessModule`,
  :func:`make_fitness` (hand-built Traces for tests: ``neatsoccer.fitness.testing``);
- compiled kernels: :func:`kernel_status`.

The package is layered (see the design notes in the repository): ``world`` (pymunk physics) at
the bottom, then ``vision``, ``control``, ``fitness``, the trial runner, ``evolution`` and the
command line on top. Lower layers never import higher ones. The names here are imported on
first use, so ``import neatsoccer`` loads none of the layers.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

_EXPORTS = {
    "Action": "neatsoccer.world.state",
    "Event": "neatsoccer.world.state",
    "WorldView": "neatsoccer.world.state",
    "WorldSpec": "neatsoccer.world.spec",
    "World": "neatsoccer.world.world",
    "load_world": "neatsoccer.world.loading",
    "list_worlds": "neatsoccer.world.loading",
    "check_world": "neatsoccer.world.check",
    "CameraSpec": "neatsoccer.vision.spec",
    "Camera": "neatsoccer.vision.camera",
    "CameraRig": "neatsoccer.vision.camera",
    "Controller": "neatsoccer.control.protocol",
    "Observation": "neatsoccer.control.protocol",
    "NetworkController": "neatsoccer.control.neat_controller",
    "resolve_controller": "neatsoccer.control.resolve",
    "run_trial": "neatsoccer.sim.trial",
    "TrialOptions": "neatsoccer.sim.trial",
    "load_experiment": "neatsoccer.evolution.experiment",
    "Experiment": "neatsoccer.evolution.experiment",
    "Coevolution": "neatsoccer.evolution.loop",
    "evaluate": "neatsoccer.evaluation.benchmark",
    "Condition": "neatsoccer.evaluation.benchmark",
    "DEFAULT_CONDITIONS": "neatsoccer.evaluation.benchmark",
    "compare": "neatsoccer.evaluation.compare",
    "load_genome_file": "neatsoccer.control.genome_file",
    "save_genome_file": "neatsoccer.control.genome_file",
    "GenomeRecord": "neatsoccer.control.genome_file",
    "Trace": "neatsoccer.fitness.trace",
    "FitnessResult": "neatsoccer.fitness.module",
    "FitnessModule": "neatsoccer.fitness.module",
    "make_fitness": "neatsoccer.fitness.registry",
    "kernel_status": "neatsoccer.kernels",
}
_RENAMED = {"kernel_status": "status"}
"""Exports whose name here differs from their module's."""

__all__ = [
    "Action", "Camera", "CameraRig", "CameraSpec", "Coevolution", "Condition", "Controller",
    "DEFAULT_CONDITIONS", "Event", "Experiment", "FitnessModule", "FitnessResult", "GenomeRecord",
    "NetworkController", "Observation", "Trace", "TrialOptions", "World", "WorldSpec", "WorldView",
    "check_world", "compare", "evaluate", "kernel_status", "list_worlds", "load_experiment",
    "load_genome_file", "load_world", "make_fitness", "resolve_controller", "run_trial",
    "save_genome_file",
]
"""The names above (a test checks that they are exactly ``_EXPORTS``)."""


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'neatsoccer' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), _RENAMED.get(name, name))
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


if TYPE_CHECKING:  # for type checkers and editors: the same names, eagerly
    from neatsoccer.control.genome_file import GenomeRecord, load_genome_file, save_genome_file
    from neatsoccer.control.neat_controller import NetworkController
    from neatsoccer.control.protocol import Controller, Observation
    from neatsoccer.control.resolve import resolve_controller
    from neatsoccer.evaluation.benchmark import DEFAULT_CONDITIONS, Condition, evaluate
    from neatsoccer.evaluation.compare import compare
    from neatsoccer.evolution.experiment import Experiment, load_experiment
    from neatsoccer.evolution.loop import Coevolution
    from neatsoccer.fitness.module import FitnessModule, FitnessResult
    from neatsoccer.fitness.registry import make_fitness
    from neatsoccer.fitness.trace import Trace
    from neatsoccer.kernels import status as kernel_status
    from neatsoccer.sim.trial import TrialOptions, run_trial
    from neatsoccer.vision.camera import Camera, CameraRig
    from neatsoccer.vision.spec import CameraSpec
    from neatsoccer.world.check import check_world
    from neatsoccer.world.loading import list_worlds, load_world
    from neatsoccer.world.spec import WorldSpec
    from neatsoccer.world.state import Action, Event, WorldView
    from neatsoccer.world.world import World
