"""export_population: a checkpoint's whole population as genome files."""

import json

import pytest
from test_evolve import evolve

from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.errors import NeatsoccerError
from neatsoccer.evolution.export import export_population


@pytest.fixture
def run_dir(tiny_experiment, tmp_path):
    exp = tiny_experiment(pop_size=5, extra="[champion]\ncandidates = 2\ntrials = 2\n")
    assert evolve(exp, "--run-dir", tmp_path / "run") == 0
    return tmp_path / "run"


def test_a_checkpoint_population_as_genome_files(run_dir, tmp_path):
    paths = export_population(run_dir, 1, "player", tmp_path / "population")
    assert len(paths) == 5 and all(p.name.startswith("player-gen0001-key") for p in paths)
    # The generation's crowned champion is one of them, with the same genes and network.
    champion = json.loads((run_dir / "champions" / "player-gen0001.json").read_text())
    mine = json.loads(next(p for p in paths
                           if p.name.endswith(f"-key{champion['genome']['key']}.json"))
                      .read_text())
    assert mine["genome"] == champion["genome"] and mine["network"] == champion["network"]
    assert mine["generation"] == 1 and mine["provenance"]["checkpoint"] == "gen-00001.json"
    record = load_genome_file(paths[0])  # each is a genome file evaluate and replay take
    assert record.role == "player" and record.encoder == champion["encoder"]
    defenders = export_population(run_dir, 1, "defender", tmp_path / "defenders")
    assert len(defenders) == 5 and defenders[0].name.startswith("defender-gen0001-key")


def test_no_such_checkpoint_or_role(run_dir, tmp_path):
    with pytest.raises(NeatsoccerError, match="gen-00009"):
        export_population(run_dir, 9, "player", tmp_path / "population")
    with pytest.raises(NeatsoccerError, match="evolves no goalie"):
        export_population(run_dir, 1, "goalie", tmp_path / "population")
