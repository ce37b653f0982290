"""goal_only and the per-trial goal record."""

import pytest

from neatsoccer.errors import SpecError
from neatsoccer.fitness import GoalRecord, goal_only, goal_record, make_fitness, total_goals
from neatsoccer.fitness.goals import early_fraction
from neatsoccer.fitness.testing import TraceBuilder


def test_no_goals_no_fitness():
    result = goal_only(TraceBuilder(ticks=20).build(), "player")
    assert result.primary == 0
    assert dict(result.terms) == {"goals_scored": 0, "goals_conceded": 0, "early_goal": 0}


def test_a_goal_scored_counts_one_plus_the_early_bonus():
    trace = TraceBuilder(ticks=20).goal("left", tick=9, robot="player").build()
    terms = goal_only(trace, "player").terms
    assert terms["goals_scored"] == 1
    assert terms["early_goal"] == pytest.approx(0.5 * (20 - 10) / 20)
    assert terms["goals_conceded"] == 0


def test_earlier_goals_earn_a_larger_bonus():
    def bonus(tick):
        trace = TraceBuilder(ticks=20).goal("left", tick=tick).build()
        return goal_only(trace, "player").terms["early_goal"]
    assert bonus(0) > bonus(5) > bonus(18) > bonus(19) == 0


def test_bonus_uses_the_trials_allowed_length_when_it_stopped_at_the_goal():
    # The trial of 250 ticks stopped after tick 7, when the ball crossed the line.
    stopped = TraceBuilder(ticks=8, max_ticks=250).goal("left", tick=7).build()
    assert goal_only(stopped, "player").terms["early_goal"] == pytest.approx(
        0.5 * (250 - 8) / 250)
    # Without max_ticks the trace is taken as the whole trial: no time was left.
    unknown = TraceBuilder(ticks=8).goal("left", tick=7).build()
    assert goal_only(unknown, "player").terms["early_goal"] == 0


def test_only_the_first_goal_earns_the_bonus():
    one = TraceBuilder(ticks=20).goal("left", tick=4).build()
    two = TraceBuilder(ticks=20).goal("left", tick=4).goal("left", tick=10).build()
    assert goal_only(two, "player").terms["early_goal"] == goal_only(one, "player").terms[
        "early_goal"]
    assert goal_only(two, "player").terms["goals_scored"] == 2


def test_a_goal_conceded_counts_minus_one_and_earns_no_bonus():
    trace = TraceBuilder(ticks=20).goal("right", tick=2, robot="defender").build()
    result = goal_only(trace, "player")
    assert result.terms["goals_conceded"] == -1
    assert result.terms["early_goal"] == 0
    assert result.primary == -1


def test_an_own_goal_by_the_opponent_counts_for_the_player():
    trace = TraceBuilder(ticks=20).goal("left", tick=5, robot="defender").build()
    assert goal_only(trace, "player").terms["goals_scored"] == 1
    assert goal_only(trace, "defender").terms["goals_conceded"] == -1


def test_the_defender_scores_in_the_purple_goal():
    trace = TraceBuilder(ticks=20).goal("right", tick=5, robot="defender").build()
    assert goal_only(trace, "defender").terms["goals_scored"] == 1
    assert goal_only(trace, "player").terms["goals_conceded"] == -1


def test_weights():
    trace = TraceBuilder(ticks=10).goal("left", tick=0).goal("right", tick=3).build()
    result = goal_only(trace, "player", {"goals_conceded": 3, "early_goal": 0})
    assert dict(result.terms) == {"goals_scored": 1, "goals_conceded": -3, "early_goal": 0}


def test_negative_weights_are_rejected():
    with pytest.raises(SpecError, match=r"fitness.player.weights.goals_conceded = -1.0: must be"):
        make_fitness("goal_only", {"goals_conceded": -1}, source="e.toml",
                     key="fitness.player")


def test_early_fraction_bounds():
    assert early_fraction(None, 250) == 0
    assert early_fraction(0, 250) == pytest.approx(249 / 250)
    assert early_fraction(249, 250) == 0
    assert early_fraction(5, 0) == 0


def test_goal_record_per_trial():
    trace = (TraceBuilder(ticks=30).goal("left", tick=12, robot="player")
             .goal("left", tick=20).goal("right", tick=25).build())
    assert goal_record(trace, "player") == GoalRecord(goals_for=2, goals_against=1,
                                                      first_goal_tick=12, ticks=30)
    assert goal_record(trace, "defender") == GoalRecord(goals_for=1, goals_against=2,
                                                        first_goal_tick=25, ticks=30)


def test_goal_records_total_over_trials():
    records = [GoalRecord(1, 0, 40, 250), GoalRecord(0, 2, None, 250), GoalRecord(2, 0, 17, 99)]
    total = total_goals(records)
    assert total == GoalRecord(goals_for=3, goals_against=2, first_goal_tick=17, ticks=599,
                               trials=3)
    assert total.to_dict()["trials"] == 3
    assert total_goals([GoalRecord(0, 0, None, 10)]).first_goal_tick is None
    with pytest.raises(ValueError):
        total_goals([])
