"""A run killed at any point (SIGKILL mid-checkpoint, Ctrl-C, a random moment) and resumed ends
exactly like the same run left alone."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from neatsoccer.cli import main
from neatsoccer.evolution.stats import deterministic_part

KILLER = r"""
import os, signal, sys
target_suffix, target_count = os.environ["KILL_SUFFIX"], int(os.environ["KILL_COUNT"])
real_replace, seen = os.replace, [0]
def replace(src, dst):
    # Called by atomic_write once the temporary file is complete and fsynced, just before it
    # replaces the target: dying here is dying in the middle of writing a checkpoint.
    if "checkpoints" in str(dst) and str(dst).endswith(target_suffix):
        seen[0] += 1
        if seen[0] == target_count:
            os.kill(os.getpid(), signal.SIGKILL)
    return real_replace(src, dst)
os.replace = replace
from neatsoccer.cli import main
sys.exit(main(sys.argv[1:]))
"""

GENERATIONS = 4


def stats_of(run_dir):
    return [deterministic_part(json.loads(line))
            for line in (run_dir / "statistics.jsonl").read_text().splitlines()]


def champion_files(run_dir):
    out = {}
    for role in ("player", "defender"):
        data = json.loads((run_dir / "champions" / f"{role}.json").read_text())
        out[role] = (data["network"], data["genome"], data["fitness"], data["generation"])
    return out


@pytest.fixture
def experiment(tiny_experiment):
    return tiny_experiment(generations=GENERATIONS)


@pytest.fixture
def straight(experiment, tmp_path):
    run_dir = tmp_path / "straight"
    assert main(["evolve", str(experiment), "--run-dir", str(run_dir), "--quiet"]) == 0
    return stats_of(run_dir), champion_files(run_dir)


def cli(*args, env=None, **kwargs):
    return subprocess.Popen([sys.executable, "-c", KILLER if env else
                             "import sys; from neatsoccer.cli import main; "
                             "sys.exit(main(sys.argv[1:]))", *map(str, args)],
                            env={**os.environ, **(env or {})}, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, **kwargs)


def resume_and_compare(run_dir, straight):
    assert main(["resume", str(run_dir), "--quiet"]) == 0
    assert stats_of(run_dir) == straight[0]
    assert champion_files(run_dir) == straight[1]


@pytest.mark.parametrize("suffix, count", [(".pkl", 2), (".json", 2), (".pkl", 4)],
                         ids=["data-of-2nd", "manifest-of-2nd", "data-of-last"])
def test_sigkill_while_writing_a_checkpoint(experiment, tmp_path, straight, suffix, count):
    run_dir = tmp_path / "killed"
    process = cli("evolve", experiment, "--run-dir", run_dir, "--quiet",
                  env={"KILL_SUFFIX": suffix, "KILL_COUNT": str(count)})
    process.wait(timeout=300)
    assert process.returncode == -signal.SIGKILL
    resume_and_compare(run_dir, straight)


def test_sigkill_at_a_random_moment_repeatedly(tiny_experiment, tmp_path):
    # Long enough that every kill below lands mid-run: each waits for one more generation in
    # the statistics, then up to 0.3 s more (a tiny generation takes about 0.1 s).
    experiment = tiny_experiment(generations=24)
    assert main(["evolve", str(experiment), "--run-dir", str(tmp_path / "straight"),
                 "--quiet"]) == 0
    straight = stats_of(tmp_path / "straight"), champion_files(tmp_path / "straight")
    run_dir = tmp_path / "random"
    delays = iter([0.12, 0.3, 0.05, 0.22, 0.17, 0.08, 0.27])
    args = ("evolve", experiment, "--run-dir", run_dir, "--quiet", "--resume")
    kills = 0
    for delay in delays:
        done = _lines(run_dir / "statistics.jsonl")
        process = cli(*args)
        # Kill only once the run is under way: a generation more than before this start.
        deadline = time.monotonic() + 120
        while process.poll() is None and _lines(run_dir / "statistics.jsonl") <= done \
                and time.monotonic() < deadline:
            time.sleep(0.02)
        time.sleep(delay)
        if process.poll() is not None:
            assert process.returncode == 0, process.stderr.read()
            break
        process.kill()
        process.wait()
        kills += 1
    assert kills >= 1
    resume_and_compare(run_dir, straight)


def test_ctrl_c_checkpoints_and_resumes(experiment, tmp_path, straight):
    run_dir = tmp_path / "interrupted"
    process = cli("evolve", experiment, "--run-dir", run_dir, "--quiet")
    stats = run_dir / "statistics.jsonl"
    while process.poll() is None and not stats.exists():
        time.sleep(0.02)
    process.send_signal(signal.SIGINT)
    process.wait(timeout=120)
    if process.returncode == 130:
        assert "interrupted" in process.stderr.read()
    resume_and_compare(run_dir, straight)


@pytest.mark.parametrize("backend", ["process", "ray"])
def test_sigterm_checkpoints_stops_the_workers_and_resumes(experiment, tmp_path, straight,
                                                           backend):
    if backend == "ray" and not os.environ.get("CI"):  # CI installs ray and must test it
        pytest.importorskip("ray")
    run_dir = tmp_path / "terminated"
    process = cli("evolve", experiment, "--run-dir", run_dir, "--quiet", "--backend", backend,
                  "--workers", "2")
    stats = run_dir / "statistics.jsonl"
    while process.poll() is None and not stats.exists():
        time.sleep(0.02)
    workers = _children(process.pid)
    process.send_signal(signal.SIGTERM)
    process.wait(timeout=120)
    if process.returncode != 0:  # it may have finished first
        assert process.returncode == 128 + signal.SIGTERM
        assert "terminated (SIGTERM)" in process.stderr.read()
    deadline = time.monotonic() + 10
    while any(_alive(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not [pid for pid in workers if _alive(pid)], "worker processes outlived the run"
    resume_and_compare(run_dir, straight)


def _lines(path):
    return len(path.read_text().splitlines()) if path.exists() else 0


def _children(pid):
    """Process ids whose parent is ``pid`` (Linux /proc)."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _alive(pid):
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"
