"""Experiment files that extend others: a variant lists only what it changes."""

import pytest

from neatsoccer.data import PATH_ENV, shipped_folder
from neatsoccer.errors import SpecError
from neatsoccer.evolution.experiment import load_experiment

SHIPPED = shipped_folder("configs")


def write(folder, name, text):
    path = folder / name
    path.write_text(text)
    return path


def test_a_variant_inherits_every_key_it_does_not_set(tmp_path):
    base = write(tmp_path, "base.toml", f'''
description = "the base"
world = "phase2_wall_v1"
generations = 7
goalie_modes = ["static", "track"]
[roles.player]
neat_config = "{SHIPPED}/neat_player.ini"
kick_threshold = 0.4
fitness = {{ module = "player_composite", weights = {{ goals_scored = 10, wild_kicks = 5 }} }}
[roles.defender]
neat_config = "{SHIPPED}/neat_defender.ini"
kick = false
[camera.noise]
pixel_sigma = 7.0
''')
    variant = write(tmp_path, "variant.toml", '''
extends = "base.toml"
generations = 9
goalie_modes = ["active"]
[roles.player]
fitness.weights = { wild_kicks = 50 }
[camera.noise]
colour_jitter = 3.0
''')
    parent, child = load_experiment(base).config, load_experiment(variant).config
    assert (parent.name, child.name) == ("base", "variant")  # a file's name is its own
    assert (parent.description, child.description) == ("the base", "")
    assert (child.world, child.generations, child.goalie_modes) == \
        ("phase2_wall_v1", 9, ("active",))  # an array replaces the parent's whole
    assert child.roles["player"].kick_threshold == 0.4  # tables merge key by key
    assert child.roles["player"].fitness == {"module": "player_composite",
                                             "weights": {"goals_scored": 10, "wild_kicks": 50}}
    assert child.roles["defender"] == parent.roles["defender"]
    assert (child.camera.noise.pixel_sigma, child.camera.noise.colour_jitter) == (7.0, 3.0)


def test_a_shipped_parent_by_name_keeps_its_own_relative_paths(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(PATH_ENV, raising=False)
    variant = write(tmp_path, "longer.toml", 'extends = "phase2"\ngenerations = 40\n')
    experiment = load_experiment(variant)
    assert experiment.config.generations == 40 and experiment.config.name == "longer"
    assert experiment.neat_configs["player"] == SHIPPED / "neat_player_edges.ini"
    # Beside a file of the same name, the file beside it wins over the shipped one.
    write(tmp_path, "phase2.toml", (SHIPPED / "phase1_static.toml").read_text()
          .replace('"neat_player.ini"', f'"{SHIPPED}/neat_player.ini"'))
    write(tmp_path, "longer.toml", 'extends = "phase2.toml"\n')
    assert load_experiment(variant).config.evolved == ("player",)


@pytest.mark.parametrize("text, key, value, expected", [
    ('extends = "nowhere.toml"\n', "extends", "'nowhere.toml'", "no such experiment"),
    ("extends = 3\n", "extends", "3", "must be a string"),
    ('extends = "b.toml"\n', "extends", "'a.toml'", "cycle (a.toml -> b.toml -> a.toml)"),
])
def test_bad_parents_name_the_file_the_key_and_the_value(tmp_path, text, key, value,
                                                         expected):
    a = write(tmp_path, "a.toml", text)
    write(tmp_path, "b.toml", 'extends = "a.toml"\n')
    with pytest.raises(SpecError) as caught:
        load_experiment(a)
    message = str(caught.value)
    assert message.startswith(f"{tmp_path / ('b.toml' if 'cycle' in expected else 'a.toml')}"
                              f": {key} = {value}: "), message
    assert expected in message


def test_a_bad_key_is_blamed_on_the_file_that_set_it(tmp_path):
    write(tmp_path, "base.toml", 'extends = "phase2"\n[roles.player]\nencodr = "blobs"\n')
    child = write(tmp_path, "child.toml", 'extends = "base.toml"\ntrials = 0\n')
    with pytest.raises(SpecError, match=r"base\.toml: roles\.player\.encodr = 'blobs'"):
        load_experiment(child)
    write(tmp_path, "base.toml", 'extends = "phase2"\n')
    with pytest.raises(SpecError, match=r"child\.toml: trials = 0: must be >= 1"):
        load_experiment(child)


def test_the_shipped_set_is_small_and_its_variants_say_only_what_they_change():
    experiments = sorted(SHIPPED.glob("*.toml"))
    assert len(experiments) <= 13
    roots = [p.stem for p in experiments if "extends" not in p.read_text()]
    # team2v2 is a root: it evolves one role only, which no other experiment's roles give.
    assert roots == ["phase1_static", "phase2", "study", "team2v2"]
    for path in experiments:
        if path.stem not in roots:
            assert "seed = " not in path.read_text() and "ticks = " not in path.read_text()


def test_inherited_paths_in_arrays_of_tables_are_made_absolute(tmp_path):
    from neatsoccer.evolution.experiment_file import read_experiment

    parent_folder = tmp_path / "parent"
    parent_folder.mkdir()
    write(parent_folder, "base.toml", 'world = "w.toml"\nmore_worlds = ["a.toml", "id_v1"]\n'
          '[[conditions]]\nworld = "c.toml"\ndefender = "d.json"\nplayer = "chase"\n')
    child = write(tmp_path, "child.toml", 'extends = "parent/base.toml"\n')
    data, _ = read_experiment(child)
    assert data["world"] == str(parent_folder / "w.toml")
    assert data["more_worlds"] == [str(parent_folder / "a.toml"), "id_v1"]
    assert data["conditions"][0] == {"world": str(parent_folder / "c.toml"),
                                     "defender": str(parent_folder / "d.json"),
                                     "player": "chase"}
