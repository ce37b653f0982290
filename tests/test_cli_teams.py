"""Team worlds on the command line: a controller per robot, every robot drawn, and a bad team
world or --robot value is one line on stderr with exit status 2."""

import numpy as np
import pytest
from PIL import Image

from neatsoccer.cli import main
from neatsoccer.vision.colours import bgr
from neatsoccer.vision.render import render_top_down
from neatsoccer.world.loading import find_world, load_world
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.world import World


def test_trial_gives_each_robot_its_controller(capsys):
    assert main(["trial", "team_2v2_goalies_wall_v1", "--robot", "player2=striker",
                 "--defender", "stop", "--robot", "goalie=goalie:static", "--ticks", "40"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.endswith("player = chase, player2 = striker, goalie2 = goalie:active, "
                          "defender = stop, defender2 = stop, goalie = goalie:static")


def test_replay_films_a_team_world(tmp_path, capsys):
    out = tmp_path / "teams.gif"
    assert main(["replay", "chase", "--world", "team_3v3_wall_v1", "--robot",
                 "defender=striker", "--ticks", "12", "--frame-every", "4", "--out",
                 str(out)]) == 0
    printed = capsys.readouterr().out
    assert "defender = striker" in printed and "goalie2 = goalie:active" in printed
    with Image.open(out) as gif:
        assert gif.n_frames >= 3


def test_the_top_down_view_draws_every_robot():
    spec = load_world("team_3v3_wall_v1")
    view = World(spec, draw_scenario(spec, np.random.default_rng(2))).view()
    image = render_top_down(view)
    for robot in spec.robots:
        drawn = np.all(image == np.array(bgr(robot.colour), dtype=image.dtype), axis=2).sum()
        assert drawn > 100, (robot.name, robot.colour, drawn)


@pytest.mark.parametrize("argv, message", [
    (["--robot", "keeper=chase"], "--robot = 'keeper=chase': world team_2v2_wall_v1 has no "
                                  "robot 'keeper'; robots: player, player2, defender, defender2"),
    (["--robot", "player2"], "--robot = 'player2': must be NAME=CONTROLLER"),
    (["--robot", "player2=sleepwalk"], "--robot player2 = 'sleepwalk': not a controller"),
])
def test_a_bad_robot_option_is_one_line_and_exit_2(capsys, argv, message):
    assert main(["trial", "team_2v2_wall_v1", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def swap(text: str, old: str, new: str, count: int = 1) -> str:
    assert text.count(old) >= count, old
    return text.replace(old, new, count)


@pytest.mark.parametrize("change, message", [
    # A second robot named player.
    (lambda t: swap(t, 'name = "player2"', 'name = "player"'),
     "robots[1].name = 'player': robot names must be unique"),
    # A team that is not a goal's side.
    (lambda t: swap(t, 'attacks = "right"', 'attacks = "middle"'),
     "robots[2].attacks = 'middle': must be one of 'left', 'right'"),
    # Four robots on a 2 x 1.8 m field.
    (lambda t: swap(swap(swap(swap(swap(t, "length = 6.0", "length = 2.0"), "width = 5.5",
                                   "width = 1.8"), "mouth_width = 5.1", "mouth_width = 1.4", 2),
                         "box_width = 5.3", "box_width = 1.6", 2),
                    "box_depth = 0.9", "box_depth = 0.5", 2),
     "robots = 4: too many robots for the field"),
])
def test_a_bad_team_world_is_one_line_and_exit_2(tmp_path, capsys, change, message):
    text = find_world("team_2v2_wall_v1").read_text()
    bad = tmp_path / "team_2v2_wall_v1.toml"
    bad.write_text(change(text))
    assert main(["check-world", str(bad), "--scenarios", "1", "--ticks", "5"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"neatsoccer check-world: {bad}: {message}"), err
    assert err.count("\n") == 1
