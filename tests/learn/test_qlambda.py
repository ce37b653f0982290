"""Seed 000's Q(lambda) learner (neatsoccer.learn.qlambda, qlambda_run) and its policy files
(neatsoccer.control.qpolicy): the state on hand-built views, the update rule on a toy sequence
with hand-computed numbers, determinism, resume equality, the policy file's round trip through
resolve_controller, and the command line's errors."""

import json

import numpy as np
import pytest

from neatsoccer.cli import main
from neatsoccer.control.field_play import BEHAVIOURS, behaviour_action
from neatsoccer.control.fields import FieldGains
from neatsoccer.control.qpolicy import (
    Grid,
    QPolicy,
    QPolicyController,
    describe_state,
    encode_state,
    load_policy_file,
    save_policy_file,
    team_actions,
)
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.errors import SpecError
from neatsoccer.learn.qlambda import (
    QLambda,
    QLambdaSettings,
    QLambdaTrainer,
    training_opponents,
)
from neatsoccer.learn.qlambda_run import RunSettings, play_games, train, training_cost
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.world import World

GRID = Grid(3, 3)
SHORT = QLambdaSettings(ticks=40)


@pytest.fixture(scope="module")
def two_v_two():
    return load_world("team_2v2_wall_v1")


def view_with(spec, ball, robots):
    """A view of ``spec`` with the ball at ``ball`` and robots moved to ``robots`` (name ->
    (x, y)); the others where the scenario put them."""
    view = World(spec, draw_scenario(spec, np.random.default_rng(0))).view()
    moved = {n: r._replace(x=robots[n][0], y=robots[n][1]) if n in robots else r
             for n, r in view.robots.items()}
    return view._replace(ball=view.ball._replace(x=ball[0], y=ball[1]), robots=moved)


def test_state_on_a_hand_built_view(two_v_two):
    # the 6 x 5.5 m field: thirds at x = +-1, y = +-0.917. Team left attacks the left goal
    # (x < 0), so its "forward" is -x and its "left" is -y.
    view = view_with(two_v_two, ball=(-2.5, 2.0), robots={
        "player": (-2.3, 1.8), "player2": (0.0, 0.0),
        "defender": (-2.0, 2.2), "defender2": (2.0, -2.0)})
    me = view.robots["player"]
    state = encode_state(view, me, GRID)
    # column 2 (the third at the goal attacked), row 0 (the team's right): cell 6; closest
    # the robot itself; one of ours and one of theirs in the cell: level
    assert describe_state(state, GRID) == {"cell": 6, "column": 2, "row": 0, "closest": "me",
                                           "dominance": "level"}
    assert state == (6 * 3 + 0) * 3 + 0
    # the same view for player2: a teammate is closest
    assert describe_state(encode_state(view, view.robots["player2"], GRID), GRID)["closest"] \
        == "teammate"
    # for team right the field is turned: the ball is in its own third, on its left (row 2);
    # its defender is not the closest (player is); the cell is level
    theirs = describe_state(encode_state(view, view.robots["defender2"], GRID), GRID)
    assert theirs == {"cell": 2, "column": 0, "row": 2, "closest": "opponent",
                      "dominance": "level"}
    # the defender moves off: team left dominates the ball's cell
    away = view_with(two_v_two, ball=(-2.5, 2.0), robots={
        "player": (-2.3, 1.8), "player2": (-2.6, 1.5), "defender": (0.0, 0.0),
        "defender2": (2.0, -2.0)})
    assert describe_state(encode_state(away, away.robots["player"], GRID),
                          GRID)["dominance"] == "us"
    assert describe_state(encode_state(away, away.robots["defender"], GRID),
                          GRID)["dominance"] == "opponents"


def test_actions_fit_the_team_size(two_v_two):
    assert team_actions(two_v_two, "left") == BEHAVIOURS
    assert team_actions(load_world("phase2_wall_v1"), "left") == ("attack", "defend", "support")


def test_update_rule_on_a_toy_sequence():
    learner = QLambda(2, 2, QLambdaSettings(alpha=0.5, gamma=0.5, lam=0.5))
    learner.start_episode(["a"])
    # Q = 0: target 1 + 0.5 * 0, delta 1; Q(0,0) = 0.5; trace(0,0) = 1 -> 0.25
    assert learner.update("a", 0, 0, 1.0, 1, True) == 1.0
    assert learner.table.tolist() == [[0.5, 0.0], [0.0, 0.0]]
    # target -1 + 0.5 * 0.5 = -0.75; Q(0,0) += 0.5 * -0.75 * 0.25; Q(1,1) = 0.5 * -0.75
    assert learner.update("a", 1, 1, -1.0, 0, True) == -0.75
    assert learner.table.tolist() == [[0.40625, 0.0], [0.0, -0.375]]
    # terminal: delta 2 - 0.40625; the traces: (0,0) replaced by 1, (1,1) 0.25
    assert learner.update("a", 0, 0, 2.0, None, False) == 1.59375
    assert learner.table.tolist() == [[1.203125, 0.0], [0.0, -0.17578125]]
    assert not learner.traces["a"].any()


def test_an_exploratory_step_cuts_the_traces():
    learner = QLambda(2, 2, QLambdaSettings(alpha=0.5, gamma=0.5, lam=0.5))
    learner.start_episode(["a", "b"])
    learner.update("a", 0, 0, 1.0, 1, False)  # next behaviour exploratory: trace cut
    learner.update("a", 1, 1, 1.0, 1, True)  # only (1,1) moves: 0.5 * (1 + 0.5 * 0)
    assert learner.table[0, 0] == 0.5
    assert learner.table[1, 1] == 0.5
    # robot b's traces are its own
    assert not learner.traces["b"].any()


def test_delayed_reward_reaches_back_inversely_to_distance():
    learner = QLambda(2, 2, QLambdaSettings(alpha=0.5, delayed=4.0, history=2))
    learner.reward_history([(0, 1), (1, 0), (0, 0)], -1.0)
    # the last action -0.5 * 4 / 1, the one before -0.5 * 4 / 2, the first out of the history
    assert learner.table.tolist() == [[-2.0, 0.0], [-1.0, 0.0]]


def test_choose_is_greedy_without_exploration():
    learner = QLambda(1, 3, QLambdaSettings(), table=np.array([[0.0, 2.0, 2.0]]))
    rng = np.random.default_rng(0)
    assert learner.choose(0, rng, 0.0) == (1, True)  # ties to the first best
    picks = [learner.choose(0, rng, 1.0) for _ in range(50)]
    assert {a for a, _ in picks} == {0, 1, 2}
    assert all(g == (a == 1) for a, g in picks)


def test_bad_settings_name_the_key():
    with pytest.raises(SpecError, match="alpha"):
        QLambdaSettings(alpha=1.5)
    with pytest.raises(SpecError, match="decision_ticks"):
        QLambdaSettings(decision_ticks=0)


def test_same_seed_same_table_bit_for_bit(two_v_two):
    tables = []
    for seed in (3, 3, 4):
        trainer = QLambdaTrainer(two_v_two, "chase", seed=seed, settings=SHORT)
        results = [trainer.play_episode(e) for e in range(3)]
        tables.append((trainer.learner.table.tobytes(), results))
    assert tables[0] == tables[1]
    assert tables[0][0] != tables[2][0]
    assert np.count_nonzero(np.frombuffer(tables[0][0])) > 0


def test_resume_equals_a_straight_run(tmp_path):
    settings = RunSettings(world="team_2v2_wall_v1", opponent="chase", seed=5, learner=SHORT)
    straight = train(tmp_path / "a", 6, settings, checkpoint_every=2)
    train(tmp_path / "b", 3, settings, checkpoint_every=2)
    resumed = train(tmp_path / "b", 6, resume=True, checkpoint_every=2)
    assert straight.table.tobytes() == resumed.table.tobytes()
    a, b = (json.loads((tmp_path / d / "checkpoint.json").read_text()) for d in "ab")
    walls = a.pop("wall_time_s"), b.pop("wall_time_s")  # seconds differ; the rest may not
    assert a == b and a["episodes"] == 6 and len(a["curve"]) == 6
    assert all(w > 0 for w in walls)
    saved = load_policy_file(tmp_path / "b" / "policy.json")
    assert saved.table.tobytes() == straight.table.tobytes() and saved.episodes == 6
    with pytest.raises(SpecError, match="already holds a run"):
        train(tmp_path / "a", 8, settings)
    with pytest.raises(SpecError, match="opponent"):
        train(tmp_path / "a", 8, RunSettings(**{**settings.__dict__, "opponent": "stop"}),
              resume=True)


def test_policy_file_round_trip_and_resolve(tmp_path, two_v_two):
    rng = np.random.default_rng(1)
    table = rng.normal(size=(GRID.states, len(BEHAVIOURS)))
    policy = QPolicy(table=table, actions=BEHAVIOURS, world="team_2v2_wall_v1", seed=7)
    path = save_policy_file(policy, tmp_path / "policy.json")
    loaded = load_policy_file(path)
    assert loaded.table.tobytes() == table.tobytes()
    assert (loaded.actions, loaded.seed, loaded.world) == (BEHAVIOURS, 7, "team_2v2_wall_v1")
    data = json.loads(path.read_text())
    assert data["kind"] == "qlambda" and "numpy" in data["provenance"]
    controller = resolve_controller(str(path), two_v_two, "player2")
    assert isinstance(controller, QPolicyController)
    # it plays the greedy behaviour of its state, chosen every decision_ticks ticks
    seen = []

    class Recording(QPolicyController):
        def act(self, observation):
            action = super().act(observation)
            state = encode_state(observation.view, observation.me, GRID)
            seen.append((self._tick, self.playing, state, action,
                         behaviour_action(self.playing, observation, FieldGains())))
            return action

    recording = Recording(table, BEHAVIOURS, GRID, 5)
    run_trial(two_v_two, 2, {"player": recording, "defender": resolve_controller(
        "chase", two_v_two, "defender")}, None, TrialOptions(ticks=30))
    assert len(seen) >= 11
    for tick, playing, state, action, expected in seen:
        assert action == expected
        if (tick - 1) % 5 == 0:
            assert playing == BEHAVIOURS[int(np.argmax(table[state]))]


def test_damaged_policy_files_name_the_key(tmp_path):
    path = save_policy_file(QPolicy(table=np.zeros((GRID.states, 3)),
                                    actions=("attack", "defend", "support")),
                            tmp_path / "p.json")
    data = json.loads(path.read_text())
    for key, value, match in (("table", [[0.0]], "table"), ("actions", ["dance"], "actions"),
                              ("version", 9, "version"), ("decision_ticks", 0, "decision")):
        bad = tmp_path / f"bad-{key}.json"
        bad.write_text(json.dumps({**data, key: value}))
        with pytest.raises(SpecError, match=match):
            load_policy_file(bad)


def test_held_out_games_count_wins_and_losses():
    result = play_games("stop", "team_2v2_wall_v1", "chase", games=4, ticks=60)
    assert result.won == 0 and result.games == 4
    assert result.score_rate == -result.lost / 4


def test_cli_trains_resumes_exports_and_plays(tmp_path, capsys):
    run = str(tmp_path / "run")
    args = ["learn", "qlambda", "--world", "team_2v2_wall_v1", "--seed", "2", "--run-dir", run,
            "--ticks", "40", "--checkpoint-every", "2"]
    assert main([*args, "--episodes", "2"]) == 0
    assert main(["learn", "qlambda", "--episodes", "4", "--run-dir", run, "--resume",
                 "--export", str(tmp_path / "out.json")]) == 0
    out = capsys.readouterr().out
    assert "episode 2/2" in out and "episode 4/4" in out and "out.json" in out
    assert main(["trial", "team_2v2_wall_v1", "--player", str(tmp_path / "out.json"),
                 "--ticks", "20"]) == 0
    assert main(["learn", "score", str(tmp_path / "out.json"), "--world", "team_2v2_wall_v1",
                 "--games", "2", "--ticks", "20"]) == 0
    assert "2 held-out games" in capsys.readouterr().out
    # the study's held-out conditions take it as the player, as they take a genome file
    assert main(["evaluate", str(tmp_path / "out.json"), "--trials", "1", "--ticks", "10"]) \
        == 0
    assert "active goalie + defender" in capsys.readouterr().out


@pytest.mark.parametrize("argv, needle", [
    (["--episodes", "0"], "--episodes"),
    (["--episodes", "2", "--world", "nowhere"], "--world nowhere"),
    (["--episodes", "2", "--opponent", "dancer"], "--opponent"),
    (["--episodes", "2", "--export", "policy.txt"], "--export policy.txt"),
    (["--episodes", "2", "--seed", "-1"], "--seed"),
    (["--episodes", "2", "--set", "alpha=2"], "--set alpha=2: must be a number in [0, 1]"),
    (["--episodes", "2", "--set", "history=2.5"], "--set history=2.5: must be a whole"),
    (["--episodes", "2", "--set", "gamma=fast"], "--set gamma=fast: 'fast' is not a number"),
    (["--episodes", "2", "--set", "temperature=1"], "--set temperature=1: expected NAME=VALUE"),
    (["--episodes", "2", "--set", "alpha"], "--set alpha: expected NAME=VALUE"),
    (["--episodes", "2", "--set", "ticks=30"], "--set ticks=30: give --ticks instead"),
])
def test_cli_bad_values_are_one_line_and_exit_2(argv, needle, tmp_path, capsys):
    base = ["learn", "qlambda", "--run-dir", str(tmp_path / "r")]
    if "--world" not in argv:
        base += ["--world", "team_2v2_wall_v1"]
    code = None
    try:
        code = main([*base, *argv])
    except SystemExit as exit_:
        code = exit_.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1
    assert not (tmp_path / "r" / "run.json").exists()


def test_cli_sets_the_learners_settings_and_the_run_keeps_them(tmp_path, capsys):
    run = tmp_path / "run"
    assert main(["learn", "qlambda", "--world", "team_2v2_wall_v1", "--run-dir", str(run),
                 "--ticks", "20", "--episodes", "1", "--quiet", "--set", "alpha=0.02",
                 "--set", "epsilon_min=0.2", "--set", "history=4"]) == 0
    learner = json.loads((run / "run.json").read_text())["learner"]
    assert (learner["alpha"], learner["epsilon_min"], learner["history"]) == (0.02, 0.2, 4)
    assert learner["gamma"] == QLambdaSettings().gamma
    assert main(["learn", "qlambda", "--run-dir", str(run), "--episodes", "2", "--resume",
                 "--quiet"]) == 0
    assert json.loads((run / "run.json").read_text())["learner"] == learner


def test_cli_resume_without_a_run(tmp_path, capsys):
    assert main(["learn", "qlambda", "--episodes", "2", "--run-dir", str(tmp_path),
                 "--resume"]) == 2
    assert "holds no Q(lambda) run" in capsys.readouterr().err


def test_cli_resume_refuses_settings_other_than_the_runs(tmp_path, capsys):
    """A resumed run keeps what it started with: a setting given that it would not use is an
    error, not silently dropped, and the run is left as it was."""
    run = tmp_path / "run"
    base = ["learn", "qlambda", "--run-dir", str(run), "--quiet"]
    assert main([*base, "--world", "team_2v2_wall_v1", "--ticks", "30", "--episodes", "2",
                 "--checkpoint-every", "2"]) == 0
    before = (run / "checkpoint.json").read_bytes()
    capsys.readouterr()
    for extra, needle in ((["--ticks", "40"], "--ticks 40: a resumed run keeps"),
                          (["--seed", "3"], "--seed 3: a resumed run keeps"),
                          (["--world", "team_2v2_wall_v1", "--ticks", "40"],
                           "learner.ticks = 40: the run was started with 30"),
                          (["--world", "team_2v2_wall_v1"],
                           "learner.ticks = 250: the run was started with 30"),
                          (["--set", "alpha=0.5"], "--set alpha=0.5: a resumed run keeps"),
                          (["--world", "team_2v2_wall_v1", "--ticks", "30", "--set",
                            "alpha=0.5"], "learner.alpha = 0.5: the run was started with 0.1")):
        assert main([*base, "--episodes", "4", "--resume", *extra]) == 2
        err = capsys.readouterr().err.strip()
        assert needle in err and len(err.splitlines()) == 1, err
    assert (run / "checkpoint.json").read_bytes() == before
    assert main([*base, "--episodes", "4", "--resume", "--world", "team_2v2_wall_v1",
                 "--ticks", "30"]) == 0


def test_several_opponents_take_turns_by_episode(two_v_two):
    assert training_opponents("stop, chase") == ("stop", "chase")
    with pytest.raises(SpecError, match="opponent"):
        training_opponents("stop,,chase")
    mixed = QLambdaTrainer(two_v_two, "stop,chase", seed=3, settings=SHORT)
    assert [e.trial.scripts["defender"] for e in mixed.envs] == ["stop", "chase"]
    alone = {name: QLambdaTrainer(two_v_two, name, seed=3, settings=SHORT)
             for name in ("stop", "chase")}
    # episode 1 of the mix is episode 1 against chase, from the table episode 0 left
    first = mixed.play_episode(0)
    assert first == alone["stop"].play_episode(0)
    alone["chase"].learner.table[:] = mixed.learner.table
    assert mixed.play_episode(1) == alone["chase"].play_episode(1)
    assert mixed.learner.table.tobytes() == alone["chase"].learner.table.tobytes()


def test_training_carries_no_camera(two_v_two):
    trainer = QLambdaTrainer(two_v_two, "chase", seed=3, settings=SHORT)
    trial = trainer.envs[0].trial
    assert trial.rig is None and trial.seeing == ()


def test_training_cost_sums_the_ticks_and_keeps_the_seconds_over_a_resume(tmp_path):
    settings = RunSettings(world="team_2v2_wall_v1", opponent="chase", seed=5, learner=SHORT)
    train(tmp_path / "run", 2, settings, checkpoint_every=1)
    first = training_cost(tmp_path / "run")
    train(tmp_path / "run", 4, resume=True, checkpoint_every=1)
    cost = training_cost(tmp_path / "run")
    curve = json.loads((tmp_path / "run" / "checkpoint.json").read_text())["curve"]
    assert cost.episodes == 4 and cost.ticks == sum(r["ticks"] for r in curve)
    assert 4 <= cost.ticks <= 4 * SHORT.ticks and first.ticks < cost.ticks
    assert cost.wall_time_s > first.wall_time_s > 0  # the second session adds to the first


def test_training_cost_of_a_run_that_predates_the_wall_record(tmp_path):
    settings = RunSettings(world="team_2v2_wall_v1", opponent="chase", seed=5, learner=SHORT)
    train(tmp_path / "run", 1, settings)
    checkpoint = tmp_path / "run" / "checkpoint.json"
    data = json.loads(checkpoint.read_text())
    del data["wall_time_s"]
    checkpoint.write_text(json.dumps(data))
    assert training_cost(tmp_path / "run").wall_time_s is None
