"""benchmarks/compare_learners.py at a tiny size: a row per contender and cell, counted act
calls, training figures from the runs that made the contenders, and exit 2 on bad input."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.learn.qlambda import QLambdaSettings
from neatsoccer.learn.qlambda_run import RunSettings, train

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "benchmarks" / "compare_learners.py"
PHASE2 = ROOT / "genomes" / "phase2-seed1-player.json"
TEAM = ROOT / "genomes" / "team2v2-seed1-player.json"


def compare(*args: str) -> subprocess.CompletedProcess:
    """The benchmark as a user runs it: a script, not an import."""
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True,
                          text=True, timeout=600, cwd=ROOT)


def test_a_row_per_contender_and_cell_with_its_act_calls():
    done = compare("--only", "striker", "uct", "--cells", "3", "4", "--trials", "2",
                   "--uct-trials", "1", "--ticks", "30", "--seed", "5")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    rows = {(r["contender"], r["world"]): r for r in result["rows"]}
    assert sorted(rows) == [("striker", "phase2_wall_v1"), ("striker", "team_2v1_wall_v1"),
                            ("uct", "phase2_wall_v1"), ("uct", "team_2v1_wall_v1")]
    assert rows["striker", "phase2_wall_v1"]["trials"] == 2
    assert rows["uct", "phase2_wall_v1"]["trials"] == 1
    for (_, world), row in rows.items():
        players = 2 if world == "team_2v1_wall_v1" else 1
        # one act a control tick for each robot of the contender's side; a goal ends a game
        assert 0 < row["act_calls"] <= row["trials"] * 30 * players
        assert row["act_us"] > 0 and 0 <= row["wilson95"][0] <= row["wilson95"][1] <= 1
        assert row["opponent"] == "chase"
    # a planning decision costs far more than a scripted one
    assert rows["uct", "phase2_wall_v1"]["act_us"] > 5 * rows["striker", "phase2_wall_v1"][
        "act_us"]
    assert all(c["train"] == {"wall_s": 0.0, "ticks": 0, "source": "trains nothing"}
               for c in result["contenders"])
    assert "striker" in done.stderr and "games" in done.stderr  # the table and progress


@pytest.fixture
def runs(tmp_path):
    """A NEAT run whose kept player is the shipped phase-2 one, and a tiny Q(lambda) run."""
    run = tmp_path / "phase2"
    (run / "champions").mkdir(parents=True)
    shutil.copy(PHASE2, run / "champions" / "player.json")
    (run / "statistics.jsonl").write_text("".join(
        json.dumps({"generation": g, "goalie": "active", "roles": {}, "wall_time_s": 2.5,
                    "ticks": 1000}) + "\n" for g in range(2)))
    (run / "final.json").write_text(json.dumps({"trials_per_condition": 1, "roles": {},
                                                "matches": 3, "wall_time_s": 1.0,
                                                "ticks": 70}))
    settings = RunSettings(world="team_2v2_wall_v1", seed=1, learner=QLambdaSettings(ticks=20))
    train(tmp_path / "ql", 2, settings)
    return run, tmp_path / "ql"


def test_training_figures_come_from_the_runs_that_made_the_contenders(runs):
    neat_run, ql_run = runs
    done = compare("--only", "phase2-seed1-player", "team2v2-seed1-player", "qlambda",
                   "--cells", "3", "--trials", "1", "--ticks", "10",
                   "--phase2-genome", str(PHASE2), "--phase2-run", str(neat_run),
                   "--team-genome", str(TEAM), "--team-run", str(neat_run),
                   "--qlambda-run", str(ql_run))
    assert done.returncode == 0, done.stderr
    train_of = {c["label"]: c["train"] for c in json.loads(done.stdout)["contenders"]}
    assert train_of["phase2-seed1-player"]["wall_s"] == pytest.approx(6.0)
    assert train_of["phase2-seed1-player"]["ticks"] == 2070
    # the run's kept player is not the team genome: only what its own file records
    team = train_of["team2v2-seed1-player"]
    assert team["ticks"] is None and "another network" in team["source"]
    assert team["wall_s"] == load_genome_file(TEAM).provenance["wall_time_s"]
    checkpoint = json.loads((ql_run / "checkpoint.json").read_text())
    assert train_of["qlambda"]["ticks"] == sum(r["ticks"] for r in checkpoint["curve"]) > 0
    assert train_of["qlambda"]["wall_s"] == checkpoint["wall_time_s"] > 0


@pytest.mark.parametrize(("args", "message"), [
    (["--trials", "0"], "--trials 0: must be >= 1"),
    (["--only", "nobody"], "--only nobody: no such contender"),
    (["--cells", "9"], "--cells [9]: each must be 0-4"),
])
def test_bad_input_is_exit_2(args, message):
    done = compare(*args)
    assert done.returncode == 2 and message in done.stderr
