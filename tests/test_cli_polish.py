"""The command line's help, progress and summaries say what they mean."""

from __future__ import annotations

import argparse
import json

import pytest

from neatsoccer.cli import build_parser, main
from neatsoccer.evolution.reporting import generation_summary
from neatsoccer.evolution.stats import GenerationStats, role_statistics
from neatsoccer.sim.report import trial_lines
from neatsoccer.world.state import Event


def _verbs() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    (commands,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(commands.choices)


@pytest.mark.parametrize("verb", sorted(_verbs()))
def test_every_option_has_help_and_its_default(verb):
    parser = _verbs()[verb]
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        name = "/".join(action.option_strings) or action.dest
        assert action.help, f"{verb} {name}: no help"
        if action.option_strings and not isinstance(
                action, (argparse._StoreTrueAction, argparse._AppendAction)) \
                and not action.required:
            text = parser.formatter_class(verb)._get_help_string(action) % vars(action)
            assert "default" in text, f"{verb} {name}: no default shown in {text!r}"


def test_evolve_help_shows_what_the_issue_asked_for(capsys):
    with pytest.raises(SystemExit):
        main(["evolve", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for option in ("--generations", "--seed", "--backend", "--camera", "--export-dir"):
        assert option in text
    assert "(default: genomes)" in text
    assert "default: the experiment's [backend] kind" in text


def _line() -> dict:
    player = role_statistics({1: 4.0, 2: 1.0}, {1: {"goals": 2.0}, 2: {}}, 3, 1, 6, 3, 2, 6)
    defender = role_statistics({5: 1.0}, {5: {}}, 1, 5, 1, 1, 1, 1)
    defender["champion"]["rejudged"] = {"goals_for": 0, "matches": 12, "candidates": [5]}
    return {"generation": 2, "goalie": "active", "evaluations": 6, "ticks": 60,
            "roles": {"player": player, "defender": defender}, "timings_s": {"trials": 1.5},
            "wall_time_s": 2.0}


def test_progress_says_goals_in_matches():
    text = generation_summary(_line(), 30)
    assert text.startswith("gen 3/30  player best 4.0 mean 2.5 sp 3, champion 6 goals in 3 "
                           "matches")
    assert "champion 1 goal in 1 match, rejudged 0 goals in 12 matches" in text
    assert "6/3" not in text
    assert generation_summary(GenerationStats.from_json(_line()), 30) == text


def test_a_statistics_line_reads_as_a_record_and_back():
    line = {**_line(), "curriculum_advanced_to": "active", "stopped_early": True}
    record = GenerationStats.from_json(line)
    assert record.roles["player"].champion.goals == 6
    assert record.roles["player"].terms["goals"].best == 2.0
    assert record.roles["defender"].champion.rejudged.extra == {"candidates": [5]}
    assert record.stopped_early and record.extra == {"curriculum_advanced_to": "active"}
    assert record.to_json() == line
    with pytest.raises(AttributeError):
        record.roles["player"].champion.goal  # noqa: B018 -- a misspelt field fails loudly


class _Trace:
    world_id, scenario_seed, control_dt, duration = "w", 0, 0.1, 25.0
    robots, controllers = ("player",), {"player": "chase"}

    def __init__(self, events):
        self.events = tuple(events)


def test_replay_summary_counts_the_kicks_it_lists():
    events = [Event("kick", 3, robot="player", hit=False), Event("kick", 4, robot="player",
                                                                 hit=True),
              Event("kick", 9, robot="player", hit=False), Event("touch", 4, robot="player")]
    lines = trial_lines(_Trace(events))
    listed = [line for line in lines if "kicks the ball" in line]
    assert len(listed) == 1
    assert lines[-1].endswith("1 touch, 1 kick, 2 missed kicks, 0 stalls, 0 collisions")


def test_resume_keeps_the_backend_evolve_was_given(tiny_experiment, tmp_path):
    exp = tiny_experiment(generations=1)
    run_dir = tmp_path / "run"
    assert main(["evolve", str(exp), "--run-dir", str(run_dir), "--backend", "process",
                 "--workers", "2", "--quiet"]) == 0
    stored = json.loads((run_dir / "experiment.json").read_text())["backend"]
    assert (stored["kind"], stored["workers"]) == ("process", 2)
    from neatsoccer.evolution.loop import Coevolution

    assert Coevolution.resume(run_dir, generations=2).backend_options["kind"] == "process"
    resumed = Coevolution.resume(run_dir, backend={"kind": "serial"})
    assert resumed.backend_options["kind"] == "serial"
    assert json.loads((run_dir / "experiment.json").read_text())["backend"]["kind"] == "serial"
    assert resumed.config.generations == 2
