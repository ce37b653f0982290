"""One neat-python population, stepped one generation at a time by our loop.

neat-python's ``Population.run`` owns the whole loop and cannot interleave two populations, so
this class holds the same pieces (config, reproduction, species set, genomes) and performs
neat's steps itself, in neat's order. Two traps of neat-python 2.0.0 are handled here:

- neat draws from the global ``random`` module. Each step that draws (creating the first
  population, reproducing) runs inside :func:`neat_random`, which seeds ``random`` from a
  SeedSequence of (run seed, generation, role) and restores the caller's state afterwards, so
  results never depend on what else used ``random``, or on a process boundary.
- pickling a genome config or species set advances their id counters. :meth:`state` therefore
  reads the counters' next values without advancing them, and exports plain state (genomes,
  species, counters) rather than neat's objects; :meth:`restore` rebuilds fresh objects from the
  INI and puts the state back.
"""

from __future__ import annotations

import contextlib
import copy
import random
import re
from collections.abc import Iterator, Sequence
from itertools import count
from pathlib import Path
from typing import Any

import numpy as np

from neatsoccer.errors import SpecError
from neatsoccer.evolution.neat_config import load_neat_config

ROLE_STREAM = {"player": 1, "defender": 2}


@contextlib.contextmanager
def neat_random(entropy: Sequence[int]) -> Iterator[None]:
    """Seed the global ``random`` (which neat-python draws from) for one step, then restore it."""
    saved = random.getstate()
    seed = int(np.random.SeedSequence([int(e) for e in entropy]).generate_state(2, np.uint64)[0])
    random.seed(seed)
    try:
        yield
    finally:
        random.setstate(saved)


def _next_value(counter: Any) -> int | None:
    """The value ``next(counter)`` would return, without advancing an ``itertools.count``."""
    if counter is None:
        return None
    match = re.fullmatch(r"count\((-?\d+)\)", repr(counter))
    if match is None:
        raise TypeError(f"cannot read counter {counter!r}")
    return int(match.group(1))


SEED_STREAM = (0, 0, 0, 3)
"""The entropy of the mutations that make a population from one genome
(:meth:`RolePopulation.seed_from`): purpose 3, beside creation (0) and reproduction (1)."""


def genome_from_genes(config: Any, genes: dict[str, Any], key: int) -> Any:
    """A neat-python genome rebuilt from :func:`~neatsoccer.control.genome_file.genome_genes`'
    plain data, every gene attribute and innovation number as saved."""
    genome_config = config.genome_config
    genome = config.genome_type(key)
    for saved in genes["nodes"]:
        node = genome_config.node_gene_type(int(saved["key"]))
        for attribute in node._gene_attributes:
            setattr(node, attribute.name, saved[attribute.name])
        genome.nodes[node.key] = node
    for saved in genes["connections"]:
        link = tuple(int(k) for k in saved["key"])
        connection = genome_config.connection_gene_type(link,
                                                        innovation=int(saved["innovation"]))
        for attribute in connection._gene_attributes:
            setattr(connection, attribute.name, saved[attribute.name])
        genome.connections[link] = connection
    return genome


class RolePopulation:
    """A NEAT population for one role (``player`` or ``defender``)."""

    def __init__(self, role: str, ini: Path) -> None:
        import neat

        self.role = role
        self.ini = Path(ini)
        self.config = load_neat_config(self.ini)
        self.reporters = neat.reporting.ReporterSet()
        stagnation = self.config.stagnation_type(self.config.stagnation_config, self.reporters)
        self.reproduction = self.config.reproduction_type(self.config.reproduction_config,
                                                          self.reporters, stagnation)
        self.species = self.config.species_set_type(self.config.species_set_config,
                                                    self.reporters)
        self.genomes: dict[int, Any] = {}
        self.generation = 0

    def _entropy(self, seed: int, generation: int, purpose: int) -> list[int]:
        return [seed, generation, ROLE_STREAM[self.role], purpose]

    def create(self, seed: int) -> None:
        """The initial population and its species (generation 0)."""
        with neat_random(self._entropy(seed, 0, 0)):
            self.genomes = self.reproduction.create_new(
                self.config.genome_type, self.config.genome_config, self.config.pop_size)
            self.species.speciate(self.config, self.genomes, 0)
        self.generation = 0

    def seed_from(self, genes: dict[str, Any]) -> None:
        """Generation 0 from one genome's genes (a genome file's ``genome``): the genome itself
        as genome 1, and ``pop_size - 1`` copies of it, each mutated once as neat mutates a
        child, speciated. The node and innovation counters start above the genome's, so new
        structure never reuses its numbers. The draws come from a fixed stream
        (:data:`SEED_STREAM`), not the run seed: every run seed starts from the same
        population and they part at the first reproduction."""
        parent = genome_from_genes(self.config, genes, 1)
        genome_config = self.config.genome_config
        genome_config.node_indexer = count(max(parent.nodes) + 1)
        tracker = self.reproduction.innovation_tracker
        tracker.global_counter = max((c.innovation for c in parent.connections.values()),
                                     default=0)
        genome_config.innovation_tracker = tracker
        self.genomes = {}
        with neat_random(SEED_STREAM):
            for _ in range(self.config.pop_size):
                key = next(self.reproduction.genome_indexer)
                child = copy.deepcopy(parent)
                child.key = key
                if key != parent.key:
                    child.mutate(genome_config)
                self.genomes[key] = child
                self.reproduction.ancestors[key] = ()
            self.species.speciate(self.config, self.genomes, 0)
        self.generation = 0

    def adopt(self, state: dict[str, Any]) -> None:
        """Start from another run's population (see :mod:`neatsoccer.evolution.start`): its
        genomes, species and counters, at generation 0 of this run, with what belongs to its
        old task cleared: the genomes' fitness, and each species' fitness and history, whose
        stagnation clock restarts now."""
        self.restore(copy.deepcopy(state))
        self.generation = 0
        for genome in self.genomes.values():
            genome.fitness = None
        for species in self.species.species.values():
            species.created = species.last_improved = 0
            species.fitness = species.adjusted_fitness = None
            species.fitness_history = []

    def set_fitness(self, fitness: dict[int, float]) -> None:
        missing = [k for k in self.genomes if k not in fitness]
        if missing:
            raise RuntimeError(f"{self.role}: no fitness for genomes {missing[:5]}")
        for key, genome in self.genomes.items():
            genome.fitness = float(fitness[key])

    def ranked(self) -> list[Any]:
        """The genomes, fittest first (the lowest key first among equals, so ties are
        deterministic)."""
        return sorted(self.genomes.values(), key=lambda g: (-g.fitness, g.key))

    def reproduce(self, seed: int) -> None:
        """neat's step from an evaluated generation to the next: reproduce, handle extinction,
        speciate."""
        generation = self.generation
        with neat_random(self._entropy(seed, generation + 1, 1)):
            try:
                self.genomes = self.reproduction.reproduce(self.config, self.species,
                                                           self.config.pop_size, generation)
            except RuntimeError as exc:
                if "Cannot satisfy per-species minima" not in str(exc):
                    raise
                # neat-python 2.0 refuses to reproduce when there are more species than
                # pop_size can give min_species_size members each: a species-set setting.
                threshold = self.config.species_set_config.compatibility_threshold
                raise SpecError(self.ini, "DefaultSpeciesSet.compatibility_threshold",
                                threshold, f"too low: generation {generation} split the "
                                f"{self.role}s into {len(self.species.species)} species, more "
                                f"than pop_size {self.config.pop_size} can give "
                                "max(min_species_size, elitism) members each; raise it, or "
                                "raise pop_size, or lower min_species_size") from None
            if not self.species.species:
                if not self.config.reset_on_extinction:
                    raise RuntimeError(f"{self.role}: every species went extinct and "
                                       "reset_on_extinction is off")
                self.genomes = self.reproduction.create_new(
                    self.config.genome_type, self.config.genome_config, self.config.pop_size)
            self.species.speciate(self.config, self.genomes, generation)
        self.generation = generation + 1

    # -- checkpoint state -----------------------------------------------------------------

    def state(self) -> dict[str, Any]:
        """Everything needed to continue, as plain picklable data; advances no counter."""
        tracker = self.reproduction.innovation_tracker
        return {
            "role": self.role,
            "generation": self.generation,
            "genomes": self.genomes,
            "species": self.species.species,
            "genome_to_species": self.species.genome_to_species,
            "species_next": _next_value(self.species.indexer),
            "genome_next": _next_value(self.reproduction.genome_indexer),
            "node_next": _next_value(self.config.genome_config.node_indexer),
            "ancestors": self.reproduction.ancestors,
            "innovation_counter": tracker.global_counter,
        }

    def restore(self, state: dict[str, Any]) -> None:
        """Put :meth:`state` back into this (freshly built) population."""
        if state["role"] != self.role:
            raise ValueError(f"state is for {state['role']!r}, not {self.role!r}")
        self.generation = int(state["generation"])
        self.genomes = state["genomes"]
        self.species.species = state["species"]
        self.species.genome_to_species = state["genome_to_species"]
        self.species.indexer = count(state["species_next"])
        self.reproduction.genome_indexer = count(state["genome_next"])
        node_next = state["node_next"]
        self.config.genome_config.node_indexer = None if node_next is None else count(node_next)
        self.reproduction.ancestors = state["ancestors"]
        tracker = self.reproduction.innovation_tracker
        tracker.global_counter = int(state["innovation_counter"])
        tracker.generation_innovations.clear()
        self.config.genome_config.innovation_tracker = tracker
