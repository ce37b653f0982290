"""Seed 000's behaviours and team rule: fields on hand-built scenes, trials, names."""

import math

import numpy as np
import pytest

from neatsoccer.control.field_play import (
    BEHAVIOURS,
    FIELD_CONTROLLERS,
    FieldBehaviour,
    FieldTeam,
    approach_field,
    assign,
    behaviour_action,
    behaviour_field,
)
from neatsoccer.control.fields import FieldGains, norm, unit
from neatsoccer.control.resolve import BUILT_IN, names_genome_file, resolve_controller
from neatsoccer.sim.trial import TrialOptions, observation, run_trial
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.world import World

GAINS = FieldGains()


def scene(ball, robots, world="phase2_wall_v1"):
    """The world's view with the ball and these robots (name -> (x, y, heading)); robots not
    named are left out of the world."""
    spec = load_world(world)
    import dataclasses

    spec = dataclasses.replace(spec, robots=tuple(r for r in spec.robots if r.name in robots))
    return World(spec, Scenario(ball=ball, robots=robots)).view()


def test_attack_drives_through_the_ball_toward_the_goal_from_behind():
    # the player attacks the left goal (-x); behind the ball is +x
    view = scene((0.0, 0.0), {"player": (0.5, 0.0, math.pi)})
    field = approach_field(view, view.robot("player"), (-3.0, 0.0), GAINS)
    assert unit(field)[0] < -0.99
    action = behaviour_action("attack", observation(view, "player"), GAINS)
    assert action.left == pytest.approx(action.right) and action.left > 0.9


def test_attack_goes_round_the_ball_rather_than_pushing_it_back():
    view = scene((0.0, 0.0), {"player": (-0.6, 0.0, 0.0)})  # between the ball and its goal
    field = approach_field(view, view.robot("player"), (-3.0, 0.0), GAINS)
    to_ball = (1.0, 0.0)
    assert field[0] * to_ball[0] + field[1] * to_ball[1] < 0.5 * norm(field)
    assert abs(unit(field)[1]) > 0.5  # sideways, round the ball


def test_attack_kicks_only_when_lined_up_at_the_ball():
    ball = (0.0, 0.0)
    lined = scene(ball, {"player": (0.33, 0.0, math.pi)})
    assert behaviour_action("attack", observation(lined, "player"), GAINS).kick
    askew = scene(ball, {"player": (0.33, 0.0, math.pi - 0.6)})
    assert not behaviour_action("attack", observation(askew, "player"), GAINS).kick
    far = scene(ball, {"player": (1.5, 0.0, math.pi)})
    assert not behaviour_action("attack", observation(far, "player"), GAINS).kick


def test_defend_rests_between_the_ball_and_its_own_goal():
    # the defender defends the left goal (it attacks the right one)
    ball, home = (1.0, 0.6), (-3.0 + GAINS.defend_depth, 0.0)
    share = GAINS.defend_ball_share
    rest = (home[0] + share * (ball[0] - home[0]), home[1] + share * (ball[1] - home[1]))
    view = scene(ball, {"defender": (*rest, 0.0)})
    field, aim = behaviour_field("defend", view, view.robot("defender"), GAINS)
    assert aim is None and norm(field) < 1e-9
    view = scene(ball, {"defender": (rest[0] - 1.0, rest[1], 0.0)})
    field, _ = behaviour_field("defend", view, view.robot("defender"), GAINS)
    assert unit(field)[0] > 0.99  # up toward the rest point


def test_defend_goes_round_a_ball_between_it_and_its_own_goal():
    # the defender (defending the left goal) stands on the far side of the ball: springing
    # straight to its rest point would push the ball at its own goal; it goes round instead
    ball = (0.0, 0.0)
    view = scene(ball, {"defender": (0.5, 0.0, math.pi)})
    field, _ = behaviour_field("defend", view, view.robot("defender"), GAINS)
    assert abs(unit(field)[1]) > 0.3 and unit(field)[0] > -0.9  # partly sideways, round it
    plain = FieldGains(defend_goal_side=False)
    straight, _ = behaviour_field("defend", view, view.robot("defender"), plain)
    assert unit(straight)[0] < -0.99  # through the ball, toward its own goal


def test_attack_shoots_once_its_heading_crosses_the_mouth_inside_the_posts():
    # phase2_wall_v1's left mouth spans y in (-2.55, 2.55); the ball at the kicker
    ball = (0.0, 1.5)
    for heading, shoots in ((math.pi, True), (math.pi - 0.2, True), (math.pi - 0.5, False),
                            (0.0, False)):
        me = (ball[0] - 0.33 * math.cos(heading), ball[1] - 0.33 * math.sin(heading), heading)
        view = scene(ball, {"player": me})
        action = behaviour_action("attack", observation(view, "player"), GAINS)
        assert action.kick == shoots, heading
    # without a margin, the angle rule: the goal's middle within kick_angle
    view = scene(ball, {"player": (0.33, 1.5, math.pi)})
    angled = FieldGains(shot_margin=None)
    assert not behaviour_action("attack", observation(view, "player"), angled).kick
    with pytest.raises(ValueError, match="shot_margin"):
        FieldGains(shot_margin=-0.1)


def test_support_keeps_away_from_the_ball_and_heads_up_the_field():
    view = scene((0.0, 0.0), {"player": (0.3, 0.3, 0.0)})
    field, aim = behaviour_field("support", view, view.robot("player"), GAINS)
    assert aim is None and field[0] < 0  # toward the left goal it attacks
    rest = (-3.0 + GAINS.support_depth, 0.0)
    here = scene((-0.8, 0.0), {"player": (*rest, 0.0)})
    field, _ = behaviour_field("support", here, here.robot("player"), GAINS)
    assert field[0] < 0  # a ball near the support point pushes it on, away from itself
    far = scene((1.5, 0.0), {"player": (*rest, 0.0)})
    assert norm(behaviour_field("support", far, far.robot("player"), GAINS)[0]) < 1e-9


def test_pass_aims_at_a_teammate_and_without_one_is_an_attack():
    # the goalie and the defender attack the right goal: the goalie is no pass target
    alone = scene((0.0, 0.0), {"defender": (-0.5, 0.0, 0.0), "goalie": (-2.5, 0.0, 0.0)})
    me = alone.robot("defender")
    assert behaviour_field("pass", alone, me, GAINS) == behaviour_field("attack", alone, me,
                                                                        GAINS)


def three_a_side():
    """A hand-built team of three field players (the shipped worlds have one a side): the
    goalie's, the player's and the defender's robots all attacking the left goal."""
    view = scene((0.5, 0.0), {"player": (1.0, 0.0, math.pi), "defender": (1.5, 1.0, math.pi),
                              "goalie": (2.5, 0.0, math.pi)})
    robots = {n: r._replace(role="player", attacks="left") for n, r in view.robots.items()}
    return view._replace(robots=robots)


def test_the_team_rule_sends_the_nearest_to_attack_the_deepest_to_defend_the_rest_up():
    view = three_a_side()
    roles = {name: assign(view, robot) for name, robot in view.robots.items()}
    assert roles == {"player": "attack", "goalie": "defend", "defender": "support"}


def test_the_team_rule_passes_forward_when_an_opponent_blocks_the_lane():
    view = three_a_side()
    robots = dict(view.robots)
    # the ball near the right goal, an opponent between it and the left goal, a mate ahead
    robots["goalie"] = robots["goalie"]._replace(x=-2.0, y=0.5)
    robots["blocker"] = robots["player"]._replace(name="blocker", x=-0.5, y=0.0,
                                                  attacks="right")
    blocked = view._replace(robots=robots)
    assert assign(blocked, blocked.robot("player")) == "pass-forward"
    del robots["blocker"]
    clear = view._replace(robots=robots)
    assert assign(clear, clear.robot("player")) == "attack"


def test_a_team_of_two_keeps_its_second_back_in_its_own_half_only():
    view = three_a_side()
    robots = {n: r for n, r in view.robots.items() if n != "defender"}
    two = view._replace(robots=robots)  # the ball at x = 0.5: the left attackers' own half
    assert assign(two, two.robot("goalie")) == "defend"
    up = two._replace(ball=two.ball._replace(x=-0.5))
    robots["player"] = robots["player"]._replace(x=-1.0)
    up = up._replace(robots=robots)
    assert assign(up, up.robot("goalie")) == "support"


def test_alone_on_its_side_the_team_rule_attacks():
    view = scene((0.0, 0.0), {"player": (1.0, 0.0, math.pi), "defender": (-1.0, 0.0, 0.0),
                              "goalie": (-2.5, 0.0, 0.0)})
    for name in ("player", "defender"):
        assert assign(view, view.robot(name)) == "attack"


@pytest.mark.parametrize("name", [*FIELD_CONTROLLERS])
def test_every_field_controller_resolves_by_name_and_plays_a_deterministic_trial(name):
    spec = load_world("phase2_wall_v1")
    assert name in BUILT_IN and not names_genome_file(name)

    def play():
        controllers = {r.name: resolve_controller(name if r.role != "goalie" else "goalie",
                                                  spec, r.name) for r in spec.robots}
        return run_trial(spec, (4, 2), controllers, {}, TrialOptions(ticks=80))

    first, second = play(), play()
    assert np.array_equal(first.poses, second.poses) and first.events == second.events
    assert repr(resolve_controller(name, spec, "player")) == name
    moved = np.abs(first.poses[-1, :, :2] - first.poses[0, :, :2]).max()
    assert moved > 0.1


def test_the_team_reports_the_behaviour_it_chose():
    view = three_a_side()
    team = FieldTeam()
    team.reset(np.random.default_rng(0))
    team.act(observation(view, "goalie"))
    assert team.playing == "defend"


def test_unknown_behaviours_are_refused():
    with pytest.raises(ValueError, match="sprint"):
        FieldBehaviour("sprint")  # type: ignore[arg-type]
    assert set(BEHAVIOURS) == {"attack", "defend", "support", "pass", "pass-forward"}


def test_the_two_passes_aim_at_the_nearest_mate_and_at_the_one_nearest_the_goal():
    view = three_a_side()  # player at (1, 0); mates: defender (1.5, 1), goalie (2.5, 0)
    robots = dict(view.robots)
    robots["goalie"] = robots["goalie"]._replace(x=-1.5, y=0.0)  # farther, but up the field
    view = view._replace(robots=robots)
    me = view.robot("player")
    assert behaviour_field("pass", view, me, GAINS)[1] == (1.5, 1.0)
    assert behaviour_field("pass-forward", view, me, GAINS)[1] == (-1.5, 0.0)
