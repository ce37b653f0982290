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
