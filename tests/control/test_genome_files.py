"""Genome files round-trip; foreign, damaged and misfit files are clear errors."""

import dataclasses
import json
import textwrap

import pytest

from neatsoccer.control.genome_file import (
    GenomeRecord,
    genome_genes,
    load_genome_file,
    save_genome_file,
)
from neatsoccer.control.neat_controller import NetworkController, OutputMap
from neatsoccer.control.network import NetworkSpec
from neatsoccer.control.protocol import Stop
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.control.scripted import Chaser
from neatsoccer.errors import SpecError


@pytest.fixture
def player_record(neat_config, grown_genomes):
    config = neat_config()
    genome = grown_genomes(config, 1, 20, seed=9)[0]
    return GenomeRecord(role="player", robot="player", world="phase2_v1", encoder="paper7",
                        outputs=OutputMap(kick=True),
                        network=NetworkSpec.from_genome(genome, config.genome_config),
                        genes=genome_genes(genome), fitness={"primary": 12.5},
                        generation=3, seed=1)


def test_round_trip_and_controller(tmp_path, player_record, phase2):
    path = save_genome_file(player_record, tmp_path / "champ.json")
    data = json.loads(path.read_text())
    assert data["format"] == "neatsoccer-genome" and data["version"] == 1
    assert data["provenance"]["neat-python"] == "2.0.0"
    loaded = load_genome_file(path)
    assert loaded.network == player_record.network and loaded.outputs.drive == "wheels"
    steer = dataclasses.replace(player_record, outputs=OutputMap(drive="steer"))
    assert load_genome_file(save_genome_file(steer, tmp_path / "s.json")).outputs == \
        OutputMap(drive="steer")
    del data["outputs"]["drive"]  # files written before the drive setting drive the wheels
    (tmp_path / "old.json").write_text(json.dumps(data))
    assert load_genome_file(tmp_path / "old.json").outputs.drive == "wheels"
    assert loaded.generation == 3 and loaded.fitness == {"primary": 12.5}
    controller = loaded.controller(phase2)
    assert isinstance(controller, NetworkController)
    assert repr(controller) == "champ.json"
    assert len(data["genome"]["connections"]) >= 1


def test_resolve_names(tmp_path, player_record, phase2):
    path = save_genome_file(player_record, tmp_path / "p.json")
    assert isinstance(resolve_controller(str(path), phase2, "player"), NetworkController)
    assert repr(resolve_controller("goalie", phase2, "goalie")) == "goalie:active"
    assert repr(resolve_controller("goalie:track", phase2, "goalie")) == "goalie:track"
    assert isinstance(resolve_controller("stop", phase2, "defender"), Stop)
    assert isinstance(resolve_controller("chase", phase2, "defender"), Chaser)
    assert isinstance(resolve_controller("neatsoccer.control.scripted:Chaser", phase2,
                                         "defender"), Chaser)


def test_user_controller_from_module(tmp_path, monkeypatch, phase2):
    (tmp_path / "my_bots.py").write_text(textwrap.dedent("""
        from neatsoccer.world.state import Action
        class Spinner:
            def reset(self, rng): pass
            def act(self, observation): return Action(-1.0, 1.0)
        class Broken:
            pass
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    assert type(resolve_controller("my_bots:Spinner", phase2, "player")).__name__ == "Spinner"
    with pytest.raises(SpecError, match="needs methods reset"):
        resolve_controller("my_bots:Broken", phase2, "player", key="--player")
    with pytest.raises(SpecError, match="has no 'Nope'"):
        resolve_controller("my_bots:Nope", phase2, "player")
    with pytest.raises(SpecError, match="cannot import 'no_such_mod'"):
        resolve_controller("no_such_mod:X", phase2, "player")
    with pytest.raises(SpecError, match="--goalie = 'goalie:dozing': unknown goalie mode"):
        resolve_controller("goalie:dozing", phase2, "goalie", key="--goalie")


def test_bad_genome_files(tmp_path, player_record, phase2):
    with pytest.raises(SpecError, match="no such genome file"):
        load_genome_file(tmp_path / "missing.json")
    (tmp_path / "junk.json").write_text("{not json")
    with pytest.raises(SpecError, match="junk.json: not a genome file"):
        load_genome_file(tmp_path / "junk.json")
    (tmp_path / "other.json").write_text(json.dumps({"format": "something-else"}))
    with pytest.raises(SpecError, match="format = 'something-else': not a neatsoccer genome"):
        load_genome_file(tmp_path / "other.json")
    data = player_record.to_json()
    data["version"] = 99
    (tmp_path / "future.json").write_text(json.dumps(data))
    with pytest.raises(SpecError, match="version = 99: unsupported"):
        load_genome_file(tmp_path / "future.json")
    data = player_record.to_json()
    data["encoder"] = "blobs"  # 7-input network, but blobs gives more inputs
    (tmp_path / "misfit.json").write_text(json.dumps(data))
    with pytest.raises(SpecError, match=r"misfit.json: network.inputs = 7: encoder 'blobs'"):
        load_genome_file(tmp_path / "misfit.json").controller(phase2)
    data = player_record.to_json()
    data["outputs"]["drive"] = "tank"
    (tmp_path / "drive.json").write_text(json.dumps(data))
    with pytest.raises(SpecError, match=r"drive.json: outputs.drive = 'tank': valid: wheels"):
        load_genome_file(tmp_path / "drive.json")
    data = player_record.to_json()
    del data["network"]["nodes"][0]["bias"]
    (tmp_path / "damaged.json").write_text(json.dumps(data))
    with pytest.raises(SpecError, match="damaged network"):
        load_genome_file(tmp_path / "damaged.json")
