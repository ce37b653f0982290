"""A demonstration trial: seeded random play in a world, summarised as lines of text."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from neatsoccer.world.check import random_actions
from neatsoccer.world.loading import load_world
from neatsoccer.world.world import World


def run_demo(world: str | Path, seed: int = 1, ticks: int = 250) -> list[str]:
    """Play ``ticks`` control ticks of random wheel commands and kicks; stop at a goal."""
    spec = load_world(world)
    rng = np.random.default_rng(seed)
    sim = World.from_rng(spec, rng)
    lines = [f"world {spec.id}, seed {seed}: " + ", ".join(
        f"{name} at ({x:.2f}, {y:.2f})" for name, (x, y, _) in sim.scenario.robots.items())]
    counts: Counter[str] = Counter()
    for _ in range(ticks):
        events = sim.step(random_actions(sim, rng))
        for event in events:
            counts[event.kind] += 1
            if event.kind in ("goal", "touch") or (event.kind == "kick" and event.hit):
                detail = f"goal in the {event.goal} goal, last touch {event.robot}" \
                    if event.kind == "goal" else f"{event.kind} by {event.robot}"
                lines.append(f"  t={sim.time - spec.physics.control_dt:5.1f} s  {detail}")
        if any(e.kind == "goal" for e in events):
            break
    ball = sim.view().ball
    tally = ", ".join(f"{kind} {count}" for kind, count in sorted(counts.items()))
    lines.append(f"after {sim.tick} ticks ({sim.time:.1f} s): ball at "
                 f"({ball.x:.2f}, {ball.y:.2f}); {tally}")
    return lines
