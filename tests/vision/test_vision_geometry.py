"""The camera on synthetic scenes of known geometry: sizes, sides, edges, occlusion, range."""

from __future__ import annotations

import math

import numpy as np
import pytest
from vision_scenes import BALL_RADIUS, ROBOT_LENGTH

from neatsoccer.vision import NOISE_OFF, Camera, CameraSpec
from neatsoccer.vision.colours import bgr
from neatsoccer.vision.raycast import ColumnCaster

MODES = ("image", "analytic")
PLAYER = (-2.5, 0.0, 0.0)
"""The player stands near the left goal facing +x, with the field ahead of it..."""
CAMERA_X = PLAYER[0] + ROBOT_LENGTH / 2
"""...so its camera is at (CAMERA_X, 0)."""


def camera(mode: str = "analytic", **changes) -> Camera:
    return Camera(CameraSpec(mode=mode, noise=NOISE_OFF, **changes), "player")


def expected_ball_box(spec: CameraSpec, distance: float) -> tuple[int, int]:
    """Columns and rows a ball straight ahead covers, from the pinhole model by hand: a column
    sees the ball if its ray passes within a radius of the centre; the blob reaches down to
    where the ball's near side meets the floor and up to the top of its far side (the camera
    looks down on it)."""
    f = (spec.width_px / 2) / math.tan(math.radians(spec.fov_deg) / 2)
    u = (np.arange(spec.width_px) + 0.5 - spec.width_px / 2) / f
    columns = int(np.sum(distance * np.abs(u) / np.sqrt(1 + u * u) < BALL_RADIUS))
    cy = spec.height_px / 2
    bottom = cy + f * spec.mount_height_m / (distance - BALL_RADIUS)
    top = cy + f * (spec.mount_height_m - 2 * BALL_RADIUS) / (distance + BALL_RADIUS)
    rows = min(math.ceil(bottom - 0.5), spec.height_px) - max(math.ceil(top - 0.5), 0)
    return columns, rows


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("distance", [0.6, 1.0, 2.0, 3.5])
def test_ball_straight_ahead_is_a_centred_blob_of_the_expected_size(scene, mode, distance):
    cam = camera(mode)
    blob = cam.observe(scene(ball_at=(CAMERA_X + distance, 0.0), player=PLAYER))["red"]
    spec = cam.spec
    columns, rows = expected_ball_box(spec, distance)
    assert blob.seen
    assert blob.x == 0.0  # symmetric columns about the optical axis
    assert blob.y > 0  # the ball is below the camera, so below the horizon
    assert round(blob.width * spec.width_px) == columns
    assert abs(round(blob.height * spec.height_px) - rows) <= 1
    assert blob.area <= blob.width * blob.height + 1e-12


@pytest.mark.parametrize("mode", MODES)
def test_the_ball_blob_grows_as_the_robot_approaches(scene, mode):
    areas = [camera(mode).observe(scene(ball_at=(CAMERA_X + d, 0.0), player=PLAYER))["red"].area
             for d in (4.0, 2.0, 1.0, 0.5)]
    assert areas == sorted(areas) and len(set(areas)) == 4
    # Apparent size ~ 1 / distance, so area ~ 1 / distance^2: halving the distance roughly
    # quadruples the area (at a resolution where whole pixels do not dominate).
    fine = camera(mode, width_px=256, height_px=192)
    areas = [fine.observe(scene(ball_at=(CAMERA_X + d, 0.0), player=PLAYER))["red"].area
             for d in (4.0, 2.0, 1.0, 0.5)]
    for far, near in zip(areas, areas[1:], strict=False):
        assert 3.0 < near / far < 5.0


@pytest.mark.parametrize("mode", MODES)
def test_left_in_the_world_is_left_in_the_image(scene, mode):
    cam = camera(mode)
    left = cam.observe(scene(ball_at=(1.5, 0.3)))["red"]
    right = cam.observe(scene(ball_at=(1.5, -0.3)))["red"]
    assert left.seen and right.seen
    assert left.x < -0.1 and right.x > 0.1
    assert left.x == pytest.approx(-right.x)


def test_image_is_upright_with_floor_below_and_backdrop_above(scene):
    cam = camera("image")
    image = cam.image(scene(ball_at=(1.5, 0.3)))
    red = np.all(image == bgr("red"), axis=2)
    rows, cols = np.nonzero(red)
    assert cols.max() < cam.spec.width_px / 2  # the ball is on the left
    assert rows.min() >= cam.spec.height_px / 2  # and below the horizon
    assert tuple(image[-1, -1]) == bgr("floor")
    assert tuple(image[0, 0]) == bgr("backdrop")  # the far wall is lower than the image top
    assert np.all(image[cam.spec.height_px // 2 - 1, -1] == bgr("white"))  # the far wall


@pytest.mark.parametrize("mode", MODES)
def test_ball_at_the_edge_of_the_view_is_partly_seen_and_beyond_it_unseen(scene, mode):
    cam = camera(mode)
    distance = 1.5
    half_fov = math.radians(cam.spec.fov_deg / 2)
    half_ball = math.asin(BALL_RADIUS / distance)

    def at(angle):  # to the robot's right, i.e. clockwise from the heading
        return (CAMERA_X + distance * math.cos(angle), -distance * math.sin(angle))

    centred = cam.observe(scene(ball_at=at(0.0), player=PLAYER))["red"]
    edge = cam.observe(scene(ball_at=at(half_fov), player=PLAYER))["red"]
    beyond = at(half_fov + half_ball + math.radians(1))
    outside = cam.observe(scene(ball_at=beyond, player=PLAYER))["red"]
    assert edge.seen and edge.x > 0.85
    assert edge.x + edge.width <= 1.0 + 1e-12  # the box stops at the image edge
    assert edge.area < centred.area  # cut by the edge
    assert not outside.seen
    assert outside.area == 0.0 and outside.x == 0.0


@pytest.mark.parametrize("mode", MODES)
def test_ball_hidden_behind_a_robot(scene, mode):
    cam = camera(mode)
    blocker = [("defender", "grey", 1.3, 0.0, math.pi / 2),
               ("goalie", "yellow", -2.5, -2.0, 0.0)]
    hidden = cam.observe(scene(ball_at=(2.3, 0.0), others=blocker))
    assert not hidden["red"].seen
    assert hidden["grey"].seen and abs(hidden["grey"].x) < 0.05
    aside = [("defender", "grey", 1.3, 0.8, math.pi / 2), blocker[1]]
    shown = cam.observe(scene(ball_at=(2.3, 0.0), others=aside))
    assert shown["red"].seen and shown["grey"].seen


@pytest.mark.parametrize("mode", MODES)
def test_nearer_ball_is_drawn_over_the_goal_behind_it(scene, mode):
    cam = camera(mode)
    facing_goal = (0.0, 0.0, math.pi)
    without = cam.observe(scene(ball_at=(2.0, 2.0), player=facing_goal))
    with_ball = cam.observe(scene(ball_at=(-1.0, 0.0), player=facing_goal))
    assert without["blue"].seen and with_ball["blue"].seen and with_ball["red"].seen
    assert with_ball["blue"].area < without["blue"].area


@pytest.mark.parametrize("mode", MODES)
def test_ball_out_of_range(scene, mode):
    cam = camera(mode, range_m=3.0)
    # Range counts to the ball's nearest surface.
    assert cam.observe(scene(ball_at=(CAMERA_X + 3.0, 0.0), player=PLAYER))["red"].seen
    assert not cam.observe(scene(ball_at=(CAMERA_X + 3.2, 0.0), player=PLAYER))["red"].seen
    assert camera(mode).observe(scene(ball_at=(CAMERA_X + 3.2, 0.0), player=PLAYER))["red"].seen


@pytest.mark.parametrize("mode", MODES)
def test_goals_in_their_colours(scene, mode):
    cam = camera(mode)
    left = cam.observe(scene(ball_at=(2.0, 2.0), player=(0.0, 0.0, math.pi)))
    right = cam.observe(scene(ball_at=(-2.0, 2.0), player=(0.0, 0.0, 0.0)))
    assert left["blue"].seen and not left["purple"].seen
    assert right["purple"].seen and not right["blue"].seen
    assert abs(left["blue"].x) <= 2 / cam.spec.width_px
    nearer = cam.observe(scene(ball_at=(2.0, 2.0), player=(-1.5, 0.0, math.pi)))
    assert nearer["blue"].area > left["blue"].area


@pytest.mark.parametrize("mode", MODES)
def test_a_goal_split_by_a_robot_reports_its_larger_part(scene, mode):
    # Under the default mounting a robot in front of a goal rarely hides it from top to
    # bottom (the goal shows above the robot). A low camera and tall robots make it happen:
    # the goalie stands left of centre, more of the goal is left on the right.
    tall = {"mount_height_m": 0.1, "robot_height_m": 0.45}
    cam = camera(mode, **tall)
    player = (2.0, 0.0, math.pi)
    others = [("goalie", "yellow", -1.0, -0.1, 0.0), ("defender", "grey", 2.5, 2.0, 0.0)]
    split = cam.observe(scene(ball_at=(2.5, -2.0), player=player, others=others))
    whole = cam.observe(scene(ball_at=(2.5, -2.0), player=player))
    assert split["blue"].seen and split["yellow"].seen
    assert split["yellow"].x < 0
    assert split["blue"].width < whole["blue"].width
    assert split["blue"].x - split["blue"].width / 2 >= split["yellow"].x
    image = camera("image", **tall).image(scene(ball_at=(2.5, -2.0), player=player,
                                                 others=others))
    blue_columns = np.nonzero(np.all(image == bgr("blue"), axis=2).any(axis=0))[0]
    assert np.any(np.diff(blue_columns) > 1)  # the goal really is in two pieces
    left_piece = blue_columns[blue_columns < blue_columns[np.argmax(np.diff(blue_columns))
                                                          + 1]]
    assert len(left_piece) < split["blue"].width * cam.spec.width_px


@pytest.mark.parametrize("mode", MODES)
def test_a_robot_never_sees_its_own_body(scene, mode):
    cam = camera(mode)
    for heading in np.linspace(-math.pi, math.pi, 13):
        assert not cam.observe(scene(player=(0.5, 0.3, heading)))["green"].seen


def test_a_camera_against_a_wall_sees_only_wall(scene):
    cam = camera("image")
    touching = scene(ball_at=(0.0, 0.0), player=(3.0 - ROBOT_LENGTH / 2 - 0.001, 2.0, 0.0))
    image = cam.image(touching)
    assert np.all(image == bgr("white"))


def test_column_rays_span_the_field_of_view():
    spec = CameraSpec(noise=NOISE_OFF, width_px=64, fov_deg=60.0)
    caster = ColumnCaster(spec)
    edge = math.atan(caster.u[-1] + 0.5 / caster.focal_px)
    assert edge == pytest.approx(math.radians(30.0))
    assert np.all(np.diff(caster.u) > 0)
    assert caster.u[0] == pytest.approx(-caster.u[-1])
