"""benchmarks/misses.py sorts held-out trials by what happened; bad values are exit 2."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

from neatsoccer.fitness.testing import TraceBuilder
from neatsoccer.fitness.trace import Event

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "misses.py"
SPEC = importlib.util.spec_from_file_location("misses", SCRIPT)
misses = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(misses)


def test_each_kind_of_trial():
    far = TraceBuilder(ticks=4, robots=("player", "goalie")).place("player", 2.0, 0.0) \
        .ball_at(0.0, 0.0).build()
    assert misses.classify(far, "player", 0.35, 0.7)["kind"] == "never reached"
    line_x = far.geometry.goals["left"].line_x
    short = TraceBuilder(ticks=4, robots=("player", "goalie")) \
        .ball_path((0.0, 0.0), (line_x + 0.5, 0.0)).move("player", (0.2, 0.0),
                                                         (line_x + 0.7, 0.0)).build()
    assert misses.classify(short, "player", 0.35, 0.7)["kind"] == "stopped short"
    scored = TraceBuilder(ticks=4, robots=("player", "goalie")).goal("left", 3, "player") \
        .build()
    assert misses.classify(scored, "player", 0.35, 0.7)["kind"] == "scored"
    conceded = TraceBuilder(ticks=4, robots=("player", "goalie")).goal("right", 3).build()
    assert misses.classify(conceded, "player", 0.35, 0.7)["kind"] == "conceded"


def test_reversing_after_the_first_kick_is_measured():
    builder = TraceBuilder(ticks=10, robots=("player", "goalie")).ball_at(0.2, 0.0)
    builder.event(Event("kick", 2, "player", hit=True))
    builder.actions[5:, 0, :2] = -1.0  # full reverse for 5 ticks
    found = misses.classify(builder.build(), "player", 0.35, 0.7)
    assert found["kicks"] == 1 and found["backwards_m"] == pytest.approx(5 * 0.1 * 0.7)


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True,
                          text=True, timeout=300)


def test_the_script_counts_every_trial():
    done = run("striker", "--condition", "1", "--trials", "4", "--seed", "3")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert sum(result["counts"].values()) == 4 == len(result["trials"])
    assert result["condition"] == "track goalie" and "striker, track goalie" in done.stderr


@pytest.mark.parametrize("args, says", [(["--trials", "0"], "--trials 0"),
                                        (["--reach", "0"], "--reach 0.0")])
def test_bad_values_are_exit_2(args, says):
    done = run("striker", *args)
    assert done.returncode == 2 and says in done.stderr
