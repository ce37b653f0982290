"""Seconds to generation 1 of a first run: numba compiling into an empty cache, then warm.

    .venv/bin/python benchmarks/first_run.py [--experiment configs/phase2.toml]
        [--backend serial|process] [--workers N] [--warm]

Runs ``neatsoccer evolve EXPERIMENT --generations 1 --run-dir TMP`` in a fresh process with
``NUMBA_CACHE_DIR`` pointing at a new, empty folder, so every kernel the run uses compiles
(``cold_s``); with ``--warm``, runs it once more on that filled cache (``warm_s``: what a
second run pays). Prints JSON: the wall and processor times, the run's own generation-1
time from its statistics file (``generation_s``), how many cache files numba wrote
(``cache_files``) and the machine. The package's own ``__pycache__`` caches are not
touched (numba reads ``NUMBA_CACHE_DIR`` instead of them while it is set).

On a machine shared with other work the wall times stretch with the load; ``cpu_s`` (the
processor time of the run and its workers) much less so. On an idle machine the wall time is
about the processor time plus a second of start-up (serial), or the larger of the workers'
shares (``--backend process``: the workers split the first compile, see
:func:`neatsoccer.kernels.share_compiling`).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def first_generation(experiment: str, cache: Path, run_dir: Path, extra: list[str]) -> dict:
    """One ``evolve --generations 1`` into ``run_dir`` with numba's cache at ``cache``:
    its wall time (seconds, process start to exit), the processor time of it and its workers
    (seconds; on a machine shared with other work, the steadier figure) and the run's own
    generation-1 time."""
    command = [sys.executable, "-m", "neatsoccer", "evolve", experiment, "--generations", "1",
               "--run-dir", str(run_dir), "--quiet", *extra]
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    subprocess.run(command, check=True, env=environment)
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    stats = run_dir / "statistics.jsonl"
    generation = None
    if stats.exists():
        lines = stats.read_text().splitlines()
        if lines:
            generation = json.loads(lines[0]).get("wall_time_s")
    return {"wall_s": round(wall, 2), "cpu_s": round(cpu, 2), "generation_s": generation}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--experiment", default="configs/phase2.toml",
                        help="the experiment file evolve runs")
    parser.add_argument("--backend", choices=("serial", "process"),
                        help="evolve's --backend (default: the experiment's)")
    parser.add_argument("--workers", type=int, help="evolve's --workers (default: the "
                        "experiment's)")
    parser.add_argument("--warm", action="store_true",
                        help="also time a second run on the cache the first one filled")
    args = parser.parse_args()
    extra = []
    if args.backend:
        extra += ["--backend", args.backend]
    if args.workers is not None:
        extra += ["--workers", str(args.workers)]
    with tempfile.TemporaryDirectory(prefix="neatsoccer-first-run-") as folder:
        root = Path(folder)
        cache = root / "numba-cache"
        cache.mkdir()
        result: dict = {"command": f"neatsoccer evolve {args.experiment} --generations 1 "
                                   f"--run-dir TMP --quiet {' '.join(extra)}".strip(),
                        "cold": first_generation(args.experiment, cache, root / "cold", extra)}
        result["cache_files"] = sum(1 for _ in cache.rglob("*.nb[ic]"))
        if args.warm:
            result["warm"] = first_generation(args.experiment, cache, root / "warm", extra)
    result["machine"] = {"python": platform.python_version(), "platform": platform.platform(),
                         "cpus": os.cpu_count()}
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
