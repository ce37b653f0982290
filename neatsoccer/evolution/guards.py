"""Refusals a run makes before it writes anything: a run directory it cannot create or write,
a resume that asks for another experiment than the run's, or fewer generations than it has done.

Each raises a :class:`~neatsoccer.errors.NeatsoccerError` naming the run directory and what
conflicts, so the command line ends in one line and nothing already saved changes.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from neatsoccer.errors import NeatsoccerError, os_error_text


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def probe_writable(folder: Path, what: str) -> None:
    """Raise unless a file can be made (and removed) in ``folder``: the honest test of
    permissions, a read-only file system and quotas, which ``os.access`` does not see."""
    try:
        handle, probe = tempfile.mkstemp(dir=folder, prefix=".neatsoccer-probe-")
    except OSError as exc:
        raise NeatsoccerError(f"{folder}: cannot {what}: the folder is not writable "
                              f"({_reason(exc)})") from None
    os.close(handle)
    os.unlink(probe)


@contextlib.contextmanager
def new_run_dir(run_dir: Path) -> Iterator[None]:
    """Around the writing of a new run: make ``run_dir`` (and its parents), and if anything
    fails while the run is being set up (a full disk, a folder that cannot be written),
    remove what the setup added, so a later ``evolve`` starts cleanly, and raise one
    NeatsoccerError naming the file."""
    run_dir = Path(run_dir)
    made = [p for p in (run_dir, *run_dir.parents) if not p.exists()]
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise NeatsoccerError(f"{run_dir}: cannot create the run directory (a file of that "
                              "name is in the way)") from None
    except OSError as exc:
        raise NeatsoccerError(f"{run_dir}: cannot create the run directory "
                              f"({_reason(exc)})") from None
    before = set(os.listdir(run_dir))
    try:
        probe_writable(run_dir, "start a run there")
        yield
    except BaseException as exc:
        for name in set(os.listdir(run_dir)) - before:
            path = run_dir / name
            if path.is_dir() and not path.is_symlink():
                shutil.rmtree(path, ignore_errors=True)
            else:
                path.unlink(missing_ok=True)
        for folder in made:  # innermost first
            with contextlib.suppress(OSError):
                folder.rmdir()
        if isinstance(exc, OSError):
            raise NeatsoccerError(f"cannot start the run in {run_dir}: "
                                  f"{os_error_text(exc)}") from None
        raise


def check_generations(run_dir: Path, requested: int | None, done: int) -> None:
    """Refuse ``--generations`` below the generations a run has already played."""
    if requested is not None and requested < done:
        raise NeatsoccerError(f"{run_dir}: --generations {requested}: the run has already "
                              f"played {done} generations; give {done} or more to extend it "
                              "(a run is never cut back)")


RESUME_KEYS = ("name", "seed", "ticks", "trials")
"""Experiment values a resumed run must share with the experiment named on the command line."""


def resume_conflicts(requested: Any, run: Any) -> list[str]:
    """What differs between an experiment named for ``evolve --resume`` (overrides applied)
    and the run it would resume (both :class:`~neatsoccer.evolution.experiment.Experiment`):
    its name, seed, ticks, trials, world, evolved roles and camera mode."""
    found = [f"{key} {getattr(requested.config, key)!r} (the run's: "
             f"{getattr(run.config, key)!r})"
             for key in RESUME_KEYS if getattr(requested.config, key) != getattr(run.config, key)]
    if requested.world.id != run.world.id:
        found.append(f"world {requested.world.id!r} (the run's: {run.world.id!r})")
    if requested.config.evolved != run.config.evolved:
        found.append(f"roles {'+'.join(requested.config.evolved)} (the run's: "
                     f"{'+'.join(run.config.evolved)})")
    if requested.config.camera.mode != run.config.camera.mode:
        found.append(f"camera {requested.config.camera.mode!r} (the run's: "
                     f"{run.config.camera.mode!r})")
    return found


def check_resume(requested: Any, run: Any, run_dir: Path) -> None:
    """Refuse to resume ``run_dir`` for an experiment that is not the one it runs."""
    conflicts = resume_conflicts(requested, run)
    if conflicts:
        raise NeatsoccerError(f"{run_dir}: --resume: this run is another experiment than "
                              f"{requested.source}: {'; '.join(conflicts)}; resume it with "
                              f"'neatsoccer resume {run_dir}', or choose another --run-dir")
