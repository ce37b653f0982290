import re
from pathlib import Path

import pytest

from neatsoccer.world.loading import load_world


@pytest.fixture(scope="session")
def phase2():
    return load_world("phase2_v1")


@pytest.fixture(scope="session")
def phase1():
    return load_world("phase1_static_v1")


CONFIGS = Path(__file__).resolve().parents[1] / "configs"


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


def write_tiny_experiment(folder: Path, pop_size: int = 6, generations: int = 2, ticks: int = 20,
                          extra: str = "", phase: int = 2, backend: str = "serial",
                          recurrent: bool = False) -> Path:
    """A tiny copy of the default experiment: population 6, 2 generations, 20 ticks."""
    folder.mkdir(parents=True, exist_ok=True)
    for role in ("player", "defender"):
        text = (CONFIGS / f"neat_{role}.ini").read_text()
        text = re.sub(r"(?m)^pop_size\s*=.*$", f"pop_size = {pop_size}", text)
        if recurrent:
            text = re.sub(r"(?m)^feed_forward\s*=.*$", "feed_forward = False", text)
        (folder / f"neat_{role}.ini").write_text(text)
    defender = "" if phase == 1 else """
[roles.defender]
neat_config = "neat_defender.ini"
kick = false
act_every = 4
recurrent = """ + str(recurrent).lower() + """
"""
    world = "phase1_active_v1" if phase == 1 else "phase2_v1"
    path = folder / "tiny.toml"
    path.write_text(f"""
name = "tiny"
world = "{world}"
seed = 5
generations = {generations}
trials = 2
ticks = {ticks}

[roles.player]
neat_config = "neat_player.ini"
recurrent = {str(recurrent).lower()}
{defender}
[backend]
kind = "{backend}"
{extra}
""")
    return path


@pytest.fixture
def tiny_experiment(tmp_path):
    def make(**kwargs):
        return write_tiny_experiment(tmp_path / "exp", **kwargs)
    return make


@pytest.fixture(scope="session")
def experiment_writer():
    """write_tiny_experiment, for fixtures wider than a test."""
    return write_tiny_experiment
