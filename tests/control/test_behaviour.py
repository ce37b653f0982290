"""Seed 003's behaviour-based controllers: Table 1, the basis tables, Safety, Patrol, decay,
and whole trials."""

import math

import numpy as np
import pytest

from neatsoccer.control.behaviour import (
    BASIS_TABLES,
    GRID,
    KICK_AHEAD_TABLE,
    ORBIT_CCW_TABLE,
    ORBIT_CW_TABLE,
    ORIENTER_TABLE,
    Afterimage,
    Bolivia,
    BoliviaGoalie,
    Box,
    grid_cell,
    heading_class,
    orient,
    safety_speed,
)
from neatsoccer.control.resolve import BUILT_IN, resolve_controller
from neatsoccer.sim.trial import TrialOptions, observation, run_trial
from neatsoccer.vision.blobs import Blob, Blobs
from neatsoccer.world import World, load_world
from neatsoccer.world.scenario import Scenario

BALL = Box(-0.1, 0.1, 0.2, 0.4)


def box_at(left, right):
    return Box(left, right, -0.3, 0.1)


def test_table_1_is_the_papers_rows():
    # Werger 1999, Table 1: ball left/right of goal, left/right of my goal, heading, behaviour.
    assert ORIENTER_TABLE == (
        (0, 1, None, None, None, "orbit_ccw"),
        (1, 0, None, None, None, "orbit_cw"),
        (1, 1, None, None, None, "kick_ahead"),
        (0, 0, 0, 1, None, "orbit_cw"),
        (0, 0, 1, None, None, "orbit_ccw"),
        (0, 0, 0, 0, "west", "orbit_cw"),
        (0, 0, 0, 0, "east", "orbit_ccw"),
        (0, 0, 0, 0, "north", "kick_ahead"),
    )


@pytest.mark.parametrize("goal, my_goal, heading, expected", [
    # Section 4.3.2's rules, one by one: the opponent's goal first ...
    (box_at(-0.3, 0.3), None, "east", "kick_ahead"),     # B overlaps OG
    (box_at(0.3, 0.8), box_at(-0.9, -0.5), "north", "orbit_cw"),  # B left of OG
    (box_at(-0.8, -0.3), None, "west", "orbit_ccw"),     # B right of OG
    # ... then the robot's own goal ...
    (None, box_at(0.3, 0.8), "north", "orbit_ccw"),       # B left of MG
    (None, box_at(-0.8, -0.3), "north", "orbit_cw"),      # B right of MG
    (None, box_at(-0.3, 0.3), "north", "orbit_ccw"),      # overlapping MG: Table 1 row 5
    # ... then the heading alone.
    (None, None, "north", "kick_ahead"),
    (None, None, "east", "orbit_ccw"),
    (None, None, "west", "orbit_cw"),
])
def test_the_orienter_follows_the_papers_rules(goal, my_goal, heading, expected):
    assert orient(BALL, goal, my_goal, heading) == expected


def test_headings_are_north_within_60_degrees_and_east_to_its_right():
    north = math.pi  # attacking the left goal
    assert heading_class(math.pi - math.radians(59), north) == "north"
    assert heading_class(math.pi + math.radians(59), north) == "north"
    assert heading_class(math.pi / 2, north) == "east"   # facing +y, with -x ahead as north
    assert heading_class(-math.pi / 2, north) == "west"
    assert heading_class(math.pi / 2, 0.0) == "west"


def test_basis_tables_are_5_by_5_and_recover_toward_the_ball():
    for table in BASIS_TABLES.values():
        assert len(table) == GRID and all(len(row) == GRID for row in table)
        assert all(-1.0 <= v <= 1.0 for row in table for v in row)
    # The orbits mirror each other; every edge cell of an orbit turns toward the ball's side.
    assert ORBIT_CCW_TABLE == tuple(tuple(-v for v in reversed(r)) for r in ORBIT_CW_TABLE)
    for row in ORBIT_CW_TABLE:
        assert row[0] > 0 > row[-1]
    # Near, Orbit-CW turns left (away) with the ball centred: the ball stays on its right.
    assert ORBIT_CW_TABLE[-1][GRID // 2] > 0 > ORBIT_CCW_TABLE[-1][GRID // 2]
    # Kick-Ahead's lower corners turn hard away from the ball: the rear-end kick.
    assert KICK_AHEAD_TABLE[-1][0] == -1.0 and KICK_AHEAD_TABLE[-1][-1] == 1.0
    assert KICK_AHEAD_TABLE[0][0] > 0 > KICK_AHEAD_TABLE[0][-1]


def test_grid_cells():
    assert grid_cell(0.0, 0.0) == (2, 2)
    assert grid_cell(-1.0, 1.0) == (4, 0)
    assert grid_cell(0.99, -0.99) == (0, 4)
    assert grid_cell(0.19, 0.21) == (3, 2)


def test_safety_is_proportional_to_the_nearest_sonar_range():
    assert safety_speed((2.0, 0.5, 3.0), 1.0, 0.6) == pytest.approx(0.5)
    assert safety_speed((2.0, 1.5), 1.0, 0.6) == 1.0
    assert safety_speed((0.0,), 1.0, 0.6) == 0.0
    assert safety_speed(None, 1.0, 0.6) == 0.6  # no sonar: the documented blind speed


def test_the_ball_leaves_an_afterimage_for_decay_ticks():
    decay = Afterimage(3)
    seen, lost = Blob(True, 0.5, 0.6, 0.1, 0.1, 0.01), Blob(False)
    assert decay.see(seen, 10) is seen
    assert [decay.see(lost, t) for t in (11, 12, 13)] == [seen] * 3
    assert decay.see(lost, 14) is None
    decay.reset()
    assert decay.see(lost, 15) is None


def view_with(spec, robot, pose, ball):
    poses = {r.name: (2.5, 1.5 * (i - 1), 0.0) for i, r in enumerate(spec.robots)}
    poses[robot] = pose
    return World(spec, Scenario(ball=ball, robots=poses)).view()


def test_the_fielder_patrols_and_slows_near_walls():
    spec = load_world("phase2_wall_sonar_v1")
    view = view_with(spec, "player", (0.0, 0.0, 0.0), (0.0, 2.0))
    nothing = Blobs.unseen(("red", "blue", "purple"))
    bolivia = Bolivia()
    bolivia.reset(np.random.default_rng(0))
    clear = bolivia.act(observation(view, "player", nothing, (3.0,) * 5))
    blocked = bolivia.act(observation(view, "player", nothing, (0.1,) * 5))
    assert bolivia.behaviour == "patrol"
    assert clear.right > clear.left  # Patrol's counter-clockwise rotation
    assert clear.left + clear.right > 3 * (blocked.left + blocked.right)
    assert blocked.left < 0 < blocked.right  # nearly on the spot: Safety stops, Patrol turns


def test_the_fielder_pushes_a_ball_it_sees_ahead_with_its_goal_in_view():
    spec = load_world("phase2_wall_sonar_v1")  # the player attacks blue, on the left
    view = view_with(spec, "player", (0.0, 0.0, math.pi), (-0.5, 0.0))
    blobs = Blobs(("red", "blue", "purple"), np.array([
        [1, 0.02, 0.6, 0.08, 0.1, 0.01], [1, 0.0, -0.1, 0.9, 0.2, 0.3], [0, 0, 0, 0, 0, 0]]))
    bolivia = Bolivia()
    bolivia.reset(np.random.default_rng(0))
    action = bolivia.act(observation(view, "player", blobs, (3.0,) * 5))
    assert bolivia.behaviour == "kick_ahead"
    assert action.left == pytest.approx(action.right) == pytest.approx(1.0)


@pytest.mark.parametrize("player, defender, world", [
    ("bolivia", "stop", "phase2_wall_sonar_v1"),
    ("striker", "bolivia:home", "phase2_wall_sonar_v1"),
    ("chase", "bolivia", "phase2_wall_v1"),
])
def test_a_trial_with_bolivia_is_deterministic(player, defender, world):
    spec = load_world(world)

    def play():
        controllers = {"player": resolve_controller(player, spec, "player"),
                       "defender": resolve_controller(defender, spec, "defender"),
                       "goalie": resolve_controller("goalie", spec, "goalie")}
        from neatsoccer.vision.camera import CameraRig
        from neatsoccer.vision.spec import CameraSpec

        return run_trial(spec, (9, 4), controllers, CameraRig(CameraSpec(), ("player",
                                                                                "defender")),
                         TrialOptions(ticks=60))

    first, second = play(), play()
    np.testing.assert_array_equal(first.poses, second.poses)
    moved = np.abs(first.poses[-1] - first.poses[0]).max(axis=1)
    assert moved[spec.robot_names.index("player" if player == "bolivia" else "defender")] > 0.2


def test_the_goalie_sees_through_its_own_camera_when_the_trial_gives_none():
    spec = load_world("phase2_wall_v1")
    goalie = BoliviaGoalie()
    runs = [run_trial(spec, 21, {"goalie": goalie, "player": resolve_controller(
        "striker", spec, "player")}, options=TrialOptions(ticks=80)) for _ in range(2)]
    np.testing.assert_array_equal(runs[0].poses, runs[1].poses)
    index = spec.robot_names.index("goalie")
    assert np.abs(runs[0].poses[:, index, :2] - runs[0].poses[0, index, :2]).max() > 0.05


def test_names_resolve():
    spec = load_world("phase2_wall_v1")
    for name in ("bolivia", "bolivia:home", "bolivia:goalie"):
        assert name in BUILT_IN
        assert repr(resolve_controller(name, spec, "defender")) == name
    assert isinstance(resolve_controller("bolivia:goalie", spec, "goalie"), BoliviaGoalie)


def test_the_sonar_encoder_appends_one_input_per_beam():
    from neatsoccer.control.encoders import make_encoder
    from neatsoccer.errors import NeatsoccerError

    spec = load_world("phase2_wall_sonar_v1")
    encoder = make_encoder("blobs_edges_sonar", spec, "player")
    base = make_encoder("blobs_edges", spec, "player")
    assert encoder.input_names == (*base.input_names, "sonar_-60", "sonar_-30", "sonar_0",
                                   "sonar_30", "sonar_60")
    view = view_with(spec, "player", (0.0, 0.0, 0.0), (0.0, 2.0))
    blobs = Blobs.unseen(("red", "blue", "purple", "green", "grey", "yellow"))
    inputs = encoder.encode(observation(view, "player", blobs, (3.0, 1.5, 0.0, 3.0, 3.0)))
    assert inputs[-5:] == [0.0, 0.5, 1.0, 0.0, 0.0]
    assert inputs[:-5] == base.encode(observation(view, "player", blobs))
    with pytest.raises(NeatsoccerError, match="has no sonar beams"):
        make_encoder("blobs_edges_sonar", load_world("phase2_wall_v1"), "player")
