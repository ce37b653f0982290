"""The trial runner: deterministic, handicaps the defender, records a consistent Trace."""

import dataclasses

import numpy as np
import pytest

from neatsoccer.control.goalie import Goalie
from neatsoccer.control.protocol import Observation
from neatsoccer.control.scripted import Chaser
from neatsoccer.sim.trial import TrialOptions, observation, run_trial, trial_streams
from neatsoccer.world.world import World


class Recorder:
    """A controller that notes the ticks it was asked to act on, and drives forward."""

    def __init__(self):
        self.ticks = []

    def reset(self, rng):
        self.ticks = []
        self.draw = float(rng.random())

    def act(self, observation):
        from neatsoccer.world.state import Action

        self.ticks.append(observation.tick)
        return Action(0.6, 0.6)


def controllers():
    return {"player": Chaser(), "defender": Chaser(), "goalie": Goalie("active")}


def test_same_seed_same_trace(phase2):
    a = run_trial(phase2, 5, controllers(), options=TrialOptions(ticks=120))
    b = run_trial(phase2, 5, controllers(), options=TrialOptions(ticks=120))
    assert np.array_equal(a.poses, b.poses) and np.array_equal(a.ball, b.ball)
    assert a.events == b.events
    c = run_trial(phase2, 6, controllers(), options=TrialOptions(ticks=120))
    assert not np.array_equal(a.poses, c.poses)


def test_trace_shapes_and_metadata(phase2):
    trace = run_trial(phase2, (1, 2, 3, 4), controllers(), options=TrialOptions(ticks=40,
                                                                              stop_on_goal=False))
    trace.check()
    assert trace.ticks == 40 and trace.poses.shape == (41, 3, 3)
    assert trace.controllers == {"player": "chase", "defender": "chase",
                                 "goalie": "goalie:active"}
    assert trace.metadata["seed"] == [1, 2, 3, 4]
    start = trace.metadata["scenario"]["robots"]["player"]
    assert trace.pose("player")[0].tolist() == pytest.approx(start)


def test_defender_acts_only_every_fourth_tick(phase2):
    defender = Recorder()
    trace = run_trial(phase2, 3, {"defender": defender},
                      options=TrialOptions(ticks=21, act_every={"defender": 4}))
    assert defender.ticks == [0, 4, 8, 12, 16, 20]
    moving = trace.actions[:, trace.index("defender"), 0] != 0
    assert np.flatnonzero(moving).tolist() == [0, 4, 8, 12, 16, 20]


def test_controller_rng_streams_are_independent_of_other_robots(phase2):
    first, second = Recorder(), Recorder()
    run_trial(phase2, 8, {"player": first})
    run_trial(phase2, 8, {"player": second, "defender": Recorder()})
    assert first.draw == second.draw
    streams = trial_streams(8, phase2.robot_names)
    assert set(streams) == {"scenario", "camera", "player", "goalie", "defender"}


def test_trial_stops_at_a_goal(phase1):
    trace = run_trial(phase1, 2, {"player": Chaser(), "goalie": Goalie("static")},
                      options=TrialOptions(ticks=400))
    goals = [e for e in trace.events if e.kind == "goal"]
    assert goals, "the scripted chaser should beat a static goalie on this seed"
    assert trace.ticks == goals[0].tick + 1 < 400


def test_unknown_robot_is_an_error(phase1):
    with pytest.raises(ValueError, match="no robot 'defender' in world phase1_static_v1"):
        run_trial(phase1, 1, {"defender": Chaser()})


def test_camera_rig_gives_the_same_trial_as_separate_cameras(phase2):
    from neatsoccer.vision.camera import Camera, CameraRig
    from neatsoccer.vision.spec import CameraSpec

    spec = CameraSpec()  # noise on: the rig must draw from the generator in the same order
    rig = run_trial(phase2, 3, controllers(), CameraRig(spec, ["player", "defender"]),
                    TrialOptions(ticks=80))
    separate = run_trial(phase2, 3, controllers(), {"player": Camera(spec, "player"),
                                                   "defender": Camera(spec, "defender")},
                         TrialOptions(ticks=80))
    assert rig.blob_colours == separate.blob_colours
    for name in ("player", "defender"):
        assert np.array_equal(rig.blobs[name], separate.blobs[name])
        assert rig.blobs[name][:, :, 0].any()  # something was seen
    assert np.array_equal(rig.poses, separate.poses)


def test_the_fast_observation_is_the_dataclass_own(phase2):
    view = World.from_rng(phase2, np.random.default_rng(4)).view()
    for name in view.robots:
        made = observation(view, name, blobs={"x": 1})
        me = view.robots[name]
        assert made == Observation(robot=name, tick=view.tick, blobs={"x": 1},
                                   breakbeam=me.breakbeam, touching_ball=me.touching_ball,
                                   stalled=me.stalled, view=view)
        assert set(vars(made)) == {f.name for f in dataclasses.fields(Observation)}
        with pytest.raises(dataclasses.FrozenInstanceError):
            made.tick = 5
