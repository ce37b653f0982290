"""plot writes PNGs from a tiny run; show draws every node and connection."""

import cv2
import pytest

from neatsoccer.cli import main
from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.errors import NeatsoccerError
from neatsoccer.report.network_diagram import draw_network


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory, experiment_writer):
    folder = tmp_path_factory.mktemp("report")
    experiment = experiment_writer(folder / "exp", generations=2, ticks=15)
    run_dir = folder / "run"
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet"]) == 0
    return run_dir


def decodes(path):
    image = cv2.imread(str(path))
    return image is not None and image.shape[0] > 50 and image.shape[1] > 50


def test_plot_writes_pngs(tiny_run, capsys):
    assert main(["plot", str(tiny_run), "--tournament", "--trials", "1"]) == 0
    names = {"fitness.png", "species.png", "terms-player.png", "terms-defender.png",
             "tournament.png"}
    assert {p.name for p in (tiny_run / "plots").iterdir()} == names
    assert all(decodes(tiny_run / "plots" / name) for name in names)


def test_show_draws_every_node_and_connection(tiny_run, tmp_path, neat_config, grown_genomes):
    import dataclasses

    from neatsoccer.control.network import NetworkSpec

    record = load_genome_file(tiny_run / "champions" / "player.json")
    config = neat_config()
    genome = grown_genomes(config, 1, 40, seed=11)[0]
    grown = dataclasses.replace(record, network=NetworkSpec.from_genome(genome,
                                                                        config.genome_config))
    assert grown.network.hidden  # the drawing covers hidden nodes
    diagram = draw_network(grown, tmp_path / "net.png", engine="matplotlib")
    network = grown.network
    assert diagram.inputs == len(network.inputs) == 7 and diagram.outputs == 3
    assert diagram.hidden == len(network.hidden)
    assert diagram.edges == sum(len(n.links) for n in network.nodes)
    assert decodes(tmp_path / "net.png")
    svg = draw_network(grown, tmp_path / "net.svg", engine="matplotlib")
    assert svg.path.read_text().lstrip().startswith("<?xml")


def test_show_cli_and_bad_output(tiny_run, tmp_path, capsys):
    genome = tiny_run / "champions" / "defender.json"
    assert main(["show", str(genome), "--out", str(tmp_path / "d.png")]) == 0
    assert "2 outputs" in capsys.readouterr().out
    with pytest.raises(NeatsoccerError, match="must be a .png or .svg"):
        draw_network(load_genome_file(genome), tmp_path / "net.gif")
    assert main(["show", str(genome), "--out", "/proc/forbidden/net.png"]) == 2
    assert "cannot write the diagram" in capsys.readouterr().err


def test_plot_on_a_folder_that_is_not_a_run(tmp_path, capsys):
    assert main(["plot", str(tmp_path)]) == 2
    assert "no statistics.jsonl" in capsys.readouterr().err
