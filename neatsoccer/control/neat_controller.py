"""The NEAT network controller: an encoder, a compiled phenotype and an output mapping."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from neatsoccer.control.encoders import Encoder
from neatsoccer.control.network import CompiledNetwork, NetworkSpec
from neatsoccer.control.protocol import Observation
from neatsoccer.kernels import Kernels, check_kernels, default_kernels
from neatsoccer.world.state import Action

DEFAULT_KICK_THRESHOLD = 0.5
"""The study's: kick when the network's third output exceeds 0.5."""

DRIVES = ("wheels", "steer")
"""How outputs 0 and 1 drive the wheels: ``wheels``, the study's (left and right wheel
commands); ``steer``, a turn and a speed (left = speed - turn, right = speed + turn, each
clipped to [-1, 1]), so that a network drives straight with its turn output at 0 and turns in
proportion to it, the way the scripts steer."""


def steer_wheels(turn: float, speed: float) -> tuple[float, float]:
    """The ``steer`` drive's wheel commands for a turn and a speed (the compiled trial loop
    does the same float operations)."""
    return max(-1.0, min(1.0, speed - turn)), max(-1.0, min(1.0, speed + turn))


@dataclass(frozen=True)
class OutputMap:
    """How a network's outputs become an Action: outputs 0 and 1 are the left and right wheel
    commands (tanh, already in [-1, 1]), or with ``drive = "steer"`` a turn and a speed (see
    :data:`DRIVES`); output 2, if ``kick`` is on, fires the kicker when above
    ``kick_threshold``."""

    kick: bool = True
    kick_threshold: float = DEFAULT_KICK_THRESHOLD
    drive: str = "wheels"

    def __post_init__(self) -> None:
        if self.drive not in DRIVES:
            raise ValueError(f"drive = {self.drive!r}: must be one of {', '.join(DRIVES)}")

    @property
    def steer(self) -> bool:
        return self.drive == "steer"

    def wheels(self, out: list[float]) -> tuple[float, float]:
        """The left and right wheel commands for a network's outputs."""
        if self.steer:
            return steer_wheels(out[0], out[1])
        return out[0], out[1]

    @property
    def num_outputs(self) -> int:
        return 3 if self.kick else 2

    @property
    def output_names(self) -> tuple[str, ...]:
        wheels = ("turn", "speed") if self.steer else ("left", "right")
        return (*wheels, "kick") if self.kick else wheels


class NetworkController:
    """Drives a robot with an evolved network. The phenotype is compiled once, at construction.

    ``last_outputs`` holds the raw outputs of the latest ``act`` (the trial runner records them).
    ``kernels`` (default: :func:`default_kernels <neatsoccer.kernels.default_kernels>`): with
    ``numba``, encoder and network run in one compiled call where both are of the kinds
    :mod:`neatsoccer.control.compiled` compiles, with the same outputs.
    """

    def __init__(self, network: NetworkSpec | CompiledNetwork, encoder: Encoder,
                 outputs: OutputMap = OutputMap(), label: str = "network",
                 kernels: Kernels | None = None) -> None:
        self.network = network if isinstance(network, CompiledNetwork) else network.compile()
        spec = self.network.spec
        if len(spec.inputs) != len(encoder.input_names):
            raise ValueError(f"network has {len(spec.inputs)} inputs, encoder {encoder.name!r} "
                             f"gives {len(encoder.input_names)}")
        if len(spec.outputs) != outputs.num_outputs:
            raise ValueError(f"network has {len(spec.outputs)} outputs, the robot needs "
                             f"{outputs.num_outputs} ({', '.join(outputs.output_names)})")
        self.encoder = encoder
        self.outputs = outputs
        self.label = label
        self.last_outputs: list[float] = [0.0] * outputs.num_outputs
        self._kernels = default_kernels() if kernels is None else check_kernels(kernels)
        self._policy = None
        self._policy_of: tuple = ()

    @property
    def policy(self):
        """The compiled encoder and network (:mod:`neatsoccer.control.compiled`) for the
        current ``network`` and ``encoder``, or None where they have none or the kernels are
        numpy; made again when either attribute is reassigned."""
        if self._kernels != "numba":
            return None
        network, encoder = self.network, self.encoder
        of = self._policy_of
        if not of or of[0] is not network or of[1] is not encoder:
            from neatsoccer.control.compiled import policy_for

            self._policy = policy_for(network, encoder)
            self._policy_of = (network, encoder)
        return self._policy

    def reset(self, rng: np.random.Generator) -> None:
        self.network.reset()
        self.encoder.reset()

    def act(self, observation: Observation) -> Action:
        policy = self.policy
        out = None if policy is None else policy.outputs(observation)
        if out is None:
            out = self.network.activate(self.encoder.encode(observation))
        self.last_outputs = out
        kick = self.outputs.kick and out[2] > self.outputs.kick_threshold
        left, right = self.outputs.wheels(out)
        return Action(left, right, kick)

    def __repr__(self) -> str:
        return self.label
