"""The callback pool: viser's bound and order, and threads that leave once idle (a hall that has left
leaves no thread behind), without a task ever waiting for a thread that left."""

from __future__ import annotations

import queue
import random
import threading
import time
from concurrent.futures import wait

import pytest

from app.callback_pool import IdleExitPool
from tests.waiting import until


def pool_threads(name: str) -> int:
    return sum(t.name.startswith(f"{name}-") for t in threading.enumerate())


def test_results_and_exceptions_come_back_through_the_futures():
    pool = IdleExitPool(max_workers=2, idle_seconds=1.0, name="t-results")
    try:
        assert pool.submit(pow, 2, 10).result(5) == 1024
        failed = pool.submit(lambda: 1 / 0)
        assert isinstance(failed.exception(5), ZeroDivisionError)
        assert pool.submit(sorted, [3, 1, 2], reverse=True).result(5) == [3, 2, 1]
    finally:
        pool.shutdown()


def test_never_more_threads_than_the_bound_and_tasks_run_in_order_of_submission():
    pool = IdleExitPool(max_workers=3, idle_seconds=1.0, name="t-bound")
    gate = threading.Event()
    running = []
    lock = threading.Lock()
    most = 0

    def task(i: int) -> int:
        nonlocal most
        with lock:
            running.append(i)
            most = max(most, len(running))
        gate.wait(5)
        with lock:
            running.remove(i)
        return i

    try:
        futures = [pool.submit(task, i) for i in range(10)]
        assert until(lambda: len(running) == 3)
        assert sorted(running) == [0, 1, 2]  # the first three, the rest queued behind them
        assert pool.threads == 3 and pool_threads("t-bound") == 3
        gate.set()
        assert [f.result(5) for f in futures] == list(range(10))
        assert most == 3
    finally:
        pool.shutdown()


def test_idle_threads_leave_and_a_later_burst_starts_them_again():
    pool = IdleExitPool(max_workers=8, idle_seconds=0.2, name="t-idle")
    barrier = threading.Barrier(8)
    try:
        wait([pool.submit(barrier.wait, 5) for _ in range(8)], timeout=5)  # needs all 8 at once
        assert pool.threads == 8
        assert until(lambda: pool.threads == 0 and pool_threads("t-idle") == 0, timeout=3)
        barrier.reset()
        again = [pool.submit(barrier.wait, 5) for _ in range(8)]  # eight threads again, or it breaks
        assert all(f.exception(5) is None for f in again)
        assert until(lambda: pool_threads("t-idle") == 0, timeout=3)
    finally:
        pool.shutdown()


def test_a_task_submitted_as_threads_time_out_still_runs():
    """Submits timed around the idle timeout, again and again: each finds a thread or starts one."""
    pool = IdleExitPool(max_workers=2, idle_seconds=0.01, name="t-race")
    jitter = random.Random(7)
    try:
        for i in range(300):
            time.sleep(0.01 + jitter.uniform(-0.004, 0.004))  # about when the threads give up
            futures = [pool.submit(lambda i=i: i) for _ in range(jitter.choice((1, 2, 3)))]
            assert [f.result(2) for f in futures] == [i] * len(futures)
    finally:
        pool.shutdown()


class SlowToGiveUp:
    """The pool's queue, with a thread that times out held back before it decides to leave (as if
    descheduled there): a task submitted in that moment must still run."""

    def __init__(self, inner: queue.SimpleQueue, hold: float) -> None:
        self.inner, self.hold = inner, hold

    def put(self, item) -> None:
        self.inner.put(item)

    def get_nowait(self):
        return self.inner.get_nowait()

    def get(self, timeout: float):
        try:
            return self.inner.get(timeout=timeout)
        except queue.Empty:
            time.sleep(self.hold)
            raise


def test_a_task_submitted_while_the_last_thread_is_leaving_still_runs():
    pool = IdleExitPool(max_workers=1, idle_seconds=0.05, name="t-leaving")
    pool._tasks = SlowToGiveUp(pool._tasks, hold=0.2)
    try:
        for i in range(3):
            assert pool.submit(lambda i=i: i).result(2) == i
            time.sleep(0.1)  # the thread has timed out and is held before leaving
            assert pool.threads == 1
            assert pool.submit(lambda i=i: -i).result(2) == -i
    finally:
        pool.shutdown()


def test_shutdown_runs_what_is_queued_stops_the_threads_and_refuses_more():
    pool = IdleExitPool(max_workers=2, idle_seconds=30.0, name="t-shutdown")
    futures = [pool.submit(time.sleep, 0.05) for _ in range(4)]
    pool.shutdown(wait=True)
    assert all(f.done() and f.exception() is None for f in futures)
    assert pool.threads == 0 and pool_threads("t-shutdown") == 0
    with pytest.raises(RuntimeError, match="after shutdown"):
        pool.submit(print)


def test_shutdown_can_cancel_what_has_not_started():
    pool = IdleExitPool(max_workers=1, idle_seconds=30.0, name="t-cancel")
    started = threading.Event()
    gate = threading.Event()
    first = pool.submit(lambda: (started.set(), gate.wait(5)))
    assert started.wait(5)
    queued = [pool.submit(print) for _ in range(3)]
    pool.shutdown(wait=False, cancel_futures=True)
    gate.set()
    assert first.result(5) == (None, True)
    assert all(f.cancelled() for f in queued)
    assert until(lambda: pool_threads("t-cancel") == 0)


@pytest.mark.parametrize("bad", [{"max_workers": 0}, {"idle_seconds": 0.0}, {"idle_seconds": float("nan")}])
def test_a_pool_that_could_not_work_is_refused(bad):
    with pytest.raises(ValueError):
        IdleExitPool(**bad)
