"""The command line through its real entry points."""

import subprocess
import sys
from pathlib import Path

from neatsoccer.cli import main

WORLDS = Path(__file__).resolve().parents[1] / "worlds"


def test_worlds_lists_one_line_each(capsys):
    assert main(["worlds"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == len(list(WORLDS.glob("*.toml")))
    assert any(line.startswith("phase2_v1 ") for line in lines)


def test_check_world_ok(capsys):
    assert main(["check-world", str(WORLDS / "phase1_track_v1.toml"), "--scenarios", "3",
                 "--ticks", "50"]) == 0
    assert "ok" in capsys.readouterr().out


def test_check_world_bad_file_is_one_line_and_exit_2(tmp_path, capsys):
    bad = tmp_path / "phase1_static_v1.toml"
    bad.write_text((WORLDS / "phase1_static_v1.toml").read_text().replace(
        "width = 4.0", "width = -1.0", 1))
    assert main(["check-world", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert str(bad) in err and "field.width = -1.0" in err


def test_bad_command_line_value_is_one_line_and_exit_2():
    result = subprocess.run([sys.executable, "-m", "neatsoccer", "trial", "--seed", "minus"],
                            capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "--seed" in result.stderr


def test_trial_runs_through_module_entry_point():
    result = subprocess.run([sys.executable, "-m", "neatsoccer", "trial", "phase2_v1", "--seed",
                             "3", "--ticks", "30"], capture_output=True, text=True, check=True)
    assert result.stdout.startswith("world phase2_v1, scenario seed 3")
    assert " s; " in result.stdout.splitlines()[-1]


def test_trial_prints_events_and_saves_last_frame(tmp_path, capsys):
    import cv2

    png = tmp_path / "last.png"
    assert main(["trial", "phase1_static_v1", "--seed", "1", "--ticks", "60", "--png",
                 str(png)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("world phase1_static_v1, scenario seed 1: player = chase")
    assert "goalie = goalie:static" in out
    image = cv2.imread(str(png))
    assert image is not None and image.shape[1] > 300


def test_trial_with_a_bad_controller_name(capsys):
    assert main(["trial", "--goalie", "goalie:sleepy"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--goalie = 'goalie:sleepy'" in err


def test_snapshot_writes_png_and_rejects_other_names(tmp_path, capsys):
    import cv2

    out = tmp_path / "scene.png"
    assert main(["snapshot", "phase2_v1", "--seed", "2", "--out", str(out)]) == 0
    assert cv2.imread(str(out)) is not None
    assert main(["snapshot", "phase2_v1", "--out", str(tmp_path / "scene.jpg")]) == 2
    assert "give a .png file name" in capsys.readouterr().err


def test_sigterm_is_reported_as_such_even_when_a_library_turns_it_into_ctrl_c(
        tmp_path, capsys, monkeypatch):
    """Ray's ``ray.get`` runs signal handlers itself and re-raises what they raise as a plain
    KeyboardInterrupt; the command must still say SIGTERM and exit 143, and Ctrl-C 130."""
    import os
    import signal

    from neatsoccer.cli import Terminated
    from neatsoccer.evolution.loop import Coevolution

    def like_ray(self):
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            signal.sigtimedwait([], 0)  # let the handler run here, as a blocking call would
        except Terminated:
            raise KeyboardInterrupt() from None

    monkeypatch.setattr(Coevolution, "run", like_ray)
    args = ["evolve", "configs/phase1.toml", "--quiet", "--run-dir"]
    assert main([*args, str(tmp_path / "a")]) == 128 + signal.SIGTERM
    assert "terminated (SIGTERM)" in capsys.readouterr().err

    def ctrl_c(self):
        raise KeyboardInterrupt()

    monkeypatch.setattr(Coevolution, "run", ctrl_c)
    assert main([*args, str(tmp_path / "b")]) == 130
    assert "interrupted" in capsys.readouterr().err


def test_a_reader_that_goes_away_ends_the_command_quietly():
    # The pipe is closed before the command writes its first line, as `| head -0` would.
    child = subprocess.Popen([sys.executable, "-m", "neatsoccer.cli", "worlds"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    child.stdout.close()
    err = child.stderr.read().decode()
    assert child.wait(timeout=120) == 141 and "Traceback" not in err, err
