"""The composite modules' incremental twin gives the value rescoring gives, every tick, bit for
bit, with every term weighted; elsewhere the rewards rescore."""

import numpy as np
import pytest

from neatsoccer.control.resolve import resolve_controller
from neatsoccer.fitness.composite import DEFENDER_WEIGHTS, PLAYER_WEIGHTS
from neatsoccer.fitness.registry import make_fitness
from neatsoccer.learn.episode import Episode
from neatsoccer.sim.trial import trial_streams
from neatsoccer.world.loading import load_world

ALL_PLAYER = {name: 1.0 + i for i, name in enumerate(PLAYER_WEIGHTS)}
ALL_DEFENDER = {name: 1.0 + i for i, name in enumerate(DEFENDER_WEIGHTS)}
"""Every term weighted, each differently, so a wrong count shows in the value."""


@pytest.mark.parametrize("seed, scripts, kicks", [
    (9, {"player": "chase", "defender": "striker"}, True),  # the player's kicks hit the ball
    (1, {"player": "striker", "defender": "stop"}, True),   # a kick, then a goal for
    (0, {"player": "striker", "defender": "chase"}, False),  # a goal against the player
])
def test_the_twin_gives_the_rescored_value_every_tick(seed, scripts, kicks):
    spec = load_world("phase2_wall_v1")
    fitness = {"player": make_fitness("player_composite", weights=ALL_PLAYER),
               "defender": make_fitness("defender_composite", weights=ALL_DEFENDER)}
    episode = Episode(spec, fitness=fitness, ticks=150)
    assert all(c is not None for c in episode.rewards.counts.values())
    streams = trial_streams(seed, spec.robot_names)
    acting = {a: resolve_controller(s, spec, a) for a, s in scripts.items()}
    episode.reset(seed)
    for agent, controller in acting.items():
        controller.reset(streams[agent])
    changed = dict.fromkeys(fitness, 0)
    while not episode.trial.over:
        episode.step({a: c.act(episode.trial.observation(a)) for a, c in acting.items()})
        trace = episode.trial.trace()
        for agent, one in fitness.items():
            rescored = one.evaluate(trace, agent).primary
            assert episode.rewards.value[agent] == rescored, (agent, trace.ticks)
        changed = {a: changed[a] + (v != 0) for a, v in episode.rewards.value.items()}
    hits = [e for e in episode.trial.events if e.kind == "kick" and e.hit]
    goals = [e for e in episode.trial.events if e.kind == "goal"]
    assert bool(hits) == kicks and (kicks or goals)
    assert all(n > 0 for n in changed.values())


def test_other_modules_and_scaled_camera_terms_are_rescored():
    spec = load_world("phase2_wall_v1")
    scaled = make_fitness("player_composite", settings={"ball_view_proximity": 0.5})
    episode = Episode(spec, fitness={"player": scaled, "defender": "shaped"}, ticks=30)
    assert episode.rewards.counts == {"player": None, "defender": None}
    episode.reset(2)
    rng = np.random.default_rng(0)
    total = 0.0
    while not episode.trial.over:
        total += episode.step({a: rng.uniform(-1, 1, 3) for a in episode.agents})[1]["player"]
    assert total == pytest.approx(scaled.evaluate(episode.trial.trace(), "player").primary)


def test_default_weights_sum_to_the_trial_total_without_judging_kicks():
    # the default player module weighs no kick term, so a kick that hits builds no Trace;
    # the value is still the module's, bit for bit, and the rewards add up to it
    spec = load_world("phase2_wall_v1")
    episode = Episode(spec, ticks=150)
    twins = episode.rewards.counts
    assert not twins["player"]._judge_kicks
    scripts = {"player": "chase", "defender": "striker"}
    streams = trial_streams(9, spec.robot_names)
    acting = {a: resolve_controller(s, spec, a) for a, s in scripts.items()}
    episode.reset(9)
    for agent, controller in acting.items():
        controller.reset(streams[agent])
    totals = dict.fromkeys(acting, 0.0)
    while not episode.trial.over:
        rewards = episode.step({a: c.act(episode.trial.observation(a))
                                for a, c in acting.items()})[1]
        totals = {a: totals[a] + rewards[a] for a in totals}
    trace = episode.trial.trace()
    assert any(e.kind == "kick" and e.hit and e.robot == "player" for e in trace.events)
    for agent, module in (("player", "player_composite"), ("defender", "defender_composite")):
        value = make_fitness(module).evaluate(trace, agent).primary
        assert episode.rewards.value[agent] == value
        assert totals[agent] == pytest.approx(value, abs=1e-9)
