"""A genome file records the camera it was evolved with, and held-out play judges it so."""

import dataclasses
import json
from argparse import Namespace
from pathlib import Path

import numpy as np
import pytest

from neatsoccer.cli import main
from neatsoccer.control.genome_file import load_genome_file, save_genome_file
from neatsoccer.errors import SpecError
from neatsoccer.evaluation.benchmark import (
    Condition,
    EvaluationJob,
    held_out_trial,
    recorded_camera,
    scored_by_trial,
)
from neatsoccer.vision.spec import NOISE_OFF, CameraSpec

ROOT = Path(__file__).resolve().parents[2]
GENOMES = ROOT / "tests" / "data" / "genomes"
PLAYER = GENOMES / "phase2_wall_refined-player.json"
DECAY = CameraSpec(decay_ticks=3, fov_deg=70.0)


def with_camera(tmp_path, camera, name="decay.json"):
    record = dataclasses.replace(load_genome_file(PLAYER), camera=camera)
    return str(save_genome_file(record, tmp_path / name))


def test_a_recorded_camera_saves_and_loads_and_the_default_is_not_written(tmp_path):
    path = with_camera(tmp_path, DECAY)
    assert load_genome_file(path).camera == DECAY
    assert json.loads(Path(path).read_text())["camera"]["decay_ticks"] == 3
    plain = with_camera(tmp_path, None, "plain.json")
    assert "camera" not in json.loads(Path(plain).read_text())
    assert load_genome_file(plain).camera is None


def test_a_bad_recorded_camera_names_the_file_and_key(tmp_path, capsys):
    path = Path(with_camera(tmp_path, DECAY))
    data = json.loads(path.read_text())
    data["camera"]["decay_ticks"] = -1
    path.write_text(json.dumps(data))
    before = path.read_text()
    with pytest.raises(SpecError, match=r"decay.json: camera.decay_ticks = -1"):
        load_genome_file(path)
    assert main(["evaluate", str(path), "--trials", "1"]) == 2
    assert "camera.decay_ticks" in capsys.readouterr().err.strip().splitlines()[-1]
    assert path.read_text() == before


def test_held_out_play_uses_the_players_recorded_camera(tmp_path):
    path = with_camera(tmp_path, DECAY)
    assert recorded_camera(path) == DECAY
    assert recorded_camera(str(PLAYER)) == CameraSpec() == recorded_camera("chase")
    assert EvaluationJob.of(path, "chase", None, 50, 4, 3).camera == DECAY
    # An explicit camera wins.
    quiet = CameraSpec(noise=NOISE_OFF)
    assert EvaluationJob.of(path, "chase", quiet, 50, 4, 3).camera == quiet
    conditions = (Condition("phase1_track_wall_v1", "track", False),)
    assert scored_by_trial(path, conditions, 4, seed=3, ticks=80) == scored_by_trial(
        str(PLAYER), conditions, 4, seed=3, ticks=80, camera=DECAY)
    # The trace shows the recorded camera: a wider view than the default's sees other blobs.
    job = EvaluationJob.of(path, "chase", None, 80, 4, 3)
    default = EvaluationJob.of(str(PLAYER), "chase", None, 80, 4, 3)
    ours, theirs = held_out_trial(job, 0, conditions[0], 0)[0], \
        held_out_trial(default, 0, conditions[0], 0)[0]
    assert not np.array_equal(ours.blobs["player"], theirs.blobs["player"])


def test_a_defender_recorded_with_another_camera_is_refused(tmp_path, capsys):
    player = with_camera(tmp_path, DECAY)
    other = with_camera(tmp_path, CameraSpec(decay_ticks=5), "other.json")
    shipped = str(GENOMES / "phase2-seed1-defender.json")  # records no camera
    assert recorded_camera(player, player) == DECAY
    assert recorded_camera(player, shipped) == DECAY  # it plays through the player's camera
    for mine in (player, str(PLAYER)):  # the default camera is a camera too
        with pytest.raises(SpecError, match="other.json: camera"):
            recorded_camera(mine, other)
    # A scripted player has no camera of its own: the defender's is the trial's.
    assert recorded_camera("chase", other) == CameraSpec(decay_ticks=5)
    assert recorded_camera("striker", None) == CameraSpec()
    assert main(["evaluate", player, "--defender", other, "--trials", "1"]) == 2
    assert "other.json: camera" in capsys.readouterr().err.strip().splitlines()[-1]


def test_the_command_line_options_apply_on_top_of_the_recorded_camera(tmp_path, capsys):
    from neatsoccer.cli import _camera_spec

    path = with_camera(tmp_path, DECAY)
    image = _camera_spec(Namespace(camera="image", no_noise=False), path)
    assert image == dataclasses.replace(DECAY, mode="image")
    quiet = _camera_spec(Namespace(camera=None, no_noise=True), path)
    assert quiet == dataclasses.replace(DECAY, noise=NOISE_OFF)
    assert _camera_spec(Namespace(camera=None, no_noise=False), str(PLAYER)) == CameraSpec()
    assert main(["evaluate", path, "--world", "phase1_track_wall_v1", "--trials", "2",
                 "--camera", "image", "--json", "--ticks", "30"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["camera"] == "image" and shown["camera_spec"]["decay_ticks"] == 3
    assert main(["evaluate", path, "--world", "phase1_track_wall_v1", "--trials", "1",
                 "--ticks", "10"]) == 0
    assert "analytic camera (fov_deg 70.0, decay_ticks 3)" in capsys.readouterr().out


def test_trial_and_replay_play_the_recorded_camera(tmp_path, monkeypatch):
    import neatsoccer.cli as cli

    path = with_camera(tmp_path, DECAY)
    seen = []
    real = cli._camera_spec
    monkeypatch.setattr(cli, "_camera_spec", lambda *a: seen.append(real(*a)) or seen[-1])
    assert main(["trial", "phase1_track_wall_v1", "--player", path, "--ticks", "5"]) == 0
    assert main(["replay", path, "--world", "phase1_track_wall_v1", "--ticks", "5"]) == 0
    assert seen == [DECAY, DECAY]


def test_a_file_named_like_a_built_in_controller_is_still_the_built_in(tmp_path, monkeypatch,
                                                                         capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "chase").write_text("not a genome")
    assert main(["trial", "phase1_track_wall_v1", "--ticks", "5"]) == 0


def test_default_noise_judges_a_player_trained_with_more_noise_with_the_sensors(tmp_path,
                                                                               capsys):
    noisy = dataclasses.replace(DECAY, noise=dataclasses.replace(CameraSpec().noise,
                                                                 blob_jitter_px=2.0))
    path = with_camera(tmp_path, noisy)
    args = ["evaluate", path, "--trials", "1", "--world", "phase1_static_v1"]
    assert main([*args, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["camera_spec"]["noise"]["blob_jitter_px"] == 2.0
    assert main([*args, "--json", "--default-noise"]) == 0
    spec = json.loads(capsys.readouterr().out)["camera_spec"]
    assert spec["noise"] == dataclasses.asdict(CameraSpec().noise)
    assert spec["decay_ticks"] == 3  # the rest of the recorded camera stays
    # The header names what differs from the default camera, noise included.
    assert main(args) == 0
    assert "blob_jitter_px 2.0" in capsys.readouterr().out.splitlines()[0]
    assert main([*args, "--no-noise"]) == 0
    assert "no noise" in capsys.readouterr().out.splitlines()[0]
    with pytest.raises(SystemExit) as exit_info:
        main([*args, "--no-noise", "--default-noise"])
    assert exit_info.value.code == 2
