"""Refining a champion: the weight steps, the objective, the rounds and their resume."""

import dataclasses
import hashlib
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from neatsoccer.control.genome_file import load_genome_file, save_genome_file
from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import (
    WALL_CONDITIONS,
    EvaluationJob,
    held_out_trial,
    scored_by_trial,
    scored_on_same_scenarios,
)
from neatsoccer.evolution.refine import (
    Refiner,
    RefineSettings,
    added_parameters,
    best_of,
    connected,
    es_estimate,
    objective,
    paired_gain,
    parameters,
    perturb,
    read_log,
    reencoded,
    shortfall,
    soup,
    stepped,
    switched,
    tenures,
    weight_bounds,
    weights,
    widened,
)
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "genomes" / "phase2_wall_mixed_worlds_shipped-player.json"
REFINED = ROOT / "genomes" / "phase2_wall_refined-player.json"
EARLY = ROOT / "genomes" / "phase2_wall_early-player.json"
DEFENDER = ROOT / "genomes" / "phase2-seed1-defender.json"
TARGETS = {"a": 0.9, "b": 0.8}
ES = RefineSettings(targets=TARGETS, candidates=4, sigma=0.3, fraction=1.0, seed=10,
                    trials=40, confirm_trials=200, rule="paired_test", z=1.5, method="es")


def weights_of(record):
    """Every bias and link weight of the network, and the same read from the genes."""
    network = {}
    for node in record.network.nodes:
        network[("b", node.node)] = node.bias
        for source, weight in node.links:
            network[("w", source, node.node)] = weight
    genes = {("b", n["key"]): n["bias"] for n in record.genes["nodes"]}
    genes.update({("w", *c["key"]): c["weight"] for c in record.genes["connections"]})
    return network, genes


def test_a_step_moves_network_and_genes_together_and_keeps_the_topology():
    record = load_genome_file(SHIPPED)
    moved = perturb(record, np.random.default_rng(3), sigma=0.2, fraction=0.25)
    before, _ = weights_of(record)
    after, genes = weights_of(moved)
    assert after.keys() == before.keys()
    assert all(genes[key] == value for key, value in after.items())
    changed = [key for key in before if before[key] != after[key]]
    assert 1 <= len(changed) < len(before)
    assert [(n.node, [s for s, _ in n.links]) for n in moved.network.nodes] == \
        [(n.node, [s for s, _ in n.links]) for n in record.network.nodes]
    assert moved.encoder == record.encoder and moved.outputs == record.outputs
    # The same generator state gives the same steps.
    again = perturb(record, np.random.default_rng(3), sigma=0.2, fraction=0.25)
    assert again.network == moved.network and again.genes == moved.genes


def test_the_steps_are_the_ones_logged_searches_were_made_with():
    """Pinned: a search's log only resumes if a round's copies come out as they did."""
    moved = perturb(load_genome_file(SHIPPED), np.random.default_rng(3), sigma=0.2,
                    fraction=0.25)
    text = json.dumps([moved.network.to_json(), moved.genes], sort_keys=True)
    assert hashlib.sha256(text.encode()).hexdigest() == \
        "036da01c64ee1c0ffca735072bb861685b0911fe8c236b31cfa1a8eab9c675e5"


def test_every_parameter_moves_with_fraction_one_and_bounds_hold():
    record = load_genome_file(SHIPPED)
    assert weight_bounds(record.neat_config) == (-30.0, 30.0, -30.0, 30.0)
    moved = perturb(record, np.random.default_rng(0), sigma=1e3, fraction=1.0)
    before, _ = weights_of(record)
    after, _ = weights_of(moved)
    assert all(before[key] != after[key] for key in before)
    assert all(abs(value) <= 30.0 for value in after.values())
    # Steps of sd 1000 leave nearly every number at a bound.
    assert sum(abs(value) == 30.0 for value in after.values()) >= 0.9 * len(after)
    assert len(parameters(record.network)) == len(before)


def test_at_least_one_parameter_moves_and_bad_steps_are_refused():
    record = load_genome_file(SHIPPED)
    moved = perturb(record, np.random.default_rng(1), sigma=0.1, fraction=1e-9)
    before, _ = weights_of(record)
    after, _ = weights_of(moved)
    assert sum(before[key] != after[key] for key in before) == 1
    for sigma, fraction in ((0.0, 0.5), (0.1, 0.0), (0.1, 1.5)):
        with pytest.raises(ValueError):
            perturb(record, np.random.default_rng(1), sigma, fraction)


def test_the_moved_genome_saves_and_loads_as_written(tmp_path):
    record = load_genome_file(SHIPPED)
    moved = perturb(record, np.random.default_rng(5), sigma=0.3, fraction=0.5)
    loaded = load_genome_file(save_genome_file(moved, tmp_path / "moved.json"))
    assert loaded.network == moved.network and loaded.genes == moved.genes


def test_a_step_moves_only_the_parameters_it_names():
    record = load_genome_file(SHIPPED)
    tunable = parameters(record.network)
    assert stepped(record, {}).network == record.network
    assert stepped(record, {}).genes == record.genes
    moved = stepped(record, {tunable[0]: 0.5, tunable[3]: -100.0})
    before, _ = weights_of(record)
    after, genes = weights_of(moved)
    assert all(genes[key] == value for key, value in after.items())
    assert sum(before[key] != after[key] for key in before) == 2
    assert tunable[3][1] is not None  # a weight, pushed to its bound
    assert sorted(after.values())[0] == -30.0


def test_the_es_estimate_weighs_directions_by_their_pairs_differences():
    directions = np.array([[1.0, 0.0, 2.0], [0.0, 1.0, -1.0]])
    # d = (2, 0): rms(d) = sqrt(2); step = size * (2 e_1) / (2 sqrt(2)).
    assert es_estimate([2.0, 0.0], directions, 0.5) == pytest.approx(
        0.5 * np.array([1.0, 0.0, 2.0]) / math.sqrt(2))
    # Only the differences' signs and ratios matter, not their scale.
    assert es_estimate([0.2, -0.1], directions, 1.0) == pytest.approx(
        es_estimate([20.0, -10.0], directions, 1.0))
    assert not es_estimate([0.0, 0.0], directions, 1.0).any()
    with pytest.raises(ValueError, match="differences"):
        es_estimate([1.0], directions, 1.0)


def links_of(record):
    """The network's links and the genes' enabled connections, each as {(input, output): w}."""
    network = {(source, node.node): weight for node in record.network.nodes
               for source, weight in node.links}
    genes = {tuple(c["key"]): c["weight"] for c in record.genes["connections"] if c["enabled"]}
    return network, genes


def test_connected_links_every_input_to_every_output_and_plays_the_same(tmp_path):
    record = load_genome_file(SHIPPED)
    grown = connected(record)
    network, genes = links_of(grown)
    inputs, outputs = record.network.inputs, record.network.outputs
    assert set(network) == {(i, o) for i in inputs for o in outputs} and genes == network
    before, _ = links_of(record)
    assert 0 < len(before) < len(network)
    assert all(network[key] == weight for key, weight in before.items())
    assert all(weight == 0.0 for key, weight in network.items() if key not in before)
    # The old links keep their order; the new ones follow them.
    for old, new in zip(record.network.nodes, grown.network.nodes, strict=True):
        assert new.links[:len(old.links)] == old.links and new.bias == old.bias
    innovations = [c["innovation"] for c in grown.genes["connections"]]
    assert len(set(innovations)) == len(innovations)
    assert len(grown.genes["connections"]) == len(network)
    # It plays exactly as the start: the new links add zeros.
    plain, full = record.network.compile(), grown.network.compile()
    rng = np.random.default_rng(0)
    for scale in (0.01, 1.0, 50.0):
        for _ in range(500):
            values = list(rng.normal(size=len(inputs)) * scale)
            assert full.activate(values) == plain.activate(values)
    # Connecting twice changes nothing more; the copy saves, loads, and steps like any other.
    assert connected(grown).network == grown.network
    loaded = load_genome_file(save_genome_file(grown, tmp_path / "grown.json"))
    assert loaded.network == grown.network and loaded.genes == grown.genes
    assert len(parameters(grown.network)) == len(parameters(record.network)) + \
        len(network) - len(before)
    with pytest.raises(ValueError, match="recurrent"):
        connected(dataclasses.replace(record, network=dataclasses.replace(
            record.network, recurrent=True)))


def test_widened_adds_hidden_features_that_weigh_nothing_yet(tmp_path):
    record = connected(load_genome_file(SHIPPED))
    wide = widened(record, 3, np.random.default_rng(7))
    network = wide.network
    new = [n for n in network.nodes if n.node not in record.network.outputs]
    assert [n.node for n in network.nodes[:3]] == [n.node for n in new]
    assert min(n.node for n in new) > max(n["key"] for n in record.genes["nodes"])
    for node in new:  # fed by every input, bias 0, tanh
        assert [i for i, _ in node.links] == list(network.inputs)
        assert node.bias == 0.0 and node.activation == "tanh" and node.response == 1.0
    for old, grown in zip(record.network.nodes, network.nodes[3:], strict=True):
        assert grown.links == old.links + tuple((n.node, 0.0) for n in new)
    links, genes = links_of(wide)
    assert links == genes and {n["key"] for n in wide.genes["nodes"]} == {
        n.node for n in network.nodes}
    innovations = [c["innovation"] for c in wide.genes["connections"]]
    assert len(set(innovations)) == len(innovations)
    plain, full = record.network.compile(), network.compile()
    rng = np.random.default_rng(1)
    for scale in (0.01, 1.0, 50.0):
        for _ in range(300):
            values = list(rng.normal(size=len(network.inputs)) * scale)
            assert full.activate(values) == plain.activate(values)
    assert len(parameters(network)) == len(parameters(record.network)) + 3 * (
        1 + len(network.inputs) + len(network.outputs))
    # The same generator gives the same copy; it saves and loads; a step reaches the outputs.
    assert widened(record, 3, np.random.default_rng(7)).network == network
    loaded = load_genome_file(save_genome_file(wide, tmp_path / "wide.json"))
    assert loaded.network == network and loaded.genes == wide.genes
    out = next(k for k, key in enumerate(parameters(network)) if key == (0, len(
        network.nodes[3].links) - 1))
    stepped_out = stepped(wide, {parameters(network)[out]: 1.0}).network.compile()
    assert any(stepped_out.activate(v) != plain.activate(v)
               for v in (list(rng.normal(size=len(network.inputs))) for _ in range(20)))
    with pytest.raises(ValueError, match="hidden"):
        widened(record, 0, np.random.default_rng(7))
    with pytest.raises(ValueError, match="recurrent"):
        widened(dataclasses.replace(record, network=dataclasses.replace(
            record.network, recurrent=True)), 1, np.random.default_rng(7))


def test_reencoded_reads_the_wider_encoders_new_inputs_at_weight_0(tmp_path):
    record = load_genome_file(SHIPPED)
    wide = reencoded(record, "blobs_edges_motion")
    n = len(record.network.inputs)
    assert wide.encoder == "blobs_edges_motion" and n == 19
    assert wide.network.inputs == (*record.network.inputs, -20, -21, -22, -23)
    network, genes = links_of(wide)
    assert network == genes
    old, _ = links_of(record)
    assert {k: w for k, w in network.items() if k[0] >= -n} == old
    assert {k for k in network if k[0] < -n} == {
        (i, o) for i in (-20, -21, -22, -23) for o in record.network.outputs}
    assert all(network[k] == 0.0 for k in network if k[0] < -n)
    innovations = [c["innovation"] for c in wide.genes["connections"]]
    assert len(set(innovations)) == len(innovations)
    assert "num_inputs              = 23" in wide.neat_config
    assert wide.neat_config.replace("= 23", "= 19") == record.neat_config
    plain, full = record.network.compile(), wide.network.compile()
    rng = np.random.default_rng(2)
    for _ in range(300):
        values = list(rng.normal(size=n))
        assert full.activate(values + list(rng.uniform(-1, 1, 4))) == plain.activate(values)
    loaded = load_genome_file(save_genome_file(wide, tmp_path / "wide.json"))
    assert loaded.network == wide.network and loaded.encoder == "blobs_edges_motion"
    # On the field too: the same trial, move for move.
    job = {path: EvaluationJob.of(str(path), str(DEFENDER), None, 120, 4, 3)
           for path in (SHIPPED, tmp_path / "wide.json")}
    index, condition = next((k, c) for k, c in enumerate(WALL_CONDITIONS) if c.defender)
    traces = [held_out_trial(job[path], index, condition, 0)[0] for path in job]
    assert np.array_equal(traces[0].poses, traces[1].poses)
    assert traces[0].outputs["player"].tolist() == traces[1].outputs["player"].tolist()
    with pytest.raises(ValueError, match="does not extend 'blobs_edges'"):
        reencoded(record, "paper7")
    with pytest.raises(ValueError, match="does not extend"):
        reencoded(record, "blobs_edges")
    with pytest.raises(ValueError, match="unknown encoder"):
        reencoded(record, "fancy")
    with pytest.raises(ValueError, match="recurrent"):
        reencoded(dataclasses.replace(record, network=dataclasses.replace(
            record.network, recurrent=True)), "blobs_edges_motion")
    # Either configparser spelling of the INI's setting; one that disagrees is refused.
    colon = dataclasses.replace(record, neat_config=record.neat_config.replace(
        "num_inputs              = 19", "NUM_INPUTS: 19"))
    assert "NUM_INPUTS: 23" in reencoded(colon, "blobs_edges_motion").neat_config
    for text in ("num_inputs = 7", ""):
        other = dataclasses.replace(record, neat_config=record.neat_config.replace(
            "num_inputs              = 19", text))
        with pytest.raises(ValueError, match="num_inputs is"):
            reencoded(other, "blobs_edges_motion")


def test_motion_inputs_never_carry_over_from_one_trial_to_the_next(tmp_path):
    """Trials A, B, A with a player that weighs its motion inputs, played by one cached
    controller (as evaluate's workers do): both A trials are the same, move for move."""
    wide = reencoded(load_genome_file(SHIPPED), "blobs_edges_motion")
    keys = parameters(wide.network)
    motion = [k for k in keys if k[1] is not None and wide.network.nodes[
        [n.node for n in wide.network.nodes].index(k[0])].links[k[1]][0] < -19]
    path = save_genome_file(stepped(wide, dict.fromkeys(motion, 2.0)), tmp_path / "m.json")
    job = EvaluationJob.of(str(path), str(DEFENDER), None, 80, 4, 3)
    index, condition = next((k, c) for k, c in enumerate(WALL_CONDITIONS) if c.defender)
    first, other, again = (held_out_trial(job, index, condition, t)[0] for t in (0, 1, 0))
    assert np.array_equal(first.poses, again.poses)
    assert first.outputs["player"].tolist() == again.outputs["player"].tolist()
    assert not np.array_equal(first.poses, other.poses)
    plain = held_out_trial(EvaluationJob.of(str(SHIPPED), str(DEFENDER), None, 80, 4, 3),
                           index, condition, 0)[0]
    assert first.outputs["player"].tolist() != plain.outputs["player"].tolist()


def test_a_reencoded_search_starts_from_the_reencoded_copy(tmp_path):
    settings = RefineSettings(targets=TARGETS, candidates=2, seed=10,
                              encoder="blobs_edges_motion", hidden=1)
    refiner = Refiner(SHIPPED, tmp_path / "r", settings, fake_judge([]))
    refiner.prepare(resume=False)
    start = load_genome_file(tmp_path / "r" / "start.json")
    assert start.encoder == "blobs_edges_motion"
    assert start.network == widened(reencoded(load_genome_file(SHIPPED), "blobs_edges_motion"),
                                    1, np.random.default_rng([10])).network
    assert refiner.run(1) and settings.to_json()["encoder"] == "blobs_edges_motion"
    assert "encoder" not in dataclasses.replace(settings, encoder="").to_json()
    bad = dataclasses.replace(settings, encoder="paper7")
    with pytest.raises(NeatsoccerError, match="does not extend"):
        Refiner(SHIPPED, tmp_path / "bad", bad, fake_judge([])).prepare(resume=False)
    assert not (tmp_path / "bad").exists()


def recording_judge(moved, start):
    """fake_judge, first noting which weights and biases each candidate file moves from
    ``start`` (a genome file), while the files are still there."""
    judge = fake_judge([])

    def record(paths, seed, trials):
        before = weights_of(load_genome_file(start))[0]
        for path in paths:
            if "candidates" in Path(path).parts:
                after = weights_of(load_genome_file(path))[0]
                moved.append({k for k, v in after.items() if v != before[k]})
        return judge(paths, seed, trials)

    return record


def test_added_parameters_are_the_new_links_and_nodes():
    record = load_genome_file(SHIPPED)
    wide = reencoded(record, "blobs_edges_motion")
    assert added_parameters(record.network, wide.network) == {
        (node.node, k) for node in wide.network.nodes
        for k, (source, _) in enumerate(node.links) if source < -19}
    assert len(added_parameters(record.network, wide.network)) == 4 * len(
        record.network.outputs)
    grown = widened(record, 2, np.random.default_rng(1))
    new = {n.node for n in grown.network.nodes} - {n.node for n in record.network.nodes}
    assert added_parameters(record.network, grown.network) == {
        (node.node, None) for node in grown.network.nodes if node.node in new} | {
        (node.node, k) for node in grown.network.nodes
        for k, (source, _) in enumerate(node.links) if node.node in new or source in new}
    assert added_parameters(record.network, record.network) == set()


def test_added_steps_move_only_what_the_start_copy_added(tmp_path):
    origin = tmp_path / "player.json"
    origin.write_bytes(SHIPPED.read_bytes())
    settings = RefineSettings(targets=TARGETS, candidates=3, seed=10,
                              encoder="blobs_edges_motion", steps="added")
    folder = tmp_path / "r"
    moved: list[set] = []
    refiner = Refiner(origin, folder, settings, recording_judge(moved, folder / "start.json"))
    refiner.prepare(resume=False)
    refiner.run(1)
    # The original file changes (or goes): a resumed search still moves what the start added
    # to the genome as it was, kept in the folder.
    origin.write_bytes((ROOT / "genomes" / "phase2_wall_soup-player.json").read_bytes())
    again = Refiner(origin, folder, settings, recording_judge(moved, folder / "start.json"))
    again.prepare(resume=True)
    again.run(2)
    assert len(moved) == 6 and all(moved)
    assert all(k[0] == "w" and k[1] < -19 for step in moved for k in step)
    assert settings.to_json()["steps"] == "added"
    assert "steps" not in dataclasses.replace(settings, steps="all").to_json()
    for bad in ({"steps": "some"}, {"steps": "added", "encoder": ""},
                {"steps": "added", "method": "es", "rule": "paired_test", "fraction": 1.0}):
        with pytest.raises(ValueError, match="steps"):
            dataclasses.replace(settings, **bad)
    # A start copy that adds nothing (the soup has every input-to-output link): one error,
    # nothing written.
    full = RefineSettings(targets=TARGETS, candidates=2, seed=10, connect=True, steps="added")
    with pytest.raises(NeatsoccerError, match="adds nothing"):
        Refiner(origin, tmp_path / "none", full, fake_judge([])).prepare(resume=False)
    assert not (tmp_path / "none").exists()


def test_a_search_of_some_nodes_moves_only_their_parameters(tmp_path):
    settings = RefineSettings(targets=TARGETS, candidates=3, seed=10, fraction=1.0, nodes=(2,))
    folder = tmp_path / "r"
    moved: list[set] = []
    refiner = Refiner(SHIPPED, folder, settings, recording_judge(moved, folder / "start.json"))
    refiner.prepare(resume=False)
    refiner.run(1)
    again = Refiner(SHIPPED, folder, settings, recording_judge(moved, folder / "start.json"))
    again.prepare(resume=True)  # the log's nodes (a JSON list) are these settings' nodes
    again.run(2)
    touched = {k for step in moved for k in step}
    # Every one of node 2's parameters moves at fraction 1, and nothing else.
    node = next(n for n in load_genome_file(SHIPPED).network.nodes if n.node == 2)
    assert len(moved) == 6 and touched == {("b", 2), *(("w", s, 2) for s, _ in node.links)}
    assert RefineSettings(targets=TARGETS, nodes=(3, 2, 3)).nodes == (2, 3)
    assert settings.to_json()["nodes"] == [2] and "nodes" not in dataclasses.replace(
        settings, nodes=()).to_json()
    with pytest.raises(ValueError, match="nodes"):
        RefineSettings(targets=TARGETS, nodes=(2,), method="es", rule="paired_test",
                       fraction=1.0)
    for nodes in ((7,), (-1,)):  # no such node; an input has no parameters
        bad = dataclasses.replace(settings, nodes=nodes)
        with pytest.raises(NeatsoccerError, match="nodes"):
            Refiner(SHIPPED, tmp_path / "bad", bad, fake_judge([])).prepare(resume=False)
    assert not (tmp_path / "bad").exists()


def test_a_widened_search_starts_from_the_widened_copy(tmp_path):
    settings = RefineSettings(targets=TARGETS, candidates=2, seed=10, hidden=2)
    refiner = Refiner(SHIPPED, tmp_path / "r", settings, fake_judge([]))
    refiner.prepare(resume=False)
    start = load_genome_file(tmp_path / "r" / "start.json")
    assert start.network == widened(load_genome_file(SHIPPED), 2,
                                    np.random.default_rng([10])).network
    assert refiner.run(2) and settings.to_json()["hidden"] == 2
    assert "hidden" not in dataclasses.replace(settings, hidden=0).to_json()
    with pytest.raises(ValueError, match="hidden"):
        RefineSettings(targets=TARGETS, hidden=-1)


def test_a_connected_search_starts_from_the_connected_copy(tmp_path):
    plain = RefineSettings(targets=TARGETS, candidates=2, seed=10)
    assert "connect" not in plain.to_json()  # the logs of searches before the option resume
    settings = dataclasses.replace(plain, connect=True)
    refiner = Refiner(SHIPPED, tmp_path / "r", settings, fake_judge([]))
    refiner.prepare(resume=False)
    refiner.run(2)
    start = load_genome_file(tmp_path / "r" / "start.json")
    assert start.network == connected(load_genome_file(SHIPPED)).network
    header = json.loads((tmp_path / "r" / "refine.jsonl").read_text().splitlines()[0])
    assert header["settings"]["connect"] is True
    with pytest.raises(NeatsoccerError, match="resume it with those"):
        Refiner(SHIPPED, tmp_path / "r", plain, fake_judge([])).prepare(resume=True)


def test_shortfall_and_objective():
    assert shortfall({"a": 0.95, "b": 0.85}, TARGETS) == 0.0
    assert shortfall({"a": 0.8, "b": 0.85}, TARGETS) == pytest.approx(0.1)
    assert shortfall({"a": 0.8, "b": 0.7}, TARGETS) == pytest.approx(0.2)
    # Shortfall first: meeting more of the targets beats a higher mean.
    assert objective({"a": 0.9, "b": 0.8}, TARGETS) > objective({"a": 1.0, "b": 0.75}, TARGETS)
    # Once every target is met, the mean decides.
    assert objective({"a": 0.95, "b": 0.85}, TARGETS) > objective({"a": 0.9, "b": 0.8}, TARGETS)


def test_settings_refuse_the_report_and_validation_seeds():
    for seed in (0, 1):
        with pytest.raises(ValueError, match="seed"):
            RefineSettings(targets=TARGETS, seed=seed)
    with pytest.raises(ValueError):
        RefineSettings(targets=TARGETS, candidates=0)
    with pytest.raises(ValueError):
        RefineSettings(targets={})
    for bad in ({"rule": "best"}, {"z": -1.0}, {"safe_weight": 2.0}, {"trials": 0},
                {"confirm_trials": -1}, {"method": "cma"}, {"ticks": 0},
                {"method": "es", "rule": "paired_test"},  # fraction 0.25
                {"method": "es", "fraction": 1.0},  # rule shortfall
                {"method": "es", "rule": "paired_test", "fraction": 1.0, "es_step": 0.0}):
        with pytest.raises(ValueError):
            RefineSettings(targets=TARGETS, **bad)
    # The default method is logged as the settings were before it was there.
    assert {"method", "es_step", "connect", "ticks"}.isdisjoint(
        RefineSettings(targets=TARGETS).to_json())
    assert RefineSettings(targets=TARGETS, ticks=150).to_json()["ticks"] == 150
    es = RefineSettings(targets=TARGETS, method="es", rule="paired_test", fraction=1.0)
    assert es.to_json()["method"] == "es" and es.to_json()["es_step"] == 1.0


def fake_judge(calls):
    """Outcomes whose rate rises with the first output node's bias (toward a 0.9 / 0.8 player
    at bias +1.0): scenario i of a batch is scored when the batch's i-th uniform draw is below
    the rate, so every player meets the same scenarios. Calls are recorded."""

    def judge(paths, seed, trials):
        calls.append(([Path(p).name for p in paths], seed, trials))
        played = []
        for path in paths:
            bias = load_genome_file(path).network.nodes[0].bias
            rate = max(0.0, min(1.0, 0.5 + 0.2 * bias))
            draws = np.random.default_rng(seed).random((2, trials))
            played.append({"a": list(draws[0] < rate), "b": list(draws[1] < rate - 0.1)})
        return played

    return judge


def assert_kept_biases_rise(folder, rows):
    """A kept copy is better: the fake judge's rate rises with the first node's bias."""
    biases = [load_genome_file(folder / row["kept"]).network.nodes[0].bias
              for row in rows if row["kept"]]
    start = load_genome_file(SHIPPED).network.nodes[0].bias
    assert biases[0] > start and biases == sorted(biases)


def test_rounds_keep_only_a_copy_that_wins_twice(tmp_path):
    settings = RefineSettings(targets=TARGETS, candidates=3, sigma=0.3, fraction=1.0, seed=10)
    calls = []
    refiner = Refiner(SHIPPED, tmp_path / "r", settings, fake_judge(calls))
    refiner.prepare(resume=False)
    rows = refiner.run(6)
    assert [row["round"] for row in rows] == list(range(6))
    kept = [row for row in rows if row["kept"]]
    assert kept, "the fake judge rewards a higher bias; some copy should win twice"
    for row in rows:
        assert row["screen_seed"] == 10 + 2 * row["round"]
        if row["kept"]:
            assert objective(row["confirm_best"], TARGETS) > objective(
                row["confirm_incumbent"], TARGETS)
            assert objective(row["best_rates"], TARGETS) > objective(row["incumbent"], TARGETS)
        elif "confirm_seed" in row:
            assert objective(row["confirm_best"], TARGETS) <= objective(
                row["confirm_incumbent"], TARGETS)
    # Screens play the incumbent and every copy; confirmations the incumbent and the best.
    screens = [c for c in calls if c[1] % 2 == 0]
    assert len(screens) == 6 and all(len(names) == 4 for names, _, _ in screens)
    assert all(len(names) == 2 for names, seed, _ in calls if seed % 2)
    # The incumbent is the last kept copy; the start is kept beside it.
    folder = tmp_path / "r"
    assert load_genome_file(folder / "incumbent.json").network == load_genome_file(
        folder / kept[-1]["kept"]).network
    assert load_genome_file(folder / "start.json").network == load_genome_file(SHIPPED).network
    assert load_genome_file(folder / "incumbent.json").provenance["refined_from"] == str(SHIPPED)
    assert list((folder / "candidates").iterdir()) == []
    log = [json.loads(line) for line in (folder / "refine.jsonl").read_text().splitlines()]
    assert log[0]["settings"] == settings.to_json() and log[1:] == rows


@pytest.mark.parametrize("settings", [
    RefineSettings(targets=TARGETS, candidates=3, sigma=0.3, fraction=1.0, seed=10),
    ES,
    dataclasses.replace(ES, z=1e9),  # one tenure: its pooled steps span the resume
], ids=["mutants", "es", "es-one-tenure"])
def test_a_resumed_search_gives_what_one_run_gives(tmp_path, settings):
    whole = Refiner(SHIPPED, tmp_path / "whole", settings, fake_judge([]))
    whole.prepare(resume=False)
    whole.run(6)
    part = Refiner(SHIPPED, tmp_path / "part", settings, fake_judge([]))
    part.prepare(resume=False)
    part.run(3)
    again = Refiner(SHIPPED, tmp_path / "part", settings, fake_judge([]))
    again.prepare(resume=True)
    assert len(again.rows) == 3
    again.run(6)
    assert again.rows == whole.rows
    assert load_genome_file(tmp_path / "part" / "incumbent.json").network == \
        load_genome_file(tmp_path / "whole" / "incumbent.json").network


def test_a_started_folder_needs_resume_and_the_same_settings(tmp_path):
    settings = RefineSettings(targets=TARGETS, candidates=2, seed=10)
    Refiner(SHIPPED, tmp_path, settings, fake_judge([])).prepare(resume=False)
    with pytest.raises(NeatsoccerError, match="already"):
        Refiner(SHIPPED, tmp_path, settings, fake_judge([])).prepare(resume=False)
    other = dataclasses.replace(settings, sigma=0.5)
    with pytest.raises(NeatsoccerError, match="resume it with those"):
        Refiner(SHIPPED, tmp_path, other, fake_judge([])).prepare(resume=True)
    with pytest.raises(NeatsoccerError, match="no refinement"):
        Refiner(SHIPPED, tmp_path / "empty", settings, fake_judge([])).prepare(resume=True)


def test_paired_outcomes_are_evaluates_own():
    """Every player plays evaluate's scenarios of the seed: the outcomes are scored_by_trial's,
    trial by trial."""
    conditions = WALL_CONDITIONS[:2]
    players = [str(SHIPPED), "chase"]
    found = scored_on_same_scenarios(players, conditions, 3, seed=7)
    for player, outcomes in zip(players, found, strict=True):
        scored = scored_by_trial(player, conditions, 3, seed=7)
        assert outcomes == {c.label: scored[i] for i, c in enumerate(conditions)}


def test_weights_and_the_paired_gain():
    assert weights({"a": 0.95, "b": 0.7}, TARGETS, 0.25) == {"a": 0.25, "b": 1.0}
    assert weights({"a": 0.91, "b": 0.85}, TARGETS, 0.25) == {"a": 1.0, "b": 0.25}
    incumbent = {"a": [True, False, False, True], "b": [False, False, True, True]}
    candidate = {"a": [True, True, False, True], "b": [False, False, True, False]}
    gain, error = paired_gain(candidate, incumbent, {"a": 1.0, "b": 0.5})
    assert gain == pytest.approx(0.25 - 0.5 * 0.25)
    # var of d_a = (0, 1, 0, 0) is 0.25, of d_b = (0, 0, 0, -1) 0.25; n = 4 each.
    assert error == pytest.approx(math.sqrt(0.25 / 4 + 0.25 * 0.25 / 4))
    assert paired_gain(incumbent, incumbent, {"a": 1.0, "b": 1.0}) == (0.0, 0.0)
    with pytest.raises(ValueError, match="different scenarios"):
        paired_gain({"a": [True]}, {"a": [True, False]}, {"a": 1.0})


def test_the_paired_test_keeps_only_a_significant_gain(tmp_path):
    settings = RefineSettings(targets=TARGETS, candidates=3, sigma=0.3, fraction=1.0, seed=10,
                              trials=40, confirm_trials=200, rule="paired_test", z=1.5)
    calls = []
    refiner = Refiner(SHIPPED, tmp_path / "r", settings, fake_judge(calls))
    refiner.prepare(resume=False)
    rows = refiner.run(8)
    assert any(row["kept"] for row in rows)
    for row in rows:
        assert len(row["gains"]) == 3 and row["best"] == row["gains"].index(max(row["gains"]))
        if "confirm_gain" in row:
            assert max(row["gains"]) > 0
            assert bool(row["kept"]) == (row["confirm_gain"] > 1.5 * row["confirm_se"] > 0)
        else:
            assert max(row["gains"]) <= 0 and not row["kept"]
    assert {trials for _, seed, trials in calls if seed % 2} == {200}
    assert {trials for _, seed, trials in calls if seed % 2 == 0} == {40}
    assert_kept_biases_rise(tmp_path / "r", rows)


def test_es_rounds_step_along_the_pairs_and_keep_only_a_significant_gain(tmp_path):
    calls = []
    refiner = Refiner(SHIPPED, tmp_path / "r", ES, fake_judge(calls))
    refiner.prepare(resume=False)
    rows = refiner.run(8)
    assert any(row["kept"] for row in rows)
    for row in rows:
        gains = row["gains"]
        assert len(gains) == 8 and row["differences"] == [
            plus - minus for plus, minus in zip(gains[:4], gains[4:], strict=True)]
        if "confirm_gain" in row:
            assert row["step_norm"] > 0
            assert bool(row["kept"]) == (row["confirm_gain"] > 1.5 * row["confirm_se"] > 0)
        else:
            assert not any(row["differences"]) and not row["kept"]
    # Screens play the incumbent and both copies of every pair; confirmations two players.
    assert {len(names) for names, seed, _ in calls if seed % 2 == 0} == {9}
    assert {(len(names), trials) for names, seed, trials in calls if seed % 2} == {(2, 200)}
    assert_kept_biases_rise(tmp_path / "r", rows)
    assert list((tmp_path / "r" / "candidates").iterdir()) == []


def test_an_es_step_pools_the_estimates_of_the_incumbents_tenure(tmp_path):
    never = dataclasses.replace(ES, z=1e9)  # nothing is kept: one tenure throughout
    refiner = Refiner(SHIPPED, tmp_path / "r", never, fake_judge([]))
    refiner.prepare(resume=False)
    rows = refiner.run(4)
    assert [row["pooled_rounds"] for row in rows] == [1, 2, 3, 4]
    count = len(parameters(load_genome_file(SHIPPED).network))
    estimates = [es_estimate(row["differences"], np.random.default_rng([10, row["round"]])
                         .standard_normal((4, count)), 1.0) for row in rows]
    for k, row in enumerate(rows):
        pooled = np.mean(estimates[:k + 1], axis=0)
        assert row["step_norm"] == pytest.approx(0.3 * float(np.linalg.norm(pooled)))
    # Noise averages out: the pooled step is shorter than a single round's.
    assert rows[-1]["step_norm"] < rows[0]["step_norm"]
    # A kept copy starts a new tenure (the fake judge rewards a higher bias).
    kept = Refiner(SHIPPED, tmp_path / "k", ES, fake_judge([]))
    kept.prepare(resume=False)
    assert [row["pooled_rounds"] for row in kept.run(2)] == [1, 1]


def decay_defender(folder):
    """The shipped defender's file, as if evolved with perceptual decay."""
    record = load_genome_file(ROOT / "genomes" / "phase2-seed1-defender.json")
    return str(save_genome_file(dataclasses.replace(record, camera=CameraSpec(decay_ticks=2)),
                                folder / "decay-defender.json"))


def test_the_command_refuses_bad_arguments_with_exit_2(monkeypatch, capsys, tmp_path):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import refine

    for argv, expected in (
            ([str(tmp_path / "nope.json")], "nope.json"),
            ([str(SHIPPED), "--seed", "1"], "seed"),
            ([str(SHIPPED), "--defender", "nobody"], "nobody"),
            ([str(SHIPPED), "--defender", decay_defender(tmp_path)], "decay-defender.json: camera"),
            ([str(SHIPPED), "--trials", "0"], "--trials"),
            ([str(SHIPPED), "--ticks", "0"], "ticks"),
            ([str(SHIPPED), "--method", "es", "--rule", "shortfall"], "paired_test"),
            ([str(SHIPPED), "--method", "es", "--rule", "paired_test", "--es-step", "-1"],
             "es_step")):
        monkeypatch.setattr(sys, "argv", ["refine.py", *argv, "--out", str(tmp_path / "o"),
                                          "--workers", "1"])
        with pytest.raises(SystemExit) as stop:
            refine.main()
        assert stop.value.code == 2
        error = capsys.readouterr().err.strip().splitlines()
        assert expected in error[-1]
    assert not (tmp_path / "o").exists()


def test_the_command_searches_on_trials_of_ticks_ticks(monkeypatch, capsys, tmp_path):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import refine

    def first_round(ticks, folder):
        monkeypatch.setattr(sys, "argv", [
            "refine.py", str(SHIPPED), "--out", str(tmp_path / folder), "--rounds", "1",
            "--candidates", "1", "--trials", "3", "--seed", "40", "--wall-goals",
            "--workers", "1", "--ticks", str(ticks)])
        refine.main()
        row = json.loads(capsys.readouterr().out.splitlines()[0])
        return row["incumbent"], read_log(tmp_path / folder)[0]["settings"].get("ticks")

    scored, logged = first_round(250, "full")
    assert logged is None and max(scored.values()) > 0  # these scenarios hold goals...
    scored, logged = first_round(5, "short")
    assert logged == 5 and set(scored.values()) == {0.0}  # ...none of them within 0.5 s


@pytest.mark.parametrize("chosen, labels", [
    (["alone"], ["static goalie", "track goalie", "active goalie"]),
    (["defender"], ["active goalie + defender"]),
    (["defender", "track"], ["track goalie", "active goalie + defender"])])
def test_the_command_searches_and_picks_on_the_chosen_conditions(monkeypatch, capsys, tmp_path,
                                                                  chosen, labels):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import refine

    common = ["--trials", "2", "--wall-goals", "--workers", "1", "--conditions", *chosen]
    monkeypatch.setattr(sys, "argv", ["refine.py", str(SHIPPED), "--out", str(tmp_path / "r"),
                                      "--rounds", "1", "--candidates", "1", "--seed", "40",
                                      *common])
    refine.main()
    row = json.loads(capsys.readouterr().out.splitlines()[0])
    assert list(row["incumbent"]) == labels
    assert list(read_log(tmp_path / "r")[0]["settings"]["targets"]) == labels
    monkeypatch.setattr(sys, "argv", ["refine.py", str(SHIPPED), "--out", str(tmp_path / "r"),
                                      "--pick", *common])
    refine.main()
    assert list(json.loads(capsys.readouterr().out.splitlines()[0])["rates"]) == labels


def test_best_of_takes_the_best_objective_and_the_later_on_ties():
    rates = [{"a": 0.9, "b": 0.7}, {"a": 0.95, "b": 0.85}, {"a": 0.91, "b": 0.85},
             {"a": 0.95, "b": 0.85}]
    assert best_of(rates, TARGETS) == 3
    assert best_of(rates[:3], TARGETS) == 1
    assert best_of(rates[:1], TARGETS) == 0


def test_the_command_picks_among_the_kept_copies(monkeypatch, capsys, tmp_path):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import refine

    folder = tmp_path / "r"
    settings = RefineSettings(targets=TARGETS, candidates=2, sigma=0.3, fraction=1.0, seed=10)
    searched = Refiner(SHIPPED, folder, settings, fake_judge([]))
    searched.prepare(resume=False)
    kept = [row["kept"] for row in searched.run(4) if row["kept"]]
    monkeypatch.setattr(sys, "argv", ["refine.py", str(SHIPPED), "--out", str(folder), "--pick",
                                      "--trials", "1", "--wall-goals", "--workers", "1"])
    refine.main()
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [Path(line["genome"]).name for line in lines[:-1]] == ["start.json", *kept]
    summary = lines[-1]
    assert summary["judged"] == len(kept) + 1 and summary["seed"] == 1
    assert (folder / "pick.json").read_bytes() == Path(summary["pick"]["genome"]).read_bytes()
    monkeypatch.setattr(sys, "argv", ["refine.py", "unused", "--out", str(folder), "--summary"])
    refine.main()
    listed = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert listed == json.loads(json.dumps(tenures(searched.rows)))
    assert [t["genome"] for t in listed] == ["start.json", *kept]


def test_tenures_follow_the_incumbents():
    rows = [{"round": 0, "incumbent": {"a": 0.5}, "kept": None},
            {"round": 1, "incumbent": {"a": 0.7}, "kept": "accepted-round0001.json"},
            {"round": 2, "incumbent": {"a": 0.8}, "kept": None},
            {"round": 3, "incumbent": {"a": 0.9}, "kept": None}]
    assert tenures(rows) == [
        {"genome": "start.json", "rounds": [0, 1], "rates": {"a": pytest.approx(0.6)}},
        {"genome": "accepted-round0001.json", "rounds": [2, 3],
         "rates": {"a": pytest.approx(0.85)}}]
    kept_last = [*rows[:2]]
    assert tenures(kept_last)[-1] == {"genome": "accepted-round0001.json", "rounds": [],
                                      "rates": {}}


def test_a_soup_averages_the_connected_players_in_any_order():
    record = load_genome_file(SHIPPED)
    a = perturb(record, np.random.default_rng(1), sigma=0.3, fraction=0.5)
    b = perturb(record, np.random.default_rng(2), sigma=0.3, fraction=0.5)
    c = connected(perturb(record, np.random.default_rng(3), sigma=0.3, fraction=0.5))
    # One player, or the same player twice, is its connected self.
    assert soup([record]).network == connected(record).network
    assert soup([a, a]).network == connected(a).network
    # Two players: link by link and bias by bias, the midpoint.
    mixed = soup([a, b])
    for node, left, right in zip(mixed.network.nodes, connected(a).network.nodes,
                                 connected(b).network.nodes, strict=True):
        assert node.bias == (left.bias + right.bias) / 2
        assert node.links == tuple((s, (x + y) / 2) for (s, x), (_, y) in
                                   zip(left.links, right.links, strict=True))
    # The order of the players does not matter; the genes follow the network.
    assert soup([a, b, c]).network == soup([c, a, b]).network
    network, genes = links_of(soup([a, b, c]))
    assert genes == network
    made = soup([dataclasses.replace(a, source="a.json"), b])
    assert made.provenance["soup_of"] == ["a.json", "genome 2"] and made.fitness == {}
    refined = dataclasses.replace(a, provenance={"experiment": "x", "refined_from": "s.json",
                                                 "refine_round": 3})
    assert soup([refined, b]).provenance == {"experiment": "x", "soup_of": ["genome 1",
                                                                            "genome 2"]}


def test_a_soup_refuses_players_of_other_networks():
    record = dataclasses.replace(load_genome_file(SHIPPED), source="first.json")
    other = dataclasses.replace(record, encoder="blobs", source="other.json")
    with pytest.raises(ValueError, match="other.json: not the same network as first.json"):
        soup([record, other])
    seen = dataclasses.replace(record, camera=CameraSpec(decay_ticks=2), source="other.json")
    with pytest.raises(ValueError, match="other.json: not the same network"):
        soup([record, seen])
    assert soup([seen, seen]).camera == CameraSpec(decay_ticks=2)
    with pytest.raises(ValueError, match="at least one"):
        soup([])


def assert_refused(monkeypatch, capsys, command, argv, expected):
    """``command.main()`` with ``argv`` exits with status 2, its last line on stderr naming
    ``expected``."""
    monkeypatch.setattr(sys, "argv", argv)
    with pytest.raises(SystemExit) as stop:
        command.main()
    assert stop.value.code == 2
    error = capsys.readouterr().err.strip().splitlines()
    assert len(error) >= 1 and expected in error[-1]


def test_the_soup_command_writes_judges_and_refuses_bad_input(monkeypatch, capsys, tmp_path):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import soup as command

    copy = tmp_path / "copy.json"
    save_genome_file(perturb(load_genome_file(SHIPPED), np.random.default_rng(4), 0.3, 0.5),
                     copy)
    out = tmp_path / "soups" / "soup.json"
    monkeypatch.setattr(sys, "argv", ["soup.py", str(SHIPPED), str(copy), "--out", str(out),
                                      "--judge", "--against", str(SHIPPED), "--trials", "2",
                                      "--wall-goals", "--workers", "1"])
    command.main()
    lines = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert load_genome_file(out).network == soup(
        [load_genome_file(SHIPPED), load_genome_file(copy)]).network
    assert [line.get("genome") for line in lines[1:3]] == [str(out), str(SHIPPED)]
    paired = lines[3]["paired"]
    assert lines[3]["soup_against"] == str(SHIPPED) and set(paired) == set(lines[1]["rates"])
    assert all(p["trials"] == 2 for p in paired.values())
    assert lines[-1]["judged"] == 2 and lines[-1]["seed"] == 1
    before = out.read_bytes()
    for argv, expected in (
            ([str(tmp_path / "nope.json"), "--out", str(tmp_path / "s.json")], "nope.json"),
            ([str(SHIPPED), "--out", str(SHIPPED)], "--out"),
            ([str(SHIPPED), "--out", str(out), "--judge", "--defender", "nobody"], "nobody"),
            ([str(SHIPPED), "--out", str(tmp_path / "s.json"), "--trials", "0"], "--trials")):
        assert_refused(monkeypatch, capsys, command, ["soup.py", *argv], expected)
    assert out.read_bytes() == before and not (tmp_path / "s.json").exists()


def test_a_switch_plays_before_until_it_sees_the_defender_then_after():
    from neatsoccer.sim.trial import observation
    from neatsoccer.vision.blobs import Blobs
    from neatsoccer.vision.spec import DEFAULT_COLOURS
    from neatsoccer.world.scenario import draw_scenario
    from neatsoccer.world.world import World

    before, after = load_genome_file(REFINED), load_genome_file(EARLY)
    made = switched(before, after)
    assert made.encoder == "blobs_edges_met" and len(made.network.inputs) == 39
    assert made.provenance["switch_of"] == [str(REFINED), str(EARLY)] and made.fitness == {}
    # The shipped switch is what the command makes of the two.
    assert load_genome_file(ROOT / "genomes" / "phase2_wall_switch-player.json").network == \
        made.network
    spec = load_world("phase2_wall_v1")
    players = [record.controller(spec, "player") for record in (made, before, after)]
    rng = np.random.default_rng(5)
    view = World(spec, draw_scenario(spec, rng)).view()
    grey = DEFAULT_COLOURS.index("grey")
    for tick in range(40):
        rows = np.zeros((len(DEFAULT_COLOURS), 6))
        rows[:, 0] = rng.random(len(rows)) < 0.7
        rows[:, 1:3] = rng.uniform(-1, 1, (len(rows), 2)) * rows[:, :1]
        rows[:, 3:6] = rng.uniform(0, 0.3, (len(rows), 3)) * rows[:, :1]
        rows[grey] = rows[grey] * (tick >= 20)  # the defender first seen at tick 20
        obs = dataclasses.replace(observation(view, "player", Blobs(DEFAULT_COLOURS, rows)),
                                  tick=tick)
        switch, first, second = (player.act(obs) for player in players)
        outputs = [player.last_outputs for player in players]
        if tick < 20:
            assert switch == first and outputs[0] == outputs[1]
        else:
            assert outputs[0] == pytest.approx(outputs[2], abs=1e-12)
    assert players[0].encoder.met


def test_a_switch_without_a_defender_is_its_first_player_to_the_bit(tmp_path):
    path = save_genome_file(switched(load_genome_file(REFINED), load_genome_file(EARLY)),
                            tmp_path / "switch.json")
    for index, condition in enumerate(WALL_CONDITIONS[:3]):  # the goalies alone
        jobs = [EvaluationJob.of(str(p), str(DEFENDER), None, 120, 4, 3) for p in (path, REFINED)]
        for trial in range(2):
            made, plain = (held_out_trial(job, index, condition, trial)[0] for job in jobs)
            assert np.array_equal(made.poses, plain.poses)
            assert made.outputs["player"].tolist() == plain.outputs["player"].tolist()


def test_a_switch_refuses_players_it_cannot_join():
    before = dataclasses.replace(load_genome_file(REFINED), source="before.json")
    after = dataclasses.replace(load_genome_file(EARLY), source="after.json")
    hidden = dataclasses.replace(widened(after, 1, np.random.default_rng(0)), source="h.json")
    with pytest.raises(ValueError, match="h.json: a switch needs a feed-forward network"):
        switched(before, hidden)
    blobs = dataclasses.replace(after, encoder="blobs")
    with pytest.raises(ValueError, match="after.json: reads 'blobs'"):
        switched(before, blobs)
    nodes = after.network.nodes
    other = dataclasses.replace(after, network=dataclasses.replace(after.network, nodes=(
        dataclasses.replace(nodes[0], response=2.0), *nodes[1:])))
    with pytest.raises(ValueError, match="after.json: not the same kind of network"):
        switched(before, other)


def test_the_switch_command_writes_and_refuses_bad_input(monkeypatch, capsys, tmp_path):
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import switch as command

    out = tmp_path / "made" / "switch.json"
    monkeypatch.setattr(sys, "argv", ["switch.py", str(REFINED), str(EARLY), "--out", str(out)])
    command.main()
    assert json.loads(capsys.readouterr().out)["out"] == str(out)
    assert load_genome_file(out).network == switched(load_genome_file(REFINED),
                                                     load_genome_file(EARLY)).network
    before = out.read_bytes()
    hidden = save_genome_file(widened(load_genome_file(EARLY), 1, np.random.default_rng(0)),
                              tmp_path / "hidden.json")
    for argv, expected in (
            ([str(tmp_path / "nope.json"), str(EARLY), "--out", str(tmp_path / "s.json")],
             "nope.json"),
            ([str(REFINED), str(EARLY), "--out", str(EARLY)], "--out"),
            ([str(REFINED), str(hidden), "--out", str(tmp_path / "s.json")], "hidden nodes")):
        assert_refused(monkeypatch, capsys, command, ["switch.py", *argv], expected)
    assert out.read_bytes() == before and not (tmp_path / "s.json").exists()
