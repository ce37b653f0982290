"""``neatsoccer compare``: players on the same held-out scenarios, paired against the first."""

import json

import pytest

from neatsoccer.cli import main
from neatsoccer.evaluation.benchmark import WALL_CONDITIONS, evaluate, scored_on_same_scenarios
from neatsoccer.evaluation.compare import compare, comparison_table, letter
from neatsoccer.evaluation.paired import mcnemar_p

CONDITIONS = (WALL_CONDITIONS[1], WALL_CONDITIONS[5])  # tracking goalie; active + defender
TICKS = 120


def test_rates_are_evaluates_and_pairs_are_trial_by_trial():
    players = ["chase", "striker"]
    found = compare(players, CONDITIONS, 6, 3, ticks=TICKS)
    for k, player in enumerate(players):
        alone = evaluate(player, CONDITIONS, 6, 3, ticks=TICKS)
        assert [found.rate(k, c) for c in range(2)] == [(r.scored, r.trials) for r in alone]
    scored = scored_on_same_scenarios(players, CONDITIONS, 6, 3, ticks=TICKS)
    for c, condition in enumerate(CONDITIONS):
        first, other = scored[0][condition.label], scored[1][condition.label]
        paired = found.paired(1, c)
        assert paired.only_a == sum(b and not a for a, b in zip(first, other, strict=True))
        assert paired.only_b == sum(a and not b for a, b in zip(first, other, strict=True))
        assert paired.p_value == mcnemar_p(paired.only_a, paired.only_b)
    pooled = found.paired(1)
    assert pooled.trials == 12
    assert pooled.only_a == sum(found.paired(1, c).only_a for c in range(2))


def test_a_player_against_itself_differs_nowhere_and_workers_change_nothing():
    found = compare(["chase", "chase"], CONDITIONS, 4, 0, ticks=TICKS)
    assert all(found.paired(1, c).difference == 0 and found.paired(1, c).p_value == 1.0
               for c in range(2))
    assert found.scored[0] == found.scored[1]
    assert compare(["chase", "chase"], CONDITIONS, 4, 0, ticks=TICKS, workers=2) == found
    with pytest.raises(ValueError, match="two players"):
        compare(["chase"], CONDITIONS, 4, 0)


def test_the_table_names_each_player_and_each_pair():
    found = compare(["chase", "striker", "chase"], CONDITIONS, 3, 1, ticks=TICKS)
    lines = comparison_table(found)
    assert lines[:3] == ["A = chase", "B = striker", "C = chase"]
    assert sum(line.startswith("B against A") for line in lines) == 1
    assert sum(line.startswith("C against A") for line in lines) == 1
    assert sum(line.startswith("pooled") for line in lines) == 2
    assert [letter(k) for k in (0, 25, 26)] == ["A", "Z", "P27"]


def test_the_command_prints_text_and_json_and_refuses_bad_input(capsys, tmp_path):
    common = ["--world", "phase1_track_v1", "--trials", "3", "--ticks", str(TICKS)]
    assert main(["compare", "chase", "striker", *common]) == 0
    out = capsys.readouterr().out
    assert "A = chase" in out and "B against A" in out
    assert main(["compare", "chase", "striker", *common, "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["players"] == ["chase", "striker"] and len(report["camera_specs"]) == 2
    assert report["ticks"] == TICKS
    row = report["conditions"][0]
    assert row["condition"] == "track goalie" and len(row["rates"]) == 2
    assert len(row["against_first"]) == 1 and len(report["pooled_against_first"]) == 1
    pair, first, other = row["against_first"][0], *row["rates"]
    assert pair["scored"] == other["goals"] and pair["scored_first"] == first["goals"]
    assert pair["difference"] == (other["goals"] - first["goals"]) / 3
    for argv in (["compare", "chase", *common],
                 ["compare", "chase", str(tmp_path / "missing.json"), *common]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith("neatsoccer compare:")
