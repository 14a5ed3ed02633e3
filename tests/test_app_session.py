"""The session's render worker on its own: renderers subscribed with a period follow a burst of changes
at that period at most, render the first change after a pause at once, and never end on a stale state."""

from __future__ import annotations

import itertools
import time

import pytest

from app.readout import Readout
from app.session import Session


class Recorder:
    """A renderer that keeps the joint-1 angle of every readout it is given, and when."""

    def __init__(self) -> None:
        self.seen: list[tuple[float, float]] = []  # (time.monotonic(), q1)

    def __call__(self, r: Readout) -> None:
        self.seen.append((time.monotonic(), r.state.q[0]))


@pytest.fixture
def session():
    s = Session()
    yield s
    s.close()


def test_a_throttled_renderer_follows_a_burst_at_its_period_and_ends_on_the_last_state(session):
    every = 0.2
    fast, slow = Recorder(), Recorder()
    session.subscribe(fast)
    session.subscribe(slow, every=every)
    assert session.wait_rendered()
    start, n = time.monotonic(), 0
    while time.monotonic() - start < 1.0:  # a slider held down: a change every 10 ms
        n += 1
        session.set(q=(0.001 * n, 0.0))
        time.sleep(0.01)  # pause: a slider held down
    assert session.wait_rendered()
    final = 0.001 * n
    assert fast.seen[-1][1] == slow.seen[-1][1] == pytest.approx(final)  # nothing left stale
    burst = [t for t, _ in slow.seen if t >= start]
    assert len(burst) <= 1 + 1.0 / every + 1  # at most one per period, and the trailing one
    gaps = [b - a for a, b in itertools.pairwise(burst)]
    assert all(gap >= every * 0.95 for gap in gaps)
    assert len(fast.seen) > 2 * len(slow.seen)  # the others kept following the slider


def test_the_first_change_after_a_pause_reaches_a_throttled_renderer_without_waiting_a_period(session):
    every = 1.5
    slow = Recorder()
    session.subscribe(slow, every=every)
    assert session.wait_rendered()
    time.sleep(every + 0.1)  # pause: longer than its period
    changed = time.monotonic()
    session.set(q=(0.5, 0.0))
    assert session.wait_rendered()
    when, q1 = slow.seen[-1]
    assert q1 == 0.5 and when - changed < every / 2  # not held back to the end of a period


def test_wait_rendered_waits_for_the_throttled_renderers_too(session):
    slow = Recorder()
    session.subscribe(slow, every=0.3)
    assert session.wait_rendered()
    session.set(q=(0.1, 0.0))
    session.set(q=(0.2, 0.0))
    time.sleep(0.02)  # pause: the third change comes while the second renders
    session.set(q=(0.3, 0.0))
    assert session.wait_rendered()
    assert slow.seen[-1][1] == 0.3


def test_an_unsubscribed_renderer_is_not_called_again(session):
    r = Recorder()
    session.subscribe(r)
    assert session.wait_rendered()
    session.unsubscribe(r)
    calls = len(r.seen)
    session.set(q=(0.4, 0.0))
    assert session.wait_rendered()
    assert len(r.seen) == calls


def test_a_panels_render_method_is_found_again_to_unsubscribe_or_pace(session):
    """``panel.render`` is a new bound method at each access: the session matches it by equality."""

    class Panel:
        def __init__(self) -> None:
            self.seen = 0

        def render(self, _) -> None:
            self.seen += 1

    panel = Panel()
    session.subscribe(panel.render)
    assert session.wait_rendered()
    session.pace(panel.render, 2.5)
    assert [s.every for s in session._subscribers if s.render == panel.render] == [2.5]
    session.unsubscribe(panel.render)
    calls = panel.seen
    session.set(q=(0.4, 0.0))
    assert session.wait_rendered()
    assert panel.seen == calls


def test_when_a_throttled_renderer_is_due_the_others_are_sent_before_it_renders():
    events: list[str] = []
    session = Session(flush=lambda: events.append("flush"))
    try:
        assert session.wait_rendered()
        events.clear()
        with session._cond:  # all three subscribed before the worker looks again
            session.subscribe(lambda r: events.append("torques"))
            session.subscribe(lambda r: events.append("side tab"), every=1.0)
            session.subscribe(lambda r: events.append("scene"))
        assert session.wait_rendered()
        assert events == ["torques", "scene", "flush", "side tab", "flush"]
        assert len(session.side_seconds) == 1
    finally:
        session.close()


def test_while_the_server_is_busy_the_renderers_that_shed_follow_at_its_slowest_and_the_others_not():
    busy = {"now": True}
    session = Session(slowest=lambda: 1.0 if busy["now"] else 0.0)
    fast, side, equations = Recorder(), Recorder(), Recorder()
    session.subscribe(fast)
    session.subscribe(side, every=0.2, sheds=True)  # a side tab
    session.subscribe(equations, every=0.2)  # throttled, but not shed (the equations while playing)
    try:
        assert session.wait_rendered()

        def burst(seconds: float) -> float:
            start, n = time.monotonic(), 0
            while time.monotonic() - start < seconds:
                n += 1
                session.set(q=(round(time.monotonic() - start, 3) + 0.001 * n, 0.0))
                time.sleep(0.01)  # pause: a change every 10 ms
            assert session.wait_rendered()
            return start

        start = burst(1.5)
        shed = [t for t, _ in side.seen if t >= start]
        kept = [t for t, _ in equations.seen if t >= start]
        assert len(shed) <= 1 + 1.5 / 1.0 + 1 and all(b - a >= 0.95 for a, b in itertools.pairwise(shed))
        assert len(kept) >= 6  # its own 0.2 s
        assert side.seen[-1][1] == fast.seen[-1][1]  # nothing left stale
        busy["now"] = False  # calm again: the side tab follows at its own period
        time.sleep(1.1)  # pause: a calm second, past the busy period
        start = burst(1.0)
        assert len([t for t, _ in side.seen if t >= start]) >= 4
    finally:
        session.close()
