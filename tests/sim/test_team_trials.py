"""Trials in team worlds: every robot recorded, goals credited to a team, the same bits twice
and on the compiled loop; the study's encoders find the other team's robots."""

from pathlib import Path

import numpy as np
import pytest

from neatsoccer.control.encoders import make_encoder, role_colour
from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.control.goalie import Goalie
from neatsoccer.control.lineup import build_lineup, lineup_names
from neatsoccer.errors import SpecError
from neatsoccer.fitness.registry import get_module
from neatsoccer.kernels import numba_imports
from neatsoccer.sim.report import trial_lines
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import CameraRig
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world

GENOMES = Path(__file__).resolve().parents[1] / "data" / "genomes"
FIELDS = ("poses", "ball", "actions", "breakbeam", "stalled")


def same_trace(first, second) -> None:
    for field in FIELDS:
        a, b = getattr(first, field), getattr(second, field)
        assert a.shape == b.shape and np.array_equal(a, b), field
    assert first.events == second.events
    assert first.blobs.keys() == second.blobs.keys()
    for name in first.blobs:
        assert np.array_equal(first.blobs[name], second.blobs[name]), name


@pytest.fixture(scope="module")
def two_a_side():
    return load_world("team_2v2_goalies_wall_v1")


def test_a_2v2_trial_records_every_robot_and_repeats_to_the_bit(two_a_side):
    spec = two_a_side
    cameras = CameraRig(CameraSpec(), ("player", "player2", "defender", "defender2"))
    options = TrialOptions(ticks=120, stop_on_goal=False)
    first = run_trial(spec, (4, 1), build_lineup(spec), cameras, options)
    second = run_trial(spec, (4, 1), build_lineup(spec), cameras, options)
    same_trace(first, second)
    assert first.robots == spec.robot_names and first.poses.shape == (121, 6, 3)
    assert set(first.blobs) == {"player", "player2", "defender", "defender2"}
    # Every robot moved (the goalies along their lines), so each column is its own robot.
    moved = np.abs(first.poses[-1, :, :2] - first.poses[0, :, :2]).sum(axis=1)
    assert (moved > 0.05).all(), moved
    assert first.team("left") == ("player", "player2", "goalie2")
    assert first.opponents("goalie") == ("player", "player2", "goalie2")
    other = run_trial(spec, (4, 2), build_lineup(spec), cameras, options)
    assert not np.array_equal(other.poses, first.poses)


def test_a_goal_names_the_team_it_counts_for(two_a_side):
    spec = load_world("team_2v2_wall_v1")
    # Team right stands still: team left's chasers score in the left goal.
    lineup = build_lineup(spec, by_robot=[("defender", "stop"), ("defender2", "stop")])
    trace = run_trial(spec, 1, lineup, CameraRig(CameraSpec(), spec.robot_names),
                      TrialOptions(ticks=250))
    goals = trace.events_of("goal")
    assert [(e.goal, e.scoring_team) for e in goals] == [("left", "left")]
    assert goals[0].robot in trace.team("left")
    assert trace.goals_by_team() == {"left": 1, "right": 0} and not trace.own_goals("right")
    assert "for team left" in trial_lines(trace)[-1]
    assert any("GOAL in the left goal" in line and "team left" in line
               for line in trial_lines(trace))
    # Fitness reads the goal from each robot's team's view.
    weights = {"goals_scored": 1.0, "goals_conceded": 1.0}
    for name, module, scored, conceded in (("player2", "player_composite", 1.0, 0.0),
                                           ("defender", "defender_composite", 0.0, -1.0)):
        terms = get_module(module)(trace, name, weights).terms
        assert (terms["goals_scored"], terms["goals_conceded"]) == (scored, conceded), name


def test_an_own_goal_is_credited_to_the_other_team():
    from neatsoccer.fitness.testing import TraceBuilder

    builder = TraceBuilder(robots=("player", "defender"),
                           attacks={"player": "left", "defender": "right"})
    trace = builder.goal("left", 3, robot="defender").build()
    assert trace.goals_by_team() == {"left": 1, "right": 0}
    assert [e.tick for e in trace.own_goals("right")] == [3]
    assert "team left, own goal" in trial_lines(trace)[-1]


def test_encoders_track_the_other_teams_robots_first(two_a_side):
    spec = two_a_side
    for name in ("player", "player2"):
        targets = dict(make_encoder("blobs", spec, name).targets)
        assert targets["defender"] == "grey" and targets["goalie"] == "yellow"
        assert targets["goal"] == "blue" and targets["own_goal"] == "purple"
    # The defender's "goalie" is its own team's, as in phase 2; its "player" the other's.
    assert role_colour(spec, "defender", "goalie") == "yellow"
    assert role_colour(spec, "defender2", "player") == "green"
    # Where the study's team has none, the other team's: team left's goalie has no defender
    # teammate, so its "defender" is team right's.
    assert role_colour(spec, "goalie2", "defender") == "grey"
    phase2 = load_world("phase2_wall_v1")
    assert role_colour(phase2, "defender", "goalie") == "yellow"
    assert role_colour(phase2, "goalie", "defender") == "grey"
    assert role_colour(load_world("team_2v2_wall_v1"), "player", "goalie") == "yellow"  # unseen
    assert role_colour(load_world("phase1_static_wall_v1"), "player", "defender") == "grey"
    # A phase-2 player genome plays either team-left player.
    genome = load_genome_file(GENOMES / "phase2-seed1-player.json")
    assert genome.controller(spec, "player2").encoder.input_names == \
        genome.controller(load_world("phase2_v1"), "player").encoder.input_names


def test_a_lineup_gives_every_robot_a_controller(two_a_side):
    spec = two_a_side
    names = lineup_names(spec, {"defender": "striker"}, [("defender2", "stop")])
    assert {n: c for n, (c, _) in names.items()} == {
        "player": "chase", "player2": "chase", "goalie2": "goalie", "defender": "striker",
        "defender2": "stop", "goalie": "goalie"}
    assert names["defender2"][1] == "--robot defender2"
    lineup = build_lineup(spec)
    assert isinstance(lineup["goalie2"], Goalie) and lineup["goalie2"].mode == "active"
    with pytest.raises(SpecError, match=r"--robot = 'keeper=stop': world "
                                        r"team_2v2_goalies_wall_v1 has no robot 'keeper'"):
        build_lineup(spec, by_robot=[("keeper", "stop")])
    with pytest.raises(SpecError, match="already given 'stop'"):
        build_lineup(spec, by_robot=[("player", "stop"), ("player", "chase")])


@pytest.mark.skipif(not numba_imports(), reason="numba is not installed")
@pytest.mark.parametrize("world_id", ["team_2v2_goalies_wall_v1", "team_3v3_wall_v1"])
def test_the_compiled_loop_plays_a_team_world_to_the_bit(monkeypatch, world_id):
    from neatsoccer.sim import compiled

    spec = load_world(world_id)
    player = load_genome_file(GENOMES / "phase2-seed1-player.json")
    defender = load_genome_file(GENOMES / "phase2-seed1-defender.json")
    field = [r.name for r in spec.robots if r.role != "goalie"]

    def controllers():
        made = {r.name: Goalie("active") for r in spec.robots if r.role == "goalie"}
        made.update({r.name: (player if r.role == "player" else defender).controller(
            spec, r.name) for r in spec.robots if r.role != "goalie"})
        return made

    planned = []
    original = compiled.plan_or_reason

    def counting(*args):
        result = original(*args)
        planned.append(isinstance(result, compiled.Plan))
        return result

    monkeypatch.setattr(compiled, "plan_or_reason", counting)
    options = TrialOptions(ticks=150, stop_on_goal=False)
    seeds = [(9, trial) for trial in range(3)]
    fast = [run_trial(spec, seed, controllers(), CameraRig(CameraSpec(), field), options)
            for seed in seeds]
    assert planned == [True] * len(seeds)
    monkeypatch.setattr(compiled, "plan_or_reason", lambda *args: "turned off by a test")
    for seed, trace in zip(seeds, fast, strict=True):
        same_trace(trace, run_trial(spec, seed, controllers(), CameraRig(CameraSpec(), field),
                                    options))
    assert any(e.kind == "touch" for t in fast for e in t.events)


@pytest.mark.parametrize("mode", ["analytic", "image"])
def test_a_camera_with_the_team_colours_sees_every_robot(two_a_side, mode):
    from neatsoccer.vision.spec import TEAM_COLOURS

    spec = two_a_side
    camera = CameraSpec(mode=mode, colours=TEAM_COLOURS, colour_tolerance=29)
    trace = run_trial(spec, 2, build_lineup(spec), CameraRig(camera, spec.robot_names),
                      TrialOptions(ticks=40, stop_on_goal=False))
    for robot in spec.robots:
        seen_by = [name for name in spec.robot_names if name != robot.name
                   and trace.blob(name, robot.colour)[:, 0].any()]
        assert seen_by, robot.name
