"""Seed 000's potential fields and the Braitenberg wheel mapping, on hand-built states."""

import math

import pytest

from neatsoccer.control.fields import (
    FieldGains,
    add,
    braitenberg_wheels,
    norm,
    orbit,
    pull,
    repulsion,
    spring,
    wall_repulsion,
)
from neatsoccer.world.geometry import field_geometry
from neatsoccer.world.loading import load_world
from neatsoccer.world.state import RobotState


def robot(x=0.0, y=0.0, heading=0.0, attacks="left", name="player", role="player"):
    return RobotState(name, role, "yellow", x, y, heading, 0.0, 0.0, 0.0, 0.44, 0.38, attacks,
                      False, False, False, True)


def close(a, b, tol=1e-9):
    return abs(a[0] - b[0]) < tol and abs(a[1] - b[1]) < tol


def test_a_spring_grows_with_distance_and_two_rest_at_their_weighted_mean():
    assert close(spring((0, 0), (2, 1), 0.5), (1.0, 0.5))
    ball, goal = (1.0, 1.0), (-3.0, 0.0)
    rest = ((ball[0] + goal[0]) / 2, (ball[1] + goal[1]) / 2)
    assert close(add(spring(rest, ball, 1.0), spring(rest, goal, 1.0)), (0.0, 0.0))
    # elsewhere the sum points at the rest point
    here = (0.5, -1.0)
    total = add(spring(here, ball, 1.0), spring(here, goal, 1.0))
    assert close(total, spring(here, rest, 2.0))


def test_pull_has_constant_magnitude_toward_its_target():
    for here in ((0, 0), (5, 5), (-0.1, 0.2)):
        field = pull(here, (1.0, 2.0), 0.8)
        assert norm(field) == pytest.approx(0.8)
        assert field[0] * (1.0 - here[0]) + field[1] * (2.0 - here[1]) > 0
    assert pull((1.0, 2.0), (1.0, 2.0)) == (0.0, 0.0)


def test_repulsion_points_away_falls_linearly_and_ends_at_its_radius():
    field = repulsion((1.0, 0.0), (0.0, 0.0), gain=0.6, radius=2.0)
    assert field[0] > 0 and field[1] == 0.0
    assert norm(field) == pytest.approx(0.6 * (1 - 1.0 / 2.0))
    assert repulsion((2.5, 0.0), (0.0, 0.0), 0.6, 2.0) == (0.0, 0.0)
    assert norm(repulsion((0.2, 0.0), (0, 0), 0.6, 2.0)) > norm(field)


def test_walls_push_a_robot_near_them_back_into_the_field_and_leave_the_middle_alone():
    geometry = field_geometry(load_world("phase2_wall_v1"))
    walls = geometry.walls
    top = geometry.half_width
    push = wall_repulsion((0.0, top - 0.1), walls, gain=0.6, radius=0.3)
    assert push[1] < 0 and abs(push[0]) < 1e-9
    side = wall_repulsion((1.0, -top + 0.05), walls, 0.6, 0.3)
    assert side[1] > 0 and norm(side) > norm(push)  # nearer, stronger
    assert wall_repulsion((0.0, 0.0), walls, 0.6, 0.3) == (0.0, 0.0)


def test_the_circular_field_carries_the_robot_round_the_ball_toward_its_far_side():
    ball, aim = (0.0, 0.0), (-1.0, 0.0)  # the ball should go to -x: behind is +x
    assert orbit((0.5, 0.0), ball, aim, 1.0, 1.0) == (0.0, 0.0)  # already behind
    above = orbit((0.0, 0.5), ball, aim, 1.0, 1.0)  # beside: turn clockwise, toward +x
    assert above[0] > 0 and abs(above[1]) < 1e-9
    below = orbit((0.0, -0.5), ball, aim, 1.0, 1.0)
    assert below[0] > 0 and abs(below[1]) < 1e-9
    front = orbit((-0.5, 0.0), ball, aim, 1.0, 1.0)  # in front: the strongest push
    assert norm(front) > norm(above) and abs(front[0]) < 1e-9
    assert orbit((0.0, 1.5), ball, aim, 1.0, 1.0) == (0.0, 0.0)  # beyond its radius


@pytest.mark.parametrize("heading", [0.0, 1.0, -2.5])
def test_braitenberg_wheels_drive_straight_at_a_field_ahead(heading):
    me = robot(heading=heading)
    left, right = braitenberg_wheels(me, (math.cos(heading), math.sin(heading)))
    assert left == pytest.approx(1.0) and right == pytest.approx(1.0)


def test_braitenberg_wheels_turn_toward_the_field_and_spin_when_it_is_behind():
    me = robot(heading=0.0)
    left, right = braitenberg_wheels(me, (1.0, 1.0))  # 45 degrees to the left
    assert right > left and left == pytest.approx(0.0)  # sqrt(2) cos(theta + -45 deg)
    left, right = braitenberg_wheels(me, (1.0, -0.3))
    assert left > right > 0
    left, right = braitenberg_wheels(me, (-1.0, 0.2))  # behind, a little to the left
    assert left == pytest.approx(-right) and right > 0
    left, right = braitenberg_wheels(me, (-1.0, -0.2))
    assert left == pytest.approx(-right) and left > 0


def test_braitenberg_wheels_slow_in_a_weak_field_and_stop_in_none():
    me = robot()
    assert braitenberg_wheels(me, (0.0, 0.0)) == (0.0, 0.0)
    left, right = braitenberg_wheels(me, (0.1, 0.0), full_speed_field=0.5)
    assert left == pytest.approx(0.2) and right == pytest.approx(0.2)
    for field in ((3.0, 2.0), (-5.0, 0.1), (0.2, -9.0)):
        left, right = braitenberg_wheels(me, field, turn_gain=3.0)
        assert -1.0 <= left <= 1.0 and -1.0 <= right <= 1.0


def test_gains_are_checked():
    with pytest.raises(ValueError, match="robot_radius"):
        FieldGains(robot_radius=0.0)
    with pytest.raises(ValueError, match="lined_up"):
        FieldGains(lined_up=0.5, approach=0.3)
