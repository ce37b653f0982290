"""NEAT phenotypes as plain data, compiled once into straight-line Python.

:class:`NetworkSpec` is what neat-python's ``FeedForwardNetwork.create`` (or
``RecurrentNetwork.create``) would build, as plain data: JSON for genome files, cheap to pickle
for worker processes (no neat ``Config`` travels with it). :meth:`NetworkSpec.compile` turns it
into one generated function per network, several times faster than
``neat.nn.FeedForwardNetwork.activate`` and giving bit-identical outputs: the same operations in
the same order (tests compare them on many inputs).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import Any

from neat.activations import ActivationFunctionSet, sigmoid_activation, tanh_activation
from neat.aggregations import AggregationFunctionSet
from neat.graphs import feed_forward_layers, required_for_output

_ACTIVATIONS = ActivationFunctionSet()
_AGGREGATIONS = AggregationFunctionSet()
# From Python 3.12, sum() of floats is compensated (Neumaier); inline "+" is exact only before.
_INLINE_SUM = sys.version_info < (3, 12)


@dataclass(frozen=True)
class NodeEval:
    """One non-input node: ``activation(bias + response * aggregation(w_i * v_i))``."""

    node: int
    activation: str
    aggregation: str
    bias: float
    response: float
    links: tuple[tuple[int, float], ...]


@dataclass(frozen=True)
class NetworkSpec:
    """A phenotype: input and output node keys and the nodes in evaluation order."""

    inputs: tuple[int, ...]
    outputs: tuple[int, ...]
    nodes: tuple[NodeEval, ...]
    recurrent: bool = False

    @classmethod
    def from_genome(cls, genome: Any, genome_config: Any, recurrent: bool = False) -> NetworkSpec:
        """The phenotype neat-python builds for this genome (same nodes, links and order)."""
        inputs = tuple(genome_config.input_keys)
        outputs = tuple(genome_config.output_keys)
        if recurrent:
            return cls(inputs, outputs, _recurrent_nodes(genome, inputs, outputs), True)
        return cls(inputs, outputs, _feed_forward_nodes(genome, inputs, outputs), False)

    def to_json(self) -> dict[str, Any]:
        return {
            "inputs": list(self.inputs),
            "outputs": list(self.outputs),
            "recurrent": self.recurrent,
            "nodes": [{"node": n.node, "activation": n.activation, "aggregation": n.aggregation,
                       "bias": n.bias, "response": n.response,
                       "links": [[i, w] for i, w in n.links]} for n in self.nodes],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> NetworkSpec:
        nodes = tuple(
            NodeEval(int(n["node"]), str(n["activation"]), str(n["aggregation"]),
                     float(n["bias"]), float(n["response"]),
                     tuple((int(i), float(w)) for i, w in n["links"]))
            for n in data["nodes"])
        spec = cls(tuple(int(k) for k in data["inputs"]), tuple(int(k) for k in data["outputs"]),
                   nodes, bool(data.get("recurrent", False)))
        spec.validate()
        return spec

    def validate(self) -> None:
        """Raise ValueError if a node names an unknown function or reads an unknown node."""
        known = set(self.inputs) | {n.node for n in self.nodes}
        for node in self.nodes:
            if not _ACTIVATIONS.is_valid(node.activation):
                raise ValueError(f"node {node.node}: unknown activation {node.activation!r}")
            if not _AGGREGATIONS.is_valid(node.aggregation):
                raise ValueError(f"node {node.node}: unknown aggregation {node.aggregation!r}")
            # A recurrent link may read a node that nothing feeds; neat reads it as 0.0.
            for source, _ in () if self.recurrent else node.links:
                if source not in known:
                    raise ValueError(f"node {node.node} reads unknown node {source}")

    @property
    def hidden(self) -> tuple[int, ...]:
        """Keys of the evaluated nodes that are neither inputs nor outputs."""
        return tuple(n.node for n in self.nodes if n.node not in self.outputs)

    @property
    def connections(self) -> int:
        return sum(len(n.links) for n in self.nodes)

    def compile(self) -> CompiledNetwork:
        return CompiledNetwork(self)


def _feed_forward_nodes(genome: Any, inputs: tuple[int, ...],
                        outputs: tuple[int, ...]) -> tuple[NodeEval, ...]:
    # Mirrors neat.nn.FeedForwardNetwork.create (neat-python 2.0.0) step for step.
    connections = [cg.key for cg in genome.connections.values() if cg.enabled]
    layers, required = feed_forward_layers(inputs, outputs, connections)
    usable = required.union(set(inputs))
    nodes = []
    for layer in layers:
        for node in layer:
            links = tuple((i, genome.connections[(i, o)].weight) for i, o in connections
                          if o == node and i in usable)
            gene = genome.nodes[node]
            nodes.append(NodeEval(node, gene.activation, gene.aggregation, gene.bias,
                                  gene.response, links))
    return tuple(nodes)


def _recurrent_nodes(genome: Any, inputs: tuple[int, ...],
                     outputs: tuple[int, ...]) -> tuple[NodeEval, ...]:
    # Mirrors neat.nn.RecurrentNetwork.create (neat-python 2.0.0).
    required = required_for_output(inputs, outputs, genome.connections)
    node_inputs: dict[int, list[tuple[int, float]]] = {}
    for cg in genome.connections.values():
        if not cg.enabled:
            continue
        i, o = cg.key
        if o not in required and i not in required:
            continue
        node_inputs.setdefault(o, []).append((i, cg.weight))
    nodes = []
    for key, links in node_inputs.items():
        gene = genome.nodes[key]
        nodes.append(NodeEval(key, gene.activation, gene.aggregation, gene.bias, gene.response,
                              tuple(links)))
    return tuple(nodes)


def _var(key: int) -> str:
    return f"i{-key}" if key < 0 else f"n{key}"


def _activation_expr(name: str, z: str, namespace: dict[str, Any]) -> str:
    function = _ACTIVATIONS.get(name)
    # Inline neat's own tanh and sigmoid, operation for operation; call anything else.
    if function is tanh_activation:
        return f"tanh(max(-60.0, min(60.0, 2.5 * ({z}))))"
    if function is sigmoid_activation:
        return f"(1.0 / (1.0 + exp(-max(-60.0, min(60.0, 5.0 * ({z}))))))"
    namespace[f"act_{name}"] = function
    return f"act_{name}({z})"


def _aggregation_expr(name: str, terms: list[str], namespace: dict[str, Any]) -> str:
    if name == "sum":
        if not terms:
            return "0"
        if _INLINE_SUM:
            return "(0.0 + " + " + ".join(terms) + ")"
        return "sum((" + ", ".join(terms) + ",))"
    namespace[f"agg_{name}"] = _AGGREGATIONS.get(name)
    return f"agg_{name}([" + ", ".join(terms) + "])"


class CompiledNetwork:
    """A NetworkSpec compiled into one Python function.

    ``activate(inputs)`` takes a sequence of floats (one per input key) and returns a list of
    outputs. A recurrent network keeps its node values between calls; ``reset()`` zeroes them.
    """

    def __init__(self, spec: NetworkSpec) -> None:
        spec.validate()
        self.spec = spec
        self.num_inputs = len(spec.inputs)
        # A weight, bias or response of inf or nan is written as its repr: the names resolve.
        namespace: dict[str, Any] = {"tanh": math.tanh, "exp": math.exp, "inf": math.inf,
                                     "nan": math.nan}
        self.source = _generate(spec, namespace)
        exec(compile(self.source, "<neatsoccer-network>", "exec"), namespace)
        self._activate = namespace["activate"]
        self._state: list[float] = [0.0] * len(spec.nodes)
        if spec.recurrent:
            self._activate_recurrent = namespace["activate"]
            self._activate = self._recurrent_call

    def _recurrent_call(self, inputs: Any) -> list[float]:
        return self._activate_recurrent(inputs, self._state)

    def activate(self, inputs: Any) -> list[float]:
        if len(inputs) != self.num_inputs:
            raise RuntimeError(f"Expected {self.num_inputs} inputs, got {len(inputs)}")
        return self._activate(inputs)

    def reset(self) -> None:
        self._state[:] = [0.0] * len(self.spec.nodes)


def _generate(spec: NetworkSpec, namespace: dict[str, Any]) -> str:
    unpack = ", ".join(_var(k) for k in spec.inputs)
    lines = []
    if spec.recurrent:
        slot = {n.node: index for index, n in enumerate(spec.nodes)}
        lines.append("def activate(inputs, state):")
        if spec.inputs:
            lines.append(f"    {unpack}, = inputs")

        def read(key: int) -> str:
            # Inputs are current; every other node is read from the previous activation.
            return _var(key) if key in spec.inputs else (
                f"state[{slot[key]}]" if key in slot else "0.0")

        for index, node in enumerate(spec.nodes):
            terms = [f"{read(i)} * {w!r}" for i, w in node.links]
            z = f"{node.bias!r} + {node.response!r} * " \
                f"{_aggregation_expr(node.aggregation, terms, namespace)}"
            lines.append(f"    new{index} = {_activation_expr(node.activation, z, namespace)}")
        for index in range(len(spec.nodes)):
            lines.append(f"    state[{index}] = new{index}")
        outs = ", ".join(f"new{slot[k]}" if k in slot else "0.0" for k in spec.outputs)
        lines.append(f"    return [{outs}]")
        return "\n".join(lines) + "\n"

    lines.append("def activate(inputs):")
    if spec.inputs:
        lines.append(f"    {unpack}, = inputs")
    # neat starts every output at 0.0; a link may read one before it is evaluated.
    for key in spec.outputs:
        lines.append(f"    {_var(key)} = 0.0")
    evaluated = set()
    for node in spec.nodes:
        terms = [f"{_var(i)} * {w!r}" for i, w in node.links]
        z = f"{node.bias!r} + {node.response!r} * " \
            f"{_aggregation_expr(node.aggregation, terms, namespace)}"
        lines.append(f"    {_var(node.node)} = {_activation_expr(node.activation, z, namespace)}")
        evaluated.add(node.node)
    outs = ", ".join(_var(k) if k in evaluated or k in spec.inputs else "0.0"
                     for k in spec.outputs)
    lines.append(f"    return [{outs}]")
    return "\n".join(lines) + "\n"
