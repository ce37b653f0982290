"""The scripted goalie's three modes, in the real world."""

import dataclasses
import math

import numpy as np
import pytest

from neatsoccer.control.goalie import Goalie
from neatsoccer.control.protocol import Stop
from neatsoccer.sim.trial import observation
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.world import World


def play(world, goalie, ticks, ball_velocity=None):
    goalie.reset(np.random.default_rng(0))
    path = []
    for _ in range(ticks):
        view = world.view()
        world.step({"goalie": goalie.act(observation(view, "goalie"))})
        state = world.view().robot("goalie")
        path.append((state.x, state.y))
    return np.asarray(path)


def test_static_goalie_never_moves():
    spec = load_world("phase1_static_v1")
    world = World.from_rng(spec, np.random.default_rng(3))
    start = world.view().robot("goalie")
    path = play(world, Goalie("static"), 40)
    assert np.allclose(path, [start.x, start.y])


@pytest.mark.parametrize("ball_y", [0.3, -0.2])
def test_tracking_goalie_follows_ball_along_its_line(ball_y):
    spec = load_world("phase1_track_v1")
    scenario = Scenario(ball=(0.0, ball_y), robots={"player": (2.0, 1.5, 0.0),
                                                    "goalie": (-2.6, 0.0, 0.3)})
    world = World(spec, scenario)
    goalie = Goalie("track")
    path = play(world, goalie, 60)
    goal = world.geometry.goal("left")
    line_x = goal.line_x + goal.inward * goalie.line_offset
    assert path[-1] == pytest.approx([line_x, ball_y], abs=0.05)


def test_tracking_goalie_stays_within_its_mouth():
    spec = load_world("phase1_track_v1")
    scenario = Scenario(ball=(0.0, 1.8), robots={"player": (2.0, -1.5, 0.0),
                                                 "goalie": (-2.6, 0.0, 1.5)})
    world = World(spec, scenario)
    path = play(world, Goalie("track"), 60)
    goal = world.geometry.goal("left")
    assert goal.mouth_half_width - 0.25 < path[-1][1] <= goal.mouth_half_width


def test_active_goalie_hunts_ball_in_its_box_and_clears_it():
    spec = load_world("phase1_active_v1")
    cleared = 0
    for k, (bx, by) in enumerate([(-2.4, 0.5), (-2.3, -0.7), (-2.5, 0.9), (-2.3, 0.0)]):
        scenario = Scenario(ball=(bx, by), robots={"player": (2.0, 1.5, 0.0),
                                                   "goalie": (-2.6, -0.2 + 0.1 * k, 1.57)})
        world = World(spec, scenario)
        goal = world.geometry.goal("left")
        assert goal.in_box(bx, by)
        goalie = Goalie("active")
        start_gap = math.hypot(bx - world.view().robot("goalie").x, by - (-0.2 + 0.1 * k))
        touched = False
        for _ in range(120):
            view = world.view()
            events = world.step({"goalie": goalie.act(observation(view, "goalie"))})
            touched |= any(e.kind == "touch" and e.robot == "goalie" for e in events)
            assert not any(e.kind == "goal" for e in events)
            ball = world.view().ball
            if not goal.in_box(ball.x, ball.y):
                break
        assert touched or start_gap < 0.3
        cleared += not goal.in_box(world.view().ball.x, world.view().ball.y)
    assert cleared >= 3


def test_active_goalie_outside_the_box_tracks_like_track():
    spec = load_world("phase1_active_v1")
    scenario = Scenario(ball=(0.5, 0.4), robots={"player": (2.0, 1.5, 0.0),
                                                 "goalie": (-2.6, 0.0, 1.5)})
    active = play(World(spec, scenario), Goalie("active"), 50)
    track = play(World(spec, scenario), Goalie("track"), 50)
    assert np.array_equal(active, track)


def test_goalie_top_speed_is_the_players():
    for world_id in ("phase1_active_v1", "phase2_v1"):
        spec = load_world(world_id)
        assert spec.robot("goalie").max_wheel_speed == spec.robot("player").max_wheel_speed


def test_unknown_mode_is_an_error():
    with pytest.raises(ValueError, match="'lazy': must be one of static, track, active"):
        Goalie("lazy")


def test_stop_controller_stands_still():
    spec = load_world("phase1_static_v1")
    world = World.from_rng(spec, np.random.default_rng(1))
    before = world.view().robot("player")
    world.step({"player": Stop().act(observation(world.view(), "player"))})
    after = world.view().robot("player")
    assert (after.x, after.y) == (before.x, before.y)
    assert dataclasses.asdict(Stop().act(observation(world.view(), "player"))) == {
        "left": 0.0, "right": 0.0, "kick": False}
