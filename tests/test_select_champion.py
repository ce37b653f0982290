"""benchmarks/select_champion.py's pick: on the mean rate or on one condition's."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import select_champion  # noqa: E402
from learning_curve import CONDITIONS, WALL_CONDITIONS  # noqa: E402


def row(generation, static, track, active, defender):
    rates = dict(zip(select_champion.BY.values(), (static, track, active, defender),
                     strict=True))
    return {"genome": f"player-gen{generation:04d}.json", "generation": generation,
            "rates": rates, "mean": sum(rates.values()) / 4}


def test_by_names_the_judged_conditions():
    for conditions in (CONDITIONS, WALL_CONDITIONS):
        assert [c.label for c in conditions] == list(select_champion.BY.values())


def test_pick_on_mean_or_one_condition_later_on_ties():
    rows = [row(0, 0.9, 0.5, 0.7, 0.6), row(5, 0.5, 0.9, 0.6, 0.2), row(10, 0.9, 0.5, 0.7, 0.6)]
    assert select_champion.pick(rows, "mean")["generation"] == 10
    assert select_champion.pick(rows, "track")["generation"] == 5
    assert select_champion.pick(rows, "static")["generation"] == 10
    assert select_champion.pick(rows[:2], "defender")["generation"] == 0


def test_pick_on_the_worst_margin_over_the_targets():
    assert set(select_champion.TARGETS) == set(select_champion.BY.values())
    # Generation 5 has the best mean and generation 0 the best tracking rate, but only
    # generation 10 meets every target.
    rows = [row(0, 0.80, 0.95, 0.80, 0.70), row(5, 1.0, 0.79, 0.99, 0.99),
            row(10, 0.91, 0.81, 0.71, 0.61), row(15, 0.95, 0.85, 0.75, 0.59)]
    assert select_champion.margin(rows[2]["rates"]) > 0 > select_champion.margin(
        rows[3]["rates"])
    assert select_champion.pick(rows, "targets")["generation"] == 10
    assert select_champion.pick(rows, "mean")["generation"] == 5
    assert select_champion.pick(rows, "track")["generation"] == 0
    assert select_champion.pick(rows[:2], "targets")["generation"] == 5  # -0.01 beats -0.10


def test_the_top_k_in_their_order_later_on_ties():
    rows = [row(0, 0.9, 0.5, 0.7, 0.6), row(5, 0.5, 0.9, 0.6, 0.2), row(10, 0.9, 0.5, 0.7, 0.6),
            row(15, 0.1, 0.1, 0.1, 0.1)]
    assert [r["generation"] for r in select_champion.best(rows, "mean", 2)] == [0, 10]
    assert [r["generation"] for r in select_champion.best(rows, "static", 1)] == [10]
    assert [r["generation"] for r in select_champion.best(rows, "track", 3)] == [0, 5, 10]
    assert select_champion.best(rows, "mean", 9) == rows


def test_a_bad_defender_is_one_line_and_exit_2(monkeypatch, capsys, tmp_path):
    monkeypatch.setattr(sys, "argv", ["select_champion.py", str(tmp_path), "--defender",
                                      str(tmp_path / "nope.json")])
    try:
        select_champion.main()
    except SystemExit as stop:
        assert stop.code == 2
    else:
        raise AssertionError("no exit")
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nope.json" in err, err
