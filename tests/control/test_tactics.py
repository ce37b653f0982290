"""Seed 001's defensive tactics: their state features on hand-built states, and their play."""

import math

import numpy as np
import pytest

from neatsoccer.control.resolve import BUILT_IN, resolve_controller
from neatsoccer.control.tactics import (
    Block,
    DefenceFeatures,
    Mark,
    Pressure,
    ball_carrier,
    blocking_progress,
    defence_features,
    lane_target,
    opponents,
)
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.world import World, load_world
from neatsoccer.world.scenario import Scenario


@pytest.fixture(scope="module")
def wall():
    return load_world("phase2_wall_v1")


def view_of(spec, ball, **poses):
    return World(spec, Scenario(ball=ball, robots=poses)).view()


def test_features_of_a_defender_on_the_lane(wall):
    # The player has the ball at the centre spot; the defender stands between it and its goal.
    view = view_of(wall, (0.5, 0.0), player=(0.83, 0.0, math.pi), goalie=(-2.6, 0.0, 0.0),
                   defender=(-1.0, 0.0, 0.0))
    assert [r.name for r in opponents(view, "defender")] == ["player"]
    assert ball_carrier(view, "defender").name == "player"
    f = defence_features(view, "defender")
    assert f.carrier == "player"
    assert f.ball_distance == pytest.approx(1.5)
    assert f.ball_angle == pytest.approx(0.0) and f.carrier_angle == pytest.approx(0.0)
    assert f.lane_offset == pytest.approx(0.0) and f.goal_side
    assert f.goal_distance == pytest.approx(2.0)
    assert f.ball_goal_distance == pytest.approx(3.5)
    assert f.opponent_distance == pytest.approx(1.83)
    assert f.in_position and f.angle_gap == pytest.approx(0.0)


def test_features_of_a_defender_off_the_lane(wall):
    view = view_of(wall, (0.5, 0.0), player=(2.0, 1.0, math.pi), goalie=(-2.6, 0.0, 0.0),
                   defender=(-1.0, 1.0, math.pi / 2))
    f = defence_features(view, "defender")
    assert f.carrier is None and f.carrier_angle is None  # the player is 1.8 m from the ball
    assert f.lane_offset == pytest.approx(1.0)
    assert f.goal_side  # its projection on the lane lies between ball and goal
    assert f.ball_angle == pytest.approx(math.pi / 2 + math.atan2(1.0, 1.5))
    assert not f.in_position
    behind = defence_features(view_of(wall, (0.5, 0.0), player=(2.0, 1.0, math.pi),
                                      goalie=(-2.6, 0.0, 0.0), defender=(1.2, -0.5, 0.0)),
                              "defender")
    assert not behind.goal_side


def test_the_gap_lane_ends_beside_the_goalie(wall):
    view = view_of(wall, (0.5, 0.0), player=(2.0, 1.0, math.pi), goalie=(-2.6, 1.0, 0.0),
                   defender=(-1.0, 1.0, 0.0))
    assert lane_target(view, "defender", "centre") == (-3.0, 0.0)
    x, y = lane_target(view, "defender", "gap")
    assert x == -3.0 and y < 0.0  # the wider gap is below a goalie standing at y = 1


def test_the_shot_lane_follows_the_carrier_through_the_ball(wall):
    # The player behind the ball at (0.5, 0), driving it down and left: its shot crosses the
    # goal line (x = -3) 3.5 m further on, at y = -1.75.
    view = view_of(wall, (0.5, 0.0), player=(1.5, 0.5, math.pi), goalie=(-2.6, 0.0, 0.0),
                   defender=(-1.0, 1.0, 0.0))
    assert lane_target(view, "defender", "shot") == pytest.approx((-3.0, -1.75))
    assert lane_target(view, "defender", "near") == pytest.approx((-3.0, 0.0))
    # Driven steeply, the shot's line meets the goal line beyond the mouth: clamped to it.
    steep = view_of(wall, (0.5, 0.0), player=(0.9, 0.4, math.pi), goalie=(-2.6, 0.0, 0.0),
                    defender=(-1.0, 1.0, 0.0))
    edge = wall.goals[0].mouth_width / 2 - wall.ball.radius
    assert lane_target(steep, "defender", "shot") == pytest.approx((-3.0, -edge))
    # A player on the goal side of the ball shoots at no goal: the lane is the nearest point.
    away = view_of(wall, (0.5, 1.0), player=(-0.5, 1.0, 0.0), goalie=(-2.6, 0.0, 0.0),
                   defender=(-1.0, 0.0, 0.0))
    assert lane_target(away, "defender", "shot") == pytest.approx((-3.0, 1.0))


def test_pressure_gets_into_the_shot_and_challenges_the_ball(wall):
    # The striker drives the ball at the goal; pressure meets it from goal side of the ball.
    trace = run(wall, Pressure(), 40, "striker", seed=(3, 1))
    assert Pressure().lane == "shot"
    defender, ball = trace.pose("defender"), trace.ball
    assert any(e.kind == "touch" and e.robot == "defender" for e in trace.events)
    touch = next(e.tick for e in trace.events if e.kind == "touch" and e.robot == "defender")
    assert defender[touch, 0] < ball[touch, 0]  # goal side: nearer its goal at x = -3


def features(**changes):
    base = dict(ball_distance=1.0, ball_angle=0.2, carrier="player", carrier_distance=1.3,
                carrier_angle=0.3, opponent_distance=1.3, lane_offset=0.1, goal_side=True,
                goal_distance=2.0, ball_goal_distance=3.0)
    return DefenceFeatures(**{**base, **changes})


def test_blocking_progress_on_hand_built_features():
    before = features()
    assert blocking_progress(before, features(carrier_angle=0.25, goal_distance=1.8)) == 3.0
    assert blocking_progress(before, features(carrier_angle=0.5, goal_distance=2.2)) == -1.0
    assert blocking_progress(before, features(ball_angle=1.0, goal_distance=1.9)) == -1.0
    assert blocking_progress(before, before) == 1.0


def run(spec, defender, ticks, player="stop", seed=5):
    controllers = {"defender": defender, "player": resolve_controller(player, spec, "player"),
                   "goalie": resolve_controller("goalie", spec, "goalie")}
    return run_trial(spec, seed, controllers, options=TrialOptions(ticks=ticks))


def test_block_stands_on_the_lane_at_the_proper_depth(wall):
    trace = run(wall, Block(), 90)
    x, y, heading = trace.poses[-1, trace.index("defender")]
    # The ball rests on the centre spot, 3 m from the goal: "the middle" -> 1.2 m out.
    assert (x, y) == pytest.approx((-1.8, 0.0), abs=0.1)
    assert abs(math.remainder(heading, 2 * math.pi)) < 0.1  # facing the ball


def test_mark_waits_goal_side_of_the_ball_or_commits(wall):
    waiting = run(wall, Mark(distance=1.0, reach=0.25), 90)
    x, y, _ = waiting.poses[-1, waiting.index("defender")]
    assert (x, y) == pytest.approx((-1.0, 0.0), abs=0.1)
    committed = run(wall, Mark(), 90)
    assert any(e.kind == "touch" and e.robot == "defender" for e in committed.events)


@pytest.mark.parametrize("name", ["block", "pressure", "mark"])
def test_each_tactic_plays_a_deterministic_trial(wall, name):
    assert name in BUILT_IN
    first = run(wall, resolve_controller(name, wall, "defender"), 80, "striker", seed=(3, 1))
    second = run(wall, resolve_controller(name, wall, "defender"), 80, "striker", seed=(3, 1))
    np.testing.assert_array_equal(first.poses, second.poses)
    assert repr(resolve_controller(name, wall, "defender")) == name
    assert first.controllers["defender"] == name
