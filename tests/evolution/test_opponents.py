"""Fixed opponents (``[opponents.defender]``): a script or a saved genome in a role not evolved."""

import json
import re
from pathlib import Path

from test_evolve import evolve, stats_of

from neatsoccer.cli import main

SHIPPED_DEFENDER = Path(__file__).resolve().parents[1] / "data" / "genomes" / \
    "phase2-seed1-defender.json"


def player_only(writer, folder: Path, opponent: str, **kwargs) -> Path:
    """The tiny phase-2 experiment, in ``folder``, with the defender not evolved but
    ``opponent``."""
    exp = writer(folder, **kwargs)
    text, removed = re.subn(r"\n\[roles\.defender\]\n(?:[a-z_]+ = .*\n)+", "\n", exp.read_text())
    assert removed == 1
    exp.write_text(text + f"\n[opponents.defender]\n{opponent}\n")
    return exp


def test_a_scripted_defender_opposes_the_evolved_players(experiment_writer, tmp_path):
    runs = {}
    for name in ("chase", "stop"):
        exp = player_only(experiment_writer, tmp_path / f"exp-{name}", f'controller = "{name}"')
        assert evolve(exp, "--run-dir", tmp_path / name) == 0
        runs[name] = stats_of(tmp_path / name)
        assert list(runs[name][0]["roles"]) == ["player"]
        assert runs[name][0]["evaluations"] == 6 * 2
    assert runs["chase"] != runs["stop"]


def test_a_saved_defender_is_kept_in_the_run_and_resumes(experiment_writer, tmp_path):
    exp = player_only(experiment_writer, tmp_path / "exp",
                      f'controller = "{SHIPPED_DEFENDER}"\nact_every = 4', generations=2)
    assert evolve(exp, "--run-dir", tmp_path / "straight") == 0
    config = json.loads((tmp_path / "straight" / "experiment.json").read_text())
    assert config["opponents"] == {"defender": {"controller": "opponent_defender.json",
                                                "act_every": 4}}
    assert (tmp_path / "straight" / "opponent_defender.json").read_bytes() == \
        SHIPPED_DEFENDER.read_bytes()
    assert evolve(exp, "--run-dir", tmp_path / "split", "--generations", "1") == 0
    assert main(["resume", str(tmp_path / "split"), "--generations", "2", "--quiet"]) == 0
    assert stats_of(tmp_path / "split") == stats_of(tmp_path / "straight")
    every_tick = player_only(experiment_writer, tmp_path / "exp-every",
                             f'controller = "{SHIPPED_DEFENDER}"', generations=2)
    assert evolve(every_tick, "--run-dir", tmp_path / "every") == 0
    assert stats_of(tmp_path / "every") != stats_of(tmp_path / "straight")


def test_bad_opponents_are_one_line_and_exit_2(experiment_writer, tmp_path, capsys):
    cases = [
        (player_only(experiment_writer, tmp_path / "a", 'controller = "nope"'),
         "opponents.defender.controller = 'nope': not a controller for the defender"),
        (player_only(experiment_writer, tmp_path / "b", 'controller = "missing.json"'),
         "opponents.defender.controller = 'missing.json'"),
        (player_only(experiment_writer, tmp_path / "c", 'controller = "chase"\nact_every = 0'),
         "act_every = 0: must be >= 1"),
    ]
    evolved = experiment_writer(tmp_path / "d")
    evolved.write_text(evolved.read_text() + '\n[opponents.defender]\ncontroller = "chase"\n')
    cases.append((evolved, "opponents.defender = 'defender': an opponent is for a role not "
                           "evolved here"))
    phase1 = experiment_writer(tmp_path / "e", phase=1)
    phase1.write_text(phase1.read_text() + '\n[opponents.defender]\ncontroller = "chase"\n')
    cases.append((phase1, "no world of the experiment has a defender robot"))
    for exp, expected in cases:
        assert evolve(exp, "--run-dir", tmp_path / "run") == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], (expected, lines)
    assert not (tmp_path / "run").exists()
