"""The held-out benchmark: reproducible numbers, a correct interval, clear errors."""

import json
from pathlib import Path

import pytest

from neatsoccer.cli import main
from neatsoccer.evaluation.benchmark import (
    DEFAULT_CONDITIONS,
    HELD_OUT,
    MOUTH_CONDITIONS,
    WALL_CONDITIONS,
    Condition,
    EvaluationJob,
    conditions_for,
    evaluate,
    held_out_outcome,
    held_out_trial,
    scored_by_trial,
)
from neatsoccer.evaluation.wilson import wilson_interval
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world


@pytest.mark.parametrize("successes, trials, low, high", [
    (0, 10, 0.0, 0.2775), (10, 10, 0.7225, 1.0), (5, 10, 0.2366, 0.7634),
    (2, 3, 0.2077, 0.9385), (120, 200, 0.5308, 0.6654),
])
def test_wilson_interval_known_values(successes, trials, low, high):
    got = wilson_interval(successes, trials)
    assert got == pytest.approx((low, high), abs=1e-4)


def test_wilson_rejects_impossible_counts():
    with pytest.raises(ValueError):
        wilson_interval(4, 3)
    with pytest.raises(ValueError):
        wilson_interval(0, 0)


def test_evaluate_is_reproducible_and_parallel_equals_serial():
    conditions = (Condition("phase1_static_v1", "static", False),
                  Condition("phase2_v1", "active", True))
    first = evaluate("chase", conditions, trials=6, seed=3, ticks=150)
    again = evaluate("chase", conditions, trials=6, seed=3, ticks=150)
    pooled = evaluate("chase", conditions, trials=6, seed=3, ticks=150, workers=2)
    assert [r.to_json() for r in first] == [r.to_json() for r in again]
    assert [r.to_json() for r in pooled] == [r.to_json() for r in first]
    assert first[0].scored > 0  # the scripted chaser beats a static goalie sometimes
    assert HELD_OUT > 2**32  # held-out entropy can never equal a training run seed


def test_held_out_trial_is_the_trial_evaluate_plays():
    conditions = (Condition("phase1_track_v1", "track", False),)
    results = evaluate("chase", conditions, trials=5, seed=2, ticks=150)
    job = EvaluationJob("chase", "chase", CameraSpec(), 150, 4, 2)
    traces = [held_out_trial(job, 0, conditions[0], t) for t in range(5)]
    assert all(player == "player" for _, player in traces)
    assert sum(trace.goals_for("player") > 0 for trace, _ in traces) == results[0].scored
    # Trial for trial, too: the same outcome, in the same order.
    by_trial = scored_by_trial("chase", conditions, trials=5, seed=2, ticks=150)[0]
    assert [trace.goals_for("player") > 0 for trace, _ in traces] == by_trial
    assert len({trace.scenario_seed for trace, _ in traces}) == 5


class CountingController:
    """Plays another controller and counts the ticks it acts on."""

    def __init__(self, inner):
        self.inner, self.calls = inner, 0

    def reset(self, rng):
        self.inner.reset(rng)

    def act(self, observation):
        self.calls += 1
        return self.inner.act(observation)


PLAYER = str(Path(__file__).resolve().parents[2] / "genomes" / "phase2-seed1-player.json")


@pytest.mark.parametrize(("world", "players"), [("phase2_wall_v1", 1), ("team_2v1_wall_v1", 2)])
def test_a_wrapped_player_plays_the_same_games_and_acts_every_tick(world, players):
    condition = Condition(world, "active", True)
    job = EvaluationJob.of(PLAYER, "chase", None, 120, 1, 3)
    for trial in range(2):
        wrapped = []
        # the wrapper makes the trial run in Python; the plain one may run compiled
        plain = held_out_trial(job, 4, condition, trial)[0]
        trace, _ = held_out_trial(job, 4, condition, trial, lambda c, made=wrapped: (
            made.append(CountingController(c)) or made[-1]))
        assert len(wrapped) == players  # only the player's side, every robot of it
        assert all(w.calls == trace.ticks for w in wrapped)
        assert trace.poses.tobytes() == plain.poses.tobytes()
        assert held_out_outcome(job, 4, condition, trial, CountingController) == \
            held_out_outcome(job, 4, condition, trial)


def test_the_default_conditions_are_the_wall_worlds_and_mouth_goals_the_variant(capsys):
    walls, mouths = conditions_for(None), conditions_for(None, mouth_goals=True)
    assert walls == DEFAULT_CONDITIONS == WALL_CONDITIONS and mouths == MOUTH_CONDITIONS
    assert [(c.goalie, c.defender) for c in walls] == [(c.goalie, c.defender) for c in mouths]
    for wall, narrow in zip(walls, mouths, strict=True):
        assert wall.world == narrow.world.removesuffix("_v1") + "_wall_v1"
        assert load_world(wall.world).goals[0].mouth_width > \
            load_world(narrow.world).goals[0].mouth_width == 1.2
    with pytest.raises(ValueError):
        conditions_for(["phase1_static_v1"], mouth_goals=True)
    common = ["--trials", "2", "--ticks", "40", "--json"]
    for flags, goals, conditions in (([], "wall", walls), (["--wall-goals"], "wall", walls),
                                     (["--mouth-goals"], "mouth", mouths)):
        assert main(["evaluate", "chase", *flags, *common]) == 0
        report = json.loads(capsys.readouterr().out)
        assert report["goals"] == goals
        assert [c["world"] for c in report["conditions"]] == [c.world for c in conditions]
    assert main(["evaluate", "chase", "--mouth-goals", "--trials", "2", "--ticks", "40"]) == 0
    assert "1.2 m goal mouths" in capsys.readouterr().out.splitlines()[0]
    with pytest.raises(SystemExit):  # argparse: --world and --mouth-goals exclude each other
        main(["evaluate", "chase", "--mouth-goals", "--world", "phase1_static_v1"])


def test_evaluate_cli_json_and_bad_genome(tmp_path, capsys):
    assert main(["evaluate", "chase", "--world", "phase1_track_v1", "--trials", "4",
                 "--ticks", "60", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    (condition,) = report["conditions"]
    assert condition["trials"] == 4 and condition["goalie"] == "track"
    assert 0.0 <= condition["wilson95"][0] <= condition["scoring_rate"]
    assert main(["evaluate", str(tmp_path / "missing.json"), "--trials", "2"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no such genome file" in err
