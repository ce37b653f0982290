"""The panel: a run's player and defender judged against opponents neither trained with."""

import json
from pathlib import Path

import pytest

from neatsoccer.cli import main
from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import EvaluationJob, scored_by_trial
from neatsoccer.evaluation.panel import (
    COLUMNS,
    PANEL_CONDITIONS,
    PanelResult,
    aims_met,
    champions_of,
    run_panel,
    summary,
)

GENOMES = Path(__file__).resolve().parents[2] / "genomes"
PLAYER = GENOMES / "phase2-seed1-player.json"
DEFENDER = GENOMES / "phase2-seed1-defender.json"


def result(name, **rates):
    counts = {c: (round(100 * rates.get(c, 0.5)), 100) for c in COLUMNS}
    return PanelResult(name, "p", "d", counts)


def test_a_run_directory_or_an_exported_player_names_both_champions(tmp_path):
    assert champions_of(PLAYER) == (str(PLAYER), str(DEFENDER))
    (tmp_path / "champions").mkdir()
    with pytest.raises(NeatsoccerError, match="no player champion"):
        champions_of(tmp_path)
    with pytest.raises(NeatsoccerError, match="give a run directory"):
        champions_of(DEFENDER)


def test_the_panel_plays_each_pairing_on_the_evaluate_scenarios():
    [found] = run_panel([PLAYER], trials=3, seed=4)
    assert all(found.counts[c][1] == 3 for c in COLUMNS)
    # The player's columns are evaluate's outcomes, defender acting every tick.
    alone = scored_by_trial(str(PLAYER), PANEL_CONDITIONS, 3, 4, defender=str(DEFENDER),
                            defender_every=1)
    assert found.counts["static"][0] == sum(alone[0])
    assert found.counts["own defender"][0] == sum(alone[3])
    striker = scored_by_trial("striker", PANEL_CONDITIONS, 3, 4, defender="stop",
                              defender_every=1, played=[3])
    assert found.counts["striker vs stop"][0] == sum(striker[3])
    assert found.rate("striker lowered by") == pytest.approx(
        found.rate("striker vs stop") - found.rate("striker vs own defender"))
    assert EvaluationJob.of("striker", "stop", None, 250, 1, 4).defender_every == 1


def test_summary_median_quartiles_and_worst():
    runs = [result(f"r{k}", static=v) for k, v in enumerate((0.9, 0.95, 0.97, 0.99, 1.0))]
    found = summary(runs)["static"]
    assert found == pytest.approx({"median": 0.97, "q1": 0.95, "q3": 0.99, "worst": 0.9})
    met = aims_met(summary(runs))
    assert met["static"] and not met["tracking"]
    assert met["worst within 15"]
    spread = [result("a", chase=0.2), result("b", chase=0.6), result("c", chase=0.7)]
    assert not aims_met(summary(spread))["worst within 15"]


def test_the_panel_command_writes_its_table_and_json(tmp_path, capsys):
    out = tmp_path / "panel.json"
    assert main(["panel", str(PLAYER), "--trials", "2", "--seed", "3", "--json",
                 str(out)]) == 0
    text = capsys.readouterr().out
    assert "median" in text and "aims met:" in text
    saved = json.loads(out.read_text())
    assert saved["runs"][0]["rates"]["chase"]["trials"] == 2
    assert set(saved["aims_met"]) >= {"static", "chase", "worst within 15"}
    assert main(["panel", str(DEFENDER)]) == 2
    assert "give a run directory" in capsys.readouterr().err
