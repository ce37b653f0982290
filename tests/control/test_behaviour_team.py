"""Seed 003's team: the side and forward sonar beams, Disperse, the carried sonar ring and the
lineup ``bolivia`` plays in a team world."""

import math

import numpy as np
import pytest

from neatsoccer.control.behaviour import (
    PIONEER_SONAR,
    Bolivia,
    BoliviaGoalie,
    disperse_turn,
    split_beams,
)
from neatsoccer.control.behaviour_team import (
    TEAM_SETTINGS,
    field_mates,
    has_goalie,
    team_controller,
)
from neatsoccer.control.lineup import build_lineup
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.sim.trial import TrialOptions, observation, run_trial
from neatsoccer.vision.blobs import Blobs
from neatsoccer.vision.camera import CameraRig
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world import World, load_world
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.sonar import read_sonar

NOTHING = Blobs.unseen(("red", "blue", "purple"))


def test_side_beams_are_disperses_and_the_rest_safetys():
    readings = (0.1, 1.0, 1.1, 1.2, 1.3, 1.4, 2.0)
    assert split_beams(PIONEER_SONAR.beams, readings) == ((1.0, 1.1, 1.2, 1.3, 1.4), (0.1,),
                                                          (2.0,))
    # Without the beams' angles (a fielder built by hand), every reading is a forward one.
    assert split_beams(None, readings) == (readings, (), ())
    # The study's sonar world mounts five forward beams, +-60 degrees at most: no side beam.
    beams = load_world("phase2_wall_sonar_v1").robot("player").sonar.beams
    assert split_beams(beams, (1.0,) * 5) == ((1.0,) * 5, (), ())


def test_disperse_turns_away_from_what_is_close_beside():
    assert disperse_turn((0.1,), (3.0,), 0.5, 0.3) < 0      # something on the left: turn right
    assert disperse_turn((3.0,), (0.1,), 0.5, 0.3) > 0      # on the right: turn left
    assert disperse_turn((0.0,), (3.0,), 0.5, 0.3) == pytest.approx(-0.3)  # at contact: gain
    assert disperse_turn((0.6,), (0.6,), 0.5, 0.3) == 0.0   # beyond the range: nothing
    assert disperse_turn((0.2,), (0.2,), 0.5, 0.3) == 0.0   # squeezed evenly: no preference
    assert disperse_turn((), (), 0.5, 0.3) == 0.0           # no side beams: no Disperse
    assert abs(disperse_turn((0.1,), (3.0,), 0.5, 0.3)) > abs(disperse_turn((0.4,), (3.0,),
                                                                             0.5, 0.3))


def team_view(spec, poses, ball=(0.0, -2.0)):
    """A view of ``spec`` with the named robots at ``poses`` and the others out of the way,
    spread along the far end."""
    placed = {r.name: (2.4 - 1.2 * i, -2.4, math.pi / 2) for i, r in enumerate(spec.robots)}
    placed.update(poses)
    return World(spec, Scenario(ball=ball, robots=placed)).view()


def test_lineup_in_the_team_world_without_goalies():
    spec = load_world("team_2v2_wall_v1")
    lineup = build_lineup(spec, {"player": "bolivia", "defender": "bolivia"})
    # The last field robot of each team keeps its goal; the first is the fielder.
    for fielder, goalie in (("player", "player2"), ("defender", "defender2")):
        assert isinstance(lineup[goalie], BoliviaGoalie)
        assert type(lineup[fielder]) is Bolivia
        assert lineup[fielder].carry_sonar == PIONEER_SONAR
        assert lineup[fielder].patrol_turn > 0  # counter-clockwise first
        assert lineup[fielder].full_speed_range == TEAM_SETTINGS["full_speed_range"]
    assert field_mates(spec, "player2") == ("player", "player2")
    assert not has_goalie(spec, "player")


@pytest.mark.parametrize("name, homes", [("bolivia", (False, True)),
                                         ("bolivia:home", (True, True))])
def test_lineup_in_the_team_world_with_goalies(name, homes):
    spec = load_world("team_2v2_goalies_wall_v1")
    assert has_goalie(spec, "player") and has_goalie(spec, "defender")
    first, second = (team_controller(name, spec, robot) for robot in ("player", "player2"))
    assert type(first) is Bolivia and type(second) is Bolivia  # the world's goalie keeps goal
    # Minimal heterogeneity: opposite Patrol rotations, and territories for bolivia.
    assert first.patrol_turn == -second.patrol_turn != 0
    assert (first.home_top < first.away_top, second.home_top < second.away_top) == homes
    assert first.carry_sonar == second.carry_sonar == PIONEER_SONAR
    assert repr(first) == repr(second) == name


def test_a_lone_fielder_plays_as_it_always_did():
    plain, home = Bolivia(), Bolivia(home_top=-0.6, away_top=-0.15)
    for world in ("phase2_wall_v1", "phase2_wall_sonar_v1"):
        spec = load_world(world)
        for name, reference in (("bolivia", plain), ("bolivia:home", home)):
            for robot in ("player", "defender"):
                lone = resolve_controller(name, spec, robot)
                assert lone.carry_sonar is None
                assert (lone.patrol_turn, lone.home_top, lone.away_top, lone.full_speed_range,
                        lone.blind_speed) == (reference.patrol_turn, reference.home_top,
                                              reference.away_top, reference.full_speed_range,
                                              reference.blind_speed)
    # A goalie robot given bolivia is a lone fielder too (it is not a field robot).
    assert type(team_controller("bolivia", load_world("team_2v2_goalies_wall_v1"),
                                "goalie")) is Bolivia
    with pytest.raises(ValueError, match="bolivia or bolivia:home"):
        team_controller("bolivia:goalie", load_world("team_2v2_wall_v1"), "player")


def test_the_carried_ring_reads_what_a_mounted_sonar_would():
    spec = load_world("team_2v2_goalies_wall_v1")
    # player2 right beside player's left (player faces -x; its left is -y).
    view = team_view(spec, {"player": (0.0, 0.0, math.pi), "player2": (0.0, -0.45, math.pi)})
    fielder = team_controller("bolivia", spec, "player")
    seen = observation(view, "player", NOTHING)
    assert seen.sonar is None  # the world mounts none
    ahead, left, right = fielder.ranges(seen)
    assert (ahead, left, right) == split_beams(PIONEER_SONAR.beams,
                                               read_sonar(view, "player", PIONEER_SONAR))
    assert left[0] < 0.4 < right[0]


def test_a_teammate_close_beside_turns_the_fielder_away():
    spec = load_world("team_2v2_goalies_wall_v1")
    alone = team_view(spec, {"player": (0.0, 0.0, math.pi)})
    beside = team_view(spec, {"player": (0.0, 0.0, math.pi), "player2": (0.0, -0.4, math.pi)})
    turns = []
    for view in (alone, beside):
        fielder = team_controller("bolivia", spec, "player")
        fielder.reset(np.random.default_rng(0))
        action = fielder.act(observation(view, "player", NOTHING))
        assert fielder.behaviour == "patrol"
        turns.append(action.right - action.left)
    assert turns[0] > 0  # Patrol alone turns counter-clockwise ...
    assert turns[1] < turns[0]  # ... Disperse turns it away from the teammate on its left


def test_safety_slows_a_fielder_heading_into_a_wall():
    spec = load_world("team_2v2_wall_v1")
    fielder = team_controller("bolivia", spec, "player")
    speeds = []
    for y in (0.0, 2.5):  # the middle, then just short of the upper side wall, facing it
        view = team_view(spec, {"player": (0.0, y, math.pi / 2)})
        action = fielder.act(observation(view, "player", NOTHING))
        speeds.append(action.left + action.right)
    assert speeds[0] > 2 * speeds[1]


@pytest.mark.parametrize("world", ["team_2v2_wall_v1", "team_2v2_goalies_wall_v1"])
def test_a_team_trial_is_deterministic_and_every_robot_plays(world):
    spec = load_world(world)

    def play():
        lineup = build_lineup(spec, {"player": "bolivia", "defender": "chase"})
        seeing = [r.name for r in spec.robots if r.role != "goalie"]
        return run_trial(spec, (7100, 3), lineup, CameraRig(CameraSpec(), seeing),
                         TrialOptions(ticks=60, stop_on_goal=False))

    first, second = play(), play()
    np.testing.assert_array_equal(first.poses, second.poses)
    np.testing.assert_array_equal(first.actions, second.actions)
    for robot in ("player", "player2"):
        index = spec.robot_names.index(robot)
        assert np.abs(first.actions[:, index, :2]).max() > 0.1
