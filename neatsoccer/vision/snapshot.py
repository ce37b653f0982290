"""Snapshots: a picture of a scenario, from above and through each robot's camera.

``neatsoccer snapshot WORLD --seed S --out scene.png`` calls :func:`write_snapshot`;
:func:`write_trial_frame` draws one moment of a played trial (its Trace) the same way.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import cv2
import numpy as np

from neatsoccer.atomic import atomic_write
from neatsoccer.errors import NeatsoccerError
from neatsoccer.vision.camera import Camera
from neatsoccer.vision.render import render_scene
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import BallState, RobotState, WorldView
from neatsoccer.world.world import World

if TYPE_CHECKING:  # a type only: vision sits below fitness, which owns the Trace
    from neatsoccer.fitness.trace import Trace


def snapshot_image(spec: WorldSpec, seed: int, robot: str | None = None,
                   camera: CameraSpec | None = None, px_per_m: float = 100.0) -> np.ndarray:
    """The snapshot picture (BGR uint8) of the scenario drawn with
    ``numpy.random.default_rng(seed)``: the field with every robot's view cone, and the camera
    panel of ``robot`` (default: every robot). The panels always show the rendered image and
    its OpenCV blobs; camera noise, if the spec has any, is drawn from the same generator
    after the scenario."""
    if robot is not None and robot not in spec.robot_names:
        raise NeatsoccerError(f"{spec.id}: no robot {robot!r} to take a snapshot through; "
                              f"robots: {', '.join(spec.robot_names)}")
    camera = dataclasses.replace(camera or CameraSpec(), mode="image")
    rng = np.random.default_rng(seed)
    view = World.from_rng(spec, rng).view()
    cameras = {name: Camera(camera, name) for name in spec.robot_names}
    insets = None if robot is None else [robot]
    return render_scene(view, cameras, insets, rng=rng, px_per_m=px_per_m)


def write_snapshot(spec: WorldSpec, seed: int, out: Path, robot: str | None = None,
                   camera: CameraSpec | None = None) -> Path:
    """Write the snapshot of a scenario as a PNG file and return its path.

    Raises NeatsoccerError, naming the path, if it is not a .png name or cannot be written.
    """
    return _write_png(snapshot_image(spec, seed, robot, camera), out)


def view_at(trace: Trace, spec: WorldSpec, index: int = -1) -> WorldView:
    """The world as a Trace recorded it at state ``index`` (0 the start, -1 the end).

    Poses, ball, breakbeam and stall come from the Trace; velocities and contact flags, which
    it does not keep, are zero and False.
    """
    states = trace.poses.shape[0]
    if not -states <= index < states:
        raise NeatsoccerError(f"trace of {trace.ticks} ticks has no state {index}; "
                              f"valid: {-states} to {states - 1}")
    robots = {}
    for i, name in enumerate(trace.robots):
        robot = spec.robot(name)
        x, y, heading = (float(v) for v in trace.poses[index, i])
        robots[name] = RobotState(
            name=name, role=trace.roles.get(name, robot.role), colour=robot.colour, x=x, y=y,
            heading=heading, vx=0.0, vy=0.0, angular_velocity=0.0, length=robot.length,
            width=robot.width, attacks=trace.attacks.get(name, robot.attacks),
            breakbeam=bool(trace.breakbeam[index, i]), stalled=bool(trace.stalled[index, i]),
            touching_ball=False, kick_ready=False)
    bx, by, bvx, bvy = (float(v) for v in trace.ball[index])
    ball = BallState(x=bx, y=by, vx=bvx, vy=bvy, radius=spec.ball.radius,
                     colour=spec.ball.colour, last_touch=None)
    tick = index if index >= 0 else states + index
    return WorldView(tick=tick, time=tick * trace.control_dt, ball=ball, robots=robots,
                     geometry=trace.geometry)


def write_trial_frame(trace: Trace, spec: WorldSpec, out: Path,
                      camera: Mapping[str, Camera] | CameraSpec | None = None,
                      index: int = -1, option: str = "--out") -> Path:
    """Write one moment of a trial (default: its last state) as a PNG: the field with view
    cones, and a panel per camera. ``camera`` is the trial's cameras by robot name, or one
    spec for every robot (default: the default camera). Panels show the noise-free image.
    ``option`` is what errors call ``out`` (the command line's ``trial`` names it ``--png``)."""
    view = view_at(trace, spec, index)
    if isinstance(camera, Mapping):
        cameras = {name: Camera(dataclasses.replace(c.spec, mode="image"), name)
                   for name, c in camera.items()}
    else:
        spec_ = dataclasses.replace(camera or CameraSpec(), mode="image")
        cameras = {name: Camera(spec_, name) for name in trace.robots}
    return _write_png(render_scene(view, cameras), out, option)


def _write_png(image: np.ndarray, out: Path, option: str = "--out") -> Path:
    out = Path(out)
    if out.suffix.lower() != ".png":
        raise NeatsoccerError(f"{option} {out}: a snapshot is a PNG image; give a .png file name")
    ok, encoded = cv2.imencode(".png", image)
    if not ok:
        raise NeatsoccerError(f"{option} {out}: OpenCV could not encode the picture as PNG")
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():  # a picture does not make folders: a typo'd path is an error
        raise NeatsoccerError(f"{option} {out}: cannot write the picture (no folder {folder})")
    try:
        atomic_write(out, encoded.tobytes())
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise NeatsoccerError(f"{option} {out}: cannot write the picture ({reason})") from None
    return out
