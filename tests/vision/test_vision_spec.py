"""CameraSpec: defaults, strict TOML loading, and errors that name the bad value."""

from __future__ import annotations

import math

import pytest

from neatsoccer.errors import SpecError
from neatsoccer.strict_toml import load_dataclass, to_plain
from neatsoccer.vision import DEFAULT_COLOURS, DEFAULT_NOISE, NOISE_OFF, Camera, CameraSpec
from neatsoccer.vision.colours import BGR_TABLE, COLOUR_NAMES, bgr, max_tolerance
from neatsoccer.vision.raycast import ColumnCaster
from neatsoccer.world.colours import PALETTE


def test_defaults_are_the_pioneers_camera():
    spec = CameraSpec()
    assert (spec.fov_deg, spec.width_px, spec.height_px) == (60.0, 64, 48)
    assert spec.mode == "analytic" and spec.noise == DEFAULT_NOISE and DEFAULT_NOISE.enabled
    assert spec.colours == DEFAULT_COLOURS == ("red", "blue", "purple", "green", "grey",
                                               "yellow")
    vertical = 2 * math.degrees(math.atan(spec.height_px / 2 / ColumnCaster(spec).focal_px))
    assert vertical == pytest.approx(46.83, abs=0.01)


def test_loads_from_a_toml_table_strictly():
    spec = load_dataclass(CameraSpec, {"mode": "image", "width_px": 128, "height_px": 96,
                                       "noise": {"pixel_sigma": 3.0}}, "exp.toml", "camera")
    assert spec.mode == "image" and spec.width_px == 128 and spec.noise.pixel_sigma == 3.0
    assert spec.noise.drop_probability == 0.0
    assert load_dataclass(CameraSpec, to_plain(spec), "again.toml") == spec
    with pytest.raises(SpecError, match=r"exp.toml: camera.fov = 60: unknown key"):
        load_dataclass(CameraSpec, {"fov": 60}, "exp.toml", "camera")
    with pytest.raises(SpecError, match=r"camera.mode = 'pixels': must be one of"):
        load_dataclass(CameraSpec, {"mode": "pixels"}, "exp.toml", "camera")
    with pytest.raises(SpecError, match=r"camera.noise.drop_probability = 2.0"):
        load_dataclass(CameraSpec, {"noise": {"drop_probability": 2.0}}, "exp.toml", "camera")


@pytest.mark.parametrize(("changes", "message"), [
    ({"fov_deg": 0.5}, "fov_deg = 0.5"),
    ({"width_px": 1}, "width_px = 1"),
    ({"range_m": 0.0}, "range_m = 0.0"),
    ({"mount_height_m": 0.6}, "mount_height_m = 0.6: must be below wall_height_m"),
    ({"colours": ("red", "mauve")}, "colours\\[1\\] = 'mauve': unknown colour"),
    ({"colours": ("red", "red")}, "colours\\[1\\] = 'red': each colour may appear once"),
    ({"colour_tolerance": 40}, "colour_tolerance = 40: must be between 0 and 39"),
    ({"min_blob_px": 0}, "min_blob_px = 0"),
    ({"decay_ticks": -1}, "decay_ticks = -1"),
    ({"decay_colours": ("orange",)}, "decay_colours\\[0\\] = 'orange'"),
])
def test_bad_values_are_named(changes, message):
    with pytest.raises(ValueError, match=message):
        CameraSpec(**changes)


def test_tolerance_boxes_never_overlap():
    # Any two drawable colours differ by more than twice the allowed tolerance in some channel.
    limit = max_tolerance(DEFAULT_COLOURS)
    assert limit == 39
    table = BGR_TABLE.astype(int)
    for name in DEFAULT_COLOURS:
        own = table[COLOUR_NAMES.index(name)]
        for other, colour in zip(COLOUR_NAMES, table, strict=True):
            if other != name:
                assert max(abs(own - colour)) > 2 * limit
    assert bgr("red") == tuple(reversed(PALETTE["red"]))  # OpenCV order


def test_a_camera_on_a_missing_robot_says_which(scene):
    camera = Camera(CameraSpec(noise=NOISE_OFF), "striker")
    with pytest.raises(KeyError, match="'striker'.*player, defender, goalie"):
        camera.observe(scene())


def test_the_analytic_camera_refuses_shared_colours(geometry):
    from vision_scenes import ball, robot, view

    twins = view(geometry, [robot("player", "green", 0, 0), robot("defender", "grey", 1, 1),
                            robot("goalie", "grey", 1, -1)], ball(1.0, 0.0))
    with pytest.raises(ValueError, match="share a colour class"):
        Camera(CameraSpec(noise=NOISE_OFF), "player").observe(twins)
    Camera(CameraSpec(mode="image", noise=NOISE_OFF), "player").observe(twins)  # fine
