"""Encoders on hand-made observations."""

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from neatsoccer.control.encoders import MOTION_GAIN, closeness, make_encoder
from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.errors import NeatsoccerError
from neatsoccer.sim.trial import observation
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.world import World


@dataclass(frozen=True)
class FakeBlob:
    seen: bool = False
    x: float = 0.0
    y: float = 0.0
    width: float = 0.0
    height: float = 0.0
    area: float = 0.0


COLOURS = ("red", "blue", "purple", "green", "grey", "yellow")


def blobs(**seen):
    table = {c: FakeBlob() for c in COLOURS}
    table.update(seen)
    return table


def player_view(phase2, ball=(0.0, 0.0), player=(1.5, 0.0, math.pi)):
    world = World(phase2, Scenario(ball=ball, robots={
        "player": player, "goalie": (-2.6, 0.0, 1.57), "defender": (-1.8, 1.0, 0.0)}))
    return world.view()


@pytest.mark.parametrize("x, active", [(-0.8, 2), (0.0, 3), (0.2, 3), (0.9, 4)])
def test_paper7_ball_position_one_hot_with_bounded_distance(phase2, x, active):
    encoder = make_encoder("paper7", phase2, "player")
    view = player_view(phase2)
    obs = observation(view, "player", blobs(red=FakeBlob(True, x, 0.1, 0.1, 0.1, 0.01)))
    inputs = encoder.encode(obs)
    assert len(inputs) == 7 == len(encoder.input_names)
    distance = 1.5
    expected = closeness(distance, phase2.field.width)
    position = inputs[2:6]
    assert position[active - 2] == pytest.approx(expected)
    assert sum(1 for v in position if v != 0.0) == 1
    assert inputs[1] == pytest.approx(distance / math.hypot(phase2.field.length,
                                                             phase2.field.width))
    assert inputs[0] == 0.0 and inputs[6] == 0.0


def test_paper7_ball_unseen_goal_seen_and_breakbeam(phase2):
    encoder = make_encoder("paper7", phase2, "player")
    obs = observation(player_view(phase2), "player", blobs(blue=FakeBlob(True, 0.0, 0, .5, .2,
                                                                         0.05)))
    inputs = encoder.encode(obs)
    assert inputs[0] == 1.0 and inputs[5] > 0 and inputs[2:5] == [0.0, 0.0, 0.0]
    # The defender's goal is purple: blue does not count for it.
    defender_inputs = make_encoder("paper7", phase2, "defender").encode(
        observation(player_view(phase2), "defender", blobs(blue=FakeBlob(True, area=0.05))))
    assert defender_inputs[0] == 0.0


def test_closeness_is_bounded_and_decreasing():
    values = [closeness(d, 5.5) for d in (0.0, 0.01, 1.0, 5.5, 100.0)]
    assert values[0] == 1.0 and values[3] == 0.5
    assert all(a > b for a, b in zip(values, values[1:], strict=False))
    assert all(0 < v <= 1 for v in values)


def test_blobs_encoder_layout(phase2):
    encoder = make_encoder("blobs", phase2, "player")
    names = encoder.input_names
    assert names[:3] == ("ball_x", "ball_size", "ball_seen")
    assert "goal_seen" in names and "own_goal_seen" in names
    assert "defender_x" in names and "goalie_x" in names and "player_x" not in names
    assert names[-2:] == ("breakbeam", "stalled")
    assert len(names) == 17
    # The same layout in a world without a defender: its slot is there, and never seen.
    phase1 = load_world("phase1_static_v1")
    assert make_encoder("blobs", phase1, "player").input_names == names
    obs = observation(player_view(phase2), "player",
                      blobs(red=FakeBlob(True, -0.5, 0.0, 0.1, 0.1, 0.04),
                            grey=FakeBlob(True, 0.25, 0.0, 0.1, 0.1, 0.09)))
    inputs = dict(zip(names, encoder.encode(obs), strict=True))
    assert inputs["ball_x"] == -0.5 and inputs["ball_size"] == pytest.approx(0.2)
    assert inputs["ball_seen"] == 1.0
    assert inputs["defender_x"] == 0.25 and inputs["defender_size"] == pytest.approx(0.3)
    assert inputs["goalie_seen"] == 0.0 and inputs["goalie_x"] == 0.0


def test_encoder_needs_a_camera_and_a_known_name(phase2):
    encoder = make_encoder("paper7", phase2, "player")
    with pytest.raises(ValueError, match="needs a camera"):
        encoder.encode(observation(player_view(phase2), "player", None))
    with pytest.raises(NeatsoccerError, match="unknown encoder 'fancy'; valid encoders: paper7"):
        make_encoder("fancy", phase2, "player")


def test_blobs_edges_adds_the_goals_edges(phase2):
    plain = make_encoder("blobs", phase2, "player").input_names
    encoder = make_encoder("blobs_edges", phase2, "player")
    names = encoder.input_names
    at = plain.index("goal_seen") + 1
    assert names == (*plain[:at], "goal_left", "goal_right", *plain[at:])
    seen = observation(player_view(phase2), "player",
                       blobs(blue=FakeBlob(True, 0.25, 0.0, 0.5, 0.2, 0.04)))
    inputs = dict(zip(names, encoder.encode(seen), strict=True))
    assert inputs["goal_left"] == pytest.approx(-0.25)
    assert inputs["goal_right"] == pytest.approx(0.75)
    # Every other input is the blobs encoder's.
    same = dict(zip(plain, make_encoder("blobs", phase2, "player").encode(seen), strict=True))
    assert {k: v for k, v in inputs.items() if k in same} == same
    unseen = dict(zip(names, encoder.encode(observation(player_view(phase2), "player",
                                                        blobs())), strict=True))
    assert unseen["goal_left"] == unseen["goal_right"] == 0.0


@pytest.mark.parametrize("goalie_y", [0.8, -0.8])
def test_blobs_edges_on_a_real_camera_tell_the_wider_gap(goalie_y):
    """Facing the goal wall from the centre, the goalie moved to one side sits nearer that
    side's edge of the goal blob (the image's x grows to the robot's right)."""
    from neatsoccer.vision.camera import Camera
    from neatsoccer.vision.spec import CameraSpec

    spec = load_world("phase1_track_wall_v1")
    world = World(spec, Scenario(ball=(0.0, 0.0), robots={
        "player": (1.0, 0.0, math.pi), "goalie": (-2.6, goalie_y, math.pi / 2)}))
    view = world.view()
    encoder = make_encoder("blobs_edges", spec, "player")
    seen = Camera(CameraSpec(), "player").observe(view)
    inputs = dict(zip(encoder.input_names, encoder.encode(observation(view, "player", seen)),
                      strict=True))
    left, right, goalie = inputs["goal_left"], inputs["goal_right"], inputs["goalie_x"]
    assert inputs["goal_seen"] == inputs["goalie_seen"] == 1.0
    assert -1.0 <= left < goalie < right <= 1.0
    # Facing -x, the robot's right is +y: a goalie at +y is right of centre.
    wider_on_left = goalie - left > right - goalie
    assert wider_on_left == (goalie_y > 0)


def test_aim_x_is_the_middle_of_the_wider_gap():
    from neatsoccer.control.encoders import aim_x

    assert aim_x(-0.5, 0.5, False, 0.0, 0.0) == 0.0  # no keeper in view: the goal's middle
    assert aim_x(-0.5, 0.5, True, 0.1, 0.3) == pytest.approx(-0.2)  # left gap 0.6, right 0.2
    assert aim_x(-0.5, 0.5, True, -0.3, -0.1) == pytest.approx(0.2)
    assert aim_x(-0.5, 0.5, True, -0.1, 0.1) == pytest.approx(-0.3)  # a tie: the left gap
    assert aim_x(-0.5, 0.5, True, 0.7, 0.9) == 0.0  # a keeper beside the goal leaves it whole
    assert aim_x(-0.5, 0.5, True, -0.9, -0.7) == 0.0


@pytest.mark.parametrize("goalie_y", [0.8, -0.8])
def test_blobs_aim_points_into_the_wider_gap_on_a_real_camera(goalie_y):
    from neatsoccer.vision.camera import Camera
    from neatsoccer.vision.spec import CameraSpec

    spec = load_world("phase1_track_wall_v1")
    world = World(spec, Scenario(ball=(0.0, 0.0), robots={
        "player": (1.0, 0.0, math.pi), "goalie": (-2.6, goalie_y, math.pi / 2)}))
    view = world.view()
    encoder = make_encoder("blobs_aim", spec, "player")
    base = make_encoder("blobs_edges", spec, "player")
    seen = observation(view, "player", Camera(CameraSpec(), "player").observe(view))
    values = encoder.encode(seen)
    inputs = dict(zip(encoder.input_names, values, strict=True))
    assert encoder.input_names[-2:] == ("aim_x", "aim_offset")
    assert {k: inputs[k] for k in base.input_names} == dict(
        zip(base.input_names, base.encode(seen), strict=True))
    left, right = inputs["goal_left"], inputs["goal_right"]
    assert inputs["goalie_left"] < inputs["goalie_x"] < inputs["goalie_right"]
    # Facing -x, a goalie at +y is right of the image's centre: the wider gap is on the left.
    if goalie_y > 0:
        assert left < inputs["aim_x"] < inputs["goalie_left"]
    else:
        assert inputs["goalie_right"] < inputs["aim_x"] < right
    assert inputs["aim_offset"] == inputs["aim_x"] - inputs["ball_x"]
    blind = encoder.encode(observation(view, "player", blobs()))
    assert blind[-2:] == [0.0, 0.0]


def _at(obs, tick):
    return dataclasses.replace(obs, tick=tick)


def test_blobs_edges_motion_adds_how_the_blobs_moved(phase2):
    base = make_encoder("blobs_edges", phase2, "player")
    encoder = make_encoder("blobs_edges_motion", phase2, "player")
    names = encoder.input_names
    assert names == (*base.input_names, "ball_dx", "defender_dx", "goalie_dx", "ball_dsize")
    assert make_encoder("blobs_edges_motion", phase2, "defender").input_names[-4:] == (
        "ball_dx", "player_dx", "goalie_dx", "ball_dsize")
    view = player_view(phase2)
    first = observation(view, "player", blobs(red=FakeBlob(True, 0.10, 0, .1, .1, 0.04),
                                              grey=FakeBlob(True, -0.5, 0, .1, .1, 0.01)))
    then = observation(view, "player", blobs(red=FakeBlob(True, 0.14, 0, .1, .1, 0.09),
                                             grey=FakeBlob(True, -0.2, 0, .1, .1, 0.01),
                                             yellow=FakeBlob(True, 0.3, 0, .1, .1, 0.01)))
    inputs = encoder.encode(_at(first, 0))
    assert inputs[:len(base.input_names)] == base.encode(first)
    assert inputs[-4:] == [0.0, 0.0, 0.0, 0.0]  # nothing seen before
    moved = dict(zip(names, encoder.encode(_at(then, 1)), strict=True))
    assert moved["ball_dx"] == pytest.approx(MOTION_GAIN * 0.04)
    assert moved["ball_dsize"] == pytest.approx(MOTION_GAIN * (0.3 - 0.2))
    assert moved["defender_dx"] == 1.0  # 5 x 0.3, clipped
    assert moved["goalie_dx"] == 0.0  # not seen at the previous tick
    # Unseen now: 0, and the next sighting starts afresh.
    gone = dict(zip(names, encoder.encode(_at(observation(view, "player", blobs()), 2)),
                    strict=True))
    assert gone["ball_dx"] == gone["defender_dx"] == gone["ball_dsize"] == 0.0
    assert encoder.encode(_at(then, 3))[-4:-1] == [0.0, 0.0, 0.0]


def test_blobs_edges_motion_forgets_between_trials(phase2):
    encoder = make_encoder("blobs_edges_motion", phase2, "player")
    view = player_view(phase2)
    here = observation(view, "player", blobs(red=FakeBlob(True, 0.1, 0, .1, .1, 0.04)))
    there = observation(view, "player", blobs(red=FakeBlob(True, 0.2, 0, .1, .1, 0.04)))
    encoder.encode(_at(here, 7))
    assert encoder.encode(_at(there, 8))[-4] != 0.0
    # A tick no later than the last one is a new trial; so is reset().
    encoder.encode(_at(here, 5))
    assert encoder.encode(_at(there, 5))[-4] == 0.0
    encoder.encode(_at(here, 6))
    encoder.reset()
    assert encoder.encode(_at(there, 7))[-4] == 0.0


def test_blobs_edges_met_latches_once_the_rival_is_seen(phase2):
    base = make_encoder("blobs_edges", phase2, "player")
    encoder = make_encoder("blobs_edges_met", phase2, "player")
    names = base.input_names
    assert encoder.input_names == (*names, "defender_met", *(f"{n}_met" for n in names))
    assert make_encoder("blobs_edges_met", phase2, "defender").input_names[len(names)] == \
        "player_met"
    view = player_view(phase2)
    ball = observation(view, "player", blobs(red=FakeBlob(True, 0.1, 0, .1, .1, 0.04)))
    rival = observation(view, "player", blobs(red=FakeBlob(True, -0.3, 0, .1, .1, 0.09),
                                              grey=FakeBlob(True, 0.5, 0, .1, .1, 0.01)))
    count = len(names)

    def met_at(obs, tick):
        inputs = encoder.encode(_at(obs, tick))
        assert inputs[:count] == base.encode(obs)
        return inputs[count], inputs[count + 1:]

    latch, copies = met_at(ball, 0)
    assert latch == 0.0 and copies == [0.0] * count  # not seen yet: the copies are 0
    latch, copies = met_at(rival, 1)
    assert latch == 1.0 and copies == base.encode(rival)  # seen: they repeat the base inputs
    latch, copies = met_at(ball, 2)
    assert latch == 1.0 and copies == base.encode(ball)  # and go on once it is out of sight
    # A tick no later than the last one is a new trial; so is reset().
    assert met_at(ball, 2)[0] == 0.0
    met_at(rival, 3)
    encoder.reset()
    assert met_at(ball, 4)[0] == 0.0
    with pytest.raises(ValueError, match="rival 'referee' is not a target"):
        type(encoder)(base, "referee")


def test_the_network_controller_resets_its_encoder_each_trial(phase2):
    spec = load_world("phase2_wall_v1")
    genome = Path(__file__).resolve().parents[1] / "data" / "genomes" / \
        "phase2_wall_mixed_worlds_shipped-player.json"
    controller = load_genome_file(genome).controller(spec)
    calls = []
    controller.encoder = type("Recording", (), {"reset": lambda self: calls.append(1)})()
    controller.reset(np.random.default_rng(0))
    assert calls == [1]
