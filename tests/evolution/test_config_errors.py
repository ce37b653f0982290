"""Bad experiment files, NEAT INIs and checkpoints: one line on stderr, exit status 2."""

import re
from pathlib import Path

import pytest

from neatsoccer.cli import main
from neatsoccer.evolution.experiment import load_experiment
from neatsoccer.evolution.population import RolePopulation


def run_cli(capsys, *args):
    code = main([*map(str, args), "--quiet"])
    err = capsys.readouterr().err
    return code, err


CASES = [
    ("unknown key", "trials = 2", "trials = 2\ncolour = 1", "colour = 1: unknown key"),
    ("wrong type", "ticks = 20", 'ticks = "long"', "ticks = 'long': must be an integer"),
    ("unknown encoder", 'neat_config = "neat_player.ini"',
     'neat_config = "neat_player.ini"\nencoder = "x"', "roles.player.encoder = 'x'"),
    ("unknown drive", 'neat_config = "neat_player.ini"',
     'neat_config = "neat_player.ini"\ndrive = "tank"',
     "roles.player.drive = 'tank': valid: wheels, steer"),
    ("unknown fitness module", 'neat_config = "neat_player.ini"',
     'neat_config = "neat_player.ini"\nfitness = { module = "nope" }',
     "roles.player.fitness.module = 'nope'"),
    ("unknown fitness term", 'neat_config = "neat_player.ini"',
     'neat_config = "neat_player.ini"\nfitness = { module = "player_composite", '
     'weights = { dribble = 2 } }', "roles.player.fitness.weights.dribble = 2"),
    ("unknown backend", 'kind = "serial"', 'kind = "gpu"', "backend.kind = 'gpu'"),
    ("missing INI", 'neat_config = "neat_player.ini"', 'neat_config = "nope.ini"',
     "roles.player.neat_config ="),
    ("unknown world", 'world = "phase2_v1"', 'world = "phase9_v1"', "world = 'phase9_v1'"),
    ("unknown goalie mode in the mix", "trials = 2",
     'trials = 2\ngoalie_modes = ["track", "asleep"]',
     "goalie_modes = 'asleep': unknown goalie mode"),
    ("more goalie modes than trials", "trials = 2",
     'trials = 2\ngoalie_modes = ["static", "track", "active"]',
     "goalie_modes = ['static', 'track', 'active']: more modes than trials (2)"),
    ("unknown way to combine trials", "trials = 2", 'trials = 2\ncombine_trials = "median"',
     "combine_trials = 'median': must be one of sum, worst_condition, condition_rank"),
    ("candidates without re-judging", 'kind = "serial"',
     'kind = "serial"\n[champion]\ncandidates = 3', "champion.candidates = 3: needs trials > 0"),
    ("no champion candidates", 'kind = "serial"', 'kind = "serial"\n[champion]\ncandidates = 0',
     "champion.candidates = 0: must be >= 1"),
]


@pytest.mark.parametrize("what, old, new, message", CASES, ids=[c[0] for c in CASES])
def test_bad_experiment_file(tiny_experiment, tmp_path, capsys, what, old, new, message):
    path = tiny_experiment()
    path.write_text(path.read_text().replace(old, new, 1))
    code, err = run_cli(capsys, "evolve", path, "--run-dir", tmp_path / "run")
    assert code == 2
    assert err.count("\n") == 1, err
    assert str(path) in err and message in err, err
    assert not (tmp_path / "run").exists()


def test_goalie_mix_and_curriculum_are_exclusive(tiny_experiment, tmp_path, capsys):
    path = tiny_experiment(extra='[[curriculum]]\ngoalie = "static"\n')
    path.write_text(path.read_text().replace("trials = 2", 'trials = 2\ngoalie_modes = ["track"]'))
    code, err = run_cli(capsys, "evolve", path, "--run-dir", tmp_path / "run")
    assert code == 2 and err.count("\n") == 1, err
    assert str(path) in err
    assert "goalie_modes = ['track']: cannot be combined with a [[curriculum]]" in err


@pytest.mark.parametrize("stage, message", [
    ('goalie = "track"\ngoalie_modes = ["static"]',
     "curriculum[0].goalie_modes = ['static']: a stage takes goalie (here 'track') or "
     "goalie_modes, not both"),
    ("until_generation = 2", "curriculum[0].goalie: missing: a stage needs goalie"),
    ('goalie_modes = ["static", "sleepy"]', "goalie_modes = 'sleepy': unknown goalie mode"),
    ('goalie_modes = ["static", "track", "active"]',
     "curriculum[0].goalie_modes = ['static', 'track', 'active']: more modes than trials (2)"),
])
def test_bad_curriculum_stage(tiny_experiment, tmp_path, capsys, stage, message):
    path = tiny_experiment(extra=f"[[curriculum]]\n{stage}\n")
    code, err = run_cli(capsys, "evolve", path, "--run-dir", tmp_path / "run")
    assert code == 2 and err.count("\n") == 1, err
    assert str(path) in err and message in err, err
    assert not (tmp_path / "run").exists()


@pytest.mark.parametrize("old, new, message", [
    ("num_inputs              = 7", "num_inputs              = 9",
     "DefaultGenome.num_inputs = 9: must be 7"),
    ("num_outputs             = 3", "num_outputs             = 2",
     "DefaultGenome.num_outputs = 2: must be 3"),
    ("feed_forward            = True", "feed_forward            = True\nweight_mutat_rate = 0.1",
     "DefaultGenome.weight_mutat_rate = '0.1': unknown key"),
    ("[DefaultStagnation]", "[Stagnation]", "[DefaultStagnation]: section is missing"),
])
def test_bad_neat_ini(tiny_experiment, tmp_path, capsys, old, new, message):
    path = tiny_experiment()
    ini = path.parent / "neat_player.ini"
    ini.write_text(ini.read_text().replace(old, new, 1))
    code, err = run_cli(capsys, "evolve", path, "--run-dir", tmp_path / "run")
    assert code == 2 and err.count("\n") == 1, err
    assert str(ini) in err and message in err, err


def test_corrupt_and_foreign_checkpoints(tiny_experiment, tmp_path, capsys):
    path = tiny_experiment()
    run_dir = tmp_path / "run"
    assert main(["evolve", str(path), "--run-dir", str(run_dir), "--quiet"]) == 0
    data = run_dir / "checkpoints" / "gen-00002.pkl"
    data.write_bytes(data.read_bytes()[:-10] + b"0123456789")
    code, err = run_cli(capsys, "resume", run_dir)
    assert code == 2 and err.count("\n") == 1 and "checkpoint data is corrupt" in err
    manifest = run_dir / "checkpoints" / "gen-00002.json"
    manifest.write_text('{"format": "something-else"}')
    code, err = run_cli(capsys, "resume", run_dir)
    assert code == 2 and "format = 'something-else': not a neatsoccer checkpoint" in err
    code, err = run_cli(capsys, "resume", tmp_path / "nowhere")
    assert code == 2 and "not a run directory" in err


def test_population_state_reads_counters_without_advancing_them(tiny_experiment):
    experiment = load_experiment(tiny_experiment())
    population = RolePopulation("player", experiment.neat_configs["player"])
    population.create(seed=1)
    first = population.state()
    second = population.state()
    for key in ("species_next", "genome_next", "innovation_counter"):
        assert first[key] == second[key]
    assert first["genome_next"] == 7  # six genomes, keys 1..6
    assert re.fullmatch(r"count\(7\)", repr(population.reproduction.genome_indexer))


def test_too_many_species_is_a_clear_error_and_the_checkpoint_survives(tiny_experiment, tmp_path,
                                                                       capsys):
    path = tiny_experiment(generations=3)
    ini = path.parent / "neat_player.ini"
    ini.write_text(re.sub(r"(?m)^compatibility_threshold\s*=.*$",
                          "compatibility_threshold = 0.01", ini.read_text()))
    code, err = run_cli(capsys, "evolve", path, "--run-dir", tmp_path / "run")
    assert code == 2 and err.count("\n") == 1, err
    # The run reads its own copy of the INI, so that is the file named.
    copy = tmp_path / "run" / "neat_player.ini"
    assert f"{copy}: DefaultSpeciesSet.compatibility_threshold = 0.01: too low" in err
    assert (tmp_path / "run" / "checkpoints" / "gen-00000.json").is_file()


CONFIGS = sorted((Path(__file__).resolve().parents[2] / "configs").glob("*.toml"))


@pytest.mark.parametrize("path", CONFIGS, ids=[p.stem for p in CONFIGS])
def test_every_shipped_experiment_loads(path):
    experiment = load_experiment(path)
    assert experiment.config.name == path.stem
