import pytest

from neatsoccer.world.loading import load_world


@pytest.fixture(scope="session")
def phase2():
    return load_world("phase2_v1")


@pytest.fixture(scope="session")
def phase1():
    return load_world("phase1_static_v1")


CONFIGS = __import__("pathlib").Path(__file__).resolve().parents[1] / "configs"


def _neat_config(name="neat_player.ini", feed_forward=True):
    import neat

    config = neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                         neat.DefaultStagnation, str(CONFIGS / name))
    config.genome_config.feed_forward = feed_forward
    config.genome_config.innovation_tracker = neat.innovation.InnovationTracker()
    return config


def _grown_genomes(config, count, mutations, seed):
    """Genomes grown by many structural and weight mutations (hidden nodes, disabled links,
    recurrent links when feed_forward is off)."""
    import random

    import neat

    random.seed(seed)
    genomes = []
    for key in range(count):
        genome = neat.DefaultGenome(key)
        genome.configure_new(config.genome_config)
        for _ in range(mutations):
            genome.mutate(config.genome_config)
        genomes.append(genome)
    return genomes


@pytest.fixture
def neat_config():
    """A fresh neat Config for a NEAT INI in configs/ (its own innovation tracker)."""
    return _neat_config


@pytest.fixture
def grown_genomes():
    return _grown_genomes
