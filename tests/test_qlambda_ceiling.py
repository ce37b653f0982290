"""benchmarks/qlambda_ceiling.py: tables in seed 000's state space, a search over them, and
clean failure on bad values."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from neatsoccer.control.field_play import BEHAVIOURS
from neatsoccer.control.qpolicy import Grid, describe_state

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "qlambda_ceiling.py"
SPEC = importlib.util.spec_from_file_location("qlambda_ceiling", SCRIPT)
ceiling = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(ceiling)


def test_a_rule_becomes_the_table_that_plays_it():
    rule = ceiling.RULES["closest attacks, others defend"]
    table = ceiling.table_of(rule)
    assert table.shape == (Grid().states, len(BEHAVIOURS))
    for state in range(Grid().states):
        chosen = BEHAVIOURS[int(np.argmax(table[state]))]
        assert chosen == ("attack" if describe_state(state, Grid())["closest"] == "me"
                          else "defend")


def test_slots_read_a_rule_back_exactly():
    keys = ("closest", "column")
    rule = ceiling.RULES["pass forward from the back two thirds"]
    slots = ceiling.slots_of(rule, keys)
    assert len(slots) == 9
    again = ceiling.slot_rule(slots, keys)
    for state in range(Grid().states):
        described = describe_state(state, Grid())
        assert again(described) == rule(described)
    # a rule that reads the dominance has no slots over who is closest and the column
    assert ceiling.slots_of(ceiling.RULES["attack unless we dominate"], keys) is None


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True,
                          text=True, timeout=300)


def test_the_script_searches_and_reports_on_other_games():
    done = run("--games", "2", "--report-games", "2", "--sweeps", "1", "--keys", "closest",
               "--actions", "attack,defend", "--seed", "3", "--report-seed", "4")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    search = result["tuning"]["search"]
    assert {slot["closest"] for slot in search["pick"]} == {"me", "teammate", "opponent"}
    # the start, then each action a slot does not hold (the start's may be neither)
    assert 1 + 3 <= search["tables_played"] <= 1 + 3 * 2
    assert set(result["report"]["results"]) == {*ceiling.RULES, "search's pick"}
    assert ceiling.slots_of(ceiling.RULES[search["start"]], ("closest",)) is not None
    assert result["report"]["seed"] == 4 and result["tuning"]["seed"] == 3
    assert all(r["games"] == 2 for r in result["report"]["results"].values())


@pytest.mark.parametrize("args, says", [
    (["--games", "0"], "--games 0"),
    (["--report-seed", "77"], "--report-seed 77"),
    (["--keys", "colour"], "--keys colour"),
    (["--actions", "dance"], "--actions dance"),
    (["--policy", "no-such-policy.json"], "no-such-policy.json"),
])
def test_bad_values_are_exit_2(args, says):
    done = run(*args)
    assert done.returncode == 2 and says in done.stderr
