"""The default experiment's defender fitness pays for defending: a defender that stands
still is not what it rewards."""

import numpy as np
import pytest

from neatsoccer.control.goalie import Goalie
from neatsoccer.control.protocol import Stop
from neatsoccer.control.scripted import Chaser, Striker
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.fitness.registry import fitness_from_config
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import CameraRig
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world

SCENARIOS = 16


def defender_fitness(defender, fitness, seeds):
    spec = load_world("phase2_wall_v1")
    robots = {r.role: r.name for r in spec.robots}
    found = []
    for seed in seeds:
        controllers = {robots["player"]: Striker(), robots["goalie"]: Goalie("active"),
                       robots["defender"]: defender}
        trace = run_trial(spec, (99, seed), controllers,
                          CameraRig(CameraSpec(), [robots["player"], robots["defender"]]),
                          TrialOptions(ticks=250, stop_on_goal=True))
        found.append(fitness.evaluate(trace, robots["defender"]).primary)
    return np.array(found)


@pytest.fixture(scope="module")
def default_fitness():
    experiment = load_experiment("phase2")
    return fitness_from_config(experiment.fitness["defender"].to_config(), None, "defender")


def test_a_defender_that_chases_the_ball_beats_one_that_stands_still(default_fitness):
    seeds = range(SCENARIOS)
    still = defender_fitness(Stop(), default_fitness, seeds)
    chasing = defender_fitness(Chaser(), default_fitness, seeds)
    # The striker scores in most trials against a defender that stands still and in few
    # against the chaser; each goal conceded costs far more than any per-tick term pays.
    assert chasing.mean() > still.mean() + 500
    assert (chasing > still).sum() > SCENARIOS // 2
