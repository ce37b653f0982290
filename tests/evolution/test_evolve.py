"""Co-evolution end to end: the CLI, resume, backends, checkpoints, config errors."""

import json
import os
import shutil
from pathlib import Path

import pytest

from neatsoccer.cli import main
from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.evolution.matches import Entrant
from neatsoccer.evolution.stats import deterministic_part


def stats_of(run_dir: Path) -> list[dict]:
    lines = (run_dir / "statistics.jsonl").read_text().splitlines()
    return [deterministic_part(json.loads(line)) for line in lines]


def champions_of(run_dir: Path) -> dict:
    return {role: load_genome_file(run_dir / "champions" / f"{role}.json").network
            for role in ("player", "defender")
            if (run_dir / "champions" / f"{role}.json").exists()}


def evolve(*args) -> int:
    return main(["evolve", *map(str, args), "--quiet"])


def test_tiny_run_end_to_end_through_the_cli(tiny_experiment, tmp_path, capsys):
    exp = tiny_experiment()
    run_dir = tmp_path / "run"
    assert evolve(exp, "--run-dir", run_dir, "--export", "--export-dir", tmp_path / "g") == 0
    for name in ("experiment.json", "experiment.toml", "neat_player.ini", "neat_defender.ini",
                 "phase2_v1.toml", "statistics.jsonl"):
        assert (run_dir / name).is_file(), name
    stats = stats_of(run_dir)
    assert [line["generation"] for line in stats] == [0, 1]
    player = stats[0]["roles"]["player"]
    assert player["fitness"]["best"] >= player["fitness"]["mean"] >= player["fitness"]["worst"]
    assert "ball_closer_to_goal" in player["terms"] and player["species"] >= 1
    assert stats[0]["evaluations"] == 6 * 2  # rotation: one match per player per trial
    assert stats[0]["goalie"] == "active"
    record = load_genome_file(run_dir / "champions" / "player.json")
    assert record.generation == 1 and record.world == "phase2_v1"
    exported = sorted(p.name for p in (tmp_path / "g").iterdir())
    assert exported == ["tiny-seed5-defender.json", "tiny-seed5-player.json"]
    assert load_genome_file(tmp_path / "g" / exported[1]).provenance["generations"] == 2
    checkpoints = sorted(p.name for p in (run_dir / "checkpoints").glob("*.json"))
    assert checkpoints == ["gen-00000.json", "gen-00001.json", "gen-00002.json"]


def test_a_rerun_that_reproduces_its_champions_changes_no_exported_file(tiny_experiment,
                                                                         tmp_path, capsys):
    # What `make evolve` does on a fresh clone: the same run again, exported over the
    # shipped files. Only time stamps and wall time would differ, so the files stay.
    exp, run_dir, folder = tiny_experiment(), tmp_path / "run", tmp_path / "g"
    export = ("--run-dir", run_dir, "--export", "--export-dir", folder)
    assert evolve(exp, *export) == 0
    first = {p.name: p.read_bytes() for p in folder.iterdir()}
    shutil.rmtree(run_dir)
    capsys.readouterr()
    assert evolve(exp, *export) == 0
    out = capsys.readouterr().out
    assert out.count("unchanged ") == 2 and "exported" not in out
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == first
    # A file that holds another champion is replaced.
    path = folder / "tiny-seed5-player.json"
    data = json.loads(path.read_text())
    data["genome"]["key"] += 1000
    path.write_text(json.dumps(data))
    assert evolve(exp, *export, "--resume") == 0
    assert f"exported {path}" in capsys.readouterr().out
    assert json.loads(path.read_text())["genome"] == json.loads(first[path.name])["genome"]


def test_same_seed_same_run_and_another_seed_differs(tiny_experiment, tmp_path):
    exp = tiny_experiment()
    for name, seed in (("a", 5), ("b", 5), ("c", 6)):
        assert evolve(exp, "--run-dir", tmp_path / name, "--seed", seed) == 0
    assert stats_of(tmp_path / "a") == stats_of(tmp_path / "b")
    assert champions_of(tmp_path / "a") == champions_of(tmp_path / "b")
    assert stats_of(tmp_path / "a") != stats_of(tmp_path / "c")


def test_resume_continues_exactly(tiny_experiment, tmp_path):
    exp = tiny_experiment(generations=3)
    assert evolve(exp, "--run-dir", tmp_path / "straight") == 0
    assert evolve(exp, "--run-dir", tmp_path / "split", "--generations", "1") == 0
    assert len(stats_of(tmp_path / "split")) == 1
    assert main(["resume", str(tmp_path / "split"), "--generations", "3", "--quiet"]) == 0
    assert stats_of(tmp_path / "split") == stats_of(tmp_path / "straight")
    assert champions_of(tmp_path / "split") == champions_of(tmp_path / "straight")


@pytest.mark.parametrize("camera", ["analytic", "image"])
def test_process_backend_equals_serial_for_any_worker_count(tiny_experiment, tmp_path, camera):
    exp = tiny_experiment()
    assert evolve(exp, "--run-dir", tmp_path / "serial", "--camera", camera) == 0
    assert evolve(exp, "--run-dir", tmp_path / "p2", "--backend", "process",
                  "--workers", "2", "--camera", camera) == 0
    assert evolve(exp, "--run-dir", tmp_path / "p1", "--backend", "process",
                  "--workers", "1", "--camera", camera) == 0
    reference = stats_of(tmp_path / "serial")
    assert stats_of(tmp_path / "p2") == reference
    assert stats_of(tmp_path / "p1") == reference
    assert champions_of(tmp_path / "p2") == champions_of(tmp_path / "serial")


@pytest.mark.parametrize("camera", ["analytic", "image"])
def test_compiled_and_python_kernels_evolve_the_same_run(tiny_experiment, tmp_path,
                                                         monkeypatch, camera):
    """NEATSOCCER_NUMBA=0 (world, networks and camera in Python, numpy and OpenCV, trials in
    the Python loop) and the compiled default give the same statistics and champions."""
    pytest.importorskip("numba")
    exp = tiny_experiment(ticks=60)
    monkeypatch.setenv("NEATSOCCER_NUMBA", "1")
    assert evolve(exp, "--run-dir", tmp_path / "compiled", "--camera", camera) == 0
    monkeypatch.setenv("NEATSOCCER_NUMBA", "0")
    assert evolve(exp, "--run-dir", tmp_path / "python", "--camera", camera) == 0
    assert stats_of(tmp_path / "python") == stats_of(tmp_path / "compiled")
    assert champions_of(tmp_path / "python") == champions_of(tmp_path / "compiled")


def test_ray_backend_equals_serial(tiny_experiment, tmp_path):
    try:
        import ray  # noqa: F401
    except ImportError:
        if os.environ.get("CI"):
            pytest.fail("CI must test the ray backend: install neatsoccer[ray]")
        pytest.skip("ray is not installed (pip install 'neatsoccer[ray]')")
    exp = tiny_experiment()
    assert evolve(exp, "--run-dir", tmp_path / "serial") == 0
    assert evolve(exp, "--run-dir", tmp_path / "ray", "--backend", "ray", "--workers", "2") == 0
    assert stats_of(tmp_path / "ray") == stats_of(tmp_path / "serial")
    assert champions_of(tmp_path / "ray") == champions_of(tmp_path / "serial")


def test_phase1_with_curriculum_and_champion_pairing(tiny_experiment, tmp_path):
    exp = tiny_experiment(phase=1, generations=3, extra="""
[[curriculum]]
goalie = "static"
until_generation = 1

[[curriculum]]
goalie = "track"
""")
    assert evolve(exp, "--run-dir", tmp_path / "run") == 0
    stats = stats_of(tmp_path / "run")
    assert [line["goalie"] for line in stats] == ["static", "track", "track"]
    assert list(stats[0]["roles"]) == ["player"]
    assert stats[0]["evaluations"] == 6 * 2


def test_curriculum_stage_of_mixed_modes(tiny_experiment, tmp_path):
    def run(name, extra):
        exp = tiny_experiment(phase=1, generations=2, extra=extra)
        exp.write_text(exp.read_text().replace("trials = 2", "trials = 3"))
        assert evolve(exp, "--run-dir", tmp_path / name) == 0
        return stats_of(tmp_path / name)
    staged = run("staged", """
[[curriculum]]
goalie = "track"
until_generation = 1

[[curriculum]]
goalie_modes = ["static", "track", "active"]
""")
    assert [line["goalie"] for line in staged] == ["track", "static+track+active"]
    assert staged[0]["curriculum_advanced_to"] == "static+track+active"
    # A stage of one mix from the start plays the first generation against the mix.
    mixed = run("mixed", '[[curriculum]]\ngoalie_modes = ["static", "track", "active"]\n')
    assert mixed[0]["goalie"] == "static+track+active"
    assert mixed[0]["roles"]["player"]["fitness"] != staged[0]["roles"]["player"]["fitness"]


def test_goalie_modes_mix_within_a_generation(tiny_experiment, tmp_path):
    def run(name, modes):
        exp = tiny_experiment(phase=1, generations=1)
        if modes:
            exp.write_text(exp.read_text().replace("trials = 2", f"trials = 4\ngoalie_modes = "
                                                   f"{modes}"))
        else:
            exp.write_text(exp.read_text().replace("trials = 2", "trials = 4"))
        assert evolve(exp, "--run-dir", tmp_path / name) == 0
        line = stats_of(tmp_path / name)[0]
        return line["goalie"], line["roles"]["player"]["fitness"]
    # The world's goalie is active: a mix of one active mode is the same run, other modes not.
    default = run("default", None)
    assert run("active", '["active"]') == ("active", default[1])
    mixed = run("mix", '["static", "track", "active"]')
    assert mixed[0] == "static+track+active" and mixed[1] != default[1]
    assert run("static", '["static"]')[1] != default[1]


def test_worst_condition_fitness(tiny_experiment, tmp_path):
    """With one condition, worst_condition is the sum; in a mix, fitness is `trials` times the
    lowest condition mean, so never above the sum's, and below it for some genome."""
    def run(name, modes, combine_trials):
        exp = tiny_experiment(phase=1, generations=2)
        mix = f"goalie_modes = {modes}\n" if modes else ""
        exp.write_text(exp.read_text().replace(
            "trials = 2", f'trials = 4\n{mix}combine_trials = "{combine_trials}"'))
        assert evolve(exp, "--run-dir", tmp_path / name) == 0
        return [line["roles"]["player"]["fitness"] for line in stats_of(tmp_path / name)]

    assert run("one_worst", None, "worst_condition") == run("one_sum", None, "sum")
    summed = run("mix_sum", '["static", "track"]', "sum")[0]
    worst = run("mix_worst", '["static", "track"]', "worst_condition")[0]
    # Generation 0 is the same population on the same scenarios under either rule.
    assert worst["best"] <= summed["best"] and worst["mean"] < summed["mean"]
    ranked = run("mix_rank", '["static", "track"]', "condition_rank")[0]
    # Standings: between 0 and `trials`, one genome at least at the top of a condition.
    assert 0 <= ranked["mean"] < ranked["best"] <= 4 and ranked["best"] >= 2


def test_combine():
    from neatsoccer.evolution.matches import combine

    played = [("a", 1.0), ("b", 4.0), ("a", 3.0), ("b", 0.0)]
    assert combine(played, 4, "sum") == 8.0
    assert combine(played, 2, "sum") == 4.0  # rescaled to 2 matches
    assert combine(played, 4, "worst_condition") == 4 * 2.0  # a: 2, b: 2
    assert combine([("a", 1.0), ("b", 4.0), ("b", 6.0)], 3, "worst_condition") == 3.0
    with pytest.raises(ValueError, match="median"):
        combine(played, 4, "median")


def test_goalie_modes_cycle_per_trial():
    from neatsoccer.evolution.matches import plan_matches

    players = [Entrant("player", key, None, 0) for key in (1, 2)]
    jobs = plan_matches("champion", 0, 1, 4, players, [], {}, {}, ("static", "track", "active"))
    assert [job.goalie_mode for job in jobs[:4]] == ["static", "track", "active", "static"]
    assert [job.goalie_mode for job in plan_matches("champion", 0, 1, 2, players, [], {}, {})] \
        == [None] * 4


def test_rejudging_crowns_a_candidate_on_extra_matches(tiny_experiment, tmp_path):
    exp = tiny_experiment(extra="[champion]\ncandidates = 3\ntrials = 4\n")
    assert evolve(exp, "--run-dir", tmp_path / "run") == 0
    for line in stats_of(tmp_path / "run"):
        assert line["rejudged_evaluations"] == 2 * 3 * 4  # two roles, 3 candidates, 4 trials
        assert line["evaluations"] == 6 * 2 + line["rejudged_evaluations"]
        for role in ("player", "defender"):
            champion = line["roles"][role]["champion"]
            judged = champion["rejudged"]
            assert judged["matches"] == 4 and len(judged["candidates"]) == 3
            assert champion["key"] in judged["candidates"]
    # The crowned genome is the one saved, and re-judging is reproducible on another backend.
    record = load_genome_file(tmp_path / "run" / "champions" / "player.json")
    last = stats_of(tmp_path / "run")[-1]
    assert record.genes["key"] == last["roles"]["player"]["champion"]["key"]
    assert record.fitness["rejudged"] == last["roles"]["player"]["champion"]["rejudged"]
    assert evolve(exp, "--run-dir", tmp_path / "p2", "--backend", "process",
                  "--workers", "2") == 0
    assert stats_of(tmp_path / "p2") == stats_of(tmp_path / "run")
    from neatsoccer.evolution.reporting import generation_summary

    line = json.loads((tmp_path / "run" / "statistics.jsonl").read_text().splitlines()[0])
    judged = line["roles"]["player"]["champion"]["rejudged"]
    goals = judged["goals_for"]
    assert f"rejudged {goals} goal{'' if goals == 1 else 's'} in 4 matches" in \
        generation_summary(line, 2)


class _Ranked:
    def __init__(self, keys):
        self.keys = keys

    def ranked(self):
        return [type("G", (), {"key": k})() for k in self.keys]


def _crown(goals_of, trials, candidates, goalie_modes=(), combine_trials="sum"):
    """Coevolution._crown on a fake backend: ``goals_of(job)`` is the player's goals in a
    re-judging match, every match's fitness 1."""
    from neatsoccer.evolution import loop as loop_module
    from neatsoccer.evolution.evaluate import MatchResult

    class Backend:
        def evaluate(self, jobs):
            return [MatchResult(j.index, {"player": (1.0, {})},
                                {"player": (goals_of(j), 0, None)}, 10) for j in jobs]

    run = object.__new__(loop_module.Coevolution)
    run.config = type("C", (), {
        "champion": type("R", (), {"trials": trials, "candidates": candidates})(),
        "seed": 1, "more_worlds": (), "combine_trials": combine_trials})()
    run.experiment = type("E", (), {"conditions": ()})()
    run.populations = {"player": _Ranked([1, 2, 3])}
    entrants = {"player": [Entrant("player", k, None, 0) for k in (1, 2, 3)]}
    return run._crown(Backend(), 0, entrants, goalie_modes)


def test_rejudging_picks_the_best_goal_difference():
    """The crown goes to the candidate with the best goal difference, not the fittest."""
    # candidate 2 (the second fittest) scores in every match, the others never.
    crowned, found = _crown(lambda job: 1 if job.player.key == 2 else 0, 3, 2)
    assert crowned == {"player": 2}
    assert found.champions["player"]["goals_for"] == 3 and found.evaluations == 6


@pytest.mark.parametrize("combine_trials, champion", [("sum", 1), ("worst_condition", 2)])
def test_rejudging_by_the_worst_condition(combine_trials, champion):
    """Candidate 1 scores in all 3 matches against the static goalie and none against the
    tracking one, candidate 2 in one of each: the sum crowns 1, the worst condition 2."""
    def goals_of(job):
        if job.player.key == 1:
            return 1 if job.goalie_mode == "static" else 0
        return 1 if job.trial in (0, 1) else 0

    crowned, found = _crown(goals_of, 6, 2, ("static", "track"), combine_trials)
    assert crowned == {"player": champion}
    assert found.champions["player"]["goals_for"] == (3 if champion == 1 else 2)


@pytest.mark.parametrize("scheme", ["champion", "hall_of_fame"])
def test_other_pairing_schemes_run(tiny_experiment, tmp_path, scheme):
    exp = tiny_experiment(extra=f'[pairing]\nscheme = "{scheme}"\nhall_of_fame = 2\n')
    assert evolve(exp, "--run-dir", tmp_path / "run") == 0
    stats = stats_of(tmp_path / "run")
    assert stats[1]["evaluations"] == 2 * 6 * 2  # each side plays its own matches


def test_existing_run_dir_is_refused_and_left_alone(tiny_experiment, tmp_path, capsys):
    exp = tiny_experiment()
    assert evolve(exp, "--run-dir", tmp_path / "run") == 0
    before = (tmp_path / "run" / "statistics.jsonl").read_bytes()
    capsys.readouterr()
    assert evolve(exp, "--run-dir", tmp_path / "run") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "a run already exists here" in err
    assert (tmp_path / "run" / "statistics.jsonl").read_bytes() == before


def test_early_stopping_on_a_plateau(tiny_experiment, tmp_path):
    exp = tiny_experiment(generations=5, extra="""
[early_stop]
enabled = true
patience = 1
min_improvement = 100.0
""")
    run_dir = tmp_path / "run"
    assert evolve(exp, "--run-dir", run_dir) == 0
    stats = stats_of(run_dir)
    assert len(stats) == 2  # generation 1 did not beat generation 0 a hundredfold
    assert stats[-1].get("stopped_early") is True
    assert main(["resume", str(run_dir), "--quiet"]) == 0  # nothing more to do
    assert len(stats_of(run_dir)) == 2


def test_progress_lines_without_a_terminal(tiny_experiment, tmp_path, capsys):
    exp = tiny_experiment()
    assert main(["evolve", str(exp), "--run-dir", str(tmp_path / "run")]) == 0
    err = capsys.readouterr().err.splitlines()
    generation_lines = [line for line in err if line.startswith("gen ")]
    assert [line.split()[1] for line in generation_lines] == ["1/2", "2/2"]
    assert "player best" in generation_lines[0] and "defender best" in generation_lines[0]


def test_recurrent_networks_by_config(tiny_experiment, tmp_path):
    exp = tiny_experiment(recurrent=True, generations=3)
    assert evolve(exp, "--run-dir", tmp_path / "run") == 0
    record = load_genome_file(tmp_path / "run" / "champions" / "player.json")
    assert record.network.recurrent
    # A recurrent INI with a feed-forward role (or the reverse) is refused.
    ini = exp.parent / "neat_player.ini"
    ini.write_text(ini.read_text().replace("feed_forward = False", "feed_forward = True"))
    assert evolve(exp, "--run-dir", tmp_path / "other") == 2


def test_champions_record_a_camera_other_than_the_default(tiny_experiment, tmp_path):
    assert evolve(tiny_experiment(generations=1), "--run-dir", tmp_path / "plain") == 0
    assert load_genome_file(tmp_path / "plain" / "champions" / "player.json").camera is None
    exp = tiny_experiment(generations=1, extra="[camera]\ndecay_ticks = 2\n")
    assert evolve(exp, "--run-dir", tmp_path / "decay") == 0
    for role in ("player", "defender"):
        camera = load_genome_file(tmp_path / "decay" / "champions" / f"{role}.json").camera
        assert camera is not None and camera.decay_ticks == 2 and camera.mode == "analytic"
