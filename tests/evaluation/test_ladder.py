"""The opponent ladder and the league, seed 000's score-rate, and the ``ladder`` verb."""

import json
from pathlib import Path

import pytest

from neatsoccer.cli import main
from neatsoccer.errors import SpecError
from neatsoccer.evaluation.ladder import (
    LADDER,
    SHIPPED_DEFENDER,
    TEAM_WORLDS,
    Settings,
    check_controllers,
    defender_rung,
    league_table,
    missing_opponent,
    run_ladder,
    run_league,
    team_rung,
)
from neatsoccer.evaluation.panel import PANEL_CONDITIONS, run_pairs
from neatsoccer.evaluation.score_rate import mean_score_rate, score_rate
from neatsoccer.evaluation.wilson import wilson_interval

GENOMES = Path(__file__).resolve().parents[2] / "genomes"
PLAYER = GENOMES / "phase2-seed1-player.json"
DEFENDER = GENOMES / "phase2-seed1-defender.json"
TINY = Settings(trials=3, seed=11, ticks=60)


@pytest.mark.parametrize(("own", "opp", "rate"), [
    (0, 0, 0.0), (3, 3, 0.0), (1, 0, 1.0), (0, 2, -1.0), (3, 1, 2 / 3), (1, 4, -0.75)])
def test_score_rate_is_the_margin_over_the_winners_goals(own, opp, rate):
    assert score_rate(own, opp) == pytest.approx(rate)


def test_mean_score_rate_and_bad_scores():
    assert mean_score_rate([(1, 0), (0, 1), (0, 0), (2, 0)]) == pytest.approx(0.25)
    with pytest.raises(ValueError):
        score_rate(-1, 0)
    with pytest.raises(ValueError):
        mean_score_rate([])


@pytest.mark.parametrize("trials", [1, 3, 7, 200, 4001])
def test_wilson_holds_its_rate_at_none_and_all(trials):
    assert wilson_interval(0, trials)[0] == 0.0
    assert wilson_interval(trials, trials)[1] == 1.0
    for scored in (0, trials):
        low, high = wilson_interval(scored, trials)
        assert low <= scored / trials <= high


def test_the_ladder_is_one_table_numbered_as_the_panel():
    for rung in LADDER:
        if rung.world in TEAM_WORLDS:  # numbered past the panel's, one number a world
            assert rung.scenarios == TEAM_WORLDS[rung.world][1] >= len(PANEL_CONDITIONS)
            continue
        numbered = PANEL_CONDITIONS[rung.scenarios]
        assert (numbered.world, numbered.goalie) == (rung.world, rung.goalie)
        assert numbered.defender == (rung.defender is not None)
    assert len({r.label for r in LADDER}) == len(LADDER)
    defenders = [r.defender for r in LADDER]
    assert defenders[:3] == [None, None, None] and "stop" in defenders
    assert {"field:defend", "field:team", SHIPPED_DEFENDER} <= set(defenders)
    # the ladder plays both 2 vs 2 worlds; every team world has a number of its own
    assert {r.world for r in LADDER} >= {"team_2v2_wall_v1", "team_2v2_goalies_wall_v1"}
    assert len({number for _, number in TEAM_WORLDS.values()}) == len(TEAM_WORLDS)


def test_the_ladder_plays_the_panels_scenarios():
    """Rung for rung, the ladder's counts are the panel's for the same seed: same scenarios."""
    settings = Settings(trials=3, seed=5, ticks=80)
    rungs = [*LADDER[:3], defender_rung("stop"), defender_rung(str(DEFENDER))]
    ladder = {r.rung.label: r.tally for r in run_ladder(str(PLAYER), settings, rungs)}
    panel = run_pairs([("run", str(PLAYER), str(DEFENDER))], settings.trials, settings.seed,
                      ticks=settings.ticks)[0].counts
    pairs = {"static": "static goalie", "tracking": "tracking goalie", "active": "active goalie",
             "player vs stop": "active goalie + stop",
             "own defender": f"active goalie + {DEFENDER.name}"}
    for column, label in pairs.items():
        assert (ladder[label].scored, ladder[label].trials) == panel[column], column


def test_ladder_rows_have_their_trials_and_sane_intervals():
    rungs = [LADDER[0], defender_rung("chase")]
    results = run_ladder("striker", TINY, rungs)
    assert [r.rung for r in results] == rungs
    for result in results:
        tally = result.tally
        assert tally.trials == TINY.trials
        low, high = tally.interval
        assert 0.0 <= low <= tally.rate <= high <= 1.0 and high - low > 0.2
        assert -1.0 <= tally.score_rate <= 1.0
        assert tally.score_rate == pytest.approx((tally.scored - tally.conceded) / tally.trials)
        row = result.to_json()
        assert row["rung"] == result.rung.label and row["goals"] == tally.scored


def test_the_ladder_gives_the_same_numbers_on_two_workers():
    rungs = [defender_rung("field:defend")]
    serial = run_ladder("field:attack", TINY, rungs)
    pooled = run_ladder("field:attack", Settings(3, 11, 60, workers=2), rungs)
    assert [r.tally for r in serial] == [r.tally for r in pooled]


def test_a_missing_genome_file_is_a_rung_to_skip_and_a_script_is_not(tmp_path):
    assert missing_opponent(defender_rung(str(tmp_path / "gone.json"))) is not None
    assert missing_opponent(defender_rung("chase")) is None
    assert missing_opponent(LADDER[0]) is None


def test_the_league_crosses_every_controller_with_every_other():
    names = ["stop", "chase", "field:attack"]
    league = run_league(names, Settings(trials=2, seed=3, ticks=40))
    assert league.names == tuple(names)
    assert [len(row) for row in league.cells] == [3, 3, 3]
    assert all(cell.trials == 2 for row in league.cells for cell in row)
    assert all(cell.scored == 0 for cell in league.cells[0])  # stop never scores
    lines = league_table(league)
    assert len(lines) == 1 + 3 + 3 and lines[-1] == "  C = field:attack"
    assert len(league.to_json()["cells"]) == 9
    with pytest.raises(ValueError, match="two controllers"):
        run_league(["chase"], Settings(trials=2))


def test_unknown_controllers_are_named_with_their_option():
    with pytest.raises(SpecError, match="--league = 'nosuch'"):
        check_controllers(["chase", "nosuch"], "--league", ("player", "defender"))


def test_ladder_verb_prints_every_rung_and_writes_json(tmp_path, capsys):
    out = tmp_path / "ladder.json"
    assert main(["ladder", "striker", "--trials", "2", "--ticks", "30", "--seed", "4",
                 "--opponent", "field:support", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    record = json.loads(out.read_text())
    assert record["player"] == "striker" and record["trials"] == 2
    assert len(record["rows"]) + len(record["skipped"]) == len(LADDER) + 1
    assert record["rows"][-1]["defender"] == "field:support"
    for row in record["rows"]:
        assert row["trials"] == 2 and row["rung"] in text


def test_ladder_verb_league(tmp_path, capsys):
    out = tmp_path / "league.json"
    assert main(["ladder", "chase", "--league", "field:team", "--trials", "1", "--ticks", "20",
                 "--json", str(out)]) == 0
    assert "B = field:team" in capsys.readouterr().out
    assert json.loads(out.read_text())["league"]["names"] == ["chase", "field:team"]


@pytest.mark.parametrize(("argv", "expect"), [
    (["ladder", "nosuch"], "PLAYER = 'nosuch': not a controller"),
    (["ladder"], "give a PLAYER"),
    (["ladder", "--league", "chase"], "give two controllers or more"),
    (["ladder", "--league", "chase", "sleepy:Nobody"], "--league = 'sleepy:Nobody'"),
    (["ladder", "chase", "--opponent", "goalie:sleepy"], "--opponent = 'goalie:sleepy'"),
    (["ladder", "chase", "--trials", "0"], "--trials: 0 must be >= 1"),
])
def test_ladder_verb_bad_values_are_one_line_and_exit_2(argv, expect, capsys):
    try:
        status = main(argv)
    except SystemExit as exit:  # argparse's own checks
        status = exit.code
    assert status == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expect in err


def test_a_team_rung_plays_the_player_for_every_robot_of_its_team():
    """In a 2 vs 2 world the ladder's player plays both of team left's robots, the rung's
    opponent both of team right's, and the tally counts the team's goals."""
    rung = team_rung("stop")
    assert rung.world in TEAM_WORLDS and rung.label == "2 vs 2: stop team"
    settings = Settings(trials=3, seed=11, ticks=150)
    attack = run_ladder("chase", settings, [rung])[0].tally
    assert (attack.scored, attack.conceded, attack.score_rate) == (3, 0, 1.0)
    defend = run_ladder("stop", settings, [team_rung("chase")])[0].tally
    assert (defend.scored, defend.conceded, defend.score_rate) == (0, 3, -1.0)
