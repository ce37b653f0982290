"""benchmarks/shots.py: the goalie conditions alone, and with --defender the defender one."""

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import shots  # noqa: E402


def run(monkeypatch, capsys, *args):
    monkeypatch.setattr(sys, "argv", ["shots.py", *map(str, args)])
    code = shots.main()
    return code, capsys.readouterr()


@pytest.mark.parametrize("defender, label", [(None, "track goalie"),
                                             ("chase", "active goalie + defender")])
def test_condition_and_defender_touches(monkeypatch, capsys, tmp_path, defender, label):
    out = tmp_path / "shots.json"
    extra = ["--defender", defender] if defender else []
    code, _ = run(monkeypatch, capsys, "chase", "--trials", 3, "--wall-goals", "--out", out,
                  *extra)
    assert code == 0
    report = json.loads(out.read_text())
    assert report["condition"] == label and report["defender"] == defender
    found = report["results"]["chase"]
    assert found["trials"] == 3
    missed = found["trials"] - found["scored"]
    assert 0 <= found["missed_with_defender_touch"] <= missed
    assert 0 <= found["reached_late_scored"] <= found["reached_late"] <= found["trials"]
    assert 0 < found["reached_s_median"] < shots.LATE_S  # chase makes straight for the ball
    if defender is None:  # no defender in the phase-1 world
        assert found["missed_with_defender_touch"] == 0


def test_a_bad_defender_is_one_line_and_exit_2(monkeypatch, capsys, tmp_path):
    code, captured = run(monkeypatch, capsys, "chase", "--defender", tmp_path / "nope.json")
    assert code == 2
    assert captured.err.count("\n") == 1 and "nope.json" in captured.err
