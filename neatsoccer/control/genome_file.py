"""Genome files: portable, versioned JSON for one evolved controller.

A genome file holds everything needed to rebuild and judge the controller without the run that
made it: the compiled phenotype (``network``), the genome's genes, the NEAT INI it was evolved
with, its encoder and output mapping, the world and robot it was evolved for, the camera it was
evolved with (``camera``, only where that was not the default camera), its fitness terms,
generation and seed, and the package versions. Load with :func:`load_genome_file`; any problem
is a SpecError naming the file, the key and the value.
"""

from __future__ import annotations

import json
import math
import platform
from dataclasses import dataclass, field
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

from neatsoccer.atomic import atomic_write_text
from neatsoccer.control.encoders import ENCODERS, make_encoder
from neatsoccer.control.neat_controller import DRIVES, NetworkController, OutputMap
from neatsoccer.control.network import NetworkSpec
from neatsoccer.errors import NeatsoccerError, SpecError, missing
from neatsoccer.strict_toml import load_dataclass, to_plain
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.spec import WorldSpec

FORMAT = "neatsoccer-genome"
VERSION = 1


def package_versions() -> dict[str, str]:
    """Versions of Python and the packages a result depends on."""
    versions = {"python": platform.python_version()}
    for package in ("neatsoccer", "neat-python", "pymunk", "numpy", "opencv-python-headless"):
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            versions[package] = "not installed"
    return versions


def genome_genes(genome: Any) -> dict[str, Any]:
    """A neat-python genome's genes as plain data (every gene attribute, innovation included)."""

    def gene(g: Any) -> dict[str, Any]:
        out = {name: getattr(g, name) for name in
               (["innovation"] if hasattr(g, "innovation") else []) +
               [a.name for a in g._gene_attributes]}
        out["key"] = list(g.key) if isinstance(g.key, tuple) else g.key
        return out

    return {
        "key": genome.key,
        "nodes": [gene(n) for _, n in sorted(genome.nodes.items())],
        "connections": [gene(c) for _, c in sorted(genome.connections.items())],
    }


@dataclass(frozen=True)
class GenomeRecord:
    """The contents of a genome file."""

    role: str
    robot: str
    world: str
    encoder: str
    outputs: OutputMap
    network: NetworkSpec
    genes: dict[str, Any] = field(default_factory=dict)
    neat_config: str = ""
    """The NEAT INI text the genome was evolved with."""
    fitness: dict[str, Any] = field(default_factory=dict)
    generation: int | None = None
    seed: int | None = None
    provenance: dict[str, Any] = field(default_factory=dict)
    camera: CameraSpec | None = None
    """The camera it was evolved with, where that was not the default ``CameraSpec()``.
    Held-out play judges it through this camera (see
    :func:`~neatsoccer.evaluation.benchmark.recorded_camera`)."""
    source: str = ""
    """The file it was loaded from (not saved)."""

    def to_json(self) -> dict[str, Any]:
        camera = {} if self.camera is None else {"camera": to_plain(self.camera)}
        return {
            "format": FORMAT,
            "version": VERSION,
            "role": self.role,
            "robot": self.robot,
            "world": self.world,
            "encoder": self.encoder,
            "outputs": {"kick": self.outputs.kick, "kick_threshold": self.outputs.kick_threshold,
                        "drive": self.outputs.drive},
            **camera,
            "network": self.network.to_json(),
            "genome": self.genes,
            "fitness": self.fitness,
            "generation": self.generation,
            "seed": self.seed,
            "provenance": {**package_versions(),
                           "created": datetime.now(UTC).isoformat(timespec="seconds"),
                           **self.provenance},
            "neat_config": self.neat_config,
        }

    def controller(self, spec: WorldSpec, robot: str | None = None) -> NetworkController:
        """A NetworkController for ``robot`` (default: the robot it was evolved as) in a world.

        The encoder is rebuilt for that world; a network whose input or output count does not
        fit is a SpecError naming this file.
        """
        name = robot or self.robot
        if name not in spec.robot_names:
            raise SpecError(self.source, "robot", name,
                            f"world {spec.id} has no such robot; robots: "
                            f"{', '.join(spec.robot_names)}")
        encoder = make_encoder(self.encoder, spec, name)
        if len(self.network.inputs) != len(encoder.input_names):
            raise SpecError(self.source, "network.inputs", len(self.network.inputs),
                            f"encoder {self.encoder!r} for {name!r} in world {spec.id} gives "
                            f"{len(encoder.input_names)} inputs")
        if len(self.network.outputs) != self.outputs.num_outputs:
            raise SpecError(self.source, "network.outputs", len(self.network.outputs),
                            f"must be {self.outputs.num_outputs} "
                            f"({', '.join(self.outputs.output_names)})")
        label = Path(self.source).name if self.source else f"{self.role}-genome"
        return NetworkController(self.network, encoder, self.outputs, label=label)


def save_genome_file(record: GenomeRecord, path: str | Path) -> Path:
    """Write atomically (temporary file, fsync, rename): a reader never sees half a file."""
    path = Path(path)
    try:
        atomic_write_text(path, json.dumps(record.to_json(), indent=1) + "\n")
    except OSError as exc:
        raise NeatsoccerError(f"{path}: cannot write genome file ({exc.strerror})") from None
    return path


def _require(data: dict, key: str, kind: type | tuple[type, ...], source: str) -> Any:
    if key not in data:
        raise SpecError(source, key, missing(), "required key is missing")
    value = data[key]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise SpecError(source, key, value, f"must be {getattr(kind, '__name__', kind)}")
    return value


def load_genome_file(path: str | Path) -> GenomeRecord:
    """Read a genome file; a missing, foreign or damaged file is a SpecError naming it."""
    path = Path(path)
    source = str(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise SpecError(source, "", missing(), "no such genome file") from None
    except IsADirectoryError:
        raise SpecError(source, "", missing(), "is a directory, not a genome file") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise SpecError(source, "", missing(), f"not a genome file (not JSON: {exc})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise SpecError(source, "format", found, f"not a neatsoccer genome file "
                                                 f"(expected format {FORMAT!r})")
    version = data.get("version")
    if version != VERSION:
        raise SpecError(source, "version", version, f"unsupported genome file version; this "
                                                     f"neatsoccer reads version {VERSION}")
    encoder = _require(data, "encoder", str, source)
    if encoder not in ENCODERS:
        raise SpecError(source, "encoder", encoder, f"unknown encoder; valid: "
                                                    f"{', '.join(ENCODERS)}")
    outputs = _require(data, "outputs", dict, source)
    drive = outputs.get("drive", "wheels")
    if drive not in DRIVES:
        raise SpecError(source, "outputs.drive", drive, f"valid: {', '.join(DRIVES)}")
    try:
        output_map = OutputMap(kick=bool(outputs["kick"]),
                               kick_threshold=float(outputs.get("kick_threshold", 0.5)),
                               drive=drive)
        network = NetworkSpec.from_json(_require(data, "network", dict, source))
    except (KeyError, TypeError, ValueError) as exc:
        raise SpecError(source, "network", missing(), f"damaged network ({exc})") from None
    _check_network_numbers(network, source)
    _check_genes(data.get("genome"), network, source)
    generation = data.get("generation")
    seed = data.get("seed")
    camera = load_dataclass(CameraSpec, data["camera"], source, "camera") \
        if "camera" in data else None
    role, robot, world = (_require(data, key, str, source) for key in ("role", "robot", "world"))
    _check_robot(role, robot, world, source)
    return GenomeRecord(
        role=role,
        robot=robot,
        world=world,
        encoder=encoder,
        outputs=output_map,
        network=network,
        genes=data.get("genome") or {},
        neat_config=str(data.get("neat_config") or ""),
        fitness=data.get("fitness") or {},
        generation=int(generation) if isinstance(generation, int) else None,
        seed=int(seed) if isinstance(seed, int) else None,
        provenance=data.get("provenance") or {},
        camera=camera,
        source=source,
    )


ROLES = ("player", "defender", "goalie")


def _finite(source: str, key: str, value: float) -> None:
    if not math.isfinite(value):
        raise SpecError(source, key, value, "must be a finite number (a network with it plays "
                        "nothing but NaN)")


def _check_network_numbers(network: NetworkSpec, source: str) -> None:
    """Every bias, response and weight of the network is a finite number (JSON lets NaN and
    Infinity through)."""
    for i, node in enumerate(network.nodes):
        key = f"network.nodes[{i}]"
        _finite(source, f"{key}.bias", node.bias)
        _finite(source, f"{key}.response", node.response)
        for j, (_, weight) in enumerate(node.links):
            _finite(source, f"{key}.links[{j}]", weight)


def _check_genes(genes: Any, network: NetworkSpec, source: str) -> None:
    """The genes (``genome``), where given, are nodes and connections whose numbers are
    finite and whose links join nodes that exist: an input of the network or a node gene."""
    if not genes:
        return
    try:
        nodes = {int(n["key"]): n for n in genes["nodes"]}
        connections = [(tuple(int(k) for k in c["key"]), c) for c in genes["connections"]]
    except (KeyError, TypeError, ValueError) as exc:
        raise SpecError(source, "genome", missing(), f"damaged genes ({exc!r})") from None
    known = set(nodes) | set(network.inputs)
    for i, (key, gene) in enumerate(connections):
        if len(key) != 2:
            raise SpecError(source, f"genome.connections[{i}].key", list(key),
                            "must be [from, to]")
        for end in key:
            if end not in known:
                raise SpecError(source, f"genome.connections[{i}].key", list(key),
                                f"node {end} is neither an input nor a node gene")
        weight = gene.get("weight", 0.0)
        if isinstance(weight, (int, float)):
            _finite(source, f"genome.connections[{i}].weight", weight)
    for key, gene in nodes.items():
        for name in ("bias", "response"):
            value = gene.get(name, 0.0)
            if isinstance(value, (int, float)):
                _finite(source, f"genome.nodes[key {key}].{name}", value)


def _check_robot(role: str, robot: str, world: str, source: str) -> None:
    """``role`` is a robot role; ``robot`` is a robot of that role in ``world``, where the
    world can be found (a genome file may name a world this machine does not have)."""
    if role not in ROLES:
        raise SpecError(source, "role", role, f"must be one of {', '.join(ROLES)}")
    from neatsoccer.world.loading import load_world

    try:
        spec = load_world(world)
    except SpecError:
        return
    roles = {r.name: r.role for r in spec.robots}
    if robot not in roles:
        raise SpecError(source, "robot", robot, f"world {spec.id} has no such robot; robots: "
                        f"{', '.join(roles)}")
    if roles[robot] != role:
        raise SpecError(source, "robot", robot, f"is the {roles[robot]} in world {spec.id}, "
                        f"not a {role}")
