"""Training conditions (``[[conditions]]``): who plays whom where, scripted opponents for
evolved roles, and the final selection on validation scenarios."""

import json
import re

import pytest

from neatsoccer.cli import main
from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.control.network import NetworkSpec
from neatsoccer.evolution.final_record import FinalSelection
from neatsoccer.evolution.matches import (
    VALIDATION_STREAM,
    Entrant,
    PlannedCondition,
    plan_candidate_matches,
    plan_condition_matches,
)
from neatsoccer.evolution.stats import deterministic_part

NET = NetworkSpec((0,), (1,), (), ())


def entrants(role, count):
    return [Entrant(role, key, NET, 0) for key in range(count)]


CONDITIONS = (
    PlannedCondition(1, None, 2, "evolved", "absent"),     # a phase-1 world: player alone
    PlannedCondition(0, "active", 3, "evolved", "evolved"),  # rotation, scores both
    PlannedCondition(0, "active", 1, "evolved", "chase", defender_every=1),
    PlannedCondition(0, "track", 2, "striker", "evolved", player_every=2),
)


def test_every_genome_plays_its_conditions_trials_on_shared_scenarios():
    players, defenders = entrants("player", 4), entrants("defender", 4)
    jobs = plan_condition_matches(CONDITIONS, 3, 9, players, defenders, {}, {})
    assert [job.index for job in jobs] == list(range(len(jobs)))
    per_player = {p.key: [j.condition for j in jobs if j.player is p] for p in players}
    assert all(sorted(found) == [0, 0, 1, 1, 1, 2] for found in per_player.values())
    per_defender = {d.key: [j.condition for j in jobs if j.defender is d] for d in defenders}
    assert all(sorted(found) == [1, 1, 1, 3, 3] for found in per_defender.values())
    # Rotation: player i meets defender (i + t) mod 4 in its trial t of condition 1.
    rotation = [j for j in jobs if j.condition == 1]
    assert all(j.score == ("player", "defender") for j in rotation)
    assert {(j.player.key, j.defender.key) for j in rotation} == {
        (i, (i + t) % 4) for i in range(4) for t in range(3)}
    # Scripts stand in for an evolved role; the match scores only the genome's role.
    chase = [j for j in jobs if j.condition == 2]
    assert all(j.defender is None and j.scripted == (("defender", "chase", 1),)
               and j.score == ("player",) for j in chase)
    striker = [j for j in jobs if j.condition == 3]
    assert all(j.player is None and j.scripted == (("player", "striker", 2),)
               and j.score == ("defender",) and j.goalie_mode == "track" for j in striker)
    assert {j.world for j in jobs} == {0, 1}
    # Common random numbers: a trial's scenario is the same for every genome, and no two
    # trials of the generation share one.
    seeds = {}
    for job in jobs:
        seeds.setdefault(job.trial, set()).add(job.seed)
    assert all(len(found) == 1 for found in seeds.values())
    assert len({next(iter(found)) for found in seeds.values()}) == sum(c.trials
                                                                       for c in CONDITIONS)
    again = plan_condition_matches(CONDITIONS, 4, 9, players, defenders, {}, {})
    assert {j.seed for j in again}.isdisjoint({j.seed for j in jobs})


def test_past_champions_as_opponents():
    players = entrants("player", 3)
    hall = {"defender": entrants("defender", 2)}
    conditions = (PlannedCondition(0, None, 4, "evolved", "hall_of_fame"),
                  PlannedCondition(0, None, 1, "evolved", "champion"))
    champion = Entrant("defender", 77, NET, 5)
    jobs = plan_condition_matches(conditions, 1, 2, players, [], {"defender": champion}, hall)
    drawn = [j.defender.key for j in jobs if j.condition == 0]
    assert set(drawn) <= {0, 1} and len(drawn) == 12
    assert plan_condition_matches(conditions, 1, 2, players, [], {"defender": champion},
                                  hall) == jobs  # the draws are seeded
    assert all(j.defender is champion for j in jobs if j.condition == 1)


def test_candidates_are_judged_on_the_same_scenarios_against_one_opponent():
    candidates = {"player": entrants("player", 3), "defender": entrants("defender", 2)}
    opponents = {"player": Entrant("player", 50, NET, 1),
                 "defender": Entrant("defender", 60, NET, 1)}
    jobs = plan_candidate_matches(CONDITIONS, candidates, opponents, 5, 9, 0,
                                  VALIDATION_STREAM, fixed_seeds=True)
    assert [j.index for j in jobs] == list(range(len(jobs)))
    mine = [j for j in jobs if j.score == ("player",)]
    assert len(mine) == 3 * 3 * 5  # three conditions with an evolved player
    assert all(j.defender is opponents["defender"] for j in mine if j.condition == 1)
    theirs = [j for j in jobs if j.score == ("defender",)]
    assert len(theirs) == 2 * 2 * 5
    assert all(j.player is opponents["player"] for j in theirs if j.condition == 1)
    by_candidate = {}
    for job in mine:
        by_candidate.setdefault(job.player.key, []).append(job.seed)
    assert len({tuple(s) for s in by_candidate.values()}) == 1
    # Fixed seeds: the same scenarios in every generation, none of them a training one.
    later = plan_candidate_matches(CONDITIONS, candidates, opponents, 5, 9, 7,
                                   VALIDATION_STREAM, fixed_seeds=True)
    assert [j.seed for j in later] == [j.seed for j in jobs]
    training = plan_condition_matches(CONDITIONS, 0, 9, candidates["player"],
                                      candidates["defender"], {}, {})
    assert {j.seed for j in training}.isdisjoint({j.seed for j in jobs})


CONDITION_TABLES = """
[[conditions]]
world = "phase1_static_v1"
trials = 1
[[conditions]]
trials = 1
[[conditions]]
defender = "chase"
trials = 1
[[conditions]]
player = "striker"
goalie = "track"
trials = 1
"""


@pytest.fixture
def conditions_experiment(tiny_experiment):
    def make(extra="", generations=3):
        path = tiny_experiment(generations=generations, extra=extra)
        text = path.read_text().replace("trials = 2", "trials = 4", 1)
        text = re.sub(r"act_every = 4", "act_every = 1", text)
        path.write_text(text + CONDITION_TABLES)
        return path
    return make


def evolve(*args):
    return main(["evolve", *map(str, args), "--quiet"])


def stats_of(run_dir):
    return [deterministic_part(json.loads(line))
            for line in (run_dir / "statistics.jsonl").read_text().splitlines()]


def test_a_run_with_conditions_and_a_final_selection(conditions_experiment, tmp_path):
    exp = conditions_experiment("[final]\ncandidates = 3\ntrials = 2\n")
    run_dir = tmp_path / "run"
    assert evolve(exp, "--run-dir", run_dir) == 0
    stats = stats_of(run_dir)
    player = stats[0]["roles"]["player"]
    assert sorted(player["conditions"]) == [
        "phase1_static_v1 static player=evolved",
        "phase2_v1 active player=evolved defender=chase",
        "phase2_v1 active player=evolved defender=evolved"]
    assert all(c["matches"] == 6 for c in player["conditions"].values())
    assert sorted(stats[0]["roles"]["defender"]["conditions"]) == [
        "phase2_v1 active player=evolved defender=evolved",
        "phase2_v1 track player=striker defender=evolved"]
    # 6 players: 1 static + 1 rotation + 1 chase each; 6 defenders: 1 striker each.
    assert stats[0]["evaluations"] == 6 * 3 + 6
    final = json.loads((run_dir / "final.json").read_text())
    assert FinalSelection.from_json(final).to_json() == final  # the typed record round-trips
    assert FinalSelection.from_json(final).roles["player"].chosen_candidate.matches == 6
    # every match the selection played is counted, at most the experiment's ticks each
    assert 0 < final["ticks"] <= final["matches"] * 250
    del final["ticks"]
    assert FinalSelection.from_json(final).ticks is None  # a record from before the count
    assert list(final["roles"]) == ["defender", "player"]
    for role, found in final["roles"].items():
        champions = {load_genome_file(run_dir / "champions" / f"{role}-gen{g:04d}.json")
                     .network for g in range(3)}
        chosen = load_genome_file(run_dir / "champions" / f"{role}.json")
        assert chosen.network in champions
        assert chosen.generation == found["generation"]
        assert chosen.fitness["final_selection"]["matches"] == (3 if role == "player" else 2) * 2
        assert 1 <= len(found["candidates"]) <= 3
    assert final["roles"]["player"]["against"]["key"] == final["roles"]["defender"]["chosen"]
    assert (run_dir / "phase1_static_v1.toml").is_file()


def test_conditions_resume_and_backends_reproduce_exactly(conditions_experiment, tmp_path):
    exp = conditions_experiment("[final]\ncandidates = 2\ntrials = 1\n")
    assert evolve(exp, "--run-dir", tmp_path / "straight") == 0
    assert evolve(exp, "--run-dir", tmp_path / "split", "--generations", "1") == 0
    assert main(["resume", str(tmp_path / "split"), "--generations", "3", "--quiet"]) == 0
    assert evolve(exp, "--run-dir", tmp_path / "workers", "--backend", "process",
                  "--workers", "2") == 0
    reference = stats_of(tmp_path / "straight")
    final = json.loads((tmp_path / "straight" / "final.json").read_text())
    del final["wall_time_s"]
    for other in ("split", "workers"):
        assert stats_of(tmp_path / other) == reference
        theirs = json.loads((tmp_path / other / "final.json").read_text())
        del theirs["wall_time_s"]
        assert theirs == final
        for role in ("player", "defender"):
            assert load_genome_file(tmp_path / other / "champions" / f"{role}.json").network \
                == load_genome_file(tmp_path / "straight" / "champions" / f"{role}.json").network


@pytest.mark.parametrize(("change", "expected"), [
    ("trials = 4", "trials = 3: must be the conditions' total trials (4)"),
    ('more_worlds = ["phase1_track_v1"]', "cannot be combined with [[conditions]]"),
    ('goalie_modes = ["track"]', "cannot be combined with [[conditions]]"),
])
def test_condition_config_errors(conditions_experiment, capsys, change, expected):
    path = conditions_experiment()
    text = path.read_text()
    if change == "trials = 4":
        text = text.replace("trials = 4", "trials = 3", 1)
    else:
        text = text.replace("trials = 4", "trials = 4\n" + change, 1)
    path.write_text(text)
    assert evolve(path, "--run-dir", path.parent / "run") == 2
    err = capsys.readouterr().err
    assert expected in err and err.count("\n") == 1


@pytest.mark.parametrize(("table", "expected"), [
    ('player = "chase"\ndefender = "stop"', "one of player and defender must be 'evolved'"),
    ('defender = "nobody"', "conditions[4].defender = 'nobody': not a controller"),
    ('goalie = "asleep"', "goalie = 'asleep': unknown goalie mode"),
    ('world = "phase1_static_v1"\nplayer = "chase"', "no evolved role plays"),
    ('player = "hall_of_fame"\ndefender = "chase"', "one of player and defender"),
])
def test_bad_condition_tables(conditions_experiment, capsys, table, expected):
    path = conditions_experiment()
    path.write_text(path.read_text().replace("trials = 4", "trials = 5", 1)
                    + f"[[conditions]]\n{table}\ntrials = 1\n")
    assert evolve(path, "--run-dir", path.parent / "run") == 2
    err = capsys.readouterr().err
    assert expected in err and err.count("\n") == 1


def test_a_final_selection_needs_conditions(tiny_experiment, capsys):
    path = tiny_experiment(extra="[final]\ncandidates = 2\ntrials = 2\n")
    assert evolve(path, "--run-dir", path.parent / "run") == 2
    assert "a final selection plays the [[conditions]]" in capsys.readouterr().err


def test_a_validate_world_changes_the_final_selection_alone(conditions_experiment, tmp_path,
                                                             monkeypatch):
    """Training is the same with or without ``validate_world``; the final selection plays
    the condition in that world, which the run directory keeps; a world with other robots is
    a clear error."""
    from neatsoccer.evolution import loop
    from neatsoccer.evolution.experiment import load_experiment

    played: dict[str, list] = {}
    original = loop.plan_candidate_matches

    def spy(conditions, *args, **kwargs):
        jobs = original(conditions, *args, **kwargs)
        if kwargs.get("fixed_seeds"):
            played.setdefault(run, []).extend(sorted({j.world for j in jobs}))
        return jobs

    monkeypatch.setattr(loop, "plan_candidate_matches", spy)
    plain = conditions_experiment("[final]\ncandidates = 3\ntrials = 2\n")
    text = plain.read_text().replace('world = "phase1_static_v1"\n',
                                     'world = "phase1_static_v1"\n'
                                     'validate_world = "phase1_track_v1"\n', 1)
    other = plain.parent / "other.toml"
    other.write_text(text)
    for run, path in (("plain", plain), ("other", other)):
        assert evolve(path, "--run-dir", tmp_path / run) == 0
    assert stats_of(tmp_path / "other") == stats_of(tmp_path / "plain")
    experiment = load_experiment(other)
    worlds = (experiment.world, *experiment.more_worlds)
    assert worlds[experiment.conditions[0].world].id == "phase1_static_v1"
    assert worlds[experiment.validation_conditions[0].world].id == "phase1_track_v1"
    assert experiment.validation_conditions[1:] == experiment.conditions[1:]
    track = experiment.validation_conditions[0].world
    assert track in played["other"] and track not in played["plain"]
    assert (tmp_path / "other" / "phase1_track_v1.toml").is_file()
    bad = plain.parent / "bad.toml"
    bad.write_text(text.replace('validate_world = "phase1_track_v1"',
                                'validate_world = "phase2_v1"'))
    run = "bad"
    assert evolve(bad, "--run-dir", tmp_path / "bad") == 2
    assert not (tmp_path / "bad").exists()
