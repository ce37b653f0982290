"""Worlds mixed within a generation (``more_worlds``): phase-1 and phase-2 trials in one run."""

import json

from test_evolve import champions_of, evolve, stats_of

from neatsoccer.cli import main
from neatsoccer.evolution.evaluate import MatchWorker
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.evolution.loop import Coevolution
from neatsoccer.evolution.matches import plan_matches

MIX = 'more_worlds = ["phase1_static_v1"]\n'


def mixed(tiny_experiment, **kwargs):
    exp = tiny_experiment(**kwargs)
    exp.write_text(exp.read_text().replace("ticks = 20\n", "ticks = 20\n" + MIX, 1))
    assert MIX in exp.read_text()
    return exp


def test_odd_trials_play_in_the_phase1_world_without_the_defender(tiny_experiment, tmp_path):
    run = Coevolution.start(load_experiment(mixed(tiny_experiment)), tmp_path / "run")
    worker = MatchWorker(run.context())
    players, defenders = run._entrants("player"), run._entrants("defender")
    jobs = plan_matches("rotation", 0, 5, 2, players[:1], defenders, {}, {})
    both, alone = (worker.play(job) for job in jobs)
    assert (jobs[0].trial, jobs[1].trial) == (0, 1)
    assert sorted(both.fitness) == sorted(both.goals) == ["defender", "player"]
    assert sorted(alone.fitness) == sorted(alone.goals) == ["player"]
    assert alone.ticks == both.ticks == 20
    # A match that scores only the defender is not played in a world without it.
    defender_only = plan_matches("champion", 0, 5, 2, players[:1], defenders[:1], {}, {})[-1]
    assert defender_only.score == ("defender",) and defender_only.trial == 1
    skipped = worker.play(defender_only)
    assert (skipped.fitness, skipped.goals, skipped.ticks) == ({}, {}, 0)
    config = json.loads((tmp_path / "run" / "experiment.json").read_text())
    assert config["world"] == "phase2_v1.toml"
    assert config["more_worlds"] == ["phase1_static_v1.toml"]
    assert (tmp_path / "run" / "phase1_static_v1.toml").is_file()


def test_a_mixed_run_reproduces_on_any_backend_and_after_resume(tiny_experiment, tmp_path):
    exp = mixed(tiny_experiment, generations=2)
    assert evolve(exp, "--run-dir", tmp_path / "serial") == 0
    assert evolve(exp, "--run-dir", tmp_path / "process", "--backend", "process",
                  "--workers", "2") == 0
    assert evolve(exp, "--run-dir", tmp_path / "split", "--generations", "1") == 0
    assert main(["resume", str(tmp_path / "split"), "--generations", "2", "--quiet"]) == 0
    reference = stats_of(tmp_path / "serial")
    assert stats_of(tmp_path / "process") == reference == stats_of(tmp_path / "split")
    assert champions_of(tmp_path / "process") == champions_of(tmp_path / "serial")
    # The second world matters: the same run without it differs.
    assert evolve(tiny_experiment(generations=2), "--run-dir", tmp_path / "one") == 0
    assert stats_of(tmp_path / "one") != reference


def test_rejudging_in_mixed_worlds(tiny_experiment, tmp_path):
    exp = mixed(tiny_experiment, generations=1)
    exp.write_text(exp.read_text() + "\n[champion]\ncandidates = 2\ntrials = 3\n")
    assert evolve(exp, "--run-dir", tmp_path / "run") == 0
    roles = stats_of(tmp_path / "run")[0]["roles"]
    assert roles["player"]["champion"]["rejudged"]["matches"] == 3
    assert roles["defender"]["champion"]["rejudged"]["matches"] == 2  # trials 0 and 2


def test_bad_more_worlds_are_one_line_and_exit_2(tiny_experiment, tmp_path, capsys):
    exp = tiny_experiment()
    text = exp.read_text()
    for mix, expected in (('more_worlds = ["nope"]', "more_worlds[0] = 'nope': cannot load"),
                          ('more_worlds = ["phase1_static_v1", "phase2_v1"]',
                           "more worlds than trials (2)")):
        exp.write_text(text.replace("ticks = 20\n", f"ticks = 20\n{mix}\n", 1))
        assert evolve(exp, "--run-dir", tmp_path / "run") == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], lines
    assert not (tmp_path / "run").exists()


def test_matches_nobody_plays_are_not_counted(tiny_experiment, tmp_path, capsys):
    exp = mixed(tiny_experiment, generations=1)
    exp.write_text(exp.read_text() + '\n[pairing]\nscheme = "champion"\n')
    assert main(["evolve", str(exp), "--run-dir", str(tmp_path / "run")]) == 0
    assert "world phase2_v1+phase1_static_v1" in capsys.readouterr().err
    line = stats_of(tmp_path / "run")[0]
    # 6 players x 2 trials, and 6 defenders x 2 trials of which only trial 0 has a defender.
    assert line["evaluations"] == 6 * 2 + 6
