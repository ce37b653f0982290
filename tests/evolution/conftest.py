import re
from pathlib import Path

import pytest

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def write_tiny_experiment(folder: Path, pop_size: int = 6, generations: int = 2, ticks: int = 20,
                          extra: str = "", phase: int = 2, backend: str = "serial") -> Path:
    """A tiny copy of the default experiment: population 6, 2 generations, 20 ticks."""
    folder.mkdir(parents=True, exist_ok=True)
    for role in ("player", "defender"):
        text = (CONFIGS / f"neat_{role}.ini").read_text()
        text = re.sub(r"(?m)^pop_size\s*=.*$", f"pop_size = {pop_size}", text)
        (folder / f"neat_{role}.ini").write_text(text)
    defender = "" if phase == 1 else """
[roles.defender]
neat_config = "neat_defender.ini"
kick = false
act_every = 4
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
