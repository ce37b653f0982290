"""Differential drive, kicker, gripper breakbeam, stall and the stuck reflex."""

import dataclasses
import math

import numpy as np
import pytest

from neatsoccer.world.scenario import Scenario
from neatsoccer.world.spec import GripperSpec, RecoverySpec
from neatsoccer.world.state import Action
from neatsoccer.world.world import World

FAR_GOALIE = (-2.5, 1.5, 0.0)


def lone_player(spec, pose, ball=(0.0, 1.6)):
    """Phase-1 world with the goalie parked out of the way."""
    return World(spec, Scenario(ball=ball, robots={"player": pose, "goalie": FAR_GOALIE}))


def with_player(spec, **changes):
    robots = tuple(dataclasses.replace(r, **changes) if r.role == "player" else r
                   for r in spec.robots)
    return dataclasses.replace(spec, robots=robots)


def run(world, action, ticks, name="player"):
    events = []
    for _ in range(ticks):
        events.extend(world.step({name: action}))
    return events


def test_equal_wheels_drive_straight_along_heading(phase1):
    heading = 0.3
    world = lone_player(phase1, (-1.0, -1.0, heading))
    run(world, Action(1.0, 1.0), 20)
    state = world.view().robot("player")
    dx, dy = state.x + 1.0, state.y + 1.0
    assert math.hypot(dx, dy) > 1.0  # 2 s at up to 0.7 m/s
    assert math.atan2(dy, dx) == pytest.approx(heading, abs=0.01)
    assert state.heading == pytest.approx(heading, abs=0.01)


def test_reverse_drives_backwards(phase1):
    world = lone_player(phase1, (0.5, -1.0, 0.0))
    run(world, Action(-1.0, -1.0), 10)
    assert world.view().robot("player").x < 0.0


def test_opposite_wheels_turn_on_the_spot(phase1):
    world = lone_player(phase1, (0.5, -0.5, 0.0))
    run(world, Action(-0.5, 0.5), 5)
    state = world.view().robot("player")
    assert math.hypot(state.x - 0.5, state.y + 0.5) < 0.01
    spec = phase1.robot("player")
    expected_rate = spec.max_wheel_speed / spec.wheel_base  # (0.5 - -0.5) * v / b
    assert state.angular_velocity == pytest.approx(expected_rate, rel=0.03)
    assert state.heading > 0.5 * expected_rate * 0.5  # turned counter-clockwise


def test_top_speed_is_max_wheel_speed_and_commands_are_clipped(phase1):
    top = phase1.robot("player").max_wheel_speed
    speeds = []
    for command in (1.0, 5.0):
        world = lone_player(phase1, (1.0, -1.0, math.pi))
        run(world, Action(command, command), 10)
        speeds.append(world.view().robot("player").speed)
    assert speeds[0] == pytest.approx(top, rel=0.02)
    assert speeds[1] == speeds[0]
    world = lone_player(phase1, (1.0, -1.0, math.pi))
    run(world, Action(float("nan"), float("nan")), 5)
    assert world.view().robot("player").speed < 1e-6


def test_robot_cannot_pass_through_a_wall(phase1):
    world = lone_player(phase1, (0.0, -1.2, -math.pi / 2))
    events = run(world, Action(1.0, 1.0), 80)
    state = world.view().robot("player")
    half_width = phase1.field.width / 2
    assert state.y - state.length / 2 > -half_width - 0.01
    assert any(e.kind == "collision" and e.other == "wall" for e in events)


def test_kick_sends_ball_along_heading(phase1):
    heading = 0.4
    x, y = -0.5, -0.5
    reach = phase1.robot("player").length / 2 + phase1.ball.radius + 0.03
    ball = (x + reach * math.cos(heading), y + reach * math.sin(heading))
    world = lone_player(phase1, (x, y, heading), ball=ball)
    events = world.step({"player": Action(0.0, 0.0, kick=True)})
    kicks = [e for e in events if e.kind == "kick"]
    assert len(kicks) == 1 and kicks[0].hit
    ball_state = world.view().ball
    assert math.atan2(ball_state.vy, ball_state.vx) == pytest.approx(heading, abs=0.02)
    kicker = phase1.robot("player").kicker
    assert math.hypot(ball_state.vx, ball_state.vy) > 0.8 * kicker.impulse / phase1.ball.mass
    assert ball_state.last_touch == "player"


def test_kick_misses_a_ball_out_of_the_zone_and_cools_down(phase1):
    world = lone_player(phase1, (-0.5, -0.5, 0.0), ball=(1.5, 1.5))
    fired = []
    for _ in range(12):
        fired += [e for e in world.step({"player": Action(kick=True)}) if e.kind == "kick"]
    assert fired and not any(e.hit for e in fired)
    cooldown = phase1.robot("player").kicker.cooldown_ticks
    assert [e.tick for e in fired] == list(range(0, 12, cooldown + 1))
    assert world.view().ball.vx == 0.0


def test_breakbeam_sees_ball_between_paddles(phase1):
    gripper = GripperSpec(enabled=True)
    spec = with_player(phase1, gripper=gripper)
    front = spec.robot("player").length / 2
    inside = (front + gripper.beam_depth, 0.0)
    world = lone_player(spec, (0.0, 0.0, 0.0), ball=inside)
    assert world.view().robot("player").breakbeam
    world = lone_player(spec, (0.0, 0.0, 0.0), ball=(front + 0.6, 0.0))
    assert not world.view().robot("player").breakbeam
    # Without a gripper there is no beam.
    world = lone_player(phase1, (0.0, 0.0, 0.0), ball=inside)
    assert not world.view().robot("player").breakbeam


def test_stall_reported_when_pushing_a_wall_not_when_driving_free(phase1):
    world = lone_player(with_player(phase1, recovery=RecoverySpec()), (0.0, -1.2, -math.pi / 2))
    events = run(world, Action(1.0, 1.0), 40)
    stalls = [e.tick for e in events if e.kind == "stall"]
    assert stalls and stalls[-1] == 39
    assert world.view().robot("player").stalled
    world = lone_player(phase1, (1.0, -1.0, math.pi))
    assert not [e for e in run(world, Action(1.0, 1.0), 10) if e.kind == "stall"]
    world.step({"player": Action(0.0, 0.0)})
    assert not world.view().robot("player").stalled  # standing still is not stalling


def test_recovery_reflex_backs_off_after_blocked_ticks(phase1):
    recovery = RecoverySpec(enabled=True, blocked_ticks=5, backoff_ticks=4, turn_ticks=3)
    spec = with_player(phase1, recovery=recovery)
    world = lone_player(spec, (0.0, -1.2, -math.pi / 2))
    ys = []
    for _ in range(60):
        world.step({"player": Action(1.0, 1.0)})
        ys.append(world.view().robot("player").y)
    assert max(ys[20:]) > min(ys[:20]) + 0.05  # it backed away from the wall at least once
    # Off (the default in code), the robot stays pinned.
    world = lone_player(with_player(phase1, recovery=RecoverySpec()), (0.0, -1.2, -math.pi / 2))
    run(world, Action(1.0, 1.0), 60)
    assert world.view().robot("player").y < -1.4


def test_robot_robot_collision_event(phase2):
    scenario = Scenario(ball=(0.0, 2.0), robots={
        "player": (0.0, 0.0, math.pi), "defender": (-0.8, 0.0, 0.0), "goalie": (-2.5, 0, 0)})
    world = World(phase2, scenario)
    events = run(world, Action(1.0, 1.0), 20)
    pairs = {(e.robot, e.other) for e in events if e.kind == "collision"}
    assert ("defender", "player") in pairs


def test_touch_event_and_last_touch(phase1):
    world = lone_player(phase1, (-1.0, 0.0, 0.0), ball=(0.0, 0.0))
    events = run(world, Action(1.0, 1.0), 20)
    touches = [e for e in events if e.kind == "touch"]
    assert touches and touches[0].robot == "player"
    assert world.view().ball.last_touch == "player"
    assert world.view().ball.vx > 0  # pushed ahead


def test_ball_rolls_to_a_stop():
    from neatsoccer.world.loading import load_world

    spec = load_world("phase1_static_v1")
    world = lone_player(spec, (1.5, -1.5, 0.0), ball=(0.0, 0.0))
    world.ball.velocity = (1.0, 0.0)
    speeds = []
    for _ in range(30):
        world.step({})
        speeds.append(world.view().ball.vx)
    assert np.all(np.diff(speeds) < 0)  # monotone decay, no wall reached
    expected = math.exp(-spec.ball.rolling_damping * 3.0)
    assert speeds[-1] == pytest.approx(expected, rel=0.02)


def test_unequal_wheels_follow_the_differential_drive_arc(phase1):
    """Wheels (0.5, 1.0) turn about a centre b/2 * (r + l) / (r - l) to the robot's left."""
    spec = phase1.robot("player")
    left, right = 0.5, 1.0
    radius = spec.wheel_base / 2 * (right + left) / (right - left)
    world = lone_player(phase1, (0.0, -0.5, 0.0), ball=(1.8, 1.6))
    centre = (0.0, -0.5 + radius)
    distances, headings = [], []
    for _ in range(40):
        world.step({"player": Action(left, right)})
        state = world.view().robot("player")
        distances.append(math.hypot(state.x - centre[0], state.y - centre[1]))
        headings.append(state.heading)
    assert max(abs(d - radius) for d in distances) < 0.02
    rate = (right - left) * spec.max_wheel_speed / spec.wheel_base
    assert world.view().robot("player").angular_velocity == pytest.approx(rate, rel=0.02)


def test_view_reports_each_robot_from_its_spec_and_body(phase1):
    world = lone_player(phase1, (-1.0, -0.5, 0.4))
    run(world, Action(0.8, 1.0, kick=True), 3)
    view = world.view()
    for spec in phase1.robots:
        state = view.robot(spec.name)
        body = world.robots[spec.name].body
        assert type(state).__name__ == "RobotState"
        assert (state.name, state.role, state.colour, state.attacks) == (
            spec.name, spec.role, spec.colour, spec.attacks)
        assert (state.length, state.width) == (spec.length, spec.width)
        assert (state.x, state.y) == tuple(body.position)
        assert (state.vx, state.vy, state.angular_velocity) == (*body.velocity,
                                                                body.angular_velocity)
        assert state.heading == (body.angle + math.pi) % math.tau - math.pi
        robot = world.robots[spec.name]
        assert state.kick_ready == (spec.kicker.enabled and robot.kick_cooldown == 0)
        assert state.stalled is robot.stalled and state.touching_ball is False
        assert state.breakbeam is False  # no gripper
    assert view.robot("player").kick_ready is False  # it kicked: cooling down
    # Each flag in its own field: set the player's so that its neighbours differ.
    player = world.robots["player"]
    player.stalled, player.ball_contacts, player.kick_cooldown = True, 1, 0
    world._view = None
    state = world.view().robot("player")
    assert (state.breakbeam, state.stalled, state.touching_ball, state.kick_ready) == (
        False, True, True, True)
    assert len(state) == len(type(state)._fields) == 16
