"""The composite modules' incremental twin gives the value rescoring gives, every tick, bit for
bit, with every term weighted; elsewhere the rewards rescore."""

import math

import numpy as np
import pytest

from neatsoccer.control.resolve import resolve_controller
from neatsoccer.fitness.composite import DEFENDER_WEIGHTS, PLAYER_WEIGHTS
from neatsoccer.fitness.registry import make_fitness
from neatsoccer.kernels import default_kernels, numba_imports
from neatsoccer.learn.composite_ticks import CompiledCounts, CompositeCounts, composite_counts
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


def _twins(fitness, path, episode):
    return {agent: path(one, episode.trial, agent) for agent, one in fitness.items()}


@pytest.mark.skipif(not numba_imports(), reason="numba is not installed")
@pytest.mark.parametrize("weights", ["all", "default", "overflowing"])
def test_the_compiled_counts_give_the_python_floats_every_tick(weights):
    # several episodes, goals for and against among them, each tick's value both ways (a
    # weight of 1e308 makes a term infinite, which the Python path sums)
    spec = load_world("phase2_wall_v1")
    chosen = {"all": (ALL_PLAYER, ALL_DEFENDER), "default": (None, None),
              "overflowing": ({"ball_middle": 1e308}, {"goal_in_sight": 1e308})}[weights]
    fitness = {"player": make_fitness("player_composite", weights=chosen[0]),
               "defender": make_fitness("defender_composite", weights=chosen[1])}
    episode = Episode(spec, fitness={a: "goal_only" for a in fitness}, ticks=200)
    python = _twins(fitness, CompositeCounts, episode)
    compiled = _twins(fitness, CompiledCounts, episode)
    scripts = ({"player": "striker", "defender": "chase"},
               {"player": "chase", "defender": "striker"},
               {"player": "striker", "defender": "stop"})
    goals = ticks = infinite = 0
    for seed in range(9):
        acting = {a: resolve_controller(s, spec, a) for a, s in scripts[seed % 3].items()}
        streams = trial_streams(seed, spec.robot_names)
        episode.reset(seed)
        for twin in (*python.values(), *compiled.values()):
            twin.reset()
        for agent, controller in acting.items():
            controller.reset(streams[agent])
        while not episode.trial.over:
            episode.step({a: c.act(episode.trial.observation(a)) for a, c in acting.items()})
            ticks += 1
            for agent in fitness:
                reference, twin = python[agent].update(), compiled[agent].update()
                assert twin == reference or (math.isnan(twin) and math.isnan(reference)), (
                    seed, agent, episode.trial.tick)
                assert math.copysign(1.0, twin) == math.copysign(1.0, reference)
                infinite += math.isinf(reference)
        goals += episode.trial.goal
    assert goals >= 2 and ticks > 1000
    assert (infinite > 0) == (weights == "overflowing")


@pytest.mark.skipif(not numba_imports(), reason="numba is not installed")
def test_the_compiled_fsum_is_pythons():
    from neatsoccer.learn.compiled import fsum

    rng = np.random.default_rng(0)
    cases = [[], [0.0], [-0.0], [1e-16, 1.0, 1e16], [1e308, 1e308, -1e308], [0.1] * 10,
             [2.0 ** 53, 1.0, -(2.0 ** 53)], [1.0, 1e100, 1.0, -1e100]]
    cases += [list(rng.normal(size=16) * 10.0 ** rng.integers(-20, 20, size=16))
              for _ in range(300)]
    cases += [list(rng.integers(-250, 250, size=14) * rng.choice([0.1, 1 / 3, 6.0, 1e-3],
                                                                 size=14))
              for _ in range(300)]
    for values in cases:
        found = fsum(np.array(values, dtype=float))
        try:
            expected = math.fsum(values)
        except OverflowError:
            assert math.isnan(found), values  # the Python path then raises
            continue
        assert found == expected and math.copysign(1, found + 0.0) == \
            math.copysign(1, expected + 0.0), values


def test_the_kernels_choose_the_counting_path():
    spec = load_world("phase2_wall_v1")
    episode = Episode(spec, ticks=5)
    fitness = episode.rewards.fitness["player"]
    assert type(composite_counts(fitness, episode.trial, "player", "numpy")) is CompositeCounts
    if numba_imports():
        assert type(composite_counts(fitness, episode.trial, "player", "numba")) is \
            CompiledCounts


@pytest.mark.skipif(default_kernels() != "numba", reason="the numba kernels are off")
@pytest.mark.parametrize("encoder", ["blobs", "blobs_edges"])
def test_the_one_call_a_tick_gives_the_python_rewards_and_observations(encoder):
    # the episode's own path (AgentTicks: counts and observation in one compiled call)
    # against the Python twin and the row encoder, tick by tick, goals included
    from neatsoccer.learn.fast_blobs import rows_encoder

    spec = load_world("phase2_wall_v1")
    fitness = {"player": make_fitness("player_composite", weights=ALL_PLAYER),
               "defender": make_fitness("defender_composite", weights=ALL_DEFENDER)}
    episode = Episode(spec, fitness=fitness, encoder=encoder, ticks=200)
    assert episode._agent_ticks is not None
    python = _twins(fitness, CompositeCounts, episode)
    encoders = {a: rows_encoder(e, episode.trial.colours) for a, e in episode.encoders.items()}
    goals = 0
    for seed, scripts in enumerate(({"player": "striker", "defender": "chase"},
                                    {"player": "chase", "defender": "striker"},
                                    {"player": "striker", "defender": "stop"},
                                    {"player": "striker", "defender": "chase"})):
        acting = {a: resolve_controller(s, spec, a) for a, s in scripts.items()}
        streams = trial_streams(seed, spec.robot_names)
        episode.reset(seed)
        for twin in python.values():
            twin.reset()
        for agent, controller in acting.items():
            controller.reset(streams[agent])
        total = dict.fromkeys(fitness, 0.0)
        while not episode.trial.over:
            observations, rewards, _, _ = episode.step(
                {a: c.act(episode.trial.observation(a)) for a, c in acting.items()})
            for agent in fitness:
                assert episode.rewards.value[agent] == python[agent].update()
                seen = np.array(encoders[agent](episode.trial.observation(agent)),
                                dtype=np.float32)
                assert observations[agent].tobytes() == seen.tobytes()
                total[agent] += rewards[agent]
        trace = episode.trial.trace()
        for agent, one in fitness.items():
            assert episode.rewards.value[agent] == one.evaluate(trace, agent).primary
            assert total[agent] == pytest.approx(episode.rewards.value[agent], abs=1e-9)
        goals += episode.trial.goal
    assert goals >= 1
