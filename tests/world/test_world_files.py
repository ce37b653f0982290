"""World files: every shipped world loads; every kind of bad file is a clear error."""

import dataclasses
from pathlib import Path

import pytest

from neatsoccer.errors import SpecError
from neatsoccer.world.loading import list_worlds, load_world, load_world_file

WORLDS = Path(__file__).resolve().parents[2] / "worlds"
BASE = (WORLDS / "phase1_static_v1.toml").read_text()


def test_shipped_worlds_load_and_list():
    entries = list_worlds()
    ids = {e.id for e in entries}
    assert {"phase1_static_v1", "phase1_track_v1", "phase1_active_v1", "phase2_v1"} <= ids
    assert not [e for e in entries if e.description.startswith("INVALID")]
    phase2 = load_world("phase2_v1")
    assert {r.role for r in phase2.robots} == {"player", "defender", "goalie"}
    assert phase2.field.width > load_world("phase1_static_v1").field.width  # widened, as studied
    assert phase2.physics.substeps == 5
    for mode in ("static", "track", "active"):
        assert load_world(f"phase1_{mode}_v1").robot("goalie").goalie_mode == mode


@pytest.mark.parametrize("base", ["phase1_static_v1", "phase1_track_v1", "phase1_active_v1",
                                  "phase2_v1"])
def test_wall_worlds_differ_from_theirs_only_in_the_goals(base):
    narrow, wall = load_world(base), load_world(base.replace("_v1", "_wall_v1"))
    assert len(wall.goals) == len(narrow.goals)
    for goal, twin in zip(wall.goals, narrow.goals, strict=True):
        # The study's goal: the end wall, but for 0.2 m posts; the goal box spans it too.
        assert goal.mouth_width == pytest.approx(wall.field.width - 0.4)
        assert goal.mouth_width <= goal.box_width <= wall.field.width
        # Side, colour, depth and box depth are the narrow twin's.
        assert dataclasses.replace(goal, mouth_width=twin.mouth_width,
                                   box_width=twin.box_width) == twin
    same = dataclasses.replace(wall, id=narrow.id, description=narrow.description,
                               goals=narrow.goals)
    assert same == narrow


def test_study_colours_and_targets(phase2):
    assert phase2.goal("left").colour == "blue" and phase2.goal("right").colour == "purple"
    assert phase2.robot("player").attacks == "left"
    assert phase2.robot("defender").attacks == "right"
    colours = {r.role: r.colour for r in phase2.robots}
    assert colours == {"player": "green", "defender": "grey", "goalie": "yellow"}
    assert phase2.ball.colour == "red"


def write(tmp_path, text, name="phase1_static_v1"):
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def replace_once(text, old, new):
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


BAD_CASES = [
    # (description, old, new, key in message, value in message)
    ("unknown top-level key", 'id = "phase1_static_v1"', 'id = "phase1_static_v1"\ncolour = 3',
     "colour", "3"),
    ("unknown nested key", "wall_thickness = 0.1", "wall_thickness = 0.1\nwall_height = 1",
     "field.wall_height", "1"),
    ("wrong type", "length = 6.0", 'length = "long"', "field.length", "'long'"),
    ("negative size", "width = 4.0", "width = -4.0", "field.width", "-4.0"),
    ("goal mouth wider than its wall", "mouth_width = 1.2\ndepth = 0.4\nbox_depth = 0.9\n"
     "box_width = 2.2", "mouth_width = 4.5\ndepth = 0.4\nbox_depth = 0.9\nbox_width = 4.6",
     "goals[0].mouth_width", "4.5"),
    ("unknown role", 'role = "goalie"', 'role = "striker"', "robots[1].role", "'striker'"),
    ("unknown colour", 'colour = "red"', 'colour = "mauve"', "ball.colour", "'mauve'"),
    ("colour used twice", 'colour = "red"', 'colour = "blue"', "goals[0].colour", "'blue'"),
    ("robot in the wall colour", 'role = "player"', 'role = "player"\ncolour = "white"',
     "robots[0].colour", "'white'"),
    ("start region outside the field", "x = [0.6, 1.6]", "x = [0.6, 3.6]",
     "robots[0].start.x", "[0.6, 3.6]"),
    ("control tick not a whole number of physics steps", "control_dt = 0.1", "control_dt = 0.13",
     "physics.control_dt", "0.13"),
    ("ball fast enough to tunnel", "max_speed = 4.0", "max_speed = 40.0", "ball.max_speed",
     "40.0"),
    ("goalie mode on a player", 'attacks = "left"', 'attacks = "left"\ngoalie_mode = "track"',
     "robots[0].goalie_mode", "'track'"),
    ("attacking a missing goal", 'attacks = "left"', 'attacks = "up"', "robots[0].attacks",
     "'up'"),
    ("unknown goalie mode", 'goalie_mode = "static"', 'goalie_mode = "sleepy"',
     "robots[1].goalie_mode", "'sleepy'"),
    ("range the wrong way round", "y = [-1.0, 1.0]", "y = [1.0, -1.0]", "robots[0].start.y",
     "[1.0, -1.0]"),
]


@pytest.mark.parametrize("what, old, new, key, value", BAD_CASES, ids=[c[0] for c in BAD_CASES])
def test_bad_world_file_names_file_key_and_value(tmp_path, what, old, new, key, value):
    path = write(tmp_path, replace_once(BASE, old, new))
    with pytest.raises(SpecError) as info:
        load_world_file(path)
    message = str(info.value)
    assert str(path) in message
    assert f"{key} = {value}" in message, message
    assert "\n" not in message


def test_robot_larger_than_field(tmp_path):
    text = replace_once(BASE, "max_wheel_speed = 0.7", "max_wheel_speed = 0.7\nlength = 4.5\n"
                        "width = 0.38")
    with pytest.raises(SpecError, match=r"robots\[0\]\.length = 4\.5: the robot .* does not fit"):
        load_world_file(write(tmp_path, text))


def test_missing_required_key(tmp_path):
    text = replace_once(BASE, 'attacks = "left"\n', "")
    with pytest.raises(SpecError, match=r"robots\[0\]\.attacks: required key is missing"):
        load_world_file(write(tmp_path, text))


def test_not_toml_missing_file_and_id_mismatch(tmp_path):
    with pytest.raises(SpecError, match="not valid TOML"):
        load_world_file(write(tmp_path, "id = [unclosed"))
    with pytest.raises(SpecError, match="no such file"):
        load_world_file(tmp_path / "nope.toml")
    with pytest.raises(SpecError, match=r"id = 'phase1_static_v1': must match the file name"):
        load_world_file(write(tmp_path, BASE, name="renamed_v2"))


def test_unknown_world_id_lists_known_worlds():
    with pytest.raises(SpecError, match="unknown world; known worlds: .*phase2_v1"):
        load_world("phase9_v1")
