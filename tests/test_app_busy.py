"""The server's own load, watched: busy above 60% of a core, calm again below 35% (no flapping in
between); the watch reads the process's CPU time, and stops when closed."""

from __future__ import annotations

import threading
import time

import pytest

from app.serving.busy import Busy
from tests.support.waiting import until


def test_busy_above_calm_below_and_unchanged_in_between():
    b = Busy(above=0.6, below=0.35)
    assert not b()
    assert [b.step(s) for s in (0.5, 0.59, 0.61, 0.5, 0.4, 0.36, 0.34, 0.5, 0.59)] == [
        False, False, True, True, True, True, False, False, False,
    ]  # fmt: skip
    assert b.changes == 2


def test_the_watch_turns_busy_on_the_process_cpu_time_and_stops_when_closed():
    clock = {"cpu": 0.0}
    lock = threading.Lock()

    def cpu() -> float:
        with lock:
            clock["cpu"] += 0.9 * 0.05  # 90% of a core at every 50 ms period
            return clock["cpu"]

    t = {"now": 0.0}

    def wall() -> float:
        t["now"] += 0.05
        return t["now"]

    watches = lambda: {th for th in threading.enumerate() if th.name == "busy-watch"}  # noqa: E731
    others = watches()  # other tests' servers, in this process, may still be closing theirs
    b = Busy(period=0.05, cpu=cpu, clock=wall)
    b.start()
    assert len(watches() - others) == 1
    assert until(b)
    b.close()
    assert not {th for th in watches() - others if th.is_alive()}


def test_a_real_watch_sees_this_process_busy_then_calm():
    b = Busy(period=0.2)
    b.start()
    try:
        end = time.monotonic() + 5.0  # stops as soon as it is seen busy
        while time.monotonic() < end and not b():
            sum(i * i for i in range(20000))  # one core, fully
        assert b()
        time.sleep(0.7)  # pause: an idle window longer than the one busy is judged over
        assert not b()
    finally:
        b.close()


@pytest.mark.parametrize("above, below", [(0.3, 0.5), (0.5, 0.0)])
def test_thresholds_that_cannot_work_are_refused(above, below):
    with pytest.raises(ValueError):
        Busy(above=above, below=below)


def test_the_app_s_side_tabs_follow_once_a_second_while_it_is_busy(served, monkeypatch):
    from app.server import SIDE_TAB_BUSY_EVERY

    monkeypatch.setattr(served.busy, "_busy", True)
    assert served.slowest() == SIDE_TAB_BUSY_EVERY == 1.0
    monkeypatch.setattr(served.busy, "_busy", False)
    assert served.slowest() == 0.0
    assert any(t.name == "busy-watch" and t.is_alive() for t in threading.enumerate())
