"""Does an experiment's fitness rank controllers the way their goals do?

    .venv/bin/python benchmarks/fitness_alignment.py EXPERIMENT CONTROLLER [CONTROLLER ...]
        [--trials 20] [--seed 0] [--goalie static track active]

Each controller (a genome file, ``chase``, or ``package.module:Class``) plays ``--trials``
training-style trials per goalie mode as the experiment's player (its world, camera, ticks and
noise; no defender), and each trial is scored by the experiment's player fitness. Prints JSON:
per controller and goalie mode, the mean fitness per trial, the mean of every term, and the
goals scored. A fitness that gives a controller which scores less a higher mean is selecting
for something other than goals: that is how Fig. 3's ball-progress loophole shows up
(``README.md``, Fitness modules).

The scenario seeds are (ALIGNMENT, ``--seed``, mode index, trial), with a first word of their
own: neither training seeds nor the held-out ones of ``neatsoccer evaluate``.
"""

from __future__ import annotations

import argparse
import json
import math

from neatsoccer.control.goalie import GOALIE_MODES
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.evaluation.benchmark import HELD_OUT
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.fitness.goals import goal_record
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import CameraRig

ALIGNMENT = HELD_OUT + 1
"""First entropy word of this benchmark's scenario seeds (training seeds are below 2**32)."""


def alignment(experiment_path: str, controller: str, modes: list[str], trials: int,
              seed: int) -> dict:
    experiment = load_experiment(experiment_path)
    spec, config = experiment.world, experiment.config
    fitness = experiment.fitness["player"]
    player = next(r.name for r in spec.robots if r.role == "player")
    goalies = [r.name for r in spec.robots if r.role == "goalie"]
    if not goalies:
        raise SystemExit(f"{experiment_path}: world {spec.id} has no goalie to play against")
    goalie = goalies[0]
    rig = CameraRig(config.camera, [player])
    options = TrialOptions(ticks=config.ticks, stop_on_goal=config.stop_on_goal,
                           act_every={player: config.roles["player"].act_every})
    out = {}
    for index, mode in enumerate(modes):
        controllers = {player: resolve_controller(controller, spec, player, "CONTROLLER"),
                       goalie: resolve_controller(f"goalie:{mode}", spec, goalie, "--goalie")}
        primaries, terms, goals = [], {}, 0
        for trial in range(trials):
            trace = run_trial(spec, (ALIGNMENT, seed, index, trial), controllers, rig, options)
            result = fitness.evaluate(trace, player)
            primaries.append(result.primary)
            for name, value in result.terms.items():
                terms[name] = terms.get(name, 0.0) + value / trials
            goals += goal_record(trace, player).goals_for
        out[mode] = {"mean_fitness": round(math.fsum(primaries) / trials, 3),
                     "goals": goals, "trials": trials,
                     "mean_terms": {k: round(v, 3) for k, v in terms.items()}}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("experiment")
    parser.add_argument("controllers", nargs="+")
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--goalie", nargs="+", choices=GOALIE_MODES, default=list(GOALIE_MODES))
    args = parser.parse_args()
    if args.trials < 1:
        parser.error(f"--trials {args.trials}: must be >= 1")
    report = {"benchmark": "fitness_alignment", "experiment": args.experiment,
              "trials": args.trials, "seed": args.seed,
              "controllers": {name: alignment(args.experiment, name, args.goalie, args.trials,
                                              args.seed)
                              for name in args.controllers}}
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
