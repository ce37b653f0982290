"""The shipped data and the search path: ids and names resolve from any directory."""

import pytest

from neatsoccer.data import PATH_ENV, search_folders, shipped_folder
from neatsoccer.errors import SpecError
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.evolution.experiment_file import find_experiment
from neatsoccer.world.loading import find_world, list_worlds, load_world

CONFIGS = shipped_folder("configs")




def test_shipped_data_is_inside_the_package():
    worlds = shipped_folder("worlds")
    assert (worlds / "phase2_wall_v1.toml").is_file()
    assert (shipped_folder("configs") / "phase2.toml").is_file()
    assert worlds.parent.name == "data" and worlds.parent.parent.name == "neatsoccer"


def test_ids_and_names_resolve_from_another_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(PATH_ENV, raising=False)
    assert find_world("phase2_v1") == shipped_folder("worlds") / "phase2_v1.toml"
    assert find_experiment("phase2") == shipped_folder("configs") / "phase2.toml"
    assert load_experiment("phase2").config.name == "phase2"
    assert "phase2_wall_v1" in {e.id for e in list_worlds()}


def _user_world(folder, world_id="my_pitch_v1"):
    text = (shipped_folder("worlds") / "phase1_static_v1.toml").read_text()
    text = text.replace('id = "phase1_static_v1"', f'id = "{world_id}"')
    assert f'id = "{world_id}"' in text
    (folder / "worlds").mkdir(parents=True)
    (folder / "worlds" / f"{world_id}.toml").write_text(text)


def test_a_users_worlds_and_experiments_are_found_on_the_path(tmp_path, monkeypatch):
    project, elsewhere = tmp_path / "project", tmp_path / "elsewhere"
    elsewhere.mkdir()
    _user_world(project)
    (project / "configs").mkdir()
    (project / "configs" / "mine.toml").write_text(
        (CONFIGS / "phase1.toml").read_text().replace('name = "phase1"', 'name = "mine"')
        .replace('neat_config = "', f'neat_config = "{CONFIGS}/'))
    monkeypatch.chdir(elsewhere)
    monkeypatch.delenv(PATH_ENV, raising=False)
    with pytest.raises(SpecError, match="unknown world"):
        find_world("my_pitch_v1")
    with pytest.raises(SpecError, match="unknown experiment.*phase2"):
        find_experiment("mine")
    monkeypatch.setenv(PATH_ENV, str(project))
    assert load_world("my_pitch_v1").id == "my_pitch_v1"
    assert load_experiment("mine").config.name == "mine"
    assert search_folders("worlds")[0] == project / "worlds"


def test_the_current_directory_is_a_project_folder(tmp_path, monkeypatch):
    _user_world(tmp_path)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(PATH_ENV, raising=False)
    assert find_world("my_pitch_v1") == tmp_path / "worlds" / "my_pitch_v1.toml"
    assert "my_pitch_v1" in {e.id for e in list_worlds()}
