"""The compiled phenotype equals neat-python's own activation, bit for bit."""

import random

import neat
import pytest

from neatsoccer.control.network import NetworkSpec


def random_inputs(rng, n, count):
    return [[rng.uniform(-2, 2) for _ in range(n)] for _ in range(count)]


def test_feed_forward_compiled_equals_neat(neat_config, grown_genomes):
    config = neat_config()
    rng = random.Random(5)
    hidden_seen = 0
    for genome in grown_genomes(config, 40, 30, seed=1):
        reference = neat.nn.FeedForwardNetwork.create(genome, config)
        spec = NetworkSpec.from_genome(genome, config.genome_config)
        hidden_seen += bool(spec.hidden)
        compiled = spec.compile()
        for inputs in random_inputs(rng, 7, 50):
            assert compiled.activate(inputs) == reference.activate(inputs)
    assert hidden_seen > 10  # the comparison covered networks with hidden nodes


def test_recurrent_compiled_equals_neat_over_a_sequence(neat_config, grown_genomes):
    config = neat_config(feed_forward=False)
    rng = random.Random(6)
    for genome in grown_genomes(config, 30, 30, seed=2):
        reference = neat.nn.RecurrentNetwork.create(genome, config)
        compiled = NetworkSpec.from_genome(genome, config.genome_config, recurrent=True).compile()
        sequence = random_inputs(rng, 7, 30)
        first = [compiled.activate(x) for x in sequence]
        assert first == [reference.activate(x) for x in sequence]
        compiled.reset()
        reference.reset()
        assert [compiled.activate(x) for x in sequence] == first


def test_json_round_trip_keeps_outputs(neat_config, grown_genomes):
    config = neat_config()
    genome = grown_genomes(config, 1, 40, seed=3)[0]
    spec = NetworkSpec.from_genome(genome, config.genome_config)
    again = NetworkSpec.from_json(spec.to_json())
    assert again == spec
    inputs = [0.3, -0.1, 0.0, 0.9, 0.0, 0.0, 1.0]
    assert again.compile().activate(inputs) == spec.compile().activate(inputs)


def test_wrong_input_count_and_bad_json(neat_config, grown_genomes):
    config = neat_config()
    compiled = NetworkSpec.from_genome(grown_genomes(config, 1, 5, 4)[0],
                                       config.genome_config).compile()
    with pytest.raises(RuntimeError, match="Expected 7 inputs, got 3"):
        compiled.activate([0.0, 0.0, 0.0])
    data = NetworkSpec.from_genome(grown_genomes(config, 1, 5, 4)[0],
                                   config.genome_config).to_json()
    data["nodes"][0]["activation"] = "warp"
    with pytest.raises(ValueError, match="unknown activation 'warp'"):
        NetworkSpec.from_json(data)


def test_infinite_and_nan_parameters_compile():
    from neatsoccer.control.network import NodeEval

    spec = NetworkSpec((-1, -2), (0, 1), (
        NodeEval(0, "tanh", "sum", float("inf"), 1.0, ((-1, float("-inf")),)),
        NodeEval(1, "tanh", "sum", 0.0, float("nan"), ((-2, 1.0),))))
    out = spec.compile().activate([0.5, 0.25])
    # inf - inf and nan * 0.25 are nan, which neat's clamp, min(60.0, z), turns into 60.0.
    assert out == [1.0, 1.0]
