"""The scripted striker: it aims beside the goalie, and scores."""

import dataclasses

import numpy as np
import pytest

from neatsoccer.control.resolve import resolve_controller
from neatsoccer.control.scripted import Striker, _line_clear
from neatsoccer.evaluation.benchmark import Condition, evaluate
from neatsoccer.sim.trial import observation
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.world import World


def player_observation(goalie_y: float, world_id: str = "phase1_static_v1"):
    scenario = Scenario(ball=(0.0, 0.0), robots={"player": (1.0, 0.0, 3.14159),
                                                 "goalie": (-2.6, goalie_y, 1.57)})
    world = World(load_world(world_id), scenario)
    return observation(world.view(), "player"), world


@pytest.mark.parametrize("goalie_y", [0.45, 0.2, -0.1, -0.5])
def test_striker_aims_at_the_wider_gap_inside_the_mouth(goalie_y):
    obs, world = player_observation(goalie_y)
    target = Striker().target_y(obs)
    goal = world.geometry.goal("left")
    edge = goal.mouth_half_width - obs.view.ball.radius
    assert -edge < target < edge
    assert np.sign(target) == -np.sign(goalie_y)  # the side the goalie leaves open
    keeper = obs.view.robot("goalie")
    assert abs(target - keeper.y) > keeper.length / 2 + obs.view.ball.radius


def test_striker_without_a_goalie_aims_at_the_middle():
    spec = load_world("phase1_static_v1")
    spec = dataclasses.replace(spec, robots=tuple(r for r in spec.robots if r.role != "goalie"))
    world = World(spec, Scenario(ball=(0.0, 0.0), robots={"player": (1.0, 0.0, 3.14159)}))
    assert Striker().target_y(observation(world.view(), "player")) == 0.0


def test_line_clear_sees_a_robot_on_the_line():
    obs, _ = player_observation(0.0)
    keeper = obs.view.robot("goalie")
    assert not _line_clear(0.0, 0.0, -3.0, 0.0, keeper, 0.1)
    assert _line_clear(0.0, 0.0, -3.0, 1.5, keeper, 0.1)
    assert _line_clear(0.0, 0.0, -3.0, 0.0, None, 0.1)


def test_striker_is_a_built_in_name():
    spec = load_world("phase2_v1")
    assert isinstance(resolve_controller("striker", spec, "player"), Striker)


def test_striker_scores_against_the_static_goalie():
    static = [Condition("phase1_static_v1", "static", False)]
    assert evaluate("striker", static, trials=16, seed=5)[0].scored >= 13


def test_aim_runs_from_the_goalies_side_to_the_post():
    obs, world = player_observation(0.3)
    keeper = obs.view.robot("goalie")
    edge = world.geometry.goal("left").mouth_half_width - obs.view.ball.radius - 0.05
    side = keeper.y - max(keeper.length, keeper.width) / 2  # the wider gap is below it
    assert Striker(aim=1.0).target_y(obs) == pytest.approx(-edge)
    assert Striker(aim=0.0).target_y(obs) == pytest.approx(side)
    assert Striker(aim=0.5).target_y(obs) == pytest.approx((side - edge) / 2)
    with pytest.raises(ValueError):
        Striker(aim=1.5)


def lined_up(goalie_y: float, ball=(-1.0, 0.0)):
    """The player right behind the ball, facing the left goal; the goalie at goalie_y."""
    spec = load_world("phase1_static_v1")
    behind = spec.robot("player").length / 2 + spec.ball.radius + 0.02
    scenario = Scenario(ball=ball, robots={"player": (ball[0] + behind, ball[1], 3.14159),
                                           "goalie": (-2.6, goalie_y, 1.57)})
    return observation(World(spec, scenario).view(), "player")


def test_striker_kicks_in_range_or_with_a_clear_shot_only():
    # The ball is 2 m from the goal line; the goalie stands well off or right on the shot.
    off, on = lined_up(goalie_y=0.45), lined_up(goalie_y=-0.2)
    assert Striker(kick_range=2.5, clear_range=0.0).act(on).kick  # in range: kicks anyway
    assert not Striker(kick_range=1.0, clear_range=0.0).act(off).kick  # out of range
    assert Striker(kick_range=1.0, clear_range=3.0).act(off).kick  # clear shot
    blocked = Striker(kick_range=1.0, clear_range=3.0, aim=0.0, margin=0.0)
    keeper = on.view.robot("goalie")
    gy = blocked.target_y(on)
    assert not _line_clear(on.view.ball.x, 0.0, -3.0, gy, keeper, on.view.ball.radius)
    assert not blocked.act(on).kick  # its shot grazes the goalie: no clear shot


def test_striker_keeps_its_side_while_the_goalie_is_level_with_the_ball():
    striker = Striker()
    first = striker.target_y(player_observation(0.01)[0])
    # The goalie crosses the middle by 2 cm: the other gap is only 4 cm wider, less than
    # ``switch``, so the striker keeps its side rather than circling round.
    assert np.sign(striker.target_y(player_observation(-0.01)[0])) == np.sign(first)
    assert np.sign(striker.target_y(player_observation(-0.3)[0])) == -np.sign(first)
    striker.reset(np.random.default_rng(0))
    assert np.sign(striker.target_y(player_observation(-0.01)[0])) == 1.0


def test_striker_repr_names_what_differs_from_the_default():
    assert repr(Striker()) == "striker"
    assert repr(Striker(kick_range=2.0, aim=0.85)) == "striker(kick_range=2.0, aim=0.85)"
    with pytest.raises(ValueError):
        Striker(kick_range=-1.0)
