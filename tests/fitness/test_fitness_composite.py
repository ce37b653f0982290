"""player_composite and defender_composite (seed 004, Fig. 3): each term fires and doesn't,
weights, the quirks, and the errors for traces that lack what the modules read."""

import math

import numpy as np
import pytest

from neatsoccer.errors import SpecError
from neatsoccer.fitness import FitnessError, defender_composite, make_fitness, player_composite
from neatsoccer.fitness.composite import DEFENDER_WEIGHTS, PLAYER_WEIGHTS
from neatsoccer.fitness.signals import PYROBOT_IMAGE_PIXELS, ball_proximity
from neatsoccer.fitness.testing import TraceBuilder
from neatsoccer.world.state import Event

T = 10


def player_terms(builder, params=None):
    return player_composite(builder.build(), "player", params).terms


def defender_terms(builder, params=None):
    return defender_composite(builder.build(), "defender", params).terms


def fired(terms):
    return {name for name, value in terms.items() if value != 0}


# -- a still scene scores nothing ------------------------------------------------------------


def test_still_scene_with_nothing_seen_scores_zero_for_both_roles():
    b = TraceBuilder(ticks=T)
    assert player_composite(b.build(), "player").primary == 0
    assert defender_composite(b.build(), "defender").primary == 0


def test_primary_is_the_sum_of_the_terms():
    b = TraceBuilder(ticks=T).see("player", "red", x=0.0).move("player", (1, 0), (0.5, 0))
    result = player_composite(b.build(), "player")
    assert result.primary == pytest.approx(sum(result.terms.values()))
    assert result.primary == pytest.approx(2 * T + 3 * T)


# -- ball in the camera ----------------------------------------------------------------------


@pytest.mark.parametrize(("x", "term"), [(0.0, "ball_middle"), (1 / 3, "ball_middle"),
                                         (-0.5, "ball_left"), (0.9, "ball_right")])
def test_ball_position_in_the_image_fires_exactly_one_camera_term(x, term):
    terms = player_terms(TraceBuilder(ticks=T).see("player", "red", x=x))
    assert fired(terms) == {term}
    assert terms[term] == PLAYER_WEIGHTS[term] * T


def test_camera_terms_count_only_the_ticks_the_ball_is_seen():
    terms = player_terms(TraceBuilder(ticks=T).see("player", "red", x=0.0, ticks=[2, 3, 7]))
    assert terms["ball_middle"] == 2 * 3


def test_an_unseen_blob_row_does_not_count_even_with_a_centre():
    b = TraceBuilder(ticks=T).see("player", "red", x=0.0)
    b.blobs["player"][:, 0, 0] = 0.0  # seen flag off, x still 0
    assert fired(player_terms(b)) == set()


def test_camera_terms_read_the_robots_own_camera():
    terms = player_terms(TraceBuilder(ticks=T).see("defender", "red", x=0.0))
    assert terms["ball_middle"] == 0


def test_another_colour_in_the_middle_is_not_the_ball():
    assert fired(player_terms(TraceBuilder(ticks=T).see("player", "grey", x=0.0))) == set()


# -- gripper ---------------------------------------------------------------------------------


def test_ball_in_gripper_counts_ticks_whose_state_has_the_beam_broken():
    terms = player_terms(TraceBuilder(ticks=T).grip("player", states=[0, 1, 2]))
    assert terms["ball_in_gripper"] == 3 * 3


def test_beam_broken_only_after_the_last_tick_is_no_observation():
    # State T is after the last tick: no action was chosen seeing it.
    terms = player_terms(TraceBuilder(ticks=T).grip("player", states=[T]))
    assert terms["ball_in_gripper"] == 0


def test_defender_weighs_the_gripper_4():
    terms = defender_terms(TraceBuilder(ticks=T).grip("defender", states=[4]))
    assert terms["ball_in_gripper"] == DEFENDER_WEIGHTS["ball_in_gripper"] == 4


def test_robot_without_gripper_never_scores_it():
    b = TraceBuilder(ticks=T).place("player", 0.3, 0.0)  # touching the ball, beam never broken
    assert player_terms(b)["ball_in_gripper"] == 0


# -- progress --------------------------------------------------------------------------------


def test_closer_to_ball_fires_on_every_tick_of_an_approach():
    terms = player_terms(TraceBuilder(ticks=T).move("player", (1.5, 0), (0.5, 0)))
    assert terms["closer_to_ball"] == 3 * T


def test_closer_to_ball_fires_only_on_the_tick_the_distance_fell():
    b = TraceBuilder(ticks=T).place("player", 1.0, 0.0)
    b.place("player", 0.5, 0.0, states=range(5, T + 1))
    assert player_terms(b)["closer_to_ball"] == 3  # tick 4: state 4 -> state 5


def test_moving_away_from_the_ball_scores_nothing():
    terms = player_terms(TraceBuilder(ticks=T).move("player", (0.5, 0), (1.5, 0)))
    assert terms["closer_to_ball"] == 0


def test_creeping_below_min_progress_is_standing_still():
    b = TraceBuilder(ticks=T).move("player", (1.0, 0), (1.0 - 0.001 * T, 0))
    assert player_terms(b)["closer_to_ball"] == 0
    assert player_terms(b, {"min_progress": 0.0})["closer_to_ball"] == 3 * T


def test_the_ball_approaching_the_robot_counts_for_the_defender_too():
    b = TraceBuilder(ticks=T).ball_path((0, 0), (-1.0, 0))  # toward the defender at -1.8
    assert defender_terms(b)["closer_to_ball"] == 3 * T


def test_ball_closer_to_the_target_goal():
    toward_blue = TraceBuilder(ticks=T).ball_path((0, 0), (-1.0, 0))
    assert player_terms(toward_blue)["ball_closer_to_goal"] == 6 * T
    assert defender_terms(toward_blue)["ball_closer_to_goal"] == 0  # defender attacks purple
    toward_purple = TraceBuilder(ticks=T).ball_path((0, 0), (1.0, 0))
    assert player_terms(toward_purple)["ball_closer_to_goal"] == 0
    assert defender_terms(toward_purple)["ball_closer_to_goal"] == 6 * T


def test_ball_farther_from_goal_is_off_by_default_and_charges_each_backward_tick():
    away = TraceBuilder(ticks=T).ball_path((-1.0, 0), (0, 0))     # away from blue
    assert player_terms(away)["ball_farther_from_goal"] == 0
    assert player_terms(away, {"ball_farther_from_goal": 6})["ball_farther_from_goal"] == -6 * T
    toward = TraceBuilder(ticks=T).ball_path((0, 0), (-1.0, 0))
    assert player_terms(toward, {"ball_farther_from_goal": 6})["ball_farther_from_goal"] == 0
    # For the defender, attacking purple, the two rolls swap.
    assert defender_terms(away, {"ball_farther_from_goal": 6})["ball_farther_from_goal"] == 0
    assert defender_terms(toward, {"ball_farther_from_goal": 6})["ball_farther_from_goal"] \
        == -6 * T


def test_ball_farther_from_goal_stops_at_the_first_goal():
    """After a goal the ball rolls about in the net: that is no retreat."""
    away = TraceBuilder(ticks=T).ball_path((-1.0, 0), (0, 0)).goal("left", tick=4)
    weights = {"ball_farther_from_goal": 6}
    assert player_terms(away, weights)["ball_farther_from_goal"] == -6 * 4
    conceded = TraceBuilder(ticks=T).ball_path((-1.0, 0), (0, 0)).goal("right", tick=7)
    assert player_terms(conceded, weights)["ball_farther_from_goal"] == -6 * 7


def test_with_equal_weights_rocking_the_ball_earns_nothing():
    """The Fig. 3 loophole: to and fro pays ball_closer_to_goal on every forward tick."""
    rocking = TraceBuilder(ticks=2 * T)
    rocking.ball[:, 0] = -0.05 * np.minimum(np.arange(2 * T + 1), 2 * T - np.arange(2 * T + 1))
    fig3 = player_terms(rocking)
    assert fig3["ball_closer_to_goal"] == 6 * T and fig3["ball_farther_from_goal"] == 0
    closed = player_terms(rocking, {"ball_farther_from_goal": 6})
    assert closed["ball_closer_to_goal"] + closed["ball_farther_from_goal"] == 0


def test_defender_closer_to_its_target_goal():
    toward = TraceBuilder(ticks=T).move("defender", (-1.8, 0), (-0.8, 0))
    assert defender_terms(toward)["closer_to_goal"] == 3 * T
    away = TraceBuilder(ticks=T).move("defender", (-0.8, 0), (-1.8, 0))
    assert defender_terms(away)["closer_to_goal"] == 0


# -- the goal in the camera ------------------------------------------------------------------


SMALL = 10 / PYROBOT_IMAGE_PIXELS
LARGE = 100 / PYROBOT_IMAGE_PIXELS


@pytest.mark.parametrize(("area", "expected"), [
    (0.2, {"goal_area_large"}),
    (LARGE * 1.01, {"goal_area_large"}),
    (LARGE, {"goal_area_small"}),         # "> 100", not ">= 100"
    (0.01, {"goal_area_small"}),
    (SMALL, set()),
    (0.001, set()),
])
def test_goal_area_tests_the_larger_threshold_first(area, expected):
    terms = player_terms(TraceBuilder(ticks=T).see("player", "blue", area=area))
    assert fired(terms) == expected


def test_quirk_unreachable_branch_a_large_goal_scores_4_not_2():
    # Fig. 3 tests "> 10" first, so "> 100" could never fire; here it does, alone.
    terms = player_terms(TraceBuilder(ticks=1).see("player", "blue", area=0.3))
    assert terms["goal_area_large"] == 4 and terms["goal_area_small"] == 0


def test_player_scores_the_goal_it_attacks_not_the_other():
    terms = player_terms(TraceBuilder(ticks=T).see("player", "purple", area=0.3))
    assert fired(terms) == set()


def test_defender_goal_in_sight_is_the_purple_goal():
    assert defender_terms(TraceBuilder(ticks=T).see("defender", "purple", area=0.001))[
        "goal_in_sight"] == 6 * T
    assert defender_terms(TraceBuilder(ticks=T).see("defender", "blue", area=0.3))[
        "goal_in_sight"] == 0


def test_goal_sight_threshold():
    b = TraceBuilder(ticks=T).see("defender", "purple", area=0.01)
    assert defender_terms(b, {"goal_sight_threshold": 0.02})["goal_in_sight"] == 0


def test_goal_area_thresholds_are_overridable():
    b = TraceBuilder(ticks=T).see("player", "blue", area=0.03)
    terms = player_terms(b, {"goal_area_large_threshold": 0.02})
    assert fired(terms) == {"goal_area_large"}


# -- quirk: assignment versus sum ------------------------------------------------------------


def test_quirk_every_term_that_fires_in_a_tick_adds_its_weight():
    # Read literally, `score = baseScore * k` keeps only the last line that fired (4 here).
    b = TraceBuilder(ticks=1).see("player", "red", x=0.0).see("player", "blue", area=0.3)
    b.move("player", (1.0, 0), (0.5, 0)).grip("player", states=[0])
    result = player_composite(b.build(), "player")
    assert result.primary == 2 + 3 + 3 + 4
    assert fired(result.terms) == {"ball_middle", "ball_in_gripper", "closer_to_ball",
                                   "goal_area_large"}


def test_scores_are_sums_over_ticks():
    short = player_composite(TraceBuilder(ticks=5).see("player", "red").build(), "player")
    long = player_composite(TraceBuilder(ticks=50).see("player", "red").build(), "player")
    assert long.primary == 10 * short.primary


# -- quirk: the unbounded ratio --------------------------------------------------------------


def test_quirk_ball_proximity_is_bounded_near_the_ball():
    distances = np.array([0.0, 1e-9, 0.1, 0.3, 3.0])
    ratio = ball_proximity(distances, field_width=5.5, floor=0.3)
    assert np.all(np.isfinite(ratio))
    assert ratio.max() == pytest.approx(5.5 / 0.3)
    assert ratio[-1] == pytest.approx(5.5 / 3.0)


def test_flat_camera_terms_by_default_as_fig_3():
    near = TraceBuilder(ticks=T).place("player", 0.2, 0.0).see("player", "red")
    far = TraceBuilder(ticks=T).place("player", 2.5, 0.0).see("player", "red")
    assert player_terms(near)["ball_middle"] == player_terms(far)["ball_middle"] == 2 * T


def test_proximity_scaling_rewards_a_near_ball_more_and_never_above_the_weight():
    scaled = {"ball_view_proximity": 1.0}
    near = TraceBuilder(ticks=T).place("player", 0.05, 0.0).see("player", "red")
    far = TraceBuilder(ticks=T).place("player", 3.0, 0.0).see("player", "red")
    assert player_terms(near, scaled)["ball_middle"] == pytest.approx(2 * T)
    assert player_terms(far, scaled)["ball_middle"] == pytest.approx(2 * T * 0.3 / 3.0)
    half = player_terms(far, {"ball_view_proximity": 0.5})["ball_middle"]
    assert half == pytest.approx(2 * T * (0.5 + 0.5 * 0.1))


# -- weights ---------------------------------------------------------------------------------


def test_default_weights_are_fig_3():
    assert PLAYER_WEIGHTS == {"ball_middle": 2, "ball_left": 1, "ball_right": 1,
                              "ball_in_gripper": 3, "closer_to_ball": 3,
                              "ball_closer_to_goal": 6, "goal_area_large": 4,
                              "goal_area_small": 2, "goals_scored": 0, "goals_conceded": 0,
                              "ball_farther_from_goal": 0, "clear_shots": 0,
                              "wild_kicks": 0, "first_to_ball": 0}
    assert DEFENDER_WEIGHTS == {"ball_middle": 2, "ball_left": 1, "ball_right": 1,
                                "closer_to_ball": 3, "ball_closer_to_goal": 6,
                                "ball_in_gripper": 4, "goal_in_sight": 6, "closer_to_goal": 3,
                                "goals_scored": 0, "goals_conceded": 0,
                                "ball_farther_from_goal": 0}


def test_goal_terms_are_off_by_default_and_count_goals_when_weighted():
    scored = TraceBuilder(ticks=T).goal("left", tick=4)     # the player attacks the left goal
    conceded = TraceBuilder(ticks=T).goal("right", tick=4)
    assert fired(player_terms(scored)) == set()
    weights = {"goals_scored": 100, "goals_conceded": 40}
    assert player_terms(scored, weights)["goals_scored"] == 100
    assert player_terms(scored, weights)["goals_conceded"] == 0
    assert player_terms(conceded, weights)["goals_conceded"] == -40
    assert player_terms(conceded, weights)["goals_scored"] == 0
    # For the defender (attacking the right goal) the same goals count the other way round.
    assert defender_terms(conceded, weights)["goals_scored"] == 100
    assert defender_terms(scored, weights)["goals_conceded"] == -40


def test_overriding_one_weight_leaves_the_others():
    b = TraceBuilder(ticks=T).see("player", "red", x=0.0).see("player", "blue", area=0.3)
    terms = player_terms(b, {"ball_middle": 0.5})
    assert terms["ball_middle"] == 0.5 * T
    assert terms["goal_area_large"] == 4 * T


def test_zero_weight_switches_a_term_off():
    b = TraceBuilder(ticks=T).grip("player")
    assert player_composite(b.build(), "player", {"ball_in_gripper": 0}).primary == 0


# -- config checks ---------------------------------------------------------------------------


def test_small_threshold_at_or_above_the_large_one_is_rejected():
    with pytest.raises(SpecError, match="goal_area_large_threshold.*tested first") as info:
        make_fitness("player_composite", settings={"goal_area_small_threshold": 0.1,
                                                   "goal_area_large_threshold": 0.05},
                     source="exp.toml", key="fitness.player")
    assert str(info.value).startswith("exp.toml: fitness.player.settings.goal_area_large_threshold")


@pytest.mark.parametrize(("name", "value"), [("middle_half_width", 1.5),
                                             ("min_progress", -0.1),
                                             ("ball_view_proximity", 2.0),
                                             ("proximity_floor", 0.0)])
def test_impossible_settings_are_rejected(name, value):
    with pytest.raises(SpecError, match=name):
        make_fitness("defender_composite", settings={name: value}, source="e.toml")


# -- traces that lack what the modules read --------------------------------------------------


def test_missing_blobs_for_the_robot_is_a_clear_error():
    trace = TraceBuilder(ticks=T, observers=["defender"]).build()
    with pytest.raises(FitnessError, match=r"blobs of robot 'player'.*\['defender'\]"):
        player_composite(trace, "player")


def test_missing_blob_colour_is_a_clear_error():
    trace = TraceBuilder(ticks=T, colours=("red", "green")).build()
    with pytest.raises(FitnessError, match="'blue' blob"):
        player_composite(trace, "player")


def test_unknown_robot_is_a_clear_error():
    with pytest.raises(FitnessError, match="no robot 'striker'.*player, defender, goalie"):
        player_composite(TraceBuilder(ticks=T).build(), "striker")


def test_world_without_the_target_goal_is_a_clear_error():
    from neatsoccer.fitness.testing import hand_field
    trace = TraceBuilder(ticks=T, geometry=hand_field(sides=("left",))).build()
    with pytest.raises(FitnessError, match="attacks the right goal"):
        defender_composite(trace, "defender")
    assert math.isfinite(player_composite(trace, "player").primary)


def test_zero_tick_trace_scores_zero():
    assert player_composite(TraceBuilder(ticks=0).build(), "player").primary == 0


# -- clear shots -----------------------------------------------------------------------------


def shot(goalie_y: float, velocity=(-3.0, 0.0), hit=True, robot="player", tick=3):
    """A kick in ``tick`` from (-1, 0); the ball's state after it moves with ``velocity``. The
    goalie stands at (-2.55, goalie_y) and the defender far away."""
    b = TraceBuilder(ticks=T).ball_at(-1.0, 0.0).place("goalie", -2.55, goalie_y)
    b.place("defender", 2.0, 2.0)
    b.ball[tick + 1, 2:] = velocity
    return b.event(Event("kick", tick, robot=robot, hit=hit))


def test_clear_shots_count_kicks_at_the_mouth_past_the_opponents():
    weights = {"clear_shots": 50}
    assert player_terms(shot(goalie_y=0.5, velocity=(-3.0, -0.3)), weights)["clear_shots"] == 50
    assert player_terms(shot(goalie_y=0.5, velocity=(-3.0, -0.3)))["clear_shots"] == 0  # off
    # Straight at the goalie; wide of the mouth; away from the goal; a kick that missed the
    # ball; another robot's kick: none counts.
    for builder in (shot(goalie_y=0.0), shot(goalie_y=0.5, velocity=(-3.0, -1.5)),
                    shot(goalie_y=0.5, velocity=(3.0, 0.0)), shot(goalie_y=0.5, hit=False),
                    shot(goalie_y=0.5, robot="defender")):
        assert player_terms(builder, weights)["clear_shots"] == 0


def test_shot_clearance_decides_how_near_the_goalie_a_shot_may_pass():
    # The shot's line passes 0.25 m from the goalie's centre on the goal line side.
    near = shot(goalie_y=0.25)
    assert player_terms(near, {"clear_shots": 1})["clear_shots"] == 0
    assert player_terms(near, {"clear_shots": 1, "shot_clearance": 0.2})["clear_shots"] == 1
    with pytest.raises(SpecError):
        make_fitness("player_composite", weights={"clear_shots": -1})


def test_wild_kicks_charge_the_kicks_that_miss_the_mouth():
    weights = {"wild_kicks": 40}
    # Wide of the mouth, away from the goal, or a ball that stops dead: each costs the weight.
    for builder in (shot(goalie_y=0.5, velocity=(-3.0, -1.5)),
                    shot(goalie_y=0.5, velocity=(3.0, 0.0)),
                    shot(goalie_y=0.5, velocity=(0.0, 0.0))):
        assert player_terms(builder, weights)["wild_kicks"] == -40
        assert player_terms(builder)["wild_kicks"] == 0  # off by default
    # At the mouth (even straight at the goalie); a kick that missed the ball; another
    # robot's kick: free.
    for builder in (shot(goalie_y=0.0), shot(goalie_y=0.5, velocity=(-3.0, -0.3)),
                    shot(goalie_y=0.5, velocity=(3.0, 0.0), hit=False),
                    shot(goalie_y=0.5, velocity=(3.0, 0.0), robot="defender")):
        assert player_terms(builder, weights)["wild_kicks"] == 0
    with pytest.raises(SpecError, match="wild_kicks"):
        make_fitness("player_composite", weights={"wild_kicks": -1})


def test_first_to_ball_pays_the_robot_that_reached_the_ball_first():
    weights = {"first_to_ball": 500}

    def touches(*events):
        b = TraceBuilder(ticks=T)
        for event in events:
            b = b.event(event)
        return b

    first = touches(Event("touch", 2, robot="player"), Event("touch", 3, robot="defender"))
    assert player_terms(first, weights)["first_to_ball"] == 500
    assert player_terms(first)["first_to_ball"] == 0  # off by default
    # A hitting kick reaches the ball too; one that missed does not.
    kicked = touches(Event("kick", 1, robot="player", hit=True),
                     Event("touch", 2, robot="defender"))
    assert player_terms(kicked, weights)["first_to_ball"] == 500
    for builder in (touches(Event("touch", 2, robot="defender"),
                            Event("touch", 3, robot="player")),
                    touches(Event("kick", 1, robot="player", hit=False),
                            Event("touch", 2, robot="goalie")),
                    touches()):
        assert player_terms(builder, weights)["first_to_ball"] == 0
    with pytest.raises(SpecError, match="first_to_ball"):
        make_fitness("player_composite", weights={"first_to_ball": -1})
