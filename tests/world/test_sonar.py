"""Range sensors: geometry against walls and robots, the ball unseen, noise, and off by default."""

import dataclasses
import math

import numpy as np
import pytest

from neatsoccer import kernels
from neatsoccer.control.protocol import Observation
from neatsoccer.errors import SpecError
from neatsoccer.sim.trial import run_trial, sonar_sensors
from neatsoccer.world import World, load_world
from neatsoccer.world.loading import load_world_file
from neatsoccer.world.scenario import Scenario
from neatsoccer.world.sonar import SonarSpec, read_sonar
from neatsoccer.world.state import Action

FIVE = SonarSpec(beams=(-60, -30, 0, 30, 60), range=3.0)


def view_of(spec, ball, **robots):
    """The view of a world with the ball and robots placed by hand (others far in a corner)."""
    poses = {}
    corners = iter([(-2.5, -1.6, 0.0), (-2.5, 1.6, 0.0), (2.5, -1.6, 0.0)])
    for robot in spec.robots:
        poses[robot.name] = robots.get(robot.name) or next(corners)
    return World(spec, Scenario(ball=ball, robots=poses)).view()


def test_a_wall_at_a_known_distance_reads_that_distance():
    spec = load_world("phase1_static_v1")  # 6 x 4 m, 1.2 m mouths, 0.4 m deep recesses
    robot = spec.robot("player")
    view = view_of(spec, (-2.0, 1.5), player=(0.0, 0.0, math.pi / 2))  # facing the +y wall
    ahead, left, right = read_sonar(view, "player", SonarSpec(beams=(0, 90, -90), range=5.0))
    assert ahead == pytest.approx(2.0 - robot.length / 2)  # the side wall's face is y = 2
    # Sideways the beams pass through the goal mouths to the recesses' back walls (|x| = 3.4).
    assert left == pytest.approx(3.4 - robot.width / 2)
    assert right == pytest.approx(3.4 - robot.width / 2)
    off_centre = view_of(spec, (-2.0, 1.5), player=(0.0, 1.0, math.pi / 2))
    assert read_sonar(off_centre, "player", SonarSpec(beams=(-90,), range=5.0)) \
        == pytest.approx((3.0 - robot.width / 2,))  # beside the mouth: the end wall itself


def test_range_caps_and_the_ball_is_invisible():
    spec = load_world("phase1_static_v1")
    far = view_of(spec, (-2.0, 1.5), player=(0.0, 0.0, math.pi / 2))
    near_ball = view_of(spec, (0.0, 0.6), player=(0.0, 0.0, math.pi / 2))  # ball just ahead
    sonar = SonarSpec(beams=(0,), range=1.0)
    assert read_sonar(far, "player", sonar) == (1.0,)
    assert read_sonar(near_ball, "player", sonar) == read_sonar(far, "player", sonar)
    assert read_sonar(near_ball, "player", SonarSpec(beams=(0,), range=5.0)) \
        == pytest.approx((2.0 - spec.robot("player").length / 2,))


def test_another_robot_is_seen_at_its_near_face():
    spec = load_world("phase1_static_v1")
    robot, goalie = spec.robot("player"), spec.robot("goalie")
    view = view_of(spec, (-2.0, 1.5), player=(0.0, 0.0, 0.0), goalie=(1.5, 0.0, math.pi / 2))
    ahead, = read_sonar(view, "player", SonarSpec(beams=(0,), range=5.0))
    # Turned by 90 degrees, the goalie's length lies along y: its near face is width/2 away.
    assert ahead == pytest.approx(1.5 - goalie.width / 2 - robot.length / 2)
    beside, = read_sonar(view, "player", SonarSpec(beams=(60,), range=5.0))
    assert beside > ahead  # the 60 degree beam passes the goalie and meets a wall


def test_noise_is_drawn_from_the_generator_handed_in():
    spec = load_world("phase1_static_v1")
    view = view_of(spec, (-2.0, 1.5), player=(0.0, 0.0, math.pi / 2))
    noisy = dataclasses.replace(FIVE, noise=0.05)
    exact = read_sonar(view, "player", FIVE)
    first = read_sonar(view, "player", noisy, np.random.default_rng(3))
    again = read_sonar(view, "player", noisy, np.random.default_rng(3))
    other = read_sonar(view, "player", noisy, np.random.default_rng(4))
    assert first == again != other
    assert first != exact and max(abs(a - b) for a, b in zip(first, exact, strict=True)) < 0.3
    assert all(0.0 <= r <= FIVE.range for r in first)


def test_off_by_default_in_every_shipped_phase_world():
    for world in ("phase1_static_wall_v1", "phase1_active_wall_v1", "phase2_wall_v1",
                  "phase2_v1"):
        spec = load_world(world)
        assert not any(r.sonar.enabled for r in spec.robots)
        assert sonar_sensors(spec, 0, spec.robot_names) == {}


class Reader:
    """Records the sonar readings it is given and drives in a slow circle."""

    def reset(self, rng):
        self.readings = []

    def act(self, observation: Observation) -> Action:
        self.readings.append(observation.sonar)
        return Action(0.6, 0.3)


def test_trials_hand_sonar_readings_to_controllers_deterministically():
    spec = load_world("phase2_wall_sonar_v1")
    noisy = dataclasses.replace(
        spec, robots=tuple(dataclasses.replace(r, sonar=dataclasses.replace(r.sonar, noise=0.05))
                           if r.sonar.enabled else r for r in spec.robots))
    runs = []
    for _ in range(2):
        reader, plain = Reader(), Reader()
        run_trial(noisy, (5, 1), {"player": reader, "goalie": plain}, options=_ticks(12))
        runs.append(reader.readings)
        assert plain.readings == [None] * 12  # the goalie has no sonar in this world
    assert runs[0] == runs[1]
    assert all(len(r) == 5 for r in runs[0])
    assert len(set(runs[0])) > 1
    reader = Reader()
    run_trial(noisy, (5, 2), {"player": reader}, options=_ticks(12))
    assert reader.readings != runs[0]


def test_a_robot_with_sonar_ticks_in_python_and_says_why():
    spec = load_world("phase2_wall_sonar_v1")
    before = dict(kernels._fallbacks("trial"))
    world = World.from_rng(spec, np.random.default_rng(0))
    run_trial(spec, 3, {"player": Reader()}, options=_ticks(3))
    after = dict(kernels._fallbacks("trial"))
    reasons = [r for r, n in after.items() if n > before.get(r, 0)]
    if world.kernels == "numba":
        assert reasons == ["robot 'player' has sonar beams, which the compiled trial does not "
                           "read"]
    else:
        assert not reasons  # no compiled path to fall back from


def test_sonar_readings_do_not_change_the_play():
    plain, sonar = load_world("phase2_wall_v1"), load_world("phase2_wall_sonar_v1")
    first, second = Reader(), Reader()
    a = run_trial(plain, 11, {"player": first}, options=_ticks(30))
    b = run_trial(sonar, 11, {"player": second}, options=_ticks(30))
    np.testing.assert_array_equal(a.poses, b.poses)
    np.testing.assert_array_equal(a.ball, b.ball)


def test_bad_sonar_values_name_the_key(tmp_path):
    source = tmp_path / "phase2_wall_sonar_v1.toml"
    original = _world_text("phase2_wall_sonar_v1")
    source.write_text(original.replace("range = 3.0, noise = 0.0 }", "range = -1.0, noise = 0.0 }",
                                       1))
    with pytest.raises(SpecError, match=r"robots\[0\]\.sonar\.range = -1\.0"):
        load_world_file(source)
    source.write_text(original.replace("beams = [-60,", "beams = [-260,", 1))
    with pytest.raises(SpecError, match=r"sonar\.beams\[0\] = -260"):
        load_world_file(source)


def _world_text(world_id):
    from neatsoccer.world.loading import find_world

    return find_world(world_id).read_text()


def _ticks(n):
    from neatsoccer.sim.trial import TrialOptions

    return TrialOptions(ticks=n, stop_on_goal=False)
