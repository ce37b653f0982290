"""``show``: draw an evolved network as in the study's Fig. 8.

Inputs on the left, named by the genome's encoder; outputs on the right, named by the role;
hidden nodes between, placed by their depth from the inputs. Every connection of the phenotype
(the enabled links neat-python evaluates) is drawn, green for a positive weight and red for a
negative one, its width growing with the weight's size. matplotlib draws it; with the
``graphviz`` package and its ``dot`` program installed, ``engine="graphviz"`` (the default when
available) lays it out with dot instead.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from neatsoccer.control.genome_file import GenomeRecord
from neatsoccer.control.network import NetworkSpec
from neatsoccer.errors import NeatsoccerError


@dataclass(frozen=True)
class Diagram:
    """What was drawn: node and edge counts, and the file."""

    path: Path
    inputs: int
    hidden: int
    outputs: int
    edges: int

    @property
    def nodes(self) -> int:
        return self.inputs + self.hidden + self.outputs


def node_labels(record: GenomeRecord) -> dict[int, str]:
    """Node key -> label: encoder input names, output names, ``h<key>`` for hidden nodes."""
    network = record.network
    names = _input_names(record)
    labels = {}
    for i, key in enumerate(network.inputs):
        labels[key] = names[i] if names and i < len(names) else f"in{i}"
    for key, name in zip(network.outputs, record.outputs.output_names, strict=False):
        labels[key] = name
    for key in network.hidden:
        labels[key] = f"h{key}"
    return labels


def _input_names(record: GenomeRecord) -> tuple[str, ...] | None:
    """The encoder's input names in the genome's world (None if that world is unknown here)."""
    from neatsoccer.control.encoders import make_encoder
    from neatsoccer.world.loading import load_world

    try:
        return make_encoder(record.encoder, load_world(record.world), record.robot).input_names
    except (NeatsoccerError, KeyError):
        return None


def _depths(network: NetworkSpec) -> dict[int, int]:
    """Longest path (in links) from any input to each node; recurrent links are ignored."""
    depth = {key: 0 for key in network.inputs}
    changed, rounds = True, 0
    while changed and rounds <= len(network.nodes) + 1:
        changed, rounds = False, rounds + 1
        for node in network.nodes:
            best = max((depth[s] + 1 for s, _ in node.links if s in depth), default=1)
            if depth.get(node.node, 0) < best <= len(network.nodes) + 1:
                depth[node.node] = best
                changed = True
    return depth


def _edges(network: NetworkSpec) -> list[tuple[int, int, float]]:
    """The phenotype's links (a recurrent link from a node nothing feeds reads 0: left out)."""
    known = set(network.inputs) | {n.node for n in network.nodes}
    return [(source, node.node, weight) for node in network.nodes
            for source, weight in node.links if source in known]


def draw_network(record: GenomeRecord, out: str | Path, engine: str = "auto") -> Diagram:
    """Draw ``record``'s network to ``out`` (.png or .svg)."""
    out = Path(out)
    if out.suffix.lower() not in (".png", ".svg"):
        raise NeatsoccerError(f"{out}: the diagram must be a .png or .svg file")
    if engine == "auto":
        engine = "graphviz" if _graphviz_available() else "matplotlib"
    network = record.network
    labels = node_labels(record)
    edges = _edges(network)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        if engine == "graphviz":
            _draw_graphviz(network, labels, edges, out)
        else:
            _draw_matplotlib(network, labels, edges, out, title=_title(record))
    except OSError as exc:
        raise NeatsoccerError(f"{out}: cannot write the diagram ({exc.strerror})") from None
    return Diagram(out, len(network.inputs), len(network.hidden), len(network.outputs),
                   len(edges))


def _title(record: GenomeRecord) -> str:
    fitness = record.fitness.get("primary")
    return (f"{record.role} ({record.encoder}), generation {record.generation}"
            + (f", fitness {fitness:.1f}" if isinstance(fitness, (int, float)) else ""))


def _graphviz_available() -> bool:
    try:
        import graphviz  # noqa: F401
    except ImportError:
        return False
    return shutil.which("dot") is not None


def _draw_matplotlib(network: NetworkSpec, labels: dict[int, str],
                     edges: list[tuple[int, int, float]], out: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    depth = _depths(network)
    last = max([depth.get(k, 1) for k in network.hidden] + [0]) + 1
    columns: dict[int, list[int]] = {0: list(network.inputs), last: list(network.outputs)}
    for key in network.hidden:
        columns.setdefault(min(depth.get(key, 1), last - 1), []).append(key)
    position = {}
    for column, keys in columns.items():
        for row, key in enumerate(keys):
            position[key] = (column, -(row - (len(keys) - 1) / 2))
    height = max(len(keys) for keys in columns.values())
    figure, axes = plt.subplots(figsize=(2.2 * (last + 1) + 1.5, 0.6 * height + 1.5))
    biggest = max((abs(w) for _, _, w in edges), default=1.0) or 1.0
    for source, target, weight in edges:
        (x0, y0), (x1, y1) = position[source], position[target]
        axes.annotate("", xy=(x1, y1), xytext=(x0, y0), arrowprops={
            "arrowstyle": "-|>", "color": "tab:green" if weight > 0 else "tab:red",
            "lw": 0.5 + 3.0 * abs(weight) / biggest, "alpha": 0.75,
            "shrinkA": 9, "shrinkB": 9, "connectionstyle": "arc3,rad=0.08"})
    kinds = [(network.inputs, "#d0e4ff"), (network.hidden, "#eeeeee"),
             (network.outputs, "#ffe2c0")]
    for keys, colour in kinds:
        xs = [position[k][0] for k in keys]
        ys = [position[k][1] for k in keys]
        axes.scatter(xs, ys, s=420, c=colour, edgecolors="black", zorder=3)
        for key in keys:
            x, y = position[key]
            align = "right" if key in network.inputs else "left" if key in network.outputs \
                else "center"
            dx = -0.12 if align == "right" else 0.12 if align == "left" else 0
            axes.text(x + dx, y + (0.3 if align == "center" else 0), labels[key], ha=align,
                      va="center", fontsize=9)
    axes.set_title(title, fontsize=10)
    axes.set_axis_off()
    axes.set_xlim(-1.6, last + 1.6)
    figure.tight_layout()
    figure.savefig(out, dpi=110)
    plt.close(figure)


def _draw_graphviz(network: NetworkSpec, labels: dict[int, str],
                   edges: list[tuple[int, int, float]], out: Path) -> None:
    import graphviz

    graph = graphviz.Digraph(format=out.suffix[1:], graph_attr={"rankdir": "LR"})
    with graph.subgraph(name="inputs", graph_attr={"rank": "source"}) as inputs:
        for key in network.inputs:
            inputs.node(str(key), labels[key], shape="box", style="filled", fillcolor="#d0e4ff")
    with graph.subgraph(name="outputs", graph_attr={"rank": "sink"}) as outputs:
        for key in network.outputs:
            outputs.node(str(key), labels[key], style="filled", fillcolor="#ffe2c0")
    for key in network.hidden:
        graph.node(str(key), labels[key], style="filled", fillcolor="#eeeeee")
    biggest = max((abs(w) for _, _, w in edges), default=1.0) or 1.0
    for source, target, weight in edges:
        graph.edge(str(source), str(target), color="darkgreen" if weight > 0 else "red",
                   penwidth=f"{0.5 + 3.0 * abs(weight) / biggest:.2f}")
    graph.render(outfile=str(out), cleanup=True)
