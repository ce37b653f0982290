"""Pool workers signalled with the run (a batch system's time limit, `timeout`, `kill -- -PGID`)
must not leave the process backend's pool unable to stop."""

import multiprocessing
import os
import signal
import threading
import time

from neatsoccer.evolution.backends import StoppablePool


def test_a_pool_whose_idle_workers_were_killed_still_stops():
    spawn = multiprocessing.get_context("spawn")
    pool = StoppablePool(2, context=spawn)
    assert pool.map(abs, [-1, -2, -3]) == [1, 2, 3]
    time.sleep(0.5)  # idle: one worker waits for a task, holding the queue's lock
    for worker in multiprocessing.active_children():
        os.kill(worker.pid, signal.SIGTERM)  # as a signal to the process group would
    time.sleep(0.5)
    stopping = threading.Thread(target=lambda: (pool.terminate(), pool.join()), daemon=True)
    stopping.start()
    stopping.join(timeout=60)
    stuck = stopping.is_alive()
    for worker in multiprocessing.active_children():  # free what a failure leaves behind
        worker.kill()
    assert not stuck, "the pool waits for ever for a lock a killed worker holds"
