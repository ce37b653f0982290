"""Backends: where a generation's matches are played.

Every backend returns results in job order (assigned by index, never by completion order), and
each match is a pure function of its job and the run's context, so ``serial``, ``process`` and
``ray`` give the same fitness bit for bit, with any worker count.
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.pool
import os
import signal
import threading
import time
from collections.abc import Sequence
from typing import Any, Protocol

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evolution.evaluate import EvaluationContext, MatchResult, MatchWorker
from neatsoccer.evolution.matches import MatchJob
from neatsoccer.kernels import COMPILE_GROUPS, share_compiling


class Backend(Protocol):
    name: str
    workers: int

    def evaluate(self, jobs: Sequence[MatchJob]) -> list[MatchResult]: ...

    def close(self) -> None: ...


def _chunks(jobs: Sequence[MatchJob], workers: int, chunk_size: int) -> list[list[MatchJob]]:
    size = chunk_size or max(1, -(-len(jobs) // (4 * workers)))
    return [list(jobs[i:i + size]) for i in range(0, len(jobs), size)]


def _ordered(results: list[MatchResult], count: int) -> list[MatchResult]:
    ordered: list[MatchResult | None] = [None] * count
    for result in results:
        ordered[result.index] = result
    if any(r is None for r in ordered):
        raise RuntimeError("a backend lost match results")
    return ordered  # type: ignore[return-value]


class SerialBackend:
    """Plays every match in this process."""

    name = "serial"
    workers = 1

    def __init__(self, context: EvaluationContext) -> None:
        self._worker = MatchWorker(context)

    def evaluate(self, jobs: Sequence[MatchJob]) -> list[MatchResult]:
        return [self._worker.play(job) for job in jobs]

    def close(self) -> None:
        pass


_PROCESS_WORKER: MatchWorker | None = None


def _init_process(context: EvaluationContext, compile_locks: tuple, started: Any) -> None:
    global _PROCESS_WORKER  # one worker object per pool process, built once
    with started.get_lock():
        turn = started.value
        started.value += 1
    # The workers split numba's first compile between them (see neatsoccer.kernels).
    share_compiling(compile_locks, turn)
    _PROCESS_WORKER = MatchWorker(context)


def _play_chunk(jobs: list[MatchJob]) -> list[MatchResult]:
    assert _PROCESS_WORKER is not None
    return [_PROCESS_WORKER.play(job) for job in jobs]


QUEUE_LOCK_WAIT_S = 5.0
"""How long a stopping pool waits for its task queue's lock before it goes on without."""


class StoppablePool(multiprocessing.pool.Pool):
    """multiprocessing's Pool, whose terminate does not wait forever for the task queue's lock.

    A worker that waits for a task holds that lock; killed meanwhile (SIGTERM to the whole
    process group: a batch system's time limit, ``timeout``, ``kill -- -PGID``) it holds it
    for good, and Pool's terminate, which takes the lock to drain the queue before it ends
    the workers, would wait for ever. This one waits :data:`QUEUE_LOCK_WAIT_S`, then goes on
    to end the workers without draining (a dead reader leaves nothing to drain for)."""

    @staticmethod
    def _help_stuff_finish(inqueue, task_handler, size):  # Pool's, with a bounded wait
        if inqueue._rlock.acquire(timeout=QUEUE_LOCK_WAIT_S):
            while task_handler.is_alive() and inqueue._reader.poll():
                inqueue._reader.recv()
                time.sleep(0)


class ProcessBackend:
    """A pool of worker processes started once per run; each builds its worker once."""

    name = "process"

    def __init__(self, context: EvaluationContext, workers: int = 0, chunk_size: int = 0) -> None:
        self.workers = workers or os.cpu_count() or 1
        self.chunk_size = chunk_size
        # spawn: no inherited locks or threads, and the same behaviour on every platform.
        spawn = multiprocessing.get_context("spawn")
        locks = tuple(spawn.Lock() for _ in range(COMPILE_GROUPS))
        self._pool = StoppablePool(self.workers, initializer=_init_process,
                                   initargs=(context, locks, spawn.Value("i", 0)),
                                   context=spawn)

    def evaluate(self, jobs: Sequence[MatchJob]) -> list[MatchResult]:
        results: list[MatchResult] = []
        for chunk in self._pool.imap_unordered(_play_chunk,
                                               _chunks(jobs, self.workers, self.chunk_size)):
            results.extend(chunk)
        return _ordered(results, len(jobs))

    def close(self) -> None:
        self._pool.terminate()
        self._pool.join()


def _sigterm_handler() -> Any:
    """The current SIGTERM handler, or None off the main thread (where it cannot be set)."""
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.getsignal(signal.SIGTERM)


class RayBackend:
    """Ray actors, each building its worker once. ``address`` empty starts a local cluster."""

    name = "ray"

    def __init__(self, context: EvaluationContext, workers: int = 0, address: str = "",
                 chunk_size: int = 0) -> None:
        try:
            import ray
        except ImportError:
            raise NeatsoccerError("the ray backend needs Ray: pip install 'neatsoccer[ray]'") \
                from None
        self._ray = ray
        self.workers = workers or os.cpu_count() or 1
        self.chunk_size = chunk_size
        self._started = False
        if not ray.is_initialized():
            kwargs: dict[str, Any] = {"ignore_reinit_error": True, "log_to_driver": False,
                                      "include_dashboard": False}
            if address:
                kwargs["address"] = address
            else:
                kwargs["num_cpus"] = self.workers
            # ray.init installs its own SIGTERM handler (sys.exit); keep the caller's, so that
            # `neatsoccer evolve` still checkpoints and stops cleanly on SIGTERM.
            handler = _sigterm_handler()
            ray.init(**kwargs)
            if handler is not None:
                signal.signal(signal.SIGTERM, handler)
            self._started = True
        actor = ray.remote(num_cpus=1)(_RayWorker)
        self._actors = [actor.remote(context) for _ in range(self.workers)]

    def evaluate(self, jobs: Sequence[MatchJob]) -> list[MatchResult]:
        chunks = _chunks(jobs, self.workers, self.chunk_size)
        futures = [self._actors[i % len(self._actors)].play.remote(chunk)
                   for i, chunk in enumerate(chunks)]
        results: list[MatchResult] = []
        for chunk in self._ray.get(futures):
            results.extend(chunk)
        return _ordered(results, len(jobs))

    def close(self) -> None:
        for actor in self._actors:
            self._ray.kill(actor)
        self._actors = []
        if self._started:
            self._ray.shutdown()


class _RayWorker:
    def __init__(self, context: EvaluationContext) -> None:
        self._worker = MatchWorker(context)

    def play(self, jobs: list[MatchJob]) -> list[MatchResult]:
        return [self._worker.play(job) for job in jobs]


def make_backend(kind: str, context: EvaluationContext, workers: int = 0, address: str = "",
                 chunk_size: int = 0) -> Backend:
    if kind == "serial":
        return SerialBackend(context)
    if kind == "process":
        return ProcessBackend(context, workers, chunk_size)
    if kind == "ray":
        return RayBackend(context, workers, address, chunk_size)
    raise NeatsoccerError(f"unknown backend {kind!r}; valid: serial, process, ray")
