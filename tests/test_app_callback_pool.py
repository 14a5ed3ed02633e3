"""The callback pool: viser's bound and order, and threads that leave once idle (a hall that has left
leaves no thread behind), without a task ever waiting for a thread that left."""

from __future__ import annotations

import queue
import random
import threading
import time
from concurrent.futures import wait

import pytest
import viser

from app.serving.callback_pool import IdleExitPool
from tests.support.waiting import until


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
            time.sleep(0.01 + jitter.uniform(-0.004, 0.004))  # pause: about when the threads give up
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
            time.sleep(self.hold)  # pause: a thread slow to leave, the race tested
            raise


def test_a_task_submitted_while_the_last_thread_is_leaving_still_runs():
    pool = IdleExitPool(max_workers=1, idle_seconds=0.05, name="t-leaving")
    pool._tasks = SlowToGiveUp(pool._tasks, hold=0.2)
    try:
        for i in range(3):
            assert pool.submit(lambda i=i: i).result(2) == i
            time.sleep(0.1)  # pause: the thread has timed out and is held before leaving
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


class Element:
    """A GUI element as the pool sees it: viser's GuiEvent names it by its uuid."""

    def __init__(self, uuid: str) -> None:
        self._impl = type("Impl", (), {"uuid": uuid})()


def event(client_id: int, element: Element) -> viser.GuiEvent:
    return viser.GuiEvent(None, client_id, element)  # what viser passes a callback of that client


def test_one_client_holds_at_most_its_share_and_another_client_s_callback_runs_at_once():
    pool = IdleExitPool(max_workers=8, idle_seconds=5.0, name="t-share", per_client=2)
    gate = threading.Event()
    ran: list[tuple[int, str]] = []

    def blocking(e: viser.GuiEvent) -> None:
        ran.append((e.client_id, e.target._impl.uuid))
        gate.wait(10)

    try:
        flood = [pool.submit(blocking, event(1, Element(f"b{i}"))) for i in range(20)]  # distinct buttons
        assert until(lambda: len(ran) == 2)
        assert pool.held(1) == (2, 18) and pool.threads == 2  # 18 wait outside the pool, in its line
        other = pool.submit(lambda e: e.client_id, event(2, Element("slider")))
        assert other.result(5) == 2  # not behind client 1's 18
        gate.set()
        wait(flood, timeout=10)
        assert sorted(ran) == sorted((1, f"b{i}") for i in range(20))  # every distinct one ran, in the end
        assert until(lambda: pool.held(1) == (0, 0))
    finally:
        gate.set()
        pool.shutdown()


def test_a_client_s_repeated_callback_replaces_the_one_waiting_and_connects_are_never_held():
    pool = IdleExitPool(max_workers=8, idle_seconds=5.0, name="t-coalesce", per_client=1)
    gate = threading.Event()
    seen: list[object] = []
    slider = Element("slider")

    def on_update(e: viser.GuiEvent, n: int) -> None:
        seen.append(n)
        gate.wait(10)

    def on_connect(client: object) -> str:
        return "connected"

    try:
        pool.submit(on_update, event(1, slider), 0)
        assert until(lambda: seen == [0])
        later = [pool.submit(on_update, event(1, slider), n) for n in range(1, 30)]
        assert pool.held(1) == (1, 1) and pool.replaced == 28
        assert all(f.done() for f in later[:-1]) and not later[-1].done()  # each replaced by the next
        client = object.__new__(viser.ClientHandle)  # a client's connect: its own, never held back
        assert pool.submit(on_connect, client).result(5) == "connected"
        gate.set()
        later[-1].result(5)
        assert seen == [0, 29]  # the first, then only the last: it reads the value viser set last
    finally:
        gate.set()
        pool.shutdown()


def test_a_tab_that_took_viser_s_own_pool_before_the_install_is_served_by_the_new_one():
    """viser answers pages from inside ViserServer(), before install() runs: a tab connecting in that
    moment keeps viser's own pool in its APIs (its callbacks then failed, "cannot schedule new futures
    after shutdown", and its sliders were dead). What it submits runs in the installed pool."""
    from app.serving.callback_pool import install
    from tests.support.chromium import free_port

    server = viser.ViserServer(port=free_port(), verbose=False)
    try:
        early = server._thread_executor  # what a client made in that moment holds
        pool = install(server, IdleExitPool(name="t-early"))
        name = early.submit(lambda: threading.current_thread().name).result(5)
        assert name.startswith("t-early-") and server._thread_executor is pool
    finally:
        server.stop()
