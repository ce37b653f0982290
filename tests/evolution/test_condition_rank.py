"""``combine_trials = "condition_rank"``: each condition counts by its trials, not its scale."""

import pytest

from neatsoccer.evolution.matches import combine, rank_by_condition


def test_a_rare_goal_outweighs_the_range_of_an_easy_condition():
    # Condition "easy" pays thousands, "hard" a little; by the sum, genome 1 (best where it is
    # easy) wins; by standing, genome 2 (best where it is hard) ties it, and 3 is last.
    played = {
        1: [("easy", 6000.0), ("hard", 10.0)],
        2: [("easy", 3000.0), ("hard", 1500.0)],
        3: [("easy", 1000.0), ("hard", 0.0)],
    }
    assert max(played, key=lambda k: combine(played[k], 2, "sum")) == 1
    fitness = rank_by_condition(played, 2)
    assert fitness == {1: pytest.approx(1.5), 2: pytest.approx(1.5), 3: pytest.approx(0.0)}


def test_standings_weigh_conditions_by_matches_and_share_ties():
    played = {
        "a": [("x", 1.0), ("x", 3.0), ("y", 5.0)],  # x mean 2 (tied with b), y best
        "b": [("x", 2.0), ("x", 2.0), ("y", 0.0)],
    }
    fitness = rank_by_condition(played, 3)
    # a: x standing 0.5 (a tie), y 1.0 -> 3 * (2 * 0.5 + 1 * 1.0) / 3 = 2.0; b: 3 * 1 / 3.
    assert fitness == {"a": pytest.approx(2.0), "b": pytest.approx(1.0)}


def test_a_genome_alone_stands_first_and_no_match_is_an_error():
    assert rank_by_condition({7: [("c", -5.0)]}, 4) == {7: 4.0}
    with pytest.raises(ValueError, match="genome 8 played no match"):
        rank_by_condition({8: []}, 4)


def test_alone_the_rule_combines_as_the_sum():
    played = [("x", 1.0), ("y", 2.0)]
    assert combine(played, 4, "condition_rank") == combine(played, 4, "sum") == 6.0
