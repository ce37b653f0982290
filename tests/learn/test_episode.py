"""The environment faces' engine (neatsoccer.learn.live, episode, rewards, bounds), without any
reinforcement-learning library: it plays run_trial's trial bit for bit, its rewards add up to
the fitness module's value, same seed gives same observations and rewards, bad input is one
error naming the key."""

import math
from pathlib import Path

import numpy as np
import pytest

from neatsoccer.control.encoders import make_encoder
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.errors import NeatsoccerError, SpecError
from neatsoccer.fitness.registry import make_fitness
from neatsoccer.kernels import default_kernels
from neatsoccer.learn.bounds import encoder_bounds
from neatsoccer.learn.episode import Episode, to_action
from neatsoccer.learn.live import LiveTrial
from neatsoccer.sim.trial import TrialOptions, run_trial, trial_streams
from neatsoccer.vision.camera import CameraRig
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world
from neatsoccer.world.state import Action

GENOMES = Path(__file__).resolve().parents[1] / "data" / "genomes"
FIELDS = ("poses", "ball", "actions", "breakbeam", "stalled")


@pytest.fixture(scope="module")
def wall2():
    return load_world("phase2_wall_v1")


def play_scripted(episode: Episode, seed: int, scripts: dict[str, str]) -> list[dict]:
    """Play an episode with scripted controllers acting for its agents, each reset from the
    agent's own stream as run_trial would; the per-tick rewards."""
    spec = episode.spec
    streams = trial_streams(seed, spec.robot_names)
    acting = {a: resolve_controller(scripts[a], spec, a) for a in episode.agents}
    episode.reset(seed)
    for agent, controller in acting.items():
        controller.reset(streams[agent])
    rewards = []
    while not episode.trial.over:
        actions = {a: c.act(episode.trial.observation(a)) for a, c in acting.items()}
        rewards.append(episode.step(actions)[1])
    return rewards


@pytest.mark.parametrize("seed", [3, 11])
def test_scripted_agents_reproduce_run_trial(wall2, seed):
    scripts = {"player": "striker", "defender": "chase"}
    episode = Episode(wall2, agents=("player", "defender"), ticks=120)
    rewards = play_scripted(episode, seed, scripts)
    controllers = {n: resolve_controller(s, wall2, n) for n, s in
                   {**scripts, "goalie": "goalie"}.items()}
    expected = run_trial(wall2, seed, controllers, CameraRig(CameraSpec(), ("player", "defender")),
                         TrialOptions(ticks=120))
    got = episode.trial.trace()
    for field in FIELDS:
        assert np.array_equal(getattr(got, field), getattr(expected, field)), field
    assert got.events == expected.events
    for name in ("player", "defender"):
        assert np.array_equal(got.blobs[name], expected.blobs[name])
    # the rewards telescope to the module's value on the whole trial
    for agent, module in (("player", "player_composite"), ("defender", "defender_composite")):
        value = make_fitness(module).evaluate(expected, agent).primary
        assert episode.rewards.value[agent] == value
        assert math.isclose(math.fsum(r[agent] for r in rewards), value, abs_tol=1e-9)
    assert len(rewards) == expected.ticks


def test_a_network_agent_and_a_genome_file_script_reproduce_run_trial(wall2):
    """An evolved network acting for the player through the env, with the defender scripted
    from a genome file (it carries a camera, after the agent's)."""
    player, defender = GENOMES / "phase2-seed1-player.json", GENOMES / "phase2-seed1-defender.json"
    episode = Episode(wall2, agents=("player",), scripted={"defender": str(defender)},
                      ticks=80, fitness="goal_only")
    play_scripted(episode, 5, {"player": str(player)})
    controllers = {"player": resolve_controller(str(player), wall2, "player"),
                   "defender": resolve_controller(str(defender), wall2, "defender"),
                   "goalie": resolve_controller("goalie", wall2, "goalie")}
    expected = run_trial(wall2, 5, controllers, CameraRig(CameraSpec(), ("player", "defender")),
                         TrialOptions(ticks=80))
    got = episode.trial.trace()
    for field in FIELDS:
        assert np.array_equal(getattr(got, field), getattr(expected, field)), field
    assert np.array_equal(got.outputs["defender"], expected.outputs["defender"])


def test_same_seed_same_observations_and_rewards(wall2):
    def run(seed):
        episode = Episode(wall2, encoder="blobs_edges", ticks=40)
        rng = np.random.default_rng(0)  # the same random policy each time
        seen = [episode.reset(seed)]
        rewards = []
        while not episode.trial.over:
            observations, reward, _, _ = episode.step(
                {a: rng.uniform(-1, 1, 3) for a in episode.agents})
            seen.append(observations)
            rewards.append(reward)
        return seen, rewards

    first, again, other = run(7), run(7), run(8)
    assert len(first[0]) == len(again[0])
    for a, b in zip(first[0], again[0], strict=True):
        assert all(np.array_equal(a[k], b[k]) for k in a)
    assert first[1] == again[1]
    assert not all(np.array_equal(a["player"], b["player"])
                   for a, b in zip(first[0], other[0], strict=False))


def test_unseeded_resets_follow_the_last_seed(wall2):
    episode = Episode(wall2, ticks=5)
    episode.reset(4)
    first = episode.reset()
    assert episode.seed == (4, 1)
    episode.reset(4)
    assert np.array_equal(episode.reset()["player"], first["player"])


def test_goal_terminates_and_ticks_truncate(wall2):
    episode = Episode(wall2, agents=("player",), scripted={"defender": "stop"}, ticks=250)
    rewards = play_scripted(episode, 1, {"player": "striker"})
    trace = episode.trial.trace()
    goals = [e for e in trace.events if e.kind == "goal"]
    assert len(goals) == 1 and trace.ticks == goals[0].tick + 1 < 250  # the striker scores
    assert len(rewards) == trace.ticks and episode.trial.over
    short = Episode(wall2, ticks=3)
    short.reset(1)
    results = [short.step({a: [0.0, 0.0, 0.0] for a in short.agents}) for _ in range(3)]
    assert [r[2:] for r in results] == [(False, False), (False, False), (False, True)]


def test_observations_lie_within_the_encoders_bounds(wall2):
    for encoder in ("paper7", "blobs", "blobs_edges", "blobs_edges_motion", "blobs_edges_met",
                    "blobs_aim", "blobs_aim_met", "blob_table"):
        episode = Episode(wall2, encoder=encoder, ticks=30)
        rng = np.random.default_rng(1)
        observations = episode.reset(2)
        while True:
            for agent, seen in observations.items():
                low, high = episode.bounds[agent]
                assert seen.dtype == np.float32 and seen.shape == low.shape, encoder
                assert np.all(low <= seen) and np.all(seen <= high), encoder
            if episode.trial.over:
                break
            observations = episode.step({a: rng.uniform(-1, 1, 3) for a in episode.agents})[0]


def test_bounds_match_every_encoder_input(wall2):
    for name in ("paper7", "blobs", "blobs_edges", "blobs_edges_motion", "blobs_edges_met",
                 "blobs_aim", "blobs_aim_met"):
        encoder = make_encoder(name, wall2, "player")
        low, high = encoder_bounds(encoder)
        assert low.shape == high.shape == (len(encoder.input_names),)
        assert np.all(low < high)


def test_actions_clip_wheels_and_kick_above_half():
    assert to_action([2.0, -3.0, 0.51], "player") == Action(1.0, -1.0, True)
    assert to_action(np.array([0.25, 0.5, 0.5], np.float32), "p") == Action(0.25, 0.5, False)


@pytest.mark.parametrize("value, says", [
    ([0.0, 1.0], r"actions\['player'\] = \[0.0, 1.0\]: must have shape \(3,\)"),
    ([0.0, float("nan"), 0.0], r"actions\['player'\].*finite"),
    ("left", r"actions\['player'\] = 'left'"),
])
def test_a_bad_action_is_one_error_naming_the_agent(value, says):
    with pytest.raises(SpecError, match=says):
        to_action(value, "player")


@pytest.mark.parametrize("settings, says", [
    ({"encoder": "pixels"}, r"encoder = 'pixels': unknown encoder; valid: paper7, .*blob_table"),
    ({"agents": ("striker",)}, r"agents = 'striker': no such robot in world phase2_wall_v1"),
    ({"fitness": "goals"}, r"fitness\['player'\].module = 'goals': unknown fitness module"),
    ({"fitness": {"goalie": "goal_only"}}, r"fitness = 'goalie': not an agent"),
    ({"agents": ("goalie",)}, r"fitness\['goalie'\] = None: there is no default fitness"),
    ({"scripted": {"goalie": "goalkeeper"}}, r"scripted\['goalie'\] = 'goalkeeper'"),
    ({"scripted": {"player": "chase"}}, r"scripted\['player'\] = 'chase': this robot is an "
                                        "agent"),
    ({"ticks": 0}, r"ticks = 0: must be a whole number"),
    ({"act_every": {"player": 4}}, r"act_every\['player'\] = 4: only a scripted robot"),
])
def test_bad_settings_are_one_error_naming_key_and_value(wall2, settings, says):
    with pytest.raises(NeatsoccerError, match=says):
        Episode(wall2, **settings)


def test_an_unknown_world_is_named():
    with pytest.raises(SpecError, match="unknown world"):
        Episode("phase9_v1")


def test_step_needs_every_agent_and_a_reset(wall2):
    episode = Episode(wall2, ticks=5)
    with pytest.raises(RuntimeError, match="reset"):
        episode.trial.step({})
    episode.reset(0)
    with pytest.raises(SpecError, match="actions = 'defender': missing"):
        episode.step({"player": [0, 0, 0]})
    with pytest.raises(SpecError, match="actions = 'goalie': not an agent"):
        episode.step({"player": [0, 0, 0], "defender": [0, 0, 0], "goalie": [0, 0, 0]})


def test_robots_are_read_from_the_world(wall2):
    """Agents are keyed by robot name; a world without a defender has no defender agent."""
    phase1 = load_world("phase1_track_wall_v1")
    episode = Episode(phase1, ticks=3)
    assert episode.agents == ("player",)
    assert set(episode.reset(0)) == {"player"}
    assert LiveTrial(wall2, ("defender",)).scripts == {"player": "stop", "goalie": "goalie"}


@pytest.mark.parametrize("name", ["blobs", "blobs_edges"])
def test_the_row_encoder_gives_the_encoders_inputs_every_tick(wall2, name):
    from neatsoccer.learn.fast_blobs import rows_encoder

    episode = Episode(wall2, encoder=name, ticks=60, rewards=False)
    rng = np.random.default_rng(4)
    episode.reset(6)
    checked = 0
    while not episode.trial.over:
        for agent, encoder in episode.encoders.items():
            seen = episode.trial.observation(agent)
            twin = rows_encoder(encoder, episode.trial.colours)
            assert twin(seen) == encoder.encode(seen)
            checked += sum(seen.blobs[c].seen for c in seen.blobs)
        episode.step({a: rng.uniform(-1, 1, 3) for a in episode.agents})
    assert checked > 60  # blobs were seen, not only the all-unseen case


@pytest.mark.skipif(default_kernels() != "numba", reason="the numba kernels are off")
@pytest.mark.parametrize("name", ["blobs", "blobs_edges"])
def test_the_compiled_row_encoder_gives_the_row_encoders_floats_every_tick(wall2, name):
    from neatsoccer.learn.fast_blobs import compiled_rows_encoder, rows_encoder

    episode = Episode(wall2, encoder=name, ticks=80, rewards=False)
    assert episode._compiled_encode  # what the episode's observations come from
    rng = np.random.default_rng(5)
    episode.reset(7)
    checked = 0
    while not episode.trial.over:
        observations = episode.observations()
        for agent, encoder in episode.encoders.items():
            seen = episode.trial.observation(agent)
            python = np.array(rows_encoder(encoder, episode.trial.colours)(seen),
                              dtype=np.float32)
            twin = compiled_rows_encoder(encoder, episode.trial.colours, "numba")
            for found in (twin(seen.blobs.rows, seen.breakbeam, seen.stalled),
                          observations[agent]):
                assert found.dtype == np.float32 and found.tobytes() == python.tobytes()
            checked += sum(seen.blobs[c].seen for c in seen.blobs)
        episode.step({a: rng.uniform(-1, 1, 3) for a in episode.agents})
    assert checked > 80
    assert compiled_rows_encoder(episode.encoders["player"], episode.trial.colours,
                                 "numpy") is None


def test_without_an_encoder_the_agents_carry_no_camera_and_play_the_same_trial(wall2):
    scripts = {"player": "striker", "defender": "chase"}
    seeing = Episode(wall2, agents=("player", "defender"), ticks=60)
    blind = Episode(wall2, agents=("player", "defender"), encoder=None, rewards=False,
                    ticks=60)
    with pytest.raises(SpecError, match="encoder"):
        Episode(wall2, encoder=None)  # the composite rewards read the agents' cameras
    assert blind.trial.rig is None and blind.input_names == {"player": (), "defender": ()}
    assert all(low.shape == (0,) for low, _ in blind.bounds.values())
    play_scripted(seeing, 5, scripts)
    play_scripted(blind, 5, scripts)
    assert all(o.shape == (0,) for o in blind.observations().values())
    for field in FIELDS:
        assert np.array_equal(getattr(seeing.trial.trace(), field),
                              getattr(blind.trial.trace(), field)), field
    assert blind.trial.trace().blobs == {}
