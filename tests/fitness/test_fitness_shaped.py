"""shaped (seed 001): each event reward and progress estimator fires and doesn't; the
u + sum(w) = 1 rule and the other config checks."""

import pytest

from neatsoccer.errors import SpecError
from neatsoccer.fitness import make_fitness, shaped
from neatsoccer.fitness.shaped import SHAPED_WEIGHTS, event_counts, progress_estimates
from neatsoccer.fitness.testing import TraceBuilder

T = 20
U = SHAPED_WEIGHTS["events"]
DEFAULTS = shaped.defaults


def counts(builder, robot="player"):
    return event_counts(builder.build(), robot, DEFAULTS)


def estimates(builder, robot="player"):
    return progress_estimates(builder.build(), robot, DEFAULTS)


def far_away():
    """A scene where nobody is near the ball and nothing happens."""
    b = TraceBuilder(ticks=T).ball_at(0.0, 2.0)
    b.place("player", 1.0, -2.0).place("defender", -1.0, -2.0).place("goalie", -2.5, 0.0)
    return b


# -- event rewards ---------------------------------------------------------------------------


def test_nothing_happening_is_no_event():
    assert set(counts(far_away()).values()) == {0}


def test_goal_scored_and_conceded_rewards_weighted_by_u():
    b = far_away().goal("left", tick=3).goal("right", tick=9).goal("right", tick=12)
    terms = shaped(b.build(), "player").terms
    assert terms["goal_scored"] == pytest.approx(U * 1.0)
    assert terms["goal_conceded"] == pytest.approx(U * -1.0 * 2)
    defender = shaped(b.build(), "defender").terms
    assert defender["goal_scored"] == pytest.approx(U * 2)


def test_reaching_the_ball_first_gains_possession():
    b = far_away().ball_at(0.0, 0.0).move("player", (1.5, 0.0), (0.3, 0.0))
    assert counts(b)["possession_gained"] == 1
    assert counts(b, "defender")["possession_gained"] == 0


def test_standing_near_the_ball_from_the_start_is_no_gain():
    b = far_away().ball_at(0.0, 0.0).place("player", 0.3, 0.0)
    assert counts(b)["possession_gained"] == 0


def test_losing_the_ball_to_an_opponent():
    b = far_away().ball_at(0.0, 0.0).place("player", 0.3, 0.0)
    b.place("defender", -0.2, 0.0, states=range(8, T + 1))  # nearer than the player
    assert counts(b)["possession_lost"] == 1
    assert counts(b, "defender")["possession_gained"] == 1


def test_a_team_mate_taking_the_ball_is_not_a_loss():
    b = far_away().ball_at(-2.0, 0.0).place("defender", -1.7, 0.0)
    b.place("goalie", -2.2, 0.0, states=range(8, T + 1))
    assert counts(b, "defender")["possession_lost"] == 0


def test_regaining_a_ball_one_pushed_ahead_earns_nothing_more():
    b = far_away().ball_at(0.0, 0.0)
    b.place("player", 0.3, 0.0, states=range(0, 3))
    b.place("player", 1.0, 0.0, states=range(3, 6))   # the ball rolled away: nobody near
    b.place("player", 0.3, 0.0, states=range(6, T + 1))
    b.place("player", 1.5, 0.0, states=[0])           # so that the first approach is a gain
    assert counts(b)["possession_gained"] == 1


def test_the_breakbeam_decides_possession_over_distance():
    b = far_away().ball_at(0.0, 0.0).place("player", 0.35, 0.0)
    b.place("defender", -0.3, 0.0, states=range(5, T + 1))
    assert counts(b)["possession_lost"] == 1
    b.grip("player")
    assert counts(b)["possession_lost"] == 0


def test_ball_pinned_on_a_side_wall_is_out_of_play_for_its_holder():
    b = far_away().ball_at(0.0, 2.70).place("player", 0.0, 2.35)
    assert counts(b)["ball_out"] == 1          # 20 states pinned: one stretch, one event
    assert counts(b, "defender")["ball_out"] == 0
    assert shaped(b.build(), "player").terms["ball_out"] == pytest.approx(U * -0.1)


def test_ball_at_the_wall_for_fewer_than_out_ticks_is_still_in_play():
    b = far_away().place("player", 0.0, 2.35)
    b.ball_at(0.0, 2.70, states=range(1, 10))  # 9 states
    assert counts(b)["ball_out"] == 0
    b.ball_at(0.0, 2.70, states=range(1, 11))  # 10 states
    assert counts(b)["ball_out"] == 1


def test_ball_in_a_corner_is_out_of_play():
    b = far_away().ball_at(-2.92, -2.67).place("player", -2.65, -2.45)
    assert counts(b)["ball_out"] == 1


def test_ball_at_the_goal_mouth_is_not_out_of_play():
    b = far_away().ball_at(-2.92, 0.0).place("player", -2.6, 0.0)
    assert counts(b)["ball_out"] == 0


def test_out_ticks_and_wall_margin_are_settings():
    b = far_away().ball_at(0.0, 2.5).place("player", 0.0, 2.2)
    assert counts(b)["ball_out"] == 0
    trace = b.build()
    params = {**DEFAULTS, "wall_margin": 0.3, "out_ticks": 25}
    assert event_counts(trace, "player", params)["ball_out"] == 0   # 20 states < 25
    params["out_ticks"] = 5
    assert event_counts(trace, "player", params)["ball_out"] == 1


# -- progress estimators ---------------------------------------------------------------------


def test_goal_side_between_ball_and_own_goal():
    # The defender defends the blue goal (left): between it and the ball is goal-side.
    goal_side = TraceBuilder(ticks=T).ball_at(0.0, 0.0).place("defender", -1.5, 0.0)
    assert estimates(goal_side, "defender")["goal_side"] == pytest.approx(1.0)
    beyond = TraceBuilder(ticks=T).ball_at(0.0, 0.0).place("defender", 1.0, 0.0)
    assert estimates(beyond, "defender")["goal_side"] == pytest.approx(-1.0)
    terms = shaped(goal_side.build(), "defender").terms
    assert terms["goal_side"] == pytest.approx(SHAPED_WEIGHTS["goal_side"])


def test_goal_side_is_zero_without_the_defended_goal():
    from neatsoccer.fitness.testing import hand_field
    b = TraceBuilder(ticks=T, geometry=hand_field(sides=("left",))).place("player", 1.0, 0.0)
    assert estimates(b)["goal_side"] == 0


def test_behind_ball_toward_the_target():
    behind = TraceBuilder(ticks=T).ball_at(0.0, 0.0).place("player", 1.0, 0.0)
    assert estimates(behind)["behind_ball"] == pytest.approx(1.0)
    in_front = TraceBuilder(ticks=T).ball_at(0.0, 0.0).place("player", -1.0, 0.0)
    assert estimates(in_front)["behind_ball"] == pytest.approx(-1.0)
    beside = TraceBuilder(ticks=T).ball_at(0.0, 0.0).place("player", 0.0, 1.0)
    assert estimates(beside)["behind_ball"] == pytest.approx(0.0, abs=1e-9)


def test_estimators_average_over_ticks():
    b = TraceBuilder(ticks=T).ball_at(0.0, 0.0).place("player", 1.0, 0.0)
    b.place("player", -1.0, 0.0, states=range(T // 2 + 1, T + 1))  # behind, then in front
    assert estimates(b)["behind_ball"] == pytest.approx(0.0)


def test_ball_handling_rewards_moving_the_held_ball_toward_the_goal():
    toward = TraceBuilder(ticks=T).ball_path((0.0, 0.0), (-1.0, 0.0))
    toward.move("player", (0.3, 0.0), (-0.7, 0.0))
    assert estimates(toward)["ball_handling"] == pytest.approx(1.0)
    away = TraceBuilder(ticks=T).ball_path((0.0, 0.0), (1.0, 0.0))
    away.move("player", (-0.3, 0.0), (0.7, 0.0))
    assert estimates(away)["ball_handling"] == pytest.approx(-1.0)


def test_ball_handling_is_zero_when_the_ball_moves_without_the_robot():
    b = TraceBuilder(ticks=T).ball_path((0.0, 0.0), (-1.0, 0.0)).place("player", 2.0, 2.0)
    assert estimates(b)["ball_handling"] == 0


def test_zero_tick_trace():
    result = shaped(TraceBuilder(ticks=0).build(), "player")
    assert result.primary == 0


# -- combination and config ------------------------------------------------------------------


def test_primary_is_u_times_events_plus_weighted_estimators():
    b = TraceBuilder(ticks=T).ball_at(0.0, 0.0).place("player", 1.0, 0.0)
    b.goal("left", tick=5)
    result = shaped(b.build(), "player")
    est = estimates(b)
    expected = U * 1.0 + sum(SHAPED_WEIGHTS[k] * v for k, v in est.items())
    assert result.primary == pytest.approx(expected)
    assert result.primary == pytest.approx(sum(result.terms.values()))


def test_default_weights_sum_to_one():
    assert sum(SHAPED_WEIGHTS.values()) == pytest.approx(1.0)


def test_weights_that_do_not_sum_to_one_are_rejected_at_load():
    with pytest.raises(SpecError, match=r"e.toml: fitness.player.weights = .*sum to 1.2"):
        make_fitness("shaped", {"events": 0.7}, source="e.toml", key="fitness.player")


def test_weights_summing_to_one_are_accepted():
    fitness = make_fitness("shaped", {"events": 0.4, "goal_side": 0.3, "behind_ball": 0.1,
                                      "ball_handling": 0.2})
    assert fitness.params["events"] == 0.4


def test_negative_weight_is_rejected():
    with pytest.raises(SpecError, match="weights.goal_side = -0.1: must be >= 0"):
        make_fitness("shaped", {"events": 0.75, "goal_side": -0.1, "behind_ball": 0.15},
                     source="e.toml", key="fitness.player")


@pytest.mark.parametrize(("name", "value", "message"), [
    ("goal_scored_reward", -1.0, "must be >= 0"),
    ("goal_conceded_reward", 1.0, "must be <= 0"),
    ("possession_lost_reward", 0.5, "must be <= 0"),
    ("ball_out_reward", 0.1, "must be <= 0"),
    ("possession_radius", 0.0, "> 0"),
    ("out_ticks", 2.5, "whole number"),
    ("out_ticks", 0, "whole number"),
    ("wall_margin", -1, ">= 0"),
])
def test_impossible_settings_are_rejected(name, value, message):
    with pytest.raises(SpecError, match=f"settings.{name} = .*{message}"):
        make_fitness("shaped", settings={name: value}, source="e.toml", key="fitness.player")
