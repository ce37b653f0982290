"""The PettingZoo and Gymnasium faces pass their libraries' own checks, keep the seed's
promise, and say which extra to install when the libraries are missing."""

import importlib.util
import os
import subprocess
import sys

import numpy as np
import pytest

if os.environ.get("CI") and not all(importlib.util.find_spec(m) for m in
                                    ("pettingzoo", "gymnasium")):
    pytest.fail("CI must test the environment faces: install neatsoccer[env]", pytrace=False)
pettingzoo = pytest.importorskip("pettingzoo")
gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402
from pettingzoo.test import parallel_api_test  # noqa: E402

from neatsoccer.learn import SoccerEnv, SoccerParallelEnv, parallel_env  # noqa: E402


def test_parallel_env_passes_pettingzoos_api_test():
    env = parallel_env("phase2_wall_v1", encoder="blobs_edges", ticks=30)
    parallel_api_test(env, num_cycles=40)  # more cycles than ticks: it sees episodes end


def test_parallel_env_with_the_blob_table_passes_too():
    env = SoccerParallelEnv("phase1_track_wall_v1", encoder="blob_table", ticks=12)
    assert env.possible_agents == ["player"]
    assert env.observation_space("player").shape == (6, 6)
    parallel_api_test(env, num_cycles=15)


def test_gym_env_passes_gymnasiums_check_env():
    env = SoccerEnv("phase2_wall_v1", agent="player", ticks=20)
    check_env(env, skip_render_check=True)


def episode_record(env, seed):
    observations, _ = env.reset(seed=seed)
    record = [observations]
    rng = np.random.default_rng(3)
    while env.agents:
        step = env.step({a: rng.uniform(-1, 1, 3) for a in env.agents})
        record.append(step)
    return record


def test_parallel_env_same_seed_same_episode_bit_for_bit():
    env = parallel_env(ticks=25)
    first, again = episode_record(env, 9), episode_record(env, 9)
    assert len(first) == len(again) == 26
    for a, b in zip(first[0], again[0], strict=True):
        assert np.array_equal(first[0][a], again[0][b])
    for step, other in zip(first[1:], again[1:], strict=True):
        observations, rewards, terminations, truncations, infos = step
        assert all(np.array_equal(observations[k], other[0][k]) for k in observations)
        assert (rewards, terminations, truncations, infos) == other[1:]
    assert first[-1][3] == {"player": True, "defender": True}  # out of ticks: truncated
    assert any(r != 0.0 for step in first[1:] for r in step[1].values())


def test_a_goal_terminates_every_agent():
    env = parallel_env(agents=["player"], scripted={"defender": "stop"}, ticks=250)
    from neatsoccer.control.resolve import resolve_controller
    from neatsoccer.sim.trial import trial_streams

    striker = resolve_controller("striker", env.episode.spec, "player")
    env.reset(seed=1)
    striker.reset(trial_streams(1, env.episode.spec.robot_names)["player"])
    while env.agents:
        action = striker.act(env.observation_of("player"))
        _, rewards, terminations, truncations, infos = env.step(
            {"player": [action.left, action.right, 1.0 if action.kick else 0.0]})
    assert terminations == {"player": True} and truncations == {"player": False}
    # the actions went in as arrays; the trial is run_trial's all the same
    from neatsoccer.sim.trial import TrialOptions, run_trial
    from neatsoccer.vision.camera import CameraRig
    from neatsoccer.vision.spec import CameraSpec

    spec = env.episode.spec
    controllers = {n: resolve_controller(s, spec, n) for n, s in
                   (("player", "striker"), ("defender", "stop"), ("goalie", "goalie"))}
    expected = run_trial(spec, 1, controllers, CameraRig(CameraSpec(), ("player",)),
                         TrialOptions(ticks=250))
    trace = env.trace()
    assert trace.events == expected.events and trace.ticks == expected.ticks < 250
    for field in ("poses", "ball", "actions", "breakbeam", "stalled"):
        assert np.array_equal(getattr(trace, field), getattr(expected, field)), field
    assert infos["player"]["fitness"] == \
        env.episode.rewards.fitness["player"].evaluate(expected, "player").primary


def test_gym_env_rewards_add_up_to_the_fitness():
    env = SoccerEnv("phase2_wall_v1", ticks=40, fitness="player_composite")
    env.reset(seed=2)
    total, done = 0.0, False
    rng = np.random.default_rng(0)
    while not done:
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 3))
        total += reward
        done = terminated or truncated
    assert info["tick"] == 40
    assert total == pytest.approx(info["fitness"], abs=1e-9)
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0, 0, 0])


def test_without_the_libraries_the_error_names_the_extra():
    code = ("import sys; sys.modules['pettingzoo'] = None\n"
            "import neatsoccer.learn as learn\n"
            "from neatsoccer.learn.episode import Episode\n"  # the engine needs no library
            "try:\n    learn.SoccerParallelEnv\n"
            "except Exception as exc:\n    print(type(exc).__name__, exc)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.startswith("NeatsoccerError")
    assert "pip install 'neatsoccer[env]'" in out and "pettingzoo" in out


def test_the_guides_example_runs_as_written(tmp_path):
    import re
    from pathlib import Path

    guide = Path(__file__).resolve().parents[2] / "docs" / "guide.md"
    blocks = [code for code in re.findall(r"```python\n(.*?)```", guide.read_text("utf-8"),
                                          re.DOTALL) if code.startswith("# learn_example.py")]
    assert len(blocks) == 1
    (tmp_path / "learn_example.py").write_text(blocks[0], encoding="utf-8")
    done = subprocess.run([sys.executable, "learn_example.py"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert len(lines) == 3
    assert all(re.match(r"episode \d: \d+ ticks, returns \{'player': -?[\d.]+, 'defender': ",
                        line) for line in lines), lines
