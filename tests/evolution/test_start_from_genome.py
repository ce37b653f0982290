"""Starting a population from one genome file (``start_from``, ``--player-from``): the genome
and mutated copies of it."""

import json
from pathlib import Path

import pytest

from neatsoccer.control.genome_file import genome_genes
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.evolution.start import StartError, is_genome_file, load_start

ROOT = Path(__file__).resolve().parents[2]
PLAYER = ROOT / "genomes" / "phase2-seed1-player.json"
DEFENDER = ROOT / "genomes" / "phase2-seed1-defender.json"
INI = ROOT / "neatsoccer" / "data" / "configs" / "neat_player_edges.ini"


def start(path=PLAYER, encoder="blobs_edges", num_inputs=19, **options):
    return load_start(path, "player", encoder, True, False, num_inputs, 3, ini=INI, **options)


def test_the_genome_and_mutated_copies_of_it_make_generation_0():
    saved = json.loads(PLAYER.read_text())["genome"]
    state = start()
    genomes = state["genomes"]
    assert sorted(genomes) == list(range(1, 51))  # the INI's pop_size, keys from 1
    first = genome_genes(genomes[1])
    assert first["nodes"] == saved["nodes"] and first["connections"] == saved["connections"]
    changed = [k for k in range(2, 51) if genome_genes(genomes[k])["connections"]
               != saved["connections"] or genome_genes(genomes[k])["nodes"] != saved["nodes"]]
    assert len(changed) >= 40  # each copy mutated once (weights almost always move)
    assert all(g.fitness is None for g in genomes.values())
    assert state["generation"] == 0 and state["genome_next"] == 51
    # New structure never reuses the genome's node or innovation numbers.
    assert state["node_next"] > max(n["key"] for n in saved["nodes"])
    assert state["innovation_counter"] >= max(c["innovation"] for c in saved["connections"])
    assert set(state["genome_to_species"]) == set(genomes)


def test_the_same_genome_gives_the_same_start():
    first, second = start(), start()
    assert [genome_genes(g) for g in first["genomes"].values()] == \
        [genome_genes(g) for g in second["genomes"].values()]


def test_a_genome_file_is_told_from_a_checkpoint_manifest(tmp_path):
    assert is_genome_file(PLAYER)
    manifest = tmp_path / "gen-00001.json"
    manifest.write_text(json.dumps({"format": "neatsoccer-checkpoint"}))
    assert not is_genome_file(manifest) and not is_genome_file(tmp_path)


@pytest.mark.parametrize(("path", "encoder", "inputs", "reason"), [
    (DEFENDER, "blobs_edges", 19, "a defender's, not a player's"),
    (PLAYER, "paper7", 7, "encoder = 'blobs_edges'"),
])
def test_a_genome_that_does_not_fit_the_role_is_refused(path, encoder, inputs, reason):
    with pytest.raises(StartError, match=reason):
        start(path, encoder, inputs)


def test_an_experiment_file_names_a_genome_file_as_its_start(tmp_path):
    # docs/baselines.md's team2v2_start.toml, with the shipped player's path made absolute.
    variant = tmp_path / "team2v2_start.toml"
    variant.write_text(f'extends = "team2v2"\ngenerations = 10\n[roles.player]\n'
                       f'start_from = "{PLAYER.as_posix()}"\n')
    state = load_experiment(variant).start_states["player"]
    assert genome_genes(state["genomes"][1])["connections"] == \
        json.loads(PLAYER.read_text())["genome"]["connections"]
