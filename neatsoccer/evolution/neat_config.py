"""A neat-python ``Config`` read from an INI: one place, below the experiment and the
population that both need it."""

from __future__ import annotations

from pathlib import Path
from typing import Any


def load_neat_config(path: Path) -> Any:
    """A fresh neat ``Config`` from an INI. Each population gets its own (the innovation
    tracker lives on it, so two populations must never share one)."""
    import neat

    return neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                       neat.DefaultStagnation, str(path))
