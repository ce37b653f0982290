"""What a run took, read from its statistics lines and final selection record."""

import json

import pytest

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evolution.cost import evolution_cost
from neatsoccer.report.plots import read_statistics


def write_run(run_dir, lines, final=None):
    run_dir.mkdir()
    (run_dir / "statistics.jsonl").write_text(
        "".join(json.dumps({"generation": g, "goalie": "active", "roles": {}, **line}) + "\n"
                for g, line in enumerate(lines)))
    if final is not None:
        (run_dir / "final.json").write_text(json.dumps(
            {"trials_per_condition": 2, "roles": {}, "matches": 4, **final}))
    return run_dir


def test_generations_and_final_selection_add_up(tmp_path):
    run = write_run(tmp_path / "run", [{"wall_time_s": 1.5, "ticks": 100},
                                       {"wall_time_s": 2.0, "ticks": 250}],
                    {"wall_time_s": 0.5, "ticks": 40})
    cost = evolution_cost(run)
    assert (cost.generations, cost.generations_ticks, cost.final_ticks) == (2, 350, 40)
    assert cost.wall_time_s == pytest.approx(4.0) and cost.ticks == 390


def test_a_final_selection_without_its_ticks_leaves_the_total_unknown(tmp_path):
    run = write_run(tmp_path / "run", [{"wall_time_s": 1.0, "ticks": 10}], {"wall_time_s": 3.0})
    cost = evolution_cost(run)
    assert cost.generations_ticks == 10 and cost.final_ticks is None and cost.ticks is None
    assert cost.wall_time_s == pytest.approx(4.0)


def test_a_run_without_a_final_selection_or_with_a_line_without_ticks(tmp_path):
    cost = evolution_cost(write_run(tmp_path / "a", [{"wall_time_s": 1.0, "ticks": 10}]))
    assert cost.ticks == 10 and cost.final_wall_time_s is None and cost.wall_time_s == 1.0
    cost = evolution_cost(write_run(tmp_path / "b", [{"wall_time_s": 1.0, "ticks": 10},
                                                     {"wall_time_s": 1.0}]))
    assert cost.generations_ticks is None and cost.ticks is None


def test_not_a_run(tmp_path):
    with pytest.raises(NeatsoccerError, match="no statistics.jsonl"):
        evolution_cost(tmp_path)
    with pytest.raises(NeatsoccerError, match="empty"):
        evolution_cost(write_run(tmp_path / "empty", []))
    assert read_statistics(write_run(tmp_path / "one", [{"wall_time_s": 1.0}]))[0].ticks is None
