"""A network controller on the compiled kernel (neatsoccer.control.compiled) acts exactly as on
Python: same outputs, bit for bit, on random networks, blobs and poses."""

import dataclasses
import math
import zlib

import numpy as np
import pytest

from neatsoccer.control.encoders import CAMERA_THIRD, make_encoder
from neatsoccer.control.neat_controller import NetworkController, OutputMap
from neatsoccer.control.network import NetworkSpec, NodeEval
from neatsoccer.kernels import numba_imports
from neatsoccer.sim.trial import observation
from neatsoccer.vision.blobs import Blobs
from neatsoccer.vision.spec import DEFAULT_COLOURS
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.world import World

pytestmark = pytest.mark.skipif(not numba_imports(), reason="numba is not installed")


def random_network(rng: np.random.Generator, inputs: int, outputs: int,
                   activations=("tanh", "sigmoid")) -> NetworkSpec:
    """Hidden nodes fed by inputs, earlier hidden nodes and outputs not yet evaluated (which
    read 0.0); nodes without links; an output that is never evaluated; weights large enough
    to reach the activations' clamps."""
    input_keys = tuple(range(-1, -inputs - 1, -1))
    output_keys = tuple(range(outputs))
    hidden = list(range(outputs, outputs + int(rng.integers(0, 4))))
    evaluated = [*hidden, *(k for k in output_keys if rng.random() < 0.9)]
    # A link reads an input, an earlier node, or an evaluated output (0.0 before its turn).
    nodes, known = [], [*input_keys, *(k for k in evaluated if k in output_keys)]
    for key in evaluated:
        count = int(rng.integers(0, 6))
        links = tuple((int(known[rng.integers(len(known))]),
                       float(rng.normal(0.0, 3.0 if rng.random() < 0.8 else 40.0)))
                      for _ in range(count))
        nodes.append(NodeEval(key, str(rng.choice(activations)), "sum",
                              float(rng.normal(0.0, 1.0)), float(rng.normal(1.0, 1.0)), links))
        known.append(key)
    return NetworkSpec(input_keys, output_keys, tuple(nodes))


def random_blobs(rng: np.random.Generator) -> Blobs:
    colours = DEFAULT_COLOURS
    rows = np.zeros((len(colours), 6))
    seen = rng.random(len(colours)) < 0.6
    rows[:, 0] = seen
    rows[:, 1] = np.where(seen, rng.uniform(-1, 1, len(colours)), 0.0)
    # Now and then exactly on a third's boundary, where paper7's comparisons decide.
    rows[rng.random(len(colours)) < 0.1, 1] = CAMERA_THIRD
    rows[:, 2] = rng.uniform(-1, 1, len(colours)) * seen
    rows[:, 3:5] = rng.uniform(0, 0.5, (len(colours), 2)) * seen[:, None]
    rows[:, 5] = rng.uniform(0, 0.2, len(colours)) * seen
    return Blobs(colours, rows)


def both(network: NetworkSpec, encoder, outputs: OutputMap):
    python = NetworkController(network, encoder, outputs, kernels="numpy")
    compiled = NetworkController(network, encoder, outputs, kernels="numba")
    assert python.policy is None and compiled.policy is not None
    return python, compiled


@pytest.mark.parametrize("encoder_name", ["paper7", "blobs", "blobs_edges", "blobs_edges_met",
                                          "blobs_aim", "blobs_aim_met"])
@pytest.mark.parametrize("role", ["player", "defender"])
def test_compiled_policy_acts_as_python(phase2, encoder_name, role):
    rng = np.random.default_rng(zlib.crc32(f"{encoder_name}-{role}".encode()))
    encoder = make_encoder(encoder_name, phase2, role)
    outputs = OutputMap(kick=role == "player")
    for _ in range(30):
        network = random_network(rng, len(encoder.input_names), outputs.num_outputs)
        python, compiled = both(network, encoder, outputs)
        world = World(phase2, draw_scenario(phase2, rng))
        view = world.view()
        for _ in range(20):
            obs = observation(view, role, random_blobs(rng))
            obs = type(obs)(**{**obs.__dict__, "breakbeam": bool(rng.random() < 0.3),
                                "stalled": bool(rng.random() < 0.3)})
            assert compiled.act(obs) == python.act(obs)
            assert compiled.last_outputs == python.last_outputs
            assert all(type(v) is float for v in compiled.last_outputs)


def test_every_compiled_activation_is_neats_to_the_bit(phase2):
    """Each activation the kernel computes, on random networks whose sums reach its clamps,
    its kinks (relu, hat, inv at 0) and log's floor."""
    from neatsoccer.control.compiled import _ACTIVATIONS

    rng = np.random.default_rng(21)
    encoder = make_encoder("blobs_edges", phase2, "player")
    for name in _ACTIVATIONS:
        for _ in range(8):
            network = random_network(rng, len(encoder.input_names), 3, activations=(name,))
            python, compiled = both(network, encoder, OutputMap())
            view = World(phase2, draw_scenario(phase2, rng)).view()
            for _ in range(15):
                obs = observation(view, "player", random_blobs(rng))
                assert compiled.act(obs) == python.act(obs), name
                assert compiled.last_outputs == python.last_outputs, name
    # Sums of exactly 0 and -0 (unlinked nodes), where inv, relu, hat and log branch.
    inputs = tuple(range(-1, -len(encoder.input_names) - 1, -1))
    for name in _ACTIVATIONS:
        for bias in (0.0, -0.0, 1e-9):
            nodes = tuple(NodeEval(k, name, "sum", bias, 1.0, ()) for k in range(3))
            python, compiled = both(NetworkSpec(inputs, (0, 1, 2), nodes), encoder, OutputMap())
            obs = observation(World(phase2, draw_scenario(phase2, rng)).view(), "player",
                              random_blobs(rng))
            assert compiled.act(obs) == python.act(obs), name
            assert compiled.last_outputs == python.last_outputs, name


@pytest.mark.parametrize("name", ["blobs_edges_met", "blobs_aim_met"])
def test_compiled_met_latch_is_the_encoders_across_ticks_and_trials(phase2, name):
    """The latch is kept from tick to tick, in the encoder, whichever path encodes: ticks
    with the rival in sight now and then, a tick played in Python (plain blobs) between
    compiled ones, and a new trial (an earlier tick)."""
    rng = np.random.default_rng(11)
    encoder = make_encoder(name, phase2, "player")
    network = random_network(rng, len(encoder.input_names), 3)
    base = len(encoder.base.input_names)
    network = NetworkSpec(network.inputs, network.outputs, tuple(
        dataclasses.replace(node, links=node.links + tuple(
            (k, float(rng.normal())) for k in network.inputs[base - 2:]))
        for node in network.nodes))  # weigh the last base inputs, the latch and its copies
    python = NetworkController(network, make_encoder(name, phase2, "player"),
                               OutputMap(), kernels="numpy")
    compiled = NetworkController(network, encoder, OutputMap(), kernels="numba")
    assert compiled.policy is not None
    view = World(phase2, draw_scenario(phase2, rng)).view()
    grey = DEFAULT_COLOURS.index("grey")
    latched = []
    for tick in (*range(12), *range(5, 12)):
        rows = random_blobs(rng).as_array().copy()
        rows[grey, 0] = float(rng.random() < 0.15)  # the rival in sight now and then
        blobs = Blobs(DEFAULT_COLOURS, rows)
        seen = dict(blobs.items()) if tick == 7 else blobs
        assert compiled.act(dataclasses.replace(observation(view, "player", seen), tick=tick)) \
            == python.act(dataclasses.replace(observation(view, "player", blobs), tick=tick))
        assert compiled.encoder.met == python.encoder.met
        latched.append(python.encoder.met)
    assert False in latched and True in latched


def test_paper7_distance_at_the_ball_and_far(phase2):
    """Distances of 0 and beyond the diagonal reach the encoder's max and min."""
    encoder = make_encoder("paper7", phase2, "player")
    rng = np.random.default_rng(3)
    network = random_network(rng, 7, 3)
    python, compiled = both(network, encoder, OutputMap())
    for ball in ((1.5, 0.0), (-2.9, 2.7)):
        scenario = draw_scenario(phase2, rng)
        scenario = type(scenario)(ball=ball, robots={**scenario.robots,
                                                     "player": (1.5, 0.0, math.pi)})
        obs = observation(World(phase2, scenario).view(), "player", random_blobs(rng))
        assert compiled.act(obs) == python.act(obs)
        assert compiled.last_outputs == python.last_outputs


def test_what_the_kernel_does_not_compile_stays_in_python(phase2):
    rng = np.random.default_rng(4)
    paper7 = make_encoder("paper7", phase2, "player")
    network = random_network(rng, 7, 3)
    # Powers (gauss), recurrent networks and the motion encoder keep the Python path.
    relu = random_network(rng, 7, 3, activations=("gauss",))
    recurrent = NetworkSpec(network.inputs, network.outputs, network.nodes, recurrent=True)
    motion = make_encoder("blobs_edges_motion", phase2, "player")
    wide = random_network(rng, len(motion.input_names), 3)
    for spec, encoder in ((relu, paper7), (recurrent, paper7), (wide, motion)):
        if spec is relu and not any(n.activation == "gauss" for n in spec.nodes):
            continue
        assert NetworkController(spec, encoder, kernels="numba").policy is None
    # Blobs without paper7's colours: the Python path answers (and raises its error).
    controller = NetworkController(network, paper7, kernels="numba")
    view = World(phase2, draw_scenario(phase2, rng)).view()
    lacking = Blobs(("green",), np.zeros((1, 6)))
    with pytest.raises(KeyError, match="no blob colour"):
        controller.act(observation(view, "player", lacking))
    # A plain mapping of blobs (not a camera's) also goes to Python.
    blobs = random_blobs(rng)
    plain = dict(blobs.items())
    python = NetworkController(network, paper7, kernels="numpy")
    assert controller.act(observation(view, "player", plain)) == \
        python.act(observation(view, "player", blobs))


def test_compiled_policy_keeps_the_encoders_constant():
    from neatsoccer.control import compiled

    assert compiled._THIRD == CAMERA_THIRD  # numba's cache checks compiled.py alone
