"""Faults while writing: a full disk (and a read-only or unwritable folder) at each kind of
write ends the command with one line on stderr and exit status 2, leaves no temporary file,
leaves the last good checkpoint intact, and the run then resumes to exactly the run that
never failed.

The fault is injected at the write primitive: every file a run saves goes through
:func:`neatsoccer.atomic.atomic_write`, which fsyncs its temporary file before renaming it, and
that fsync is where a full disk shows itself; copies and pictures fail in ``shutil.copyfile``
and Pillow's ``save``, after writing half a file, as they would.
"""

import errno
import json
import os
import shutil
from pathlib import Path

import pytest
from bad_input_corpus import write_tiny_experiment

from neatsoccer.cli import main
from neatsoccer.evolution.stats import deterministic_part
from neatsoccer.evolution.storage import checkpoint_paths, list_checkpoints, load_checkpoint

REAL_FSYNC = os.fsync


class FullDisk:
    """os.fsync that fails (the disk is full from then on) once the ``nth`` temporary file
    for a target called ``name`` is synced."""

    def __init__(self, name: str, nth: int = 1, code: int = errno.ENOSPC) -> None:
        self.name, self.nth, self.code, self.seen = name, nth, code, 0

    def __call__(self, fd: int) -> None:
        try:
            base = os.path.basename(os.readlink(f"/proc/self/fd/{fd}"))
        except OSError:
            base = ""
        if base.startswith(f".{self.name}.") and base.endswith(".tmp"):
            self.seen += 1
            if self.seen >= self.nth:
                raise OSError(self.code, os.strerror(self.code))
        REAL_FSYNC(fd)


def half_then_full(code: int = errno.ENOSPC):
    """A replacement for a function that writes ``dst``/``fp``: half a file, then the error."""
    def write(*args, **kwargs):
        target = args[1] if len(args) > 1 and isinstance(args[1], (str, Path)) else args[0]
        if isinstance(target, (str, Path)):
            Path(target).write_bytes(b"half a file")
        raise OSError(code, os.strerror(code))
    return write


def stats_of(run_dir: Path) -> list[dict]:
    return [deterministic_part(json.loads(line))
            for line in (run_dir / "statistics.jsonl").read_text().splitlines()]


def temporary_files(folder: Path) -> list[str]:
    return sorted(str(p) for p in folder.rglob("*") if p.name.endswith(".tmp")
                  or ".tmp." in p.name or p.name.startswith(".neatsoccer-probe"))


def one_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


@pytest.fixture(scope="module")
def straight(tmp_path_factory):
    """The tiny experiment's run, never interrupted: what every resumed run must equal."""
    folder = tmp_path_factory.mktemp("straight")
    experiment = write_tiny_experiment(folder / "exp")
    assert main(["evolve", str(experiment), "--run-dir", str(folder / "run"), "--quiet"]) == 0
    return stats_of(folder / "run")


RUN_WRITES = [
    # (kind, target name, nth write of it that fails, the errno, the newest good checkpoint)
    ("checkpoint data", "gen-00001.pkl", 1, errno.ENOSPC, 0),
    ("checkpoint manifest", "gen-00001.json", 1, errno.ENOSPC, 0),
    ("final checkpoint", "gen-00002.pkl", 1, errno.ENOSPC, 1),
    ("statistics", "statistics.jsonl", 2, errno.ENOSPC, 1),
    ("champion", "player.json", 2, errno.ENOSPC, 1),
    ("champion of the generation", "defender-gen0000.json", 1, errno.ENOSPC, 0),
    ("checkpoint, read-only file system", "gen-00001.pkl", 1, errno.EROFS, 0),
    ("statistics, permission denied", "statistics.jsonl", 1, errno.EACCES, 0),
]


@pytest.mark.parametrize("kind, name, nth, code, good", RUN_WRITES,
                         ids=[w[0] for w in RUN_WRITES])
def test_a_fault_during_a_run_is_one_line_and_the_run_resumes_exactly(
        tmp_path, capsys, monkeypatch, straight, kind, name, nth, code, good):
    experiment = write_tiny_experiment(tmp_path / "exp")
    run_dir = tmp_path / "run"
    fault = FullDisk(name, nth, code)
    monkeypatch.setattr(os, "fsync", fault)
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet"]) == 2
    assert fault.seen >= 1, f"the {kind} write never happened"
    line = one_line(capsys)
    assert name in line and os.strerror(code) in line, line
    assert temporary_files(run_dir) == []
    generations = list_checkpoints(run_dir / "checkpoints")
    assert generations[-1] == good, generations
    assert load_checkpoint(checkpoint_paths(run_dir / "checkpoints", good)[1])["generation"] \
        == good
    assert not checkpoint_paths(run_dir / "checkpoints", good + 1)[0].exists()  # no orphan

    monkeypatch.setattr(os, "fsync", REAL_FSYNC)  # room again
    assert main(["resume", str(run_dir), "--quiet"]) == 0
    assert stats_of(run_dir) == straight


@pytest.mark.parametrize("name", ["experiment.json", "neat_player.ini", "phase2_v1.toml"])
def test_a_fault_while_setting_up_a_run_leaves_no_run_directory(tmp_path, capsys, monkeypatch,
                                                                 name):
    experiment = write_tiny_experiment(tmp_path / "exp")
    run_dir = tmp_path / "runs" / "new"
    if name == "experiment.json":
        monkeypatch.setattr(os, "fsync", FullDisk(name))
    else:
        real_copy = shutil.copyfile

        def copy(src, dst, **kwargs):
            if Path(dst).name == name:
                return half_then_full()(src, dst)
            return real_copy(src, dst, **kwargs)

        monkeypatch.setattr(shutil, "copyfile", copy)
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet"]) == 2
    line = one_line(capsys)
    assert f"cannot start the run in {run_dir}" in line and "No space left" in line, line
    assert not (tmp_path / "runs").exists()  # what the setup made, it removed
    monkeypatch.undo()
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet"]) == 0


def test_a_fault_while_exporting_leaves_the_run_whole(tmp_path, capsys, monkeypatch, straight):
    experiment = write_tiny_experiment(tmp_path / "exp")
    run_dir, exported = tmp_path / "run", tmp_path / "genomes"
    monkeypatch.setattr(os, "fsync", FullDisk("tiny-seed5-player.json"))
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet", "--export",
                 "--export-dir", str(exported)]) == 2
    line = one_line(capsys)
    assert "tiny-seed5-player.json: cannot write genome file (No space left" in line, line
    assert temporary_files(tmp_path) == []
    assert stats_of(run_dir) == straight and list_checkpoints(run_dir / "checkpoints")[-1] == 2
    monkeypatch.undo()
    checkpoint = checkpoint_paths(run_dir / "checkpoints", 2)[0]
    written = checkpoint.stat().st_mtime_ns
    assert main(["resume", str(run_dir), "--quiet", "--export", "--export-dir",
                 str(exported)]) == 0
    assert (exported / "tiny-seed5-player.json").is_file()
    assert checkpoint.stat().st_mtime_ns == written  # a finished run's checkpoint stays


def test_a_fault_while_resume_rewrites_the_run_config_changes_nothing(tmp_path, capsys,
                                                                      monkeypatch, straight):
    experiment = write_tiny_experiment(tmp_path / "exp")
    run_dir = tmp_path / "run"
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet"]) == 0
    before = (run_dir / "experiment.json").read_bytes()
    monkeypatch.setattr(os, "fsync", FullDisk("experiment.json"))
    assert main(["resume", str(run_dir), "--generations", "3", "--quiet"]) == 2
    assert "experiment.json: No space left on device" in one_line(capsys)
    assert (run_dir / "experiment.json").read_bytes() == before
    assert temporary_files(run_dir) == [] and stats_of(run_dir) == straight


def test_resume_refuses_fewer_generations_and_leaves_a_finished_run_as_it_was(
        tmp_path, capsys, straight):
    experiment = write_tiny_experiment(tmp_path / "exp")
    run_dir = tmp_path / "run"
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet"]) == 0
    files = {p: p.read_bytes() for p in run_dir.rglob("*") if p.is_file()
             and p.name != "statistics.jsonl"}
    times = {p: p.stat().st_mtime_ns for p in files}
    capsys.readouterr()
    assert main(["resume", str(run_dir), "--generations", "1", "--quiet"]) == 2
    assert "--generations 1: the run has already played 2 generations" in one_line(capsys)
    assert main(["resume", str(run_dir), "--quiet"]) == 0
    assert main(["resume", str(run_dir), "--generations", "2", "--quiet"]) == 0
    assert {p: p.read_bytes() for p in files} == files
    assert {p: p.stat().st_mtime_ns for p in files} == times  # not even rewritten alike
    assert stats_of(run_dir) == straight


@pytest.mark.parametrize("out", ["x.gif", "x.mp4"])
def test_a_fault_while_writing_a_replay_leaves_no_file(tmp_path, capsys, monkeypatch, out):
    from PIL import Image

    target = tmp_path / out
    target.write_bytes(b"an older replay")
    if out.endswith(".gif"):
        monkeypatch.setattr(Image.Image, "save", lambda self, fp, *a, **k:
                            half_then_full()(fp))
    else:
        import cv2

        class FullWriter:
            def __init__(self, path, *args):
                self.path = path

            def isOpened(self):
                return True

            def write(self, frame):
                Path(self.path).write_bytes(b"half")
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

        monkeypatch.setattr(cv2, "VideoWriter", FullWriter)
    genome = Path(__file__).parent / "inputs" / "player.json"
    assert main(["replay", str(genome), "--out", str(target), "--ticks", "3"]) == 2
    line = one_line(capsys)
    assert f"{target}: cannot write the replay (No space left on device)" in line, line
    assert target.read_bytes() == b"an older replay"
    assert sorted(p.name for p in tmp_path.iterdir()) == [out]


def test_a_fault_while_writing_a_picture_leaves_no_file(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(os, "fsync", FullDisk("x.png"))
    assert main(["snapshot", "phase2_v1", "--out", str(tmp_path / "x.png")]) == 2
    assert "x.png: cannot write the picture (No space left on device)" in one_line(capsys)
    assert list(tmp_path.iterdir()) == []


def test_resume_in_a_folder_that_cannot_be_written_is_one_line(tmp_path, capsys, monkeypatch):
    import tempfile

    experiment = write_tiny_experiment(tmp_path / "exp")
    run_dir = tmp_path / "run"
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet",
                 "--generations", "1"]) == 0
    files = {p: p.read_bytes() for p in run_dir.rglob("*") if p.is_file()}

    def denied(*args, **kwargs):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES))

    monkeypatch.setattr(tempfile, "mkstemp", denied)  # as a read-only or foreign folder
    capsys.readouterr()
    assert main(["resume", str(run_dir), "--generations", "2", "--quiet"]) == 2
    line = one_line(capsys)
    assert f"{run_dir}: cannot resume the run: the folder is not writable (Permission " \
        "denied)" in line, line
    assert {p: p.read_bytes() for p in run_dir.rglob("*") if p.is_file()} == files
