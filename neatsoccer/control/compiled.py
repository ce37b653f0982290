"""A network controller's tick in one numba-compiled call: encoder, then network.

Selected by :mod:`neatsoccer.kernels`; this module imports numba. :func:`policy_for` turns a
:class:`~neatsoccer.control.network.CompiledNetwork` and its encoder into a :class:`Policy`
when both are of the kinds compiled here (a feed-forward network of ``sum`` nodes with any of
neat-python's activations but ``gauss``, ``square`` and ``cube`` (:data:`_ACTIVATIONS`); the
``paper7``, ``blobs``, ``blobs_edges``, ``blobs_edges_met``, ``blobs_aim`` and
``blobs_aim_met`` encoders), else None, and the controller keeps its Python path. A policy
reads the camera's blob rows as they are, without making a
:class:`~neatsoccer.vision.blobs.Blob` per colour.

What keeps the bits the same: the encoders' and the generated network code's operations, in
their order (the network's sums start at 0.0 and add link by link, as the generated code does
before Python 3.12); Python's ``min`` and ``max`` tie rules; the C library's ``tanh``,
``exp``, ``sin`` and ``log``, which Python's ``math`` calls, called by address
(:mod:`neatsoccer.ccall`); and the ball distance of ``paper7`` computed by Python's
``math.hypot`` outside the kernel (CPython computes it its own way, not the C library's).
"""

from __future__ import annotations

import functools
import math
import sys
import weakref
from collections.abc import Mapping

import numba
import numpy as np

from neatsoccer.ccall import call_python, libm, libm_found, of_double
from neatsoccer.control.encoders import (
    CAMERA_THIRD,
    AimEncoder,
    BlobsEncoder,
    MetEncoder,
    Paper7Encoder,
)
from neatsoccer.control.network import CompiledNetwork
from neatsoccer.control.protocol import Observation
from neatsoccer.kernels import fresh_caches, note_fallback
from neatsoccer.vision.blobs import AREA, SEEN, WIDTH, Blobs, X

fresh_caches()  # before any kernel here loads its cache (see neatsoccer.kernels)

TANH, SIGMOID, SINE, RELU, ELU, LELU, SELU, SOFTPLUS, IDENTITY, CLAMPED, INV, LOG, EXP, ABS, \
    HAT = range(15)
PAPER7, BLOBS, MET, AIM, AIM_MET = 0, 1, 2, 3, 4
_BLOBS_KINDS = {(False, False): BLOBS, (True, False): MET, (False, True): AIM,
                (True, True): AIM_MET}
"""A blobs encoder's kind by (with the latch, with the aim inputs)."""
_ACTIVATIONS = {"tanh": TANH, "sigmoid": SIGMOID, "sin": SINE, "relu": RELU, "elu": ELU,
                "lelu": LELU, "selu": SELU, "softplus": SOFTPLUS, "identity": IDENTITY,
                "clamped": CLAMPED, "inv": INV, "log": LOG, "exp": EXP, "abs": ABS, "hat": HAT}
"""neat-python's activations the kernel computes, each as ``neat.activations`` does, operation
for operation (``gauss``, ``square`` and ``cube`` raise to a power, which CPython leaves to
the C library's ``pow``: those networks keep the Python path)."""
_SELU_LAMBDA = 1.0507009873554804934193349852946
_SELU_ALPHA = 1.6732632423543772848170429916717
_THIRD = CAMERA_THIRD  # numba's cache sees this file alone: a test checks they agree


@functools.cache
def network_functions() -> np.ndarray:
    """The C library's ``tanh``, ``exp``, ``sin`` and ``log``, by address."""
    table = np.array(libm("tanh", "exp", "sin", "log"), dtype=np.intp)
    table.setflags(write=False)
    return table


class NetworkArrays:
    """A feed-forward network as arrays: slots 0..I-1 hold the inputs, then one slot per
    evaluated node in order, then one that stays 0 (outputs never evaluated read it)."""

    def __init__(self, network: CompiledNetwork) -> None:
        spec = network.spec
        slot = {key: i for i, key in enumerate(spec.inputs)}
        for node in spec.nodes:
            slot[node.node] = len(slot)
        zero = len(slot)
        # An output read before it is evaluated reads 0.0: its slot is zeroed every call.
        self.size = zero + 1
        self.inputs = len(spec.inputs)
        self.bias = np.array([n.bias for n in spec.nodes], dtype=float)
        self.response = np.array([n.response for n in spec.nodes], dtype=float)
        self.activation = np.array([_ACTIVATIONS[n.activation] for n in spec.nodes],
                                   dtype=np.int64)
        self.start = np.cumsum([0] + [len(n.links) for n in spec.nodes]).astype(np.int64)
        self.source = np.array([slot[i] for n in spec.nodes for i, _ in n.links],
                               dtype=np.int64)
        self.weight = np.array([w for n in spec.nodes for _, w in n.links], dtype=float)
        self.outputs = np.array([slot.get(k, zero) for k in spec.outputs], dtype=np.int64)

    @staticmethod
    def supports(network: CompiledNetwork) -> bool:
        spec = network.spec
        # Before Python 3.12 the generated code's sums are "+" link by link, as here.
        return (not spec.recurrent and sys.version_info < (3, 12)
                and all(n.aggregation == "sum" and n.activation in _ACTIVATIONS
                        for n in spec.nodes))


_ARRAYS: weakref.WeakKeyDictionary[CompiledNetwork, NetworkArrays] = \
    weakref.WeakKeyDictionary()
"""Each live compiled network's arrays (a cache: they are a function of the network)."""


def _arrays(network: CompiledNetwork) -> NetworkArrays:
    """The network's arrays, made once per compiled network (matches share them)."""
    arrays = _ARRAYS.get(network)
    if arrays is None:
        arrays = _ARRAYS[network] = NetworkArrays(network)
    return arrays


class Policy:
    """One controller's encoder and network on the compiled kernel."""

    def __init__(self, network: CompiledNetwork,
                 encoder: Paper7Encoder | BlobsEncoder | MetEncoder | AimEncoder) -> None:
        self.net = _arrays(network)
        self.encoder = encoder
        self.latch: int | None = None
        """MET and AIM_MET: the latch's slot in ``values``."""
        # constants: PAPER7's field width and diagonal, or MET's (where the rival's _seen
        # input lies, where the latch) in the first two; AIM's (where the goal's and the
        # keeper's _seen inputs lie) in the last two; as floats.
        self.constants = np.zeros(4)
        if isinstance(encoder, Paper7Encoder):
            self.kind = PAPER7
            self.colours = (encoder.goal_colour, encoder.ball_colour)
            self.constants[:2] = encoder.field_width, encoder.field_diagonal
            edges = [False] * len(self.colours)
        else:
            met = encoder if isinstance(encoder, MetEncoder) else None
            inner = met.base if met is not None else encoder
            aim = inner if isinstance(inner, AimEncoder) else None
            blobs = aim.base if aim is not None else inner
            self.colours = tuple(colour for _, colour in blobs.targets)
            edges = [prefix in blobs.edges for prefix, _ in blobs.targets]
            if met is not None:
                self.latch = len(met.base.input_names)
                self.constants[:2] = met.seen_input, self.latch
            if aim is not None:
                self.constants[2:] = aim.goal_seen, aim.keeper_seen
            self.kind = _BLOBS_KINDS[met is not None, aim is not None]
        self.edges = np.array(edges, dtype=np.bool_)
        self.rows = np.zeros(len(self.colours), dtype=np.int64)
        self._rows_for: tuple[str, ...] | None = None
        self.values = np.zeros(self.net.size)
        self.out = np.zeros(len(self.net.outputs))

    def colour_rows(self, index: Mapping[str, int]) -> list[int] | None:
        """The blob row of each colour the encoder reads, from a camera's colour ``index``
        (-1 for a colour the camera does not see); None where ``paper7`` lacks one (Python
        raises that error)."""
        if self.kind == PAPER7 and not all(c in index for c in self.colours):
            return None
        return [index.get(c, -1) for c in self.colours]

    def outputs(self, observation: Observation) -> list[float] | None:
        """The network's outputs for this observation, or None where the Python path must
        answer (blobs that are not a camera's :class:`Blobs`, or that lack a colour
        ``paper7`` needs: Python raises the error)."""
        blobs = observation.blobs
        if type(blobs) is not Blobs:
            note_fallback("network", "an observation's blobs are not a camera's Blobs")
            return None
        if blobs.colours is not self._rows_for:
            rows = self.colour_rows(blobs.colour_index)
            if rows is None:
                note_fallback("network", "the camera lacks a colour the encoder reads")
                return None
            self.rows[:] = rows
            self._rows_for = blobs.colours
        distance = 0.0
        if self.kind == PAPER7:
            me, ball = observation.view.robots[observation.robot], observation.view.ball
            distance = math.hypot(ball.x - me.x, ball.y - me.y)
        net, latch = self.net, self.latch
        if latch is not None:  # the encoder holds the latch, whichever path encodes the tick
            encoder = self.encoder
            encoder.start_tick(observation.tick)
            self.values[latch] = 1.0 if encoder.met else 0.0
        policy(self.kind, blobs.rows, self.rows, self.edges, self.constants, distance,
               observation.breakbeam, observation.stalled, network_functions(), net.inputs,
               net.bias, net.response, net.activation, net.start, net.source, net.weight,
               net.outputs, self.values, self.out)
        if latch is not None:
            encoder.met = self.values[latch] != 0.0
        return self.out.tolist()


def policy_for(network: CompiledNetwork, encoder) -> Policy | None:
    """A :class:`Policy` for this network and encoder, or None where either is of a kind not
    compiled here (:func:`policy_problem` says which; the tally of
    :func:`neatsoccer.kernels.status` counts it)."""
    problem = policy_problem(network, encoder)
    if problem is not None:
        note_fallback("network", problem)
        return None
    return Policy(network, encoder)


def policy_problem(network: CompiledNetwork, encoder) -> str | None:
    """Why this network and encoder have no compiled policy, or None where they have one."""
    if type(encoder) not in (Paper7Encoder, BlobsEncoder, MetEncoder, AimEncoder):
        return f"the {type(encoder).__name__} encoder is not compiled"
    if type(encoder) is MetEncoder and type(encoder.base) not in (BlobsEncoder, AimEncoder):
        return f"the {type(encoder.base).__name__} encoder is not compiled"
    if not libm_found():
        return "the C library's tanh, exp, sin and log cannot be found"
    if not NetworkArrays.supports(network):
        spec = network.spec
        if spec.recurrent:
            return "a recurrent network"
        if sys.version_info >= (3, 12):
            return "Python 3.12 sums a network's links in another order than the kernel"
        kinds = sorted({f"{n.aggregation}/{n.activation}" for n in spec.nodes
                        if n.aggregation != "sum" or n.activation not in _ACTIVATIONS})
        return f"nodes of kinds the kernel lacks ({', '.join(kinds)})"
    return None


# -- the kernel ------------------------------------------------------------------------------


@numba.njit(cache=True)
def _smaller(first: float, second: float) -> float:
    """Python's ``min(first, second)``: the first unless the second is less."""
    return second if second < first else first


@numba.njit(cache=True)
def _larger(first: float, second: float) -> float:
    """Python's ``max(first, second)``: the first unless the second is greater."""
    return second if second > first else first


@numba.njit(cache=True)
def _activate(kind, z, functions):
    """neat-python's activation ``kind`` of ``z``, as ``neat.activations`` computes it (the C
    library's tanh, exp, sin and log by address, as Python's ``math`` calls them)."""
    if kind == TANH:
        return of_double(functions[0], _larger(-60.0, _smaller(60.0, 2.5 * z)))
    if kind == SIGMOID:
        return 1.0 / (1.0 + of_double(functions[1], -_larger(-60.0, _smaller(60.0, 5.0 * z))))
    if kind == SINE:
        return of_double(functions[2], _larger(-60.0, _smaller(60.0, 5.0 * z)))
    if kind == RELU:
        return z if z > 0.0 else 0.0
    if kind == ELU:
        return z if z > 0.0 else of_double(functions[1], z) - 1
    if kind == LELU:
        return z if z > 0.0 else 0.005 * z
    if kind == SELU:
        return _SELU_LAMBDA * z if z > 0.0 else \
            _SELU_LAMBDA * _SELU_ALPHA * (of_double(functions[1], z) - 1)
    if kind == SOFTPLUS:
        return 0.2 * of_double(functions[3], 1 + of_double(
            functions[1], _larger(-60.0, _smaller(60.0, 5.0 * z))))
    if kind == IDENTITY:
        return z
    if kind == CLAMPED:
        return _larger(-1.0, _smaller(1.0, z))
    if kind == INV:
        return 0.0 if z == 0.0 else 1.0 / z  # Python raises ZeroDivisionError, neat gives 0
    if kind == LOG:
        return of_double(functions[3], _larger(1e-7, z))
    if kind == EXP:
        return of_double(functions[1], _larger(-60.0, _smaller(60.0, z)))
    if kind == ABS:
        return abs(z)
    return _larger(0.0, 1 - abs(z))  # HAT


@numba.njit(cache=True)
def _paper7(rows, colour_rows, constants, distance, breakbeam, values):
    """Paper7Encoder.encode into ``values[:7]``."""
    width, diagonal = constants[0], constants[1]
    near = width / (width + _larger(0.0, distance))
    goal, ball = colour_rows[0], colour_rows[1]
    values[0] = 1.0 if rows[goal, SEEN] != 0.0 else 0.0
    values[1] = _smaller(1.0, distance / diagonal)
    for k in range(2, 6):
        values[k] = 0.0
    if rows[ball, SEEN] == 0.0:
        values[5] = near
    elif rows[ball, X] < -_THIRD:
        values[2] = near
    elif rows[ball, X] > _THIRD:
        values[4] = near
    else:
        values[3] = near
    values[6] = 1.0 if breakbeam else 0.0


@numba.njit(cache=True)
def _blobs(rows, colour_rows, edges, breakbeam, stalled, values):
    """BlobsEncoder.encode into ``values``' first slots."""
    k = 0
    for t in range(colour_rows.shape[0]):
        row = colour_rows[t]
        seen = row >= 0 and rows[row, SEEN] != 0.0
        if seen:
            values[k], values[k + 1], values[k + 2] = rows[row, X], math.sqrt(rows[row, AREA]), 1.0
        else:
            values[k], values[k + 1], values[k + 2] = 0.0, 0.0, 0.0
        k += 3
        if edges[t]:
            if seen:
                values[k] = rows[row, X] - rows[row, WIDTH]
                values[k + 1] = rows[row, X] + rows[row, WIDTH]
            else:
                values[k], values[k + 1] = 0.0, 0.0
            k += 2
    values[k] = 1.0 if breakbeam else 0.0
    values[k + 1] = 1.0 if stalled else 0.0


@numba.njit(cache=True)
def _met(constants, values):
    """MetEncoder.encode's inputs after the base's: the latch, set once the rival's blob is
    seen and kept, then each base input times it."""
    base = int(constants[1])
    if values[int(constants[0])] != 0.0:
        values[base] = 1.0
    met = values[base]
    for k in range(base):
        values[base + 1 + k] = values[k] * met


@numba.njit(cache=True)
def _aim(constants, at, values):
    """AimEncoder.encode's two inputs after the base's (``aim_inputs`` and ``aim_x``, the same
    float operations), into ``values[at]`` and ``values[at + 1]``."""
    goal, keeper = int(constants[2]), int(constants[3])
    aim, offset = 0.0, 0.0
    if values[goal] != 0.0:
        goal_left, goal_right = values[goal + 1], values[goal + 2]
        if values[keeper] == 0.0:
            aim = 0.5 * (goal_left + goal_right)
        else:
            keeper_left, keeper_right = values[keeper + 1], values[keeper + 2]
            inner_left = keeper_left if keeper_left < goal_right else goal_right
            inner_right = keeper_right if keeper_right > goal_left else goal_left
            if inner_left - goal_left >= goal_right - inner_right:
                aim = 0.5 * (goal_left + inner_left)
            else:
                aim = 0.5 * (inner_right + goal_right)
        offset = aim - values[0] if values[2] != 0.0 else 0.0
    values[at], values[at + 1] = aim, offset


@numba.njit(cache=True)
def policy(kind, rows, colour_rows, edges, constants, distance, breakbeam, stalled, functions,
           inputs, bias, response, activation, start, source, weight, output_slots, values,
           out):
    """Encode (``kind``: PAPER7, BLOBS, MET, AIM or AIM_MET) into the first ``inputs`` slots
    of ``values``, then evaluate the network's nodes in order into the next ones, and copy its
    outputs into ``out``; the generated code's operations in its order (see the module
    docstring). The latch (MET, AIM_MET) is its slot in ``values``, kept from the call before
    (0 in a new trial's)."""
    if kind == PAPER7:
        _paper7(rows, colour_rows, constants, distance, breakbeam, values)
    else:
        _blobs(rows, colour_rows, edges, breakbeam, stalled, values)
        if kind == AIM:
            _aim(constants, inputs - 2, values)
        elif kind == AIM_MET:  # the aim inputs end the base's, before the latch
            _aim(constants, int(constants[1]) - 2, values)
        if kind == MET or kind == AIM_MET:
            _met(constants, values)
    for k in range(inputs, values.shape[0]):
        values[k] = 0.0
    for n in range(bias.shape[0]):
        total = 0.0
        for link in range(start[n], start[n + 1]):
            total = total + values[source[link]] * weight[link]
        values[inputs + n] = _activate(activation[n], bias[n] + response[n] * total,
                                       functions)
    for k in range(output_slots.shape[0]):
        out[k] = values[output_slots[k]]


# -- the scripted goalie ---------------------------------------------------------------------

STATIC, TRACK, ACTIVE = 0, 1, 2
GOALIE_MODES = {"static": STATIC, "track": TRACK, "active": ACTIVE}
COS, SIN, HYPOT, ATAN2 = range(4)
"""Slots of :func:`goalie_functions`: the C library's cos and sin, and the ids of Python's
``math.hypot`` and ``math.atan2`` (which CPython computes its own way), called through
:func:`neatsoccer.ccall.call_python`."""


_PYTHON_FUNCTIONS = (math.hypot, math.atan2)
"""Held here, so that the ids in the table stay valid whatever happens to ``math``'s names."""


@functools.cache
def goalie_functions() -> np.ndarray:
    table = np.array([*libm("cos", "sin"), *map(id, _PYTHON_FUNCTIONS)], dtype=np.intp)
    table.setflags(write=False)
    return table


@numba.njit(cache=True)
def _drive_to(functions, api, scratch, x, y, heading, to_x, to_y, allow_reverse, tolerance,
              slow_radius, turn_gain):
    """steering.drive_to's wheel commands (left, right), operation for operation."""
    dx, dy = to_x - x, to_y - y
    cos, sin = of_double(functions[COS], heading), of_double(functions[SIN], heading)
    lx, ly = dx * cos + dy * sin, -dx * sin + dy * cos
    distance = call_python(api, functions[HYPOT], lx, ly, scratch)
    if distance < tolerance:
        return 0.0, 0.0
    bearing = call_python(api, functions[ATAN2], ly, lx, scratch)
    direction = 1.0
    if allow_reverse and abs(bearing) > math.pi / 2:
        direction = -1.0
        bearing = (bearing - math.pi + math.pi) % (2 * math.pi) - math.pi
    turn = _larger(-1.0, _smaller(1.0, turn_gain * bearing))
    speed = direction * _smaller(1.0, distance / slow_radius) * _larger(
        0.0, of_double(functions[COS], bearing))
    left, right = speed - turn, speed + turn
    scale = _larger(_larger(1.0, abs(left)), abs(right))
    return left / scale, right / scale


@numba.njit(cache=True)
def goalie(functions, api, scratch, mode, line_offset, hunt_clearance, x, y, heading, length,
           width, ball_x, ball_y, ball_radius, line_x, inward, mouth_half_width, box_depth,
           box_half_width):
    """Goalie.act's wheel commands and its ``hunting`` flag: (left, right, hunting)."""
    if mode == STATIC:
        return 0.0, 0.0, False
    into_field = (ball_x - line_x) * inward
    hunting = mode == ACTIVE and 0.0 <= into_field <= box_depth and abs(ball_y) <= box_half_width
    if hunting:  # Goalie._hunt, then steering.push_ball
        ux, uy = ball_x - line_x, ball_y - 0.0
        norm = call_python(api, functions[HYPOT], ux, uy, scratch)
        if norm == 0.0:
            norm = 1.0
        ux, uy = ux / norm, uy / norm
        behind = length / 2 + ball_radius + hunt_clearance
        rx, ry = x - ball_x, y - ball_y
        back = -(rx * ux + ry * uy)
        lateral = abs(-rx * uy + ry * ux)
        if back > 0.5 * behind and lateral < width / 2:
            left, right = _drive_to(functions, api, scratch, x, y, heading, ball_x + ux * 0.6,
                                    ball_y + uy * 0.6, False, 0.05, 0.05, 2.0)
        else:
            left, right = _drive_to(functions, api, scratch, x, y, heading,
                                    ball_x - ux * behind, ball_y - uy * behind, True, 0.02, 0.2,
                                    2.0)
        return left, right, True
    reach = _larger(0.0, mouth_half_width - length / 2)
    target_y = _larger(-reach, _smaller(reach, ball_y))
    left, right = _drive_to(functions, api, scratch, x, y, heading,
                            line_x + inward * line_offset, target_y, True, 0.03, 0.4, 2.0)
    return left, right, False
