"""Refining a champion: a local search on its weights, judged on paired scenarios.

Evolution crowns its champions on a dozen matches, so a run's best genome is found by noise
as much as by merit, and a good one is soon lost again. Refining starts from one genome file
and keeps its topology: each round it makes ``candidates`` copies with Gaussian steps on a
random share of the weights and biases (:func:`perturb`), and plays the incumbent and every copy
on the same fresh scenarios (pairing removes the part of the spread that the scenarios cause).
The copy that does best there is played again against the incumbent on a second fresh batch
(the best of several on one batch is flattered by its luck) and kept only if it wins there
too. With ``method = "es"`` a round's one candidate comes from an antithetic evolution
strategy instead: ``candidates`` random directions over every parameter, each played as a
step of ``+sigma`` and ``-sigma``, estimate the gradient of the weighted rate; the estimates of
every round the incumbent has held its place are averaged (they estimate the same gradient on
other scenarios), and the candidate is the incumbent moved ``es_step`` sigmas along that mean.
With ``connect``, the search starts from :func:`connected`'s copy: the same player with
every input linked to every output, the new links at weight 0; with ``hidden``, from
:func:`widened`'s, with new hidden nodes whose outputs weigh 0; with ``encoder``, from
:func:`reencoded`'s, reading a wider encoder's new inputs at weight 0. Two rules say what winning
is (``RefineSettings.rule``):

- ``shortfall``: a smaller summed shortfall from the targets (then a higher mean rate), on
  both batches.
- ``paired_test``: a higher weighted rate, where a condition below its target (by the
  incumbent's rates on all the fresh batches it has played since it was kept) weighs 1 and one
  above it ``safe_weight``; on the second batch the gain must exceed ``z`` standard errors of
  the paired per-scenario differences.

:class:`Refiner` runs the rounds; how a genome is played is handed to it, so the search itself
is tested without physics.

Every round's seeds, rates and verdict are a line of ``refine.jsonl`` in the output folder, and
every kept copy a genome file there (``accepted-roundNNNN.json``; ``incumbent.json`` is the
latest, ``start.json`` the genome it started from; with ``steps = 'added'``, ``origin.json``
the genome that start copy was made from). A stopped search resumes where it stopped with the
same results as one that never stopped: round ``r``'s steps and scenarios depend on the seed
and ``r`` alone, and its incumbent is the last copy the log says was kept.
"""

from __future__ import annotations

import configparser
import dataclasses
import json
import math
import re
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from neatsoccer.atomic import atomic_write_text
from neatsoccer.control.encoders import make_encoder
from neatsoccer.control.genome_file import GenomeRecord, load_genome_file, save_genome_file
from neatsoccer.control.network import NetworkSpec, NodeEval
from neatsoccer.errors import NeatsoccerError
from neatsoccer.world.loading import load_world

Rates = dict[str, float]
Outcomes = dict[str, list[bool]]
"""Condition label -> whether the player scored, scenario by scenario."""
Judge = Callable[[Sequence[Path], int, int], list[Outcomes]]
"""How genomes are played: (genome files, batch seed, scenarios per condition) -> each file's
outcomes, all on the same scenarios of that seed."""
RULES = ("shortfall", "paired_test")
METHODS = ("mutants", "es")
STEPS = ("all", "added")
SAFE_MARGIN = 0.02
"""A condition counts as safe (``paired_test``) when the incumbent's rate there is at least
this far above its target."""

LOG = "refine.jsonl"
INCUMBENT = "incumbent.json"
START = "start.json"
ORIGIN = "origin.json"
"""With ``steps = 'added'``: the genome the search was started from, as it was then (the
parameters the start copy added are found against it on resume)."""


def weight_bounds(neat_config: str) -> tuple[float, float, float, float]:
    """(weight min, weight max, bias min, bias max) of a NEAT INI's genome section; neat's
    defaults (+-30) where the INI is empty or silent."""
    parser = configparser.ConfigParser()
    try:
        parser.read_string(neat_config)
    except configparser.Error:
        parser = configparser.ConfigParser()
    section = parser["DefaultGenome"] if parser.has_section("DefaultGenome") else {}

    def read(key: str, default: float) -> float:
        try:
            return float(section.get(key, default))
        except ValueError:
            return default

    return (read("weight_min_value", -30.0), read("weight_max_value", 30.0),
            read("bias_min_value", -30.0), read("bias_max_value", 30.0))


def parameters(network: NetworkSpec) -> list[tuple[int, int | None]]:
    """The network's tunable numbers, in a fixed order: ``(node, None)`` for each evaluated
    node's bias, ``(node, k)`` for its k-th link's weight."""
    found: list[tuple[int, int | None]] = []
    for node in network.nodes:
        found.append((node.node, None))
        found.extend((node.node, k) for k in range(len(node.links)))
    return found


def added_parameters(before: NetworkSpec, after: NetworkSpec) -> set[tuple[int, int | None]]:
    """The keys of :func:`parameters` of ``after`` that ``before`` lacks: the biases of new
    nodes and the weights of new links (a link by its source and node, wherever it sits)."""
    nodes = {node.node for node in before.nodes}
    links = {(source, node.node) for node in before.nodes for source, _ in node.links}
    added: set[tuple[int, int | None]] = set()
    for node in after.nodes:
        if node.node not in nodes:
            added.add((node.node, None))
        added.update((node.node, k) for k, (source, _) in enumerate(node.links)
                     if (source, node.node) not in links)
    return added


def perturb(record: GenomeRecord, rng: np.random.Generator, sigma: float,
            fraction: float, among: set[tuple[int, int | None]] | None = None
            ) -> GenomeRecord:
    """A copy of ``record`` whose biases and link weights each move, with probability
    ``fraction`` (at least one moves), by a Gaussian step of standard deviation ``sigma``, kept
    within the INI's bounds. With ``among``, only those keys of :func:`parameters` can move.
    The network and the genes move together, so the file stays consistent; its topology,
    encoder and outputs do not change."""
    if sigma <= 0 or not 0 < fraction <= 1:
        raise ValueError(f"sigma = {sigma}, fraction = {fraction}: need sigma > 0 and "
                         f"0 < fraction <= 1")
    network = record.network
    tunable = parameters(network)
    if among is not None:
        tunable = [key for key in tunable if key in among]
    if not tunable:
        raise ValueError(f"{record.source or 'genome'}: its network has nothing to tune")
    chosen = rng.random(len(tunable)) < fraction
    if not chosen.any():
        chosen[int(rng.integers(len(tunable)))] = True
    steps = rng.standard_normal(len(tunable)) * sigma
    return stepped(record, {key: step for key, step, on in zip(tunable, steps, chosen,
                                                                strict=True) if on})


def stepped(record: GenomeRecord, moved: Mapping[tuple[int, int | None], float]
            ) -> GenomeRecord:
    """A copy of ``record`` whose parameters named in ``moved`` (keys of :func:`parameters`)
    move by those steps, kept within the INI's bounds; the others keep their exact values.
    The network and the genes move together, so the file stays consistent."""
    network = record.network
    w_low, w_high, b_low, b_high = weight_bounds(record.neat_config)
    nodes, biases, weights = [], {}, {}
    for node in network.nodes:
        bias = node.bias
        if (node.node, None) in moved:
            bias = min(b_high, max(b_low, bias + moved[(node.node, None)]))
            biases[node.node] = bias
        links = []
        for k, (source, weight) in enumerate(node.links):
            if (node.node, k) in moved:
                weight = min(w_high, max(w_low, weight + moved[(node.node, k)]))
                weights[(source, node.node)] = weight
            links.append((source, weight))
        nodes.append(dataclasses.replace(node, bias=bias, links=tuple(links)))
    return dataclasses.replace(record, network=dataclasses.replace(network, nodes=tuple(nodes)),
                               genes=_moved_genes(record.genes, biases, weights), source="")


def es_estimate(differences: Sequence[float], directions: np.ndarray,
                size: float) -> np.ndarray:
    """An antithetic evolution strategy's gradient estimate (Salimans et al., 2017): ``size``
    times ``sum_i d_i e_i / (n rms(d))``, where ``e_i`` (row ``i`` of ``directions``, P
    numbers) was played as ``+sigma e_i`` and ``-sigma e_i`` and ``d_i`` is the first's score
    minus the second's on the same scenarios. Dividing by the root mean square of the ``d_i``
    makes its length independent of the score's scale; all ``d_i`` zero give zero."""
    d = np.asarray(differences, dtype=float)
    if d.shape != (len(directions),):
        raise ValueError(f"{len(d)} differences for {len(directions)} directions")
    scale = math.sqrt(math.fsum(d * d) / len(d)) if len(d) else 0.0
    if scale == 0.0:
        return np.zeros(directions.shape[1])
    return size * (d @ directions) / (len(d) * scale)


def connected(record: GenomeRecord) -> GenomeRecord:
    """A copy of ``record`` with a link from every input to every output, the missing ones
    (absent, or disabled in the genes) at weight 0, so it plays exactly as ``record`` does but
    gives :func:`perturb` those weights to move too.

    A new link comes last among its output node's links (an input-to-output link never makes a
    cycle); a disabled gene is enabled at weight 0, and an absent one gets a new gene numbered
    after the genome's highest innovation.
    """
    network = record.network
    if network.recurrent:
        raise ValueError(f"{record.source or 'genome'}: connecting a recurrent network is not "
                         f"supported")
    outputs = set(network.outputs)
    added: dict[int, list[int]] = {}
    nodes = []
    for node in network.nodes:
        if node.node in outputs:
            linked = {source for source, _ in node.links}
            added[node.node] = [i for i in network.inputs if i not in linked]
            node = dataclasses.replace(node, links=node.links + tuple(
                (i, 0.0) for i in added[node.node]))
        nodes.append(node)
    missing = {(i, o) for o, sources in added.items() for i in sources}
    genes = record.genes
    if genes:
        connections = [{**c, "weight": 0.0, "enabled": True}
                       if tuple(c["key"]) in missing else c
                       for c in genes.get("connections", [])]
        have = {tuple(c["key"]) for c in connections}
        genes = _with_links({**genes, "connections": connections},
                            [(i, o, 0.0) for i, o in sorted(missing - have,
                                                            key=lambda k: (k[1], -k[0]))])
    return dataclasses.replace(record, network=dataclasses.replace(network, nodes=tuple(nodes)),
                               genes=genes, source="")


def reencoded(record: GenomeRecord, encoder: str) -> GenomeRecord:
    """A copy of ``record`` that reads ``encoder``'s inputs, a wider encoder whose input names
    begin with those of the record's own (``blobs_edges_motion`` after ``blobs_edges``): each
    new input is linked to every output the network evaluates at weight 0 (one nothing feeds
    stays 0, as in :func:`widened`), so it plays exactly as ``record`` does but gives
    :func:`perturb` the new inputs' weights to move. The new inputs get the next input
    keys (-n-1, -n-2, ...), their links innovations after the highest one, and the NEAT INI's
    ``num_inputs`` is raised to match.
    """
    network = record.network
    if network.recurrent:
        raise ValueError("re-encoding a recurrent network is not supported")
    spec = load_world(record.world)
    try:
        before = make_encoder(record.encoder, spec, record.robot).input_names
        after = make_encoder(encoder, spec, record.robot).input_names
    except NeatsoccerError as error:
        raise ValueError(str(error)) from None
    if after[:len(before)] != before or len(after) == len(before):
        raise ValueError(f"encoder {encoder!r} does not extend {record.encoder!r}: its inputs "
                         f"must begin with {record.encoder!r}'s {len(before)} and add more")
    if network.inputs != tuple(range(-1, -len(before) - 1, -1)):
        raise ValueError(f"input keys {list(network.inputs)} are not -1 to -{len(before)}")
    new = tuple(range(-len(before) - 1, -len(after) - 1, -1))
    outputs = _evaluated_outputs(network)
    nodes = tuple(dataclasses.replace(node, links=node.links + tuple((i, 0.0) for i in new))
                  if node.node in outputs else node for node in network.nodes)
    genes = record.genes
    if genes:
        genes = _with_links(genes, [(i, o, 0.0) for o in outputs for i in new])
    ini = record.neat_config
    if ini:
        setting = re.compile(r"(?mi)^(\s*num_inputs\s*[=:]\s*)(\d+)")
        found = [int(m.group(2)) for m in setting.finditer(ini)]
        if found != [len(before)]:
            raise ValueError(f"its NEAT INI's num_inputs is {found or 'missing'}, not "
                             f"{len(before)} once")
        ini = setting.sub(rf"\g<1>{len(after)}", ini)
    return dataclasses.replace(
        record, encoder=encoder, neat_config=ini, genes=genes, source="",
        network=dataclasses.replace(network, inputs=(*network.inputs, *new), nodes=nodes))


def widened(record: GenomeRecord, hidden: int, rng: np.random.Generator,
            scale: float = 1.0) -> GenomeRecord:
    """A copy of ``record`` with ``hidden`` new hidden nodes, each fed by every input (weights
    drawn from a Gaussian of standard deviation ``scale``, bias 0, tanh) and feeding every
    output at weight 0, so it plays exactly as ``record`` does but gives :func:`perturb` new
    features to weigh in. New nodes are numbered after the highest node key, their links get
    innovations after the highest one, and they are evaluated first (they read inputs only).
    """
    network = record.network
    if network.recurrent:
        raise ValueError(f"{record.source or 'genome'}: widening a recurrent network is not "
                         f"supported")
    if hidden < 1:
        raise ValueError(f"hidden = {hidden}: must be >= 1")
    genes = record.genes
    known = [n.node for n in network.nodes] + [n["key"] for n in genes.get("nodes", [])]
    keys = [max([*known, *network.outputs]) + 1 + k for k in range(hidden)]
    fed = {key: tuple(zip(network.inputs, (rng.standard_normal(len(network.inputs)) * scale)
                          .tolist(), strict=True)) for key in keys}
    new_nodes = tuple(NodeEval(key, "tanh", "sum", 0.0, 1.0, fed[key]) for key in keys)
    outputs = _evaluated_outputs(network)
    nodes = [dataclasses.replace(node, links=node.links + tuple((key, 0.0) for key in keys))
             if node.node in outputs else node for node in network.nodes]
    if genes:
        links = [(i, key, w) for key in keys for i, w in fed[key]]
        links += [(key, o, 0.0) for o in outputs for key in keys]
        genes = {**_with_links(genes, links), "nodes": [*genes.get("nodes", []), *(
            {"bias": 0.0, "response": 1.0, "activation": "tanh", "aggregation": "sum",
             "time_constant": 1.0, "key": key} for key in keys)]}
    return dataclasses.replace(
        record, network=dataclasses.replace(network, nodes=(*new_nodes, *nodes)), genes=genes,
        source="")


def _evaluated_outputs(network: NetworkSpec) -> list[int]:
    """The output nodes the network evaluates (one that nothing feeds is left out: it stays
    0, and a link into it would not be played)."""
    evaluated = {node.node for node in network.nodes}
    return [o for o in network.outputs if o in evaluated]


def _with_links(genes: Mapping[str, Any], links: Sequence[tuple[int, int, float]]
                ) -> dict[str, Any]:
    """``genes`` with an enabled connection gene for each ``(input, output, weight)`` of
    ``links``, numbered in that order after the highest innovation; connections sorted by key."""
    connections = list(genes.get("connections", []))
    innovation = max((c.get("innovation", 0) for c in connections), default=0)
    for i, o, w in links:
        innovation += 1
        connections.append({"innovation": innovation, "weight": w, "enabled": True,
                            "key": [i, o]})
    return {**genes, "connections": sorted(connections, key=lambda c: tuple(c["key"]))}


def soup(records: Sequence[GenomeRecord]) -> GenomeRecord:
    """The uniform average of players' weights and biases (a "model soup"). Each record is
    first :func:`connected`, so players that differ only in which input-to-output links they
    have average link by link (a missing link counts as weight 0). Once connected they must
    share encoder, outputs, camera, nodes and links, in the same order; each average is
    ``math.fsum`` over the players divided by their number, so the soup does not depend on
    their order. It keeps the first record's role, robot, world, INI and provenance (but not
    what a refinement recorded there: ``refined_from``, ``refine_round``...), no fitness, and
    names its ingredients in ``soup_of``."""
    if not records:
        raise ValueError("a soup needs at least one genome")
    grown = [connected(record) for record in records]
    base = grown[0]
    name = [record.source or f"genome {k + 1}" for k, record in enumerate(records)]

    def shape(record: GenomeRecord) -> tuple:
        network = record.network
        return (record.encoder, record.outputs, record.camera, network.inputs, network.outputs,
                [(n.node, n.activation, n.aggregation, n.response, [i for i, _ in n.links])
                 for n in network.nodes])

    wanted = shape(base)
    for k, record in enumerate(grown[1:], start=1):
        if shape(record) != wanted:
            raise ValueError(f"{name[k]}: not the same network as {name[0]} (encoder, outputs, "
                             f"camera, nodes or links differ), so their weights cannot be "
                             f"averaged")
    count = len(grown)
    nodes, biases, weights = [], {}, {}
    for k, node in enumerate(base.network.nodes):
        same = [record.network.nodes[k] for record in grown]
        bias = math.fsum(n.bias for n in same) / count
        links = tuple((source, math.fsum(n.links[j][1] for n in same) / count)
                      for j, (source, _) in enumerate(node.links))
        biases[node.node] = bias
        weights.update({(source, node.node): weight for source, weight in links})
        nodes.append(dataclasses.replace(node, bias=bias, links=links))
    return dataclasses.replace(
        base, network=dataclasses.replace(base.network, nodes=tuple(nodes)),
        genes=_moved_genes(base.genes, biases, weights), fitness={}, generation=None,
        seed=None, provenance={**{k: v for k, v in _provenance(records[0]).items()
                                  if not k.startswith("refine")}, "soup_of": name}, source="")


SWITCH_ENCODER = "blobs_edges_met"


def switched(before: GenomeRecord, after: GenomeRecord) -> GenomeRecord:
    """One player that plays ``before`` until it first sees its rival (the defender) in a
    trial and ``after`` from then on: ``before`` :func:`reencoded` to read ``blobs_edges_met``,
    whose new inputs count only once the rival has been seen, with the differences as their
    weights. Each output's link from the latch ``defender_met`` weighs the difference of the
    two biases, and its link from an input's ``_met`` copy the difference of the two weights
    on that input (a missing link weighs 0), both divided by the node's response. So until
    the latch is set it plays exactly as ``before`` does (the new inputs are 0), and after,
    as ``after`` does up to rounding (the sums add in another order).

    Both must read ``blobs_edges`` and be feed-forward networks without hidden nodes and with
    the same outputs, activations and responses. It keeps ``before``'s role, robot, world,
    INI and provenance, no fitness, and names the two in ``switch_of``."""
    name = [record.source or label for record, label in ((before, "before"), (after, "after"))]
    for record, label in zip((before, after), name, strict=True):
        network = record.network
        if record.encoder != "blobs_edges":
            raise ValueError(f"{label}: reads {record.encoder!r}; a switch needs 'blobs_edges'")
        if network.recurrent or {n.node for n in network.nodes} - set(network.outputs):
            raise ValueError(f"{label}: a switch needs a feed-forward network without hidden "
                             f"nodes")

    def shape(record: GenomeRecord) -> tuple:
        network = record.network
        return (record.outputs, record.camera, network.inputs, network.outputs,
                [(n.node, n.activation, n.aggregation, n.response) for n in network.nodes])

    if shape(before) != shape(after):
        raise ValueError(f"{name[1]}: not the same kind of network as {name[0]} (outputs, "
                         f"camera, inputs, nodes, activations or responses differ)")
    wide = reencoded(before, SWITCH_ENCODER)
    count = len(before.network.inputs)
    latch = -count - 1
    copy = {-k - count - 1: -k for k in range(1, count + 1)}  # a _met input -> its base input
    first = {n.node: n for n in before.network.nodes}
    then = {n.node: n for n in after.network.nodes}
    nodes, weights = [], {}
    for node in wide.network.nodes:
        old, new = dict(first[node.node].links), dict(then[node.node].links)
        links = []
        for source, weight in node.links:
            if source == latch:
                weight = weights[(source, node.node)] = (
                    then[node.node].bias - node.bias) / node.response
            elif source in copy:
                weight = weights[(source, node.node)] = (
                    new.get(copy[source], 0.0) - old.get(copy[source], 0.0)) / node.response
            links.append((source, weight))
        nodes.append(dataclasses.replace(node, links=tuple(links)))
    return dataclasses.replace(
        wide, network=dataclasses.replace(wide.network, nodes=tuple(nodes)),
        genes=_moved_genes(wide.genes, {}, weights), fitness={}, generation=None, seed=None,
        provenance={**{k: v for k, v in _provenance(before).items()
                       if not k.startswith("refine")}, "switch_of": name}, source="")


def _moved_genes(genes: Mapping[str, Any], biases: Mapping[int, float],
                 weights: Mapping[tuple[int, int], float]) -> dict[str, Any]:
    """The genes with these node biases and connection weights (a connection by its
    (input, output) key)."""
    if not genes:
        return {}
    nodes = [{**n, "bias": biases.get(n["key"], n["bias"])} for n in genes.get("nodes", [])]
    connections = [{**c, "weight": weights.get(tuple(c["key"]), c["weight"])}
                   for c in genes.get("connections", [])]
    return {**genes, "nodes": nodes, "connections": connections}


def _provenance(record: GenomeRecord) -> dict[str, Any]:
    """A record's provenance without its creation time (a copy gets its own)."""
    return {k: v for k, v in record.provenance.items() if k != "created"}


def rates_of(outcomes: Mapping[str, Sequence[bool]]) -> Rates:
    """The scoring rate per condition of per-scenario outcomes."""
    return {label: sum(scored) / len(scored) for label, scored in outcomes.items()}


def weights(rates: Mapping[str, float], targets: Mapping[str, float],
            safe_weight: float) -> dict[str, float]:
    """``paired_test``'s weight per target condition: 1 where the rate is short of the target
    (or above it by less than :data:`SAFE_MARGIN`), ``safe_weight`` elsewhere."""
    return {label: 1.0 if rates[label] < target + SAFE_MARGIN else safe_weight
            for label, target in targets.items()}


def paired_gain(candidate: Mapping[str, Sequence[bool]], incumbent: Mapping[str, Sequence[bool]],
                weights: Mapping[str, float]) -> tuple[float, float]:
    """The candidate's weighted gain in scoring rate over the incumbent on the same
    scenarios, and its standard error: ``sum_c w_c mean(d_c)``, with ``d_c`` the per-scenario
    differences (-1, 0 or 1) in condition ``c``, and ``sqrt(sum_c w_c^2 var(d_c) / n_c)``."""
    gain, variance = 0.0, 0.0
    for label, weight in weights.items():
        if len(candidate[label]) != len(incumbent[label]) or not incumbent[label]:
            raise ValueError(f"condition {label!r}: the two played different scenarios")
        d = np.asarray(candidate[label], dtype=float) - np.asarray(incumbent[label], dtype=float)
        gain += weight * float(d.mean())
        if len(d) > 1:
            variance += weight * weight * float(d.var(ddof=1)) / len(d)
    return gain, math.sqrt(variance)


def shortfall(rates: Mapping[str, float], targets: Mapping[str, float]) -> float:
    """How far the rates fall short of the targets, summed over conditions (0 when all are
    met)."""
    return math.fsum(max(0.0, target - rates[label]) for label, target in targets.items())


def objective(rates: Mapping[str, float], targets: Mapping[str, float]) -> tuple[float, float]:
    """What a round compares, larger is better: minus the :func:`shortfall`, then the mean
    rate over the target conditions (which decides once every target is met)."""
    return (-shortfall(rates, targets),
            math.fsum(rates[label] for label in targets) / len(targets))


def _tenures(rows: Sequence[Mapping[str, Any]]) -> list[tuple[str, list[int], list[Rates]]]:
    """Each incumbent of a logged search in turn (the start, then every kept copy): its file
    name, the rounds it was the incumbent in, and its rates on their first batches."""
    found: list[tuple[str, list[int], list[Rates]]] = [(START, [], [])]
    for row in rows:
        found[-1][1].append(row["round"])
        found[-1][2].append(row["incumbent"])
        if row.get("kept"):
            found.append((row["kept"], [], []))
    return found


def _mean(batches: Sequence[Rates]) -> Rates:
    """Per condition, the mean rate of equal-sized batches."""
    return {label: math.fsum(b[label] for b in batches) / len(batches)
            for label in batches[0]} if batches else {}


def tenures(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Each incumbent of a logged search in turn (the start, then every kept copy): the rounds
    it was the incumbent in, and its mean rates on their first batches. It was never chosen on
    those batches, so the mean is a fair estimate of it (the rates it was kept on are not)."""
    return [{"genome": genome, "rounds": rounds, "rates": _mean(batches)}
            for genome, rounds, batches in _tenures(rows)]


def read_log(folder: Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """A search's log: its header (start and settings) and its rounds' rows."""
    log = Path(folder) / LOG
    if not log.is_file():
        raise NeatsoccerError(f"{log}: no refinement here")
    lines = [json.loads(line) for line in log.read_text().splitlines() if line]
    header = lines[0] if lines and "round" not in lines[0] else {}
    return header, [line for line in lines if "round" in line]


def best_of(rates: Sequence[Mapping[str, float]], targets: Mapping[str, float]) -> int:
    """The index of the rates of best :func:`objective`; on a tie, the later."""
    return max(reversed(range(len(rates))), key=lambda i: objective(rates[i], targets))


@dataclasses.dataclass(frozen=True)
class RefineSettings:
    """What a refinement searches with. ``seed`` >= 2: batch seeds are ``seed + 2 r`` and
    ``seed + 2 r + 1`` in round ``r``, never the report's (0) or validation's (1) seed."""

    targets: dict[str, float]
    candidates: int = 6
    sigma: float = 0.2
    fraction: float = 0.25
    seed: int = 1000
    trials: int = 50
    """Scenarios per condition in the first batch of a round."""
    confirm_trials: int = 0
    """Scenarios per condition in the second batch (0: as many as the first)."""
    rule: str = "shortfall"
    z: float = 1.5
    """``paired_test``: standard errors the second batch's gain must exceed."""
    safe_weight: float = 0.25
    """``paired_test``: the weight of a condition the incumbent meets with room to spare."""
    connect: bool = False
    """Search from :func:`connected`'s copy of the start: every input linked to every output."""
    method: str = "mutants"
    """How a round finds its candidate: ``mutants`` (the best of ``candidates`` random copies)
    or ``es`` (one step along an evolution strategy's estimate of the gradient, from
    ``candidates`` antithetic pairs of copies a round, pooled over the incumbent's tenure; see
    :meth:`Refiner._es_round`)."""
    es_step: float = 1.0
    """``es``: the step's size, in units of ``sigma`` (see :func:`es_estimate`)."""
    hidden: int = 0
    """Search from :func:`widened`'s copy of the start (after ``connect``), with this many
    new hidden nodes (their input weights drawn from the generator of ``seed``)."""
    encoder: str = ""
    """Search from :func:`reencoded`'s copy of the start with this wider encoder (before
    ``connect`` and ``hidden``); empty: the start's own."""
    steps: str = "all"
    """Which parameters a copy's steps can move: ``all``, or ``added``, only those the start
    copy added to the genome it was made from (``connect``'s links, ``hidden``'s nodes,
    ``encoder``'s inputs), so the search tries the new ones without disturbing the rest."""
    nodes: tuple[int, ...] = ()
    """Only the bias and the incoming links' weights of these nodes move (after ``steps``);
    empty: every node's. A search of one output, such as the kick, alone."""
    ticks: int = 250
    """Control ticks a searched trial may last (``evaluate``'s 250 by default). Fewer judge
    the copies on how often they score early; validation and the report keep 250."""

    def __post_init__(self) -> None:
        if self.seed < 2:
            raise ValueError(f"seed = {self.seed}: must be >= 2 (evaluation seeds 0 and 1 are "
                             f"the report's and validation's)")
        if self.candidates < 1:
            raise ValueError(f"candidates = {self.candidates}: must be >= 1")
        if self.sigma <= 0 or not 0 < self.fraction <= 1:
            raise ValueError(f"sigma = {self.sigma}, fraction = {self.fraction}: need "
                             f"sigma > 0 and 0 < fraction <= 1")
        if not self.targets:
            raise ValueError("targets: name at least one condition")
        if self.trials < 1 or self.confirm_trials < 0:
            raise ValueError(f"trials = {self.trials}, confirm_trials = "
                             f"{self.confirm_trials}: need trials >= 1, confirm_trials >= 0")
        if self.rule not in RULES:
            raise ValueError(f"rule = {self.rule!r}: must be one of {', '.join(RULES)}")
        if self.z < 0 or not 0 <= self.safe_weight <= 1:
            raise ValueError(f"z = {self.z}, safe_weight = {self.safe_weight}: need z >= 0 "
                             f"and 0 <= safe_weight <= 1")
        if self.hidden < 0:
            raise ValueError(f"hidden = {self.hidden}: must be >= 0")
        if self.ticks < 1:
            raise ValueError(f"ticks = {self.ticks}: must be >= 1")
        if self.method not in METHODS:
            raise ValueError(f"method = {self.method!r}: must be one of {', '.join(METHODS)}")
        # In one order, once each, so that the same nodes named otherwise resume a search.
        object.__setattr__(self, "nodes", tuple(sorted(set(self.nodes))))
        if self.nodes and self.method != "mutants":
            raise ValueError(f"nodes = {list(self.nodes)} with method = {self.method!r}: "
                             f"searching some nodes alone needs method = 'mutants'")
        if self.method == "es" and (self.rule != "paired_test" or self.fraction != 1.0
                                    or not self.es_step > 0):
            raise ValueError(f"method = 'es' with rule = {self.rule!r}, fraction = "
                             f"{self.fraction}, es_step = {self.es_step}: it needs rule = "
                             f"'paired_test', fraction = 1 and es_step > 0")
        if self.steps not in STEPS:
            raise ValueError(f"steps = {self.steps!r}: must be one of {', '.join(STEPS)}")
        if self.steps == "added" and (self.method != "mutants" or not (
                self.connect or self.hidden or self.encoder)):
            raise ValueError("steps = 'added' needs method = 'mutants' and a start copy that "
                             "adds parameters (connect, hidden or encoder)")

    def to_json(self) -> dict[str, Any]:
        settings = dataclasses.asdict(self)
        # As the settings were logged before these options were there, so old logs resume.
        if not self.connect:
            del settings["connect"]
        if self.method == "mutants":
            del settings["method"], settings["es_step"]
        if not self.hidden:
            del settings["hidden"]
        if not self.encoder:
            del settings["encoder"]
        if self.steps == "all":
            del settings["steps"]
        if self.ticks == 250:
            del settings["ticks"]
        if self.nodes:
            settings["nodes"] = list(self.nodes)
        else:
            del settings["nodes"]
        return settings


class Refiner:
    """Rounds of :func:`perturb` (or of ``es`` steps) and paired judging, logged to
    ``folder`` (see module)."""

    def __init__(self, start: Path, folder: Path, settings: RefineSettings,
                 judge: Judge) -> None:
        self.start = Path(start)
        self.folder = Path(folder)
        self.settings = settings
        self.judge = judge
        self.log = self.folder / LOG
        self.incumbent_path = self.folder / INCUMBENT
        self.rows: list[dict[str, Any]] = []
        self._among: set[tuple[int, int | None]] | None = None

    def prepare(self, resume: bool) -> None:
        """Start a fresh search (the folder must hold none) or, with ``resume``, read the one
        there, which must have been started from the same genome with the same settings."""
        if not resume:
            if self.log.exists():
                raise NeatsoccerError(f"{self.log}: a refinement is already here; resume it "
                                      f"(--resume) or choose another folder")
            origin = record = load_genome_file(self.start)
            try:
                if self.settings.encoder:
                    record = reencoded(record, self.settings.encoder)
                if self.settings.connect:
                    record = connected(record)
                if self.settings.hidden:
                    record = widened(record, self.settings.hidden,
                                     np.random.default_rng([self.settings.seed]))
            except ValueError as error:
                raise NeatsoccerError(f"{self.start}: {error}") from None
            self._find_added(origin, record)
            self._keep_to_nodes(record)
            self.folder.mkdir(parents=True, exist_ok=True)
            (self.folder / "candidates").mkdir(exist_ok=True)
            if self.settings.steps == "added":
                save_genome_file(origin, self.folder / ORIGIN)
            record = dataclasses.replace(record, provenance={
                **_provenance(record), "refined_from": str(self.start)})
            save_genome_file(record, self.folder / START)
            save_genome_file(record, self.incumbent_path)
            self._append({"start": str(self.start), "settings": self.settings.to_json()})
            return
        if not self.log.exists():
            raise NeatsoccerError(f"{self.log}: no refinement to resume here")
        header, rows = read_log(self.folder)
        if header.get("start") != str(self.start) or \
                header.get("settings") != self.settings.to_json():
            raise NeatsoccerError(f"{self.log}: started from {header.get('start')} with "
                                  f"settings {header.get('settings')}; resume it with those")
        self.rows = rows
        (self.folder / "candidates").mkdir(exist_ok=True)
        if self.settings.steps == "added":
            # The genome the search started from as it was then, not as its file may be now.
            self._find_added(load_genome_file(self.folder / ORIGIN),
                             load_genome_file(self.folder / START))
        self._keep_to_nodes(load_genome_file(self.folder / START))

    def _keep_to_nodes(self, start: GenomeRecord) -> None:
        """With ``nodes``: only those nodes' parameters of the start copy move (of those
        :meth:`_find_added` left, if it left any); a node the network does not evaluate, or
        nothing left to move, is an error."""
        nodes = self.settings.nodes
        if not nodes:
            return
        evaluated = {node.node for node in start.network.nodes}
        absent = [n for n in nodes if n not in evaluated]
        if absent:
            raise NeatsoccerError(f"{self.start}: nodes = {absent}: not nodes its network "
                                  f"evaluates ({sorted(evaluated)})")
        keys = {key for key in parameters(start.network) if key[0] in nodes}
        self._among = keys if self._among is None else self._among & keys
        if not self._among:
            raise NeatsoccerError(f"{self.start}: nodes = {list(nodes)}: none of their "
                                  f"parameters is one the search may move")

    def _find_added(self, origin: GenomeRecord, start: GenomeRecord) -> None:
        """With ``steps = 'added'``: the parameters the start copy added to the genome it was
        made from (``origin``), the only ones a copy's steps move; none is an error."""
        if self.settings.steps != "added":
            return
        self._among = added_parameters(origin.network, start.network)
        if not self._among:
            raise NeatsoccerError(f"{self.start}: steps = 'added', but the start copy adds "
                                  f"nothing to the genome (it already has every link that "
                                  f"connect, hidden or encoder would add)")

    def current(self) -> Path:
        """The incumbent's file: the copy kept last, by the log, or the start."""
        return self.folder / _tenures(self.rows)[-1][0]

    def _append(self, row: dict[str, Any]) -> None:
        text = self.log.read_text() if self.log.exists() else ""
        atomic_write_text(self.log, text + json.dumps(row) + "\n")

    def round(self, number: int) -> dict[str, Any]:
        """Play round ``number``; keep its winner if it wins twice; log and return its row."""
        settings = self.settings
        current = self.current()
        incumbent = load_genome_file(current)
        if settings.method == "es":
            return self._es_round(number, current, incumbent)
        rng = np.random.default_rng([settings.seed, number])
        folder = self.folder / "candidates"
        paths = []
        for k in range(settings.candidates):
            mutant = perturb(incumbent, rng, settings.sigma, settings.fraction, self._among)
            mutant = dataclasses.replace(mutant, provenance={
                **_provenance(incumbent), "refine_round": number, "refine_candidate": k})
            paths.append(save_genome_file(mutant, folder / f"round{number:04d}-{k}.json"))
        screen_seed = settings.seed + 2 * number
        played = self.judge([current, *paths], screen_seed, settings.trials)
        rates = [rates_of(o) for o in played]
        row: dict[str, Any] = {"round": number, "screen_seed": screen_seed,
                               "incumbent": rates[0]}
        if settings.rule == "shortfall":
            scores = [objective(r, settings.targets) for r in rates]
            best = max(range(1, len(rates)), key=lambda i: (scores[i], -i))
            promising = scores[best] > scores[0]
        else:
            weighted = weights(self._pooled(rates[0]), settings.targets, settings.safe_weight)
            gains = [paired_gain(o, played[0], weighted)[0] for o in played]
            best = max(range(1, len(rates)), key=lambda i: (gains[i], -i))
            promising = gains[best] > 0
            row.update(weights=weighted, gains=gains[1:])
        row.update(best=best - 1, best_rates=rates[best], kept=None)
        return self._settle(row, current, paths, best - 1 if promising else None)

    def _es_round(self, number: int, current: Path, incumbent: GenomeRecord
                  ) -> dict[str, Any]:
        """An ``es`` round: ``candidates`` directions ``e_i`` over every parameter, the copies
        ``+sigma e_i`` and ``-sigma e_i`` played with the incumbent on the first batch, and
        one candidate, confirmed on the second batch as ``paired_test`` confirms: the
        incumbent moved by ``es_step * sigma`` times the mean of :func:`es_estimate`'s unit
        estimates (from the pairs' differences in weighted gain) over this round and every
        earlier round of the incumbent's tenure."""
        settings = self.settings
        tunable = parameters(incumbent.network)
        directions = self._directions(number, len(tunable))
        folder = self.folder / "candidates"
        copies = []
        for sign, name in ((1.0, "plus"), (-1.0, "minus")):
            for k, direction in enumerate(directions):
                copy = stepped(incumbent, dict(zip(tunable, sign * settings.sigma * direction,
                                                   strict=True)))
                copies.append(save_genome_file(copy, folder / f"round{number:04d}-{name}{k}.json"))
        screen_seed = settings.seed + 2 * number
        played = self.judge([current, *copies], screen_seed, settings.trials)
        weighted = weights(self._pooled(rates_of(played[0])), settings.targets,
                           settings.safe_weight)
        gains = [paired_gain(o, played[0], weighted)[0] for o in played[1:]]
        pairs = settings.candidates
        differences = [plus - minus for plus, minus in zip(gains[:pairs], gains[pairs:],
                                                           strict=True)]
        # Every round of this incumbent's tenure estimated the gradient at the same point, on
        # other scenarios (and with the condition weights of its round, which change only
        # when the pooled rates cross a target's margin): the step is their mean, so its
        # noise shrinks as the tenure grows.
        by_round = {row["round"]: row for row in self.rows}
        estimates = [es_estimate(by_round[r]["differences"], self._directions(r, len(tunable)),
                                 1.0) for r in _tenures(self.rows)[-1][1]]
        estimates.append(es_estimate(differences, directions, 1.0))
        step = settings.es_step * settings.sigma * np.mean(estimates, axis=0)
        moved = stepped(incumbent, dict(zip(tunable, step, strict=True)))
        moved = dataclasses.replace(moved, provenance={
            **_provenance(incumbent), "refine_round": number, "refine_candidate": "es"})
        path = save_genome_file(moved, folder / f"round{number:04d}-es.json")
        row: dict[str, Any] = {"round": number, "screen_seed": screen_seed,
                               "incumbent": rates_of(played[0]), "weights": weighted,
                               "gains": gains, "differences": differences,
                               "pooled_rounds": len(estimates),
                               "step_norm": float(np.sqrt(step @ step)), "kept": None}
        return self._settle(row, current, [*copies, path],
                            len(copies) if step.any() else None)

    def _directions(self, number: int, count: int) -> np.ndarray:
        """Round ``number``'s ``es`` directions over ``count`` parameters: the first draws of
        its generator, so a later round can make them again."""
        rng = np.random.default_rng([self.settings.seed, number])
        return rng.standard_normal((self.settings.candidates, count))

    def _settle(self, row: dict[str, Any], current: Path, paths: Sequence[Path],
                best: int | None) -> dict[str, Any]:
        """A round's end: ``paths[best]`` (if any) played again with the incumbent on the
        second batch and kept if it wins there; the round logged; the copies removed."""
        settings = self.settings
        if best is not None:
            confirm_seed = row["screen_seed"] + 1
            again = self.judge([current, paths[best]], confirm_seed,
                               settings.confirm_trials or settings.trials)
            confirm = [rates_of(o) for o in again]
            row.update(confirm_seed=confirm_seed, confirm_incumbent=confirm[0],
                       confirm_best=confirm[1])
            if settings.rule == "shortfall":
                wins = objective(confirm[1], settings.targets) > objective(confirm[0],
                                                                            settings.targets)
            else:
                gain, error = paired_gain(again[1], again[0], row["weights"])
                row.update(confirm_gain=gain, confirm_se=error)
                wins = gain > 0 and gain > settings.z * error
            if wins:
                kept = f"accepted-round{row['round']:04d}.json"
                paths[best].replace(self.folder / kept)
                row["kept"] = kept
        for path in paths:
            path.unlink(missing_ok=True)
        self._append(row)
        self.rows.append(row)
        if row["kept"]:
            save_genome_file(load_genome_file(self.current()), self.incumbent_path)
        return row

    def _pooled(self, screen: Rates) -> Rates:
        """The incumbent's rates over every first batch it has played since it was kept
        (this round's ``screen`` included): batches it was not chosen on."""
        return _mean([screen, *_tenures(self.rows)[-1][2]])

    def run(self, rounds: int, progress: Callable[[dict[str, Any]], None] | None = None
            ) -> list[dict[str, Any]]:
        """Play the rounds not yet logged, up to ``rounds`` in all."""
        for number in range(len(self.rows), rounds):
            row = self.round(number)
            if progress is not None:
                progress(row)
        return self.rows
