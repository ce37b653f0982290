"""The top-down renderer and snapshots."""

from __future__ import annotations

import math
import os

import cv2
import numpy as np
import pytest

from neatsoccer.errors import NeatsoccerError
from neatsoccer.vision import NOISE_OFF, Camera, CameraSpec
from neatsoccer.vision.colours import bgr
from neatsoccer.vision.render import camera_panel, render_scene, render_top_down
from neatsoccer.vision.snapshot import snapshot_image, write_snapshot

PX_PER_M = 50.0


def pixel(image: np.ndarray, x: float, y: float, view) -> tuple[int, int, int]:
    """The picture's pixel at world point (x, y) (the renderer's mapping, by hand)."""
    reach_x = max(max(abs(w.x0), abs(w.x1)) + w.thickness for w in view.geometry.walls)
    reach_y = max(max(abs(w.y0), abs(w.y1)) + w.thickness for w in view.geometry.walls)
    col = round((x + reach_x + 0.25) * PX_PER_M)
    row = round((reach_y + 0.25 - y) * PX_PER_M)
    return tuple(int(v) for v in image[row, col])


def test_top_down_draws_ball_robots_and_goals_where_they_are(scene):
    view = scene(ball_at=(1.0, 0.5), player=(-1.0, -1.0, 0.5))
    image = render_top_down(view, px_per_m=PX_PER_M)
    assert pixel(image, 1.0, 0.5, view) == bgr("red")
    assert pixel(image, -1.0 - 0.1, -1.0, view) == bgr("green")  # behind the heading line
    assert pixel(image, -3.45, 0.0, view) == bgr("blue")  # left goal's back wall
    assert pixel(image, 3.45, 0.0, view) == bgr("purple")
    assert pixel(image, 0.0, 2.8, view) == bgr("white")  # a side wall
    assert pixel(image, 1.5, -1.5, view) == bgr("floor")


def test_view_cones_tint_what_a_camera_sees_and_stop_at_walls(scene):
    view = scene(ball_at=(2.0, 2.0), player=(-2.0, 0.0, 0.0))
    camera = Camera(CameraSpec(noise=NOISE_OFF), "player")
    plain = render_top_down(view, px_per_m=PX_PER_M)
    coned = render_top_down(view, {"player": camera}, px_per_m=PX_PER_M)
    assert pixel(coned, 0.0, 0.0, view) != pixel(plain, 0.0, 0.0, view)  # ahead: tinted
    assert pixel(coned, 0.0, 2.0, view) == pixel(plain, 0.0, 2.0, view)  # outside 60 degrees
    assert pixel(coned, -2.9, 0.0, view) == pixel(plain, -2.9, 0.0, view)  # behind
    with pytest.raises(KeyError, match="'striker'"):
        render_top_down(view, {"striker": camera})


def test_camera_panel_outlines_the_blobs(scene):
    camera = Camera(CameraSpec(mode="image", noise=NOISE_OFF), "player")
    view = scene(ball_at=(1.2, 0.0))
    image = camera.image(view)
    blobs = camera.extract(image)
    panel = camera_panel(image, blobs, "player's camera", scale=4)
    assert panel.shape[1] == 4 * 64 and panel.shape[0] > 4 * 48
    body = panel[-4 * 48:]
    red = blobs["red"]
    left = round((red.x - red.width + 1) / 2 * 64 * 4)
    top = round((red.y - red.height + 1) / 2 * 48 * 4)
    assert tuple(int(v) for v in body[top, left]) == (250, 250, 250)  # the box outline
    inside = body[top + 4, left + 4]
    assert tuple(int(v) for v in inside) == bgr("red")


def test_render_scene_adds_a_panel_per_inset(scene):
    view = scene(ball_at=(1.2, 0.0), others=[("defender", "grey", 2.0, 1.0, math.pi),
                                            ("goalie", "yellow", -2.5, 0.0, 0.0)])
    cameras = {n: Camera(CameraSpec(mode="image", noise=NOISE_OFF), n) for n in view.robots}
    field = render_top_down(view, cameras)
    one = render_scene(view, cameras, insets=["player"])
    every = render_scene(view, cameras)
    assert one.shape[1] > field.shape[1] and one.shape[0] == field.shape[0]
    assert every.shape[0] >= one.shape[0]
    assert np.array_equal(one[:, :field.shape[1]], field)
    with pytest.raises(KeyError, match="no camera on 'striker'"):
        render_scene(view, cameras, insets=["striker"])


def test_write_snapshot_writes_a_reproducible_png(phase2, tmp_path):
    out = write_snapshot(phase2, 7, tmp_path / "scene.png")
    again = write_snapshot(phase2, 7, tmp_path / "again.png")
    other = write_snapshot(phase2, 8, tmp_path / "other.png")
    assert out.read_bytes() == again.read_bytes() != other.read_bytes()
    picture = cv2.imread(str(out))
    assert picture is not None and picture.shape == snapshot_image(phase2, 7).shape
    just_player = write_snapshot(phase2, 7, tmp_path / "player.png", robot="player",
                                 camera=CameraSpec(noise=NOISE_OFF, width_px=32, height_px=24))
    assert cv2.imread(str(just_player)).shape[0] <= picture.shape[0]


def test_write_snapshot_errors_name_the_path(phase2, tmp_path):
    with pytest.raises(NeatsoccerError, match="missing/scene.png: cannot write"):
        write_snapshot(phase2, 1, tmp_path / "missing" / "scene.png")
    with pytest.raises(NeatsoccerError, match="scene.jpg: a snapshot is a PNG"):
        write_snapshot(phase2, 1, tmp_path / "scene.jpg")
    with pytest.raises(NeatsoccerError, match="no robot 'striker'.*player"):
        write_snapshot(phase2, 1, tmp_path / "scene.png", robot="striker")
    if os.geteuid() != 0:  # root may write anywhere
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        with pytest.raises(NeatsoccerError, match="locked/scene.png"):
            write_snapshot(phase2, 1, locked / "scene.png")


def test_write_trial_frame_draws_a_played_trial(phase2, tmp_path):
    from neatsoccer.vision.snapshot import view_at, write_trial_frame
    from neatsoccer.world.state import Action
    from neatsoccer.world.world import World

    world = World.from_rng(phase2, np.random.default_rng(4))
    names = list(world.robots)
    poses, balls = [], []
    for _ in range(6):
        view = world.view()
        poses.append([(view.robots[n].x, view.robots[n].y, view.robots[n].heading)
                      for n in names])
        balls.append((view.ball.x, view.ball.y, view.ball.vx, view.ball.vy))
        world.step({n: Action(0.5, 0.4) for n in names})

    class FakeTrace:  # what view_at reads of a Trace
        robots = tuple(names)
        roles = {n: phase2.robot(n).role for n in names}
        attacks = {n: phase2.robot(n).attacks for n in names}
        geometry = world.geometry
        control_dt = 0.1
        ticks = 5

    trace = FakeTrace()
    trace.poses, trace.ball = np.array(poses), np.array(balls)
    trace.breakbeam = trace.stalled = np.zeros((6, len(names)), bool)
    last = view_at(trace, phase2)
    assert last.tick == 5 and last.robots["player"].x == pytest.approx(poses[-1][0][0])
    cameras = {"player": Camera(CameraSpec(noise=NOISE_OFF), "player")}
    out = write_trial_frame(trace, phase2, tmp_path / "frame.png", camera=cameras)
    assert cv2.imread(str(out)) is not None
    with pytest.raises(NeatsoccerError, match="no state 9"):
        view_at(trace, phase2, 9)
