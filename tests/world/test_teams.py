"""Team worlds: n vs m robots, each on the team of the goal it attacks, with a role name."""

import math

import numpy as np
import pytest

from neatsoccer.control.scripted import Chaser
from neatsoccer.errors import SpecError
from neatsoccer.kernels import numba_imports
from neatsoccer.sim.trial import observation
from neatsoccer.world.check import check_world, random_actions
from neatsoccer.world.loading import load_world, load_world_file
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.state import Action
from neatsoccer.world.world import World

TEAM_WORLDS = {
    # world id: (team left's roles, team right's roles), in file order
    "team_2v1_wall_v1": (("player", "player"), ("goalie", "defender")),
    "team_2v2_wall_v1": (("player", "player"), ("defender", "defender")),
    "team_2v2_goalies_wall_v1": (("player", "player", "goalie"),
                                 ("defender", "defender", "goalie")),
    "team_3v3_wall_v1": (("player", "player", "goalie"), ("defender", "defender", "goalie")),
}


@pytest.mark.parametrize("world_id", TEAM_WORLDS)
def test_shipped_team_worlds_hold_their_teams_and_pass_check_world(world_id):
    spec = load_world(world_id)
    left, right = TEAM_WORLDS[world_id]
    assert tuple(r.role for r in spec.team("left")) == left
    assert tuple(r.role for r in spec.team("right")) == right
    assert set(spec.teams) == {"left", "right"}
    # The study's geometry: goals across the end walls, but for 0.2 m posts.
    for goal in spec.goals:
        assert goal.mouth_width == pytest.approx(spec.field.width - 0.4)
    # Every robot's colour is its own; the first of each team wears its role's study colour.
    colours = [r.colour for r in spec.robots]
    assert len(set(colours)) == len(colours)
    assert spec.team("left")[0].colour == "green" and spec.team("right")[0].colour in (
        "grey", "yellow")
    assert {r.colour for r in spec.robots if r.role == "goalie" and r.attacks == "right"} <= \
        {"yellow"}
    result = check_world(spec, scenarios=3, ticks=80)
    assert result.ok, result.problems


def test_the_3v3_world_is_larger_than_the_study_field():
    study, big = load_world("phase2_wall_v1"), load_world("team_3v3_wall_v1")
    assert big.field.length * big.field.width > study.field.length * study.field.width
    assert len(big.robots) == 6


def test_team_helpers_in_spec_view_and_state():
    spec = load_world("team_2v2_goalies_wall_v1")
    assert [r.name for r in spec.teammates("player")] == ["player2", "goalie2"]
    assert [r.name for r in spec.opponents("player")] == ["defender", "defender2", "goalie"]
    assert spec.robot("goalie2").team == "left" and spec.robot("goalie2").defends == "right"
    assert spec.is_team_world and not load_world("phase2_wall_v1").is_team_world
    view = World(spec, draw_scenario(spec, np.random.default_rng(3))).view()
    assert list(view.robots) == list(spec.robot_names)  # the view holds every robot
    assert [r.name for r in view.team("right")] == ["defender", "defender2", "goalie"]
    assert [r.name for r in view.teammates("defender2")] == ["defender", "goalie"]
    assert [r.name for r in view.opponents("goalie")] == ["player", "player2", "goalie2"]
    assert view.robot("player2").team == "left"
    # The study's 1 vs 1 with a goalie is one case: the goalie is the defender's teammate.
    phase2 = load_world("phase2_wall_v1")
    assert [r.name for r in phase2.teammates("defender")] == ["goalie"]
    assert [r.name for r in phase2.opponents("player")] == ["goalie", "defender"]


def test_a_team_world_is_deterministic():
    spec = load_world("team_3v3_wall_v1")

    def play(seed):
        rng = np.random.default_rng(seed)
        world = World.from_rng(spec, rng)
        rows, events = [], []
        for _ in range(60):
            events += world.step(random_actions(world, rng))
            view = world.view()
            rows.append([v for r in view.robots.values() for v in (r.x, r.y, r.heading)])
        return np.asarray(rows), events

    first, second, other = play(5), play(5), play(6)
    assert np.array_equal(first[0], second[0]) and first[1] == second[1]
    assert first[0].shape == (60, 18)
    assert not np.array_equal(first[0], other[0])


# -- bad team worlds ------------------------------------------------------------------------

ROBOT = '''
[[robots]]
name = "{name}"
role = "{role}"
attacks = "{attacks}"
colour = "{colour}"
start = {{ x = [{x}, {x}], y = [{y}, {y}] }}
'''


def team_file(tmp_path, robots, length=6.0, width=5.5, name="bad_team_v1"):
    """A world file of this field, 1 m goal mouths and these robots."""
    head = f'''id = "{name}"
[field]
length = {length}
width = {width}
[[goals]]
side = "left"
colour = "blue"
mouth_width = 1.0
box_width = 1.2
box_depth = 0.5
[[goals]]
side = "right"
colour = "purple"
mouth_width = 1.0
box_width = 1.2
box_depth = 0.5
[ball]
colour = "red"
'''
    body = "".join(ROBOT.format(**robot) for robot in robots)
    path = tmp_path / f"{name}.toml"
    path.write_text(head + body)
    return path


def robot(name, role="player", attacks="left", colour="green", x=1.0, y=0.0):
    return {"name": name, "role": role, "attacks": attacks, "colour": colour, "x": x, "y": y}


def test_free_form_roles_need_a_colour(tmp_path):
    spec = load_world_file(team_file(tmp_path, [robot("striker", role="striker2",
                                                      colour="cyan")]))
    assert spec.robot("striker").role == "striker2"
    path = team_file(tmp_path, [robot("striker", role="striker2", colour="")])
    with pytest.raises(SpecError, match=r"robots\[0\]\.role = 'striker2': must be one of "
                                        r"'player', 'defender', 'goalie', or come with a colour"):
        load_world_file(path)
    with pytest.raises(SpecError, match=r"robots\[0\]\.role = 'wing back': must be a role name"):
        load_world_file(team_file(tmp_path, [robot("w", role="wing back")]))


@pytest.mark.parametrize("robots, key, reason", [
    ([robot("a"), robot("a", colour="cyan", y=1.0)], r"robots\[1\]\.name = 'a'",
     "robot names must be unique"),
    ([robot("a"), robot("b", attacks="middle", colour="cyan", y=1.0)],
     r"robots\[1\]\.attacks = 'middle'", "must be one of 'left', 'right'"),
    ([robot("a"), robot("b", colour="green", y=1.0)], r"robots\[1\]\.colour = 'green'",
     "already the colour of robot 'a'"),
])
def test_bad_team_worlds_name_the_key(tmp_path, robots, key, reason):
    with pytest.raises(SpecError, match=f"{key}: {reason}") as info:
        load_world_file(team_file(tmp_path, robots))
    assert "\n" not in str(info.value)


def test_too_many_robots_for_the_field(tmp_path):
    colours = ["green", "cyan", "orange", "grey", "black", "yellow"]
    crowd = [robot(f"r{i}", attacks="left" if i % 2 else "right", colour=colours[i],
                   x=-0.6 + 0.4 * (i % 3), y=-0.5 + 0.5 * (i // 3)) for i in range(6)]
    # Six robots fit a 6 x 5.5 m field; on 2 x 1.8 m they would cover more than a quarter.
    assert len(load_world_file(team_file(tmp_path, crowd)).robots) == 6
    small = team_file(tmp_path, crowd, length=2.0, width=1.8)
    with pytest.raises(SpecError, match=r"robots = 6: too many robots for the field: .* of its "
                                        r"3\.6 m\^2"):
        load_world_file(small)


@pytest.mark.skipif(not numba_imports(), reason="numba is not installed")
@pytest.mark.parametrize("world_id", ["team_2v2_goalies_wall_v1", "team_3v3_wall_v1"])
def test_the_compiled_tick_plays_team_worlds_to_the_bit(world_id):
    spec = load_world(world_id)
    kinds: set[str] = set()
    chaser = Chaser()
    for seed in range(3):
        rng = np.random.default_rng([11, seed])
        scenario = draw_scenario(spec, rng)
        reference, compiled = World(spec, scenario, "numpy"), World(spec, scenario, "numba")
        assert compiled.compiled_tick is not None
        for tick in range(150):
            # Mostly the ball chaser's commands, so that robots reach the ball and each other;
            # now and then random ones.
            view = reference.view()
            actions = {name: chaser.act(observation(view, name)) if rng.random() < 0.8 else
                       Action(float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)), True)
                       for name in spec.robot_names}
            events = reference.step(actions)
            assert compiled.step(actions) == events, tick
            assert compiled.view() == reference.view(), tick
            kinds |= {e.kind for e in events}
    assert {"kick", "collision", "touch"} <= kinds, kinds
    assert math.isfinite(compiled.view().ball.x)
