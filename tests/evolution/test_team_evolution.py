"""Homogeneous teams: an evolved role's genome plays every robot of that role in the world
(team_2v2_wall_v1: both field robots of the left team are ``player``s), its fitness the mean
of its robots', its goals its team's."""

import re
from pathlib import Path

import pytest
from test_evolve import champions_of, evolve, stats_of

from neatsoccer.cli import main
from neatsoccer.control.encoders import make_encoder
from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.control.neat_controller import NetworkController
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.evolution.evaluate import MatchWorker
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.evolution.loop import Coevolution
from neatsoccer.evolution.matches import plan_condition_matches
from neatsoccer.fitness.goals import goal_record
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import CameraRig

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def team_experiment(folder, conditions, defender=True, pop_size=4, generations=2):
    folder.mkdir(parents=True, exist_ok=True)
    for role in ("player", "defender"):
        text = (CONFIGS / f"neat_{role}.ini").read_text()
        (folder / f"neat_{role}.ini").write_text(
            re.sub(r"(?m)^pop_size\s*=.*$", f"pop_size = {pop_size}", text))
    roles = '[roles.player]\nneat_config = "neat_player.ini"\n'
    if defender:
        roles += '[roles.defender]\nneat_config = "neat_defender.ini"\nkick = false\n'
    path = folder / "team.toml"
    path.write_text(f"""
name = "team"
world = "team_2v2_wall_v1"
seed = 3
generations = {generations}
trials = {len(conditions)}
ticks = 25
{roles}
{"".join(f"[[conditions]]{chr(10)}{c}{chr(10)}trials = 1{chr(10)}" for c in conditions)}
[backend]
kind = "serial"
""")
    return path


SCRIPTED = ['defender = "field:team"', 'defender = "stop"']
BOTH = ['', 'defender = "field:team"', 'player = "chase"']


def test_the_genome_plays_both_robots_and_scores_the_team_mean(tmp_path):
    run = Coevolution.start(load_experiment(team_experiment(tmp_path / "exp", SCRIPTED,
                                                            defender=False)), tmp_path / "run")
    assert run.robots == {"player": "player"}
    context = run.context()
    worker = MatchWorker(context)
    players = run._entrants("player")
    jobs = plan_condition_matches(run.experiment.conditions, 0, 3, players, [], {}, {})
    job = next(j for j in jobs if j.condition == 0 and j.player is players[0])
    assert job.scripted == (("defender", "field:team", 1),)
    result = worker.play(job)
    # The same trial by hand: the network in both player robots, field:team in both defenders.
    spec, setup = context.world, context.roles["player"]
    controllers = {
        robot: NetworkController(players[0].network.compile(),
                                 make_encoder(setup.encoder, spec, robot), setup.outputs)
        for robot in ("player", "player2")}
    for robot in ("defender", "defender2"):
        controllers[robot] = resolve_controller("field:team", spec, robot, "test")
    trace = run_trial(spec, job.seed, controllers,
                      CameraRig(context.camera, ("player", "player2", "defender", "defender2")),
                      TrialOptions(ticks=25, stop_on_goal=context.stop_on_goal,
                                   act_every={r: 1 for r in controllers}))
    fitness = worker.fitness["player"]
    each = [fitness.evaluate(trace, robot) for robot in ("player", "player2")]
    assert each[0].primary != each[1].primary  # two robots, two different trials' worth
    primary, terms = result.fitness["player"]
    assert primary == pytest.approx((each[0].primary + each[1].primary) / 2, abs=1e-9)
    assert set(terms) == set(each[0].terms)
    for name, value in terms.items():
        assert value == pytest.approx((each[0].terms[name] + each[1].terms[name]) / 2, abs=1e-9)
    record = goal_record(trace, "player")
    assert result.goals["player"] == (record.goals_for, record.goals_against,
                                      record.first_goal_tick)
    assert record == goal_record(trace, "player2")  # a goal by either is the team's


def test_team_runs_reproduce_on_any_backend_and_after_resume(tmp_path):
    exp = team_experiment(tmp_path / "exp", BOTH)
    assert evolve(exp, "--run-dir", tmp_path / "serial") == 0
    assert evolve(exp, "--run-dir", tmp_path / "process", "--backend", "process",
                  "--workers", "2") == 0
    assert evolve(exp, "--run-dir", tmp_path / "split", "--generations", "1") == 0
    assert main(["resume", str(tmp_path / "split"), "--generations", "2", "--quiet"]) == 0
    reference = stats_of(tmp_path / "serial")
    assert [line["generation"] for line in reference] == [0, 1]
    assert stats_of(tmp_path / "process") == reference == stats_of(tmp_path / "split")
    assert champions_of(tmp_path / "process") == champions_of(tmp_path / "serial") \
        == champions_of(tmp_path / "split")
    assert set(champions_of(tmp_path / "serial")) == {"player", "defender"}


def test_an_exported_team_champion_plays_every_robot_of_its_role(tmp_path, capsys):
    exp = team_experiment(tmp_path / "exp", SCRIPTED, defender=False, generations=1)
    assert evolve(exp, "--run-dir", tmp_path / "run", "--export", "--export-dir",
                  tmp_path / "g") == 0
    path = tmp_path / "g" / "team-seed3-player.json"
    record = load_genome_file(path)
    assert (record.role, record.robot, record.world) == ("player", "player",
                                                         "team_2v2_wall_v1")
    capsys.readouterr()
    assert main(["trial", "team_2v2_wall_v1", "--player", str(path), "--defender",
                 "field:team", "--ticks", "20"]) == 0
    out = capsys.readouterr().out
    assert (f"player = {path.name}, player2 = {path.name}, defender = field:team, "
            "defender2 = field:team") in out


def test_a_bad_opponent_team_names_the_file_the_key_and_the_value(tmp_path, capsys):
    exp = team_experiment(tmp_path / "exp", ['defender = "field:teem"'], defender=False)
    assert main(["evolve", str(exp), "--run-dir", str(tmp_path / "run"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(
        f"neatsoccer evolve: {exp}: conditions[0].defender = 'field:teem': "), err
