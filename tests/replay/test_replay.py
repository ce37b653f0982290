"""replay writes videos that decode, with the expected frame count; bad paths fail first."""

import math

import cv2
import pytest
from PIL import Image

from neatsoccer.cli import main


def expected_frames(ticks_played, every):
    return math.ceil(ticks_played / every) + 1  # every k-th tick, plus the final state


def ticks_of(output):
    # "no goal in 3.0 s" / "goal in the left goal at 1.2 s": the trial's played length
    line = [text for text in output.splitlines() if "goal" in text and ";" in text][-1]
    seconds = float(line.split(" s")[0].split()[-1])
    return round(seconds / 0.1) + (1 if line.startswith("goal") else 0)


def test_gif_decodes_with_expected_frames(tmp_path, capsys):
    out = tmp_path / "demo.gif"
    assert main(["replay", "chase", "--world", "phase1_track_v1", "--ticks", "30",
                 "--out", str(out), "--frame-every", "3"]) == 0
    printed = capsys.readouterr().out
    played = ticks_of(printed)
    with Image.open(out) as gif:
        assert gif.n_frames == expected_frames(played, 3)
        assert gif.size[0] > 100 and gif.size[1] > 100
    assert f"{expected_frames(played, 3)} frames" in printed


def test_mp4_decodes_with_expected_frames(tmp_path, capsys):
    out = tmp_path / "demo.mp4"
    assert main(["replay", "chase", "--world", "phase2_v1", "--ticks", "20", "--trials", "2",
                 "--seed", "4", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    video = cv2.VideoCapture(str(out))
    count = 0
    while True:
        ok, frame = video.read()
        if not ok:
            break
        assert frame.shape[0] > 100
        count += 1
    summaries = [text for text in printed.splitlines() if " s; " in text]
    assert len(summaries) == 2
    assert count == int(printed.strip().split(": ")[-1].split()[0]) > 2 * 20


def test_without_out_prints_events(capsys):
    assert main(["replay", "chase", "--world", "phase1_static_v1", "--ticks", "40"]) == 0
    assert "world phase1_static_v1, scenario seed 0" in capsys.readouterr().out


@pytest.mark.parametrize("name, message", [
    ("demo.avi", "give a .mp4 or .gif"),
    ("missing/demo.gif", "no folder"),
])
def test_bad_output_fails_before_playing(tmp_path, capsys, name, message):
    assert main(["replay", "chase", "--out", str(tmp_path / name)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_foreign_genome_file(tmp_path, capsys):
    bad = tmp_path / "x.json"
    bad.write_text('{"format": "other"}')
    assert main(["replay", str(bad)]) == 2
    assert "not a neatsoccer genome file" in capsys.readouterr().err
