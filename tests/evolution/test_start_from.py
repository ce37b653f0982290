"""Starting a population from another run's checkpoint (``--player-from``, ``start_from``)."""

import hashlib
import json
import pickle
import re
import shutil

import pytest
from test_evolve import champions_of, evolve, stats_of

from neatsoccer.cli import main
from neatsoccer.evolution.experiment import load_experiment, with_overrides
from neatsoccer.evolution.loop import Coevolution
from neatsoccer.evolution.storage import load_checkpoint


@pytest.fixture
def phase1_run(experiment_writer, tmp_path):
    """A finished two-generation phase-1 run (players only)."""
    exp = experiment_writer(tmp_path / "p1", phase=1, generations=2)
    run_dir = tmp_path / "p1run"
    assert evolve(exp, "--run-dir", run_dir) == 0
    return run_dir


def population(run_dir, generation, role="player"):
    return load_checkpoint(run_dir / "checkpoints" / f"gen-{generation:05d}.json")[
        "run"]["populations"][role]


def genes(state):
    return {key: (sorted(g.nodes), sorted(g.connections),
                  [round(c.weight, 12) for _, c in sorted(g.connections.items())])
            for key, g in state["genomes"].items()}


def test_phase2_players_start_from_a_phase1_population(phase1_run, tiny_experiment, tmp_path):
    exp = tiny_experiment(generations=2)
    run_dir = tmp_path / "p2"
    assert evolve(exp, "--run-dir", run_dir, "--player-from", phase1_run) == 0
    source = population(phase1_run, 2)
    started = population(run_dir, 0)
    assert genes(started) == genes(source)
    assert started["generation"] == 0 and source["generation"] == 2
    assert all(g.fitness is None for g in started["genomes"].values())
    assert sorted(started["species"]) == sorted(source["species"])
    for species in started["species"].values():
        assert (species.created, species.last_improved, species.fitness_history) == (0, 0, [])
    # Genome and innovation counters continue, so new genomes never reuse a source key.
    assert started["genome_next"] == source["genome_next"]
    assert started["innovation_counter"] == source["innovation_counter"]
    new_keys = set(population(run_dir, 1)["genomes"]) - set(source["genomes"])
    assert new_keys and min(new_keys) >= source["genome_next"]
    # The defenders start from random, as without a start.
    fresh = tmp_path / "fresh"
    assert evolve(exp, "--run-dir", fresh) == 0
    assert genes(population(run_dir, 0, "defender")) == genes(population(fresh, 0, "defender"))
    assert genes(started) != genes(population(fresh, 0))
    # The run keeps its own copy of the start, and names it in its config.
    config = json.loads((run_dir / "experiment.json").read_text())
    assert config["roles"]["player"]["start_from"] == "start/player/gen-00002.json"
    assert config["roles"]["defender"]["start_from"] == ""
    assert (run_dir / "start" / "player" / "gen-00002.pkl").is_file()
    assert [line["generation"] for line in stats_of(run_dir)] == [0, 1]
    assert (run_dir / "champions" / "player-gen0000.json").is_file()


def test_same_start_same_run_and_resume_without_the_source(phase1_run, tiny_experiment,
                                                             tmp_path):
    exp = tiny_experiment(generations=2)
    checkpoint = phase1_run / "checkpoints" / "gen-00001.json"
    assert evolve(exp, "--run-dir", tmp_path / "a", "--player-from", checkpoint) == 0
    assert evolve(exp, "--run-dir", tmp_path / "b", "--player-from", checkpoint) == 0
    assert stats_of(tmp_path / "a") == stats_of(tmp_path / "b")
    assert champions_of(tmp_path / "a") == champions_of(tmp_path / "b")
    assert genes(population(tmp_path / "a", 0)) == genes(population(phase1_run, 1))
    # Started but stopped before its first checkpoint: resuming reads the run's own copy.
    Coevolution.start(load_experiment(exp), tmp_path / "c")  # a random start, for contrast
    started = with_overrides(load_experiment(exp), player_from=str(checkpoint))
    Coevolution.start(started, tmp_path / "d")
    assert not (tmp_path / "d" / "checkpoints").exists()
    # A start read from a run directory is the newest checkpoint when read, even if the run
    # moves on before the new one starts.
    newest = with_overrides(load_experiment(exp), player_from=str(phase1_run))
    assert main(["resume", str(phase1_run), "--generations", "3", "--quiet"]) == 0
    Coevolution.start(newest, tmp_path / "e")
    assert sorted(p.name for p in (tmp_path / "e" / "start" / "player").iterdir()) == [
        "gen-00002.json", "gen-00002.pkl"]
    shutil.rmtree(phase1_run)
    assert main(["resume", str(tmp_path / "d"), "--quiet"]) == 0
    assert stats_of(tmp_path / "d") == stats_of(tmp_path / "a")
    assert main(["resume", str(tmp_path / "c"), "--quiet"]) == 0
    assert stats_of(tmp_path / "c") != stats_of(tmp_path / "a")


def test_start_from_in_the_experiment_file(phase1_run, tiny_experiment, tmp_path):
    relative = "../p1run/checkpoints/gen-00002.json"
    exp = tiny_experiment(generations=1)
    text = exp.read_text().replace('recurrent = false\n\n[roles.defender]',
                                   f'recurrent = false\nstart_from = "{relative}"\n\n'
                                   '[roles.defender]', 1)
    assert text != exp.read_text()
    exp.write_text(text)
    assert (exp.parent / relative).is_file()
    assert evolve(exp, "--run-dir", tmp_path / "run") == 0
    assert genes(population(tmp_path / "run", 0)) == genes(population(phase1_run, 2))


def error_of(capsys, *args) -> str:
    assert evolve(*args) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    return lines[0]


def test_bad_starts_are_one_line_and_exit_2(phase1_run, tiny_experiment, experiment_writer,
                                            tmp_path, capsys):
    exp = tiny_experiment(generations=1)
    run_dir = tmp_path / "run"
    line = error_of(capsys, exp, "--run-dir", run_dir, "--player-from", tmp_path / "nope")
    assert "--player-from" in line and "no such checkpoint" in line
    line = error_of(capsys, exp, "--run-dir", run_dir, "--defender-from", phase1_run)
    assert "--defender-from" in line and "no defender population (it has: player)" in line
    line = error_of(capsys, exp, "--run-dir", run_dir, "--player-from", tmp_path / "p1")
    assert "no checkpoint" in line
    phase1 = experiment_writer(tmp_path / "p1b", phase=1, generations=1)
    line = error_of(capsys, phase1, "--run-dir", run_dir, "--defender-from", phase1_run)
    assert "evolves no defender" in line
    assert not run_dir.exists()

    # Another encoder, said by the source run's config...
    config = json.loads((phase1_run / "experiment.json").read_text())
    config["roles"]["player"]["encoder"] = "blobs"
    (phase1_run / "experiment.json").write_text(json.dumps(config))
    line = error_of(capsys, exp, "--run-dir", run_dir, "--player-from", phase1_run)
    assert "encoder = 'blobs', this experiment's have 'paper7'" in line

    # ...or by the genomes themselves, in a checkpoint outside any run.
    bare = tmp_path / "bare"
    bare.mkdir()
    for name in ("gen-00002.json", "gen-00002.pkl"):
        shutil.copy(phase1_run / "checkpoints" / name, bare / name)
    saved = pickle.loads((bare / "gen-00002.pkl").read_bytes())
    genome = next(iter(saved["run"]["populations"]["player"]["genomes"].values()))
    connection = next(iter(genome.connections.values()))
    genome.connections[(-40, 0)] = connection
    blob = pickle.dumps(saved)
    (bare / "gen-00002.pkl").write_bytes(blob)
    line = error_of(capsys, exp, "--run-dir", run_dir, "--player-from", bare / "gen-00002.json")
    assert "corrupt" in line
    manifest = json.loads((bare / "gen-00002.json").read_text())
    manifest["sha256"] = hashlib.sha256(blob).hexdigest()
    (bare / "gen-00002.json").write_text(json.dumps(manifest))
    line = error_of(capsys, exp, "--run-dir", run_dir, "--player-from", bare / "gen-00002.json")
    assert f"genome {genome.key} reads input 40, this role has 7 inputs" in line
    assert not run_dir.exists()


def test_start_is_refused_on_resume(phase1_run, tiny_experiment, tmp_path, capsys):
    exp = tiny_experiment(generations=1)
    run_dir = tmp_path / "run"
    assert evolve(exp, "--run-dir", run_dir) == 0
    before = stats_of(run_dir)
    line = error_of(capsys, exp, "--run-dir", run_dir, "--resume", "--player-from", phase1_run)
    assert "--player-from starts a new run" in line
    assert stats_of(run_dir) == before


def _with_encoder(exp, encoder, inputs):
    """The tiny experiment's player reading ``encoder``, its INI with ``inputs`` inputs."""
    line = 'neat_config = "neat_player.ini"'
    exp.write_text(exp.read_text().replace(line, f'{line}\nencoder = "{encoder}"'))
    ini = exp.parent / "neat_player.ini"
    ini.write_text(re.sub(r"(?m)^num_inputs\s*=.*$", f"num_inputs = {inputs}", ini.read_text()))
    return exp


def test_a_wider_encoder_starts_from_the_narrower_ones_population(experiment_writer, tmp_path,
                                                                   capsys):
    narrow = _with_encoder(experiment_writer(tmp_path / "n", phase=1, generations=1),
                           "blobs_edges", 19)
    assert evolve(narrow, "--run-dir", tmp_path / "nrun") == 0
    wide = _with_encoder(experiment_writer(tmp_path / "w", generations=2),
                         "blobs_edges_motion", 23)
    assert evolve(wide, "--run-dir", tmp_path / "wrun", "--player-from", tmp_path / "nrun") == 0
    assert genes(population(tmp_path / "wrun", 0)) == genes(population(tmp_path / "nrun", 1))
    assert (tmp_path / "wrun" / "champions" / "player-gen0001.json").is_file()
    # Not the other way, nor to an encoder whose inputs do not begin with the source's.
    line = error_of(capsys, narrow, "--run-dir", tmp_path / "back", "--player-from",
                    tmp_path / "wrun")
    assert "encoder = 'blobs_edges_motion', this experiment's have 'blobs_edges'" in line
    plain = _with_encoder(experiment_writer(tmp_path / "p", generations=1), "blobs", 17)
    line = error_of(capsys, plain, "--run-dir", tmp_path / "plain", "--player-from",
                    tmp_path / "nrun")
    assert "encoder = 'blobs_edges', this experiment's have 'blobs'" in line
