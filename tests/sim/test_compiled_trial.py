"""The compiled tick loop (neatsoccer.sim.compiled) records exactly the trial the Python loop
records, and stands aside where a part has no compiled twin."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.control.goalie import Goalie
from neatsoccer.control.scripted import Chaser
from neatsoccer.kernels import numba_imports
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import Camera, CameraRig
from neatsoccer.vision.spec import NOISE_OFF, CameraSpec
from neatsoccer.world.loading import load_world
from neatsoccer.world.spec import GripperSpec

pytestmark = pytest.mark.skipif(not numba_imports(), reason="numba is not installed")

GENOMES = Path(__file__).resolve().parents[1] / "data" / "genomes"
FIELDS = ("poses", "ball", "actions", "breakbeam", "stalled")


@pytest.fixture
def plans(monkeypatch):
    """Counts the trials the compiled loop plays; ``python()`` turns it off."""
    from neatsoccer.sim import compiled

    made = {"compiled": 0, "python": 0}
    original = compiled.plan_or_reason

    def counting(*args):
        result = original(*args)
        made["compiled" if isinstance(result, compiled.Plan) else "python"] += 1
        return result

    monkeypatch.setattr(compiled, "plan_or_reason", counting)

    def python():
        monkeypatch.setattr(compiled, "plan_or_reason", lambda *args: "turned off by a test")

    made["off"] = python
    return made


def players(spec, player: str, defender: str | None, goalie: str):
    controllers = {"player": load_genome_file(GENOMES / player).controller(spec),
                   "goalie": Goalie(goalie)}
    if defender is not None:
        controllers["defender"] = load_genome_file(GENOMES / defender).controller(spec)
    return controllers


def assert_same_trace(first, second) -> None:
    for field in FIELDS:
        a, b = getattr(first, field), getattr(second, field)
        assert a.dtype == b.dtype and a.shape == b.shape, field
        assert np.array_equal(a, b), field
    assert first.events == second.events
    assert first.blobs.keys() == second.blobs.keys() and first.outputs.keys() == \
        second.outputs.keys()
    for name in first.blobs:
        assert first.blobs[name].shape == second.blobs[name].shape
        assert np.array_equal(first.blobs[name], second.blobs[name]), name
    for name in first.outputs:
        assert first.outputs[name].shape == second.outputs[name].shape
        assert np.array_equal(first.outputs[name], second.outputs[name]), name


CASES = [
    # world, player, defender, goalie mode, rig robots, noise, stop at a goal, camera mode
    ("phase2_v1", "phase2-seed1-player.json", "phase2-seed1-defender.json", "active",
     ("player", "defender"), True, False, "analytic"),
    ("phase2_wall_v1", "phase2_wall_refined-player.json", "phase2-seed1-defender.json",
     "track", ("player", "defender"), True, True, "analytic"),
    ("phase1_static_wall_v1", "phase1_mix-seed1-player.json", None, "static", ("player",),
     True, True, "analytic"),
    ("phase1_active_v1", "phase2-seed1-player.json", None, "active", ("player",), False,
     True, "analytic"),
    ("phase2_v1", "phase2-seed1-player.json", "phase2-seed1-defender.json", "active",
     ("player", "defender"), True, False, "image"),
    ("phase1_track_wall_v1", "phase2_wall_refined-player.json", None, "track", ("player",),
     False, True, "image"),
    ("phase2_wall_v1", "phase2_wall_switch-player.json", "phase2-seed1-defender.json",
     "active", ("player", "defender"), True, True, "analytic"),
]


@pytest.mark.parametrize("case", CASES, ids=[c[0] + "-" + c[3] + "-" + c[7] for c in CASES])
def test_compiled_loop_records_the_python_loops_trial(plans, case):
    world_id, player, defender, goalie, robots, noise, stop, mode = case
    spec = load_world(world_id)
    camera = CameraSpec(mode=mode, noise=CameraSpec().noise if noise else NOISE_OFF)
    options = TrialOptions(ticks=250, stop_on_goal=stop, act_every={"defender": 4})
    seeds = [(7, trial) for trial in range(6)]
    fast = [run_trial(spec, seed, players(spec, player, defender, goalie),
                      CameraRig(camera, robots), options) for seed in seeds]
    # Cameras of one spec given one by one are computed together too.
    alone = [run_trial(spec, seed, players(spec, player, defender, goalie),
                       {name: Camera(camera, name) for name in robots}, options)
             for seed in seeds]
    assert plans["compiled"] == 2 * len(seeds) and plans["python"] == 0
    plans["off"]()
    for seed, first, second in zip(seeds, fast, alone, strict=True):
        reference = run_trial(spec, seed, players(spec, player, defender, goalie),
                              CameraRig(camera, robots), options)
        assert_same_trace(first, reference)
        assert_same_trace(second, reference)
    assert any(e.kind == "kick" for t in fast for e in t.events)  # the kicks went through
    if stop:
        assert any(len(t.actions) < 250 for t in fast)  # a goal ended a trial early


@pytest.mark.parametrize("mode", ["analytic", "image"])
def test_without_the_c_library_the_loop_draws_the_noise_in_python(plans, monkeypatch, mode):
    """Where the generator's C functions cannot be called (no C library: Windows), the
    compiled loop draws each tick's noise in Python: the same trial."""
    from neatsoccer.sim import compiled

    spec = load_world("phase2_v1")
    options = TrialOptions(ticks=80, act_every={"defender": 4})
    rig = ("player", "defender")
    camera = CameraSpec(mode=mode)

    def play() -> list:
        return [run_trial(spec, (3, trial), players(spec, "phase2-seed1-player.json",
                                                    "phase2-seed1-defender.json", "active"),
                          CameraRig(camera, rig), options) for trial in range(3)]

    in_kernels = play()
    monkeypatch.setattr(compiled, "addresses", lambda rng: None)
    in_python = play()
    assert plans["compiled"] == 6 and plans["python"] == 0
    for first, second in zip(in_kernels, in_python, strict=True):
        assert_same_trace(first, second)


NOISE_KINDS = {"analytic": {"blob_jitter_px": 1.5, "drop_probability": 0.3},
               "image": {"colour_jitter": 60.0, "pixel_sigma": 40.0, "drop_probability": 0.3}}


@pytest.mark.parametrize("mode", ["analytic", "image"])
def test_every_mix_of_noise_kinds_draws_as_the_python_loop(plans, mode):
    """Each kind of noise on or off (strong enough in the image to move blobs): the compiled
    loop's draws, made in its kernels, are the Python loop's, in their order."""
    import itertools

    from neatsoccer.sim import trial as trial_module
    from neatsoccer.vision.spec import NoiseSpec

    streams = []
    original = trial_module.trial_streams

    def recording(seed, robots):
        made = original(seed, robots)
        streams.append(made["camera"])
        return made

    spec = load_world("phase2_v1")
    options = TrialOptions(ticks=30, act_every={"defender": 4})
    kinds = NOISE_KINDS[mode]

    def play(camera) -> tuple[list, list]:
        streams.clear()
        traces = [run_trial(spec, (5, trial), players(spec, "phase2-seed1-player.json",
                                                      "phase2-seed1-defender.json", "active"),
                            CameraRig(camera, ("player", "defender")), options)
                  for trial in range(2)]
        return traces, [stream.bit_generator.state for stream in streams]

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(trial_module, "trial_streams", recording)
        results = []
        for mask in itertools.product((False, True), repeat=len(kinds)):
            noise = NoiseSpec(**{k: v for (k, v), on in zip(kinds.items(), mask, strict=True)
                                 if on})
            results.append((mask, play(CameraSpec(mode=mode, noise=noise))))
        compiled_count = plans["compiled"]
        plans["off"]()
        for mask, (traces, states) in results:
            noise = NoiseSpec(**{k: v for (k, v), on in zip(kinds.items(), mask, strict=True)
                                 if on})
            expected, expected_states = play(CameraSpec(mode=mode, noise=noise))
            for first, second in zip(traces, expected, strict=True):
                assert_same_trace(first, second)
            assert states == expected_states, mask
    assert compiled_count == 2 * 2 ** len(kinds)


@pytest.mark.parametrize("player", ["phase2-seed1-player.json",
                                    "phase2_wall_switch-player.json"])
def test_controllers_keep_their_state_as_the_python_loop_leaves_it(plans, player):
    spec = load_world("phase2_wall_v1" if "wall" in player else "phase2_v1")
    options = TrialOptions(ticks=121, act_every={"player": 3, "defender": 4})
    states = []
    for run in range(2):
        if run:
            plans["off"]()
        controllers = players(spec, player, "phase2-seed1-defender.json", "active")
        run_trial(spec, 12, controllers, CameraRig(CameraSpec(), ("player", "defender")),
                  options)
        encoder = controllers["player"].encoder
        states.append((controllers["player"].last_outputs,
                       controllers["defender"].last_outputs, controllers["goalie"].hunting,
                       getattr(encoder, "met", None), getattr(encoder, "last_tick", None)))
    assert plans["compiled"] == 1
    assert states[0] == states[1]
    assert all(type(v) is float for v in states[0][0])
    if "switch" in player:
        assert states[0][3:] == (True, 120)  # it saw the defender; it last acted at tick 120


def test_the_python_loop_plays_what_is_not_compiled(plans):
    spec = load_world("phase2_v1")
    rig = ("player", "defender")
    networks = players(spec, "phase2-seed1-player.json", "phase2-seed1-defender.json",
                       "active")
    options = TrialOptions(ticks=5)
    # A scripted controller without a compiled twin.
    run_trial(spec, 1, {**networks, "defender": Chaser()}, CameraRig(CameraSpec(), rig),
              options)
    # Perceptual decay.
    run_trial(spec, 1, networks, CameraRig(CameraSpec(decay_ticks=2), rig), options)
    # A gripper's breakbeam.
    gripping = dataclasses.replace(spec, robots=tuple(
        dataclasses.replace(r, gripper=GripperSpec(enabled=True)) for r in spec.robots))
    run_trial(gripping, 1, players(gripping, "phase2-seed1-player.json",
                                   "phase2-seed1-defender.json", "active"),
              CameraRig(CameraSpec(), rig), options)
    # A network whose robot has no camera: the Python path raises its error.
    with pytest.raises(ValueError, match="needs a camera"):
        run_trial(spec, 1, networks, CameraRig(CameraSpec(), ("player",)), options)
    assert plans == {"compiled": 0, "python": 4, "off": plans["off"]}
    # An observer (replay) never reaches the planner; nor do numpy cameras.
    run_trial(spec, 1, networks, CameraRig(CameraSpec(), rig), options,
              observer=lambda view, seen: None)
    assert plans["python"] == 4
    run_trial(spec, 1, networks, CameraRig(CameraSpec(mode="image"), rig, "numpy"), options)
    assert plans["compiled"] == 0 and plans["python"] == 5


def test_the_kick_rule_is_the_controllers_to_the_bit(plans):
    """With the threshold set to the kick output the network gives on the first tick, '>'
    and '>=' differ there."""
    spec = load_world("phase2_v1")
    rig = CameraRig(CameraSpec(), ("player",))

    def trial(threshold=None):
        controllers = players(spec, "phase2-seed1-player.json", None, "active")
        if threshold is not None:
            player = controllers["player"]
            player.outputs = dataclasses.replace(player.outputs, kick_threshold=threshold)
        return run_trial(spec, 5, controllers, rig, TrialOptions(ticks=200))

    threshold = float(trial().outputs["player"][0, 2])
    fast = trial(threshold)
    plans["off"]()
    reference = trial(threshold)
    assert_same_trace(fast, reference)
    assert fast.outputs["player"][0, 2] == threshold and fast.actions[0, 0, 2] == 0.0


def test_the_steer_drive_is_the_controllers_to_the_bit(plans):
    """The steer drive's turn-and-speed wheels (clipped) in the compiled loop are the
    controller's; and they are not the wheels drive's."""
    spec = load_world("phase2_wall_v1")
    rig = CameraRig(CameraSpec(), ("player", "defender"))

    def trial(drive):
        controllers = players(spec, "phase2_wall_switch-player.json",
                              "phase2-seed1-defender.json", "active")
        for name in ("player", "defender"):
            robot = controllers[name]
            robot.outputs = dataclasses.replace(robot.outputs, drive=drive)
        return run_trial(spec, 3, controllers, rig, TrialOptions(ticks=150))

    fast, wheels = trial("steer"), trial("wheels")
    plans["off"]()
    reference = trial("steer")
    assert_same_trace(fast, reference)
    out, actions = fast.outputs["player"], fast.actions[:, 0]
    assert np.array_equal(actions[:, 0], np.clip(out[:, 1] - out[:, 0], -1, 1))
    assert np.array_equal(actions[:, 1], np.clip(out[:, 1] + out[:, 0], -1, 1))
    assert not np.array_equal(fast.poses, wheels.poses)


@pytest.mark.parametrize("name", ["blobs_aim", "blobs_aim_met"])
def test_the_aim_encoder_is_the_pythons_to_the_bit(plans, name):
    """A network that steers by the aim inputs plays the same trial in the compiled loop as in
    Python, and those inputs move it (a copy blind to them plays another)."""
    from neatsoccer.control.encoders import make_encoder
    from neatsoccer.control.neat_controller import NetworkController, OutputMap
    from neatsoccer.control.network import NetworkSpec, NodeEval

    spec = load_world("phase1_track_wall_v1")
    rig = CameraRig(CameraSpec(), ("player",))
    encoder = make_encoder(name, spec, "player")
    names = encoder.input_names
    key = {name: -1 - i for i, name in enumerate(names)}

    def trial(aim_weight):
        network = NetworkSpec(tuple(key.values()), (0, 1, 2), (
            NodeEval(0, "tanh", "sum", 0.6, 1.0, ((key["ball_x"], 1.5),
                                                  (key["aim_offset"], aim_weight))),
            NodeEval(1, "tanh", "sum", 0.6, 1.0, ((key["ball_x"], -1.5),
                                                  (key["aim_x"], -aim_weight))),
            NodeEval(2, "sigmoid", "sum", -1.0, 1.0, ((key["ball_size"], 8.0),))))
        controllers = {"player": NetworkController(network, encoder, OutputMap(kick=True)),
                       "goalie": Goalie("track")}
        return run_trial(spec, 7, controllers, rig, TrialOptions(ticks=200))

    fast, blind = trial(2.0), trial(0.0)
    plans["off"]()
    reference = trial(2.0)
    assert plans["compiled"] == 2
    assert_same_trace(fast, reference)
    assert not np.array_equal(fast.poses, blind.poses)


def test_cases_the_compiled_loop_would_get_wrong_go_to_python(plans):
    """One controller object for two robots (Python's order of acts decides what it keeps),
    cameras keyed by another robot's name, and a NetworkController subclass all play the
    Python loop; a stale or short ``last_outputs`` changes nothing."""
    spec = load_world("phase2_v1")
    rig = CameraRig(CameraSpec(), ("player", "defender"))
    options = TrialOptions(ticks=30, act_every={"defender": 4})
    networks = players(spec, "phase2-seed1-player.json", "phase2-seed1-defender.json",
                       "active")
    goalie = Goalie("active")
    run_trial(spec, 1, {**networks, "goalie": goalie, "defender": goalie}, rig, options)
    run_trial(spec, 1, networks, {"player": Camera(CameraSpec(), "defender"),
                                  "defender": Camera(CameraSpec(), "player")}, options)

    class Halved(type(networks["player"])):
        def act(self, observation):
            action = super().act(observation)
            return dataclasses.replace(action, left=action.left / 2)

    halved = Halved(networks["player"].network, networks["player"].encoder,
                    networks["player"].outputs)
    run_trial(spec, 1, {**networks, "player": halved}, rig, options)
    assert plans["compiled"] == 0 and plans["python"] == 3
    networks["player"].last_outputs = []
    fast = run_trial(spec, 1, networks, rig, options)
    plans["off"]()
    assert_same_trace(fast, run_trial(spec, 1, players(
        spec, "phase2-seed1-player.json", "phase2-seed1-defender.json", "active"), rig,
        options))


def test_a_reassigned_network_is_the_one_that_plays(plans):
    spec = load_world("phase2_wall_v1")
    rig = CameraRig(CameraSpec(), ("player",))
    options = TrialOptions(ticks=40)
    controllers = players(spec, "phase2_wall_refined-player.json", None, "active")
    other = load_genome_file(GENOMES / "phase2_wall_soup-player.json").controller(spec)
    controllers["player"].network = other.network
    swapped = run_trial(spec, 2, controllers, rig, options)
    assert plans["compiled"] == 1
    plans["off"]()
    assert_same_trace(swapped, run_trial(spec, 2, {**controllers, "player": other}, rig,
                                         options))
