"""One arm's state and the single worker that renders it, so the page never shows a stale result.

viser runs plain callbacks concurrently in a thread pool and they may finish out of order. So callbacks
here only *record* a change; one worker thread per session re-reads the latest state and renders it, and
renders again if the state moved meanwhile. Whatever the burst of changes, the last render is of the
last state. A callback that reads its handle's ``.value`` (set by viser before the callback is queued)
records the latest value even when it runs late.

Nothing a client sends may stop the worker: a state whose numbers cannot be computed or are not finite
(huge parameters overflow) is not shown; the session goes back to the last state that could be, and
tells its ``on_refused`` listeners why, so the page can say so and put its controls back.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass, replace
from typing import Any

from dynamics.model.text import Text

from .readout import Readout, read
from .state import ArmState

log = logging.getLogger(__name__)
Renderer = Callable[[Readout], None]
Refused = Callable[[ArmState, ArmState, str], None]  # (the state refused, the state gone back to, why)


class NotShown(ValueError):
    """A state whose readout cannot be shown (not finite, or the computation failed)."""


def checked_read(state: ArmState) -> Readout:
    """``read(state)``, or NotShown saying why it cannot be shown."""
    try:
        r = read(state)
    except Exception as exc:
        raise NotShown(
            Text("these values cannot be computed ({kind}: {why})", kind=type(exc).__name__, why=str(exc))
        ) from exc
    if not r.finite():
        raise NotShown(Text("with these values the torques are too large to compute (they overflow)"))
    return r


@dataclass
class _Subscriber:
    """A renderer, how often at most it renders (s; 0: every state), whether it follows more slowly
    when the server is busy, and what it last rendered."""

    render: Renderer
    every: float
    sheds: bool = False
    last: float = -math.inf  # time.monotonic() of its last render
    version: int = 0  # the state version it last rendered


class Session:
    """The state shown by one tab (or by every tab with ``--shared``) and its render worker.

    A renderer subscribed with ``every`` renders at most that often: the first change after a pause at
    once, then during a burst (a slider held, the motion player) every ``every`` seconds, and always
    once more after the burst with the last state, so it is never left stale; when it renders with the
    others, it does so after them, in a window of its own, so what every change shows does not wait for
    it. For the panels of tabs the student may not be looking at (the server cannot tell which tab a
    page shows).
    """

    def __init__(
        self,
        state: ArmState | None = None,
        flush: Callable[[], None] | None = None,
        atomic: Callable[[], AbstractContextManager[None]] = nullcontext,
        slowest: Callable[[], float] = lambda: 0.0,
    ) -> None:
        """``flush`` sends what a render queued; ``atomic`` (the client's or server's ``atomic``) holds a
        render's messages back until its end: one wake-up of viser's event loop per render instead of
        one per message (dozens), and the page gets every number of one state in one window.
        ``slowest()``: the interval (s) the renderers subscribed with ``sheds`` follow at least, now
        (1 s while the server is busy: ``app.serving.busy``; 0 otherwise)."""
        self._cond = threading.Condition()
        self._state = state or ArmState()
        self._version = 1
        self._rendered = 0
        self._subscribers: list[_Subscriber] = []
        self._refused: list[Refused] = []
        self._valid = self._state  # the last state that could be shown
        self._flush = flush or (lambda: None)
        self._atomic = atomic
        self._slowest = slowest
        self._closed = False
        # Server-side time of each render (for the benchmark): what every change shows, and the throttled
        # renderers' passes.
        self.render_seconds: list[float] = []
        self.side_seconds: list[float] = []
        self._thread = threading.Thread(target=self._run, name="session-render", daemon=True)
        self._thread.start()

    @property
    def state(self) -> ArmState:
        with self._cond:
            return self._state

    def update(self, change: Callable[[ArmState], ArmState]) -> None:
        """Apply ``change`` to the current state atomically and schedule a render."""
        with self._cond:
            self._state = change(self._state)
            self._version += 1
            self._cond.notify_all()

    def set(self, **fields: Any) -> None:
        """Replace some fields of the state (``session.set(gravity=False)``)."""
        self.update(lambda s: replace(s, **fields))

    def subscribe(self, renderer: Renderer, every: float = 0.0, sheds: bool = False) -> None:
        """Call ``renderer(readout)`` on every render (at most every ``every`` s), in subscription order;
        ``sheds``: at most every ``slowest()`` s too (a panel that can wait when the server is busy)."""
        with self._cond:
            self._subscribers.append(_Subscriber(renderer, every, sheds))
            self._version += 1
            self._cond.notify_all()

    def pace(self, renderer: Renderer, every: float) -> None:
        """Let ``renderer`` render at most every ``every`` s from now on (it still gets the last state)."""
        with self._cond:
            for s in self._subscribers:
                if s.render == renderer and s.every != every:  # ==: a bound method is made anew each time
                    s.every = every
                    self._cond.notify_all()  # the worker's wait for it is another length now

    def unsubscribe(self, renderer: Renderer) -> None:
        """Stop calling ``renderer``."""
        with self._cond:
            self._subscribers = [s for s in self._subscribers if s.render != renderer]
            self._cond.notify_all()

    def on_refused(self, listener: Refused) -> None:
        """Call ``listener(refused, kept, why)`` when a state could not be shown and ``kept`` replaced it."""
        with self._cond:
            self._refused.append(listener)

    def wait_rendered(self, timeout: float = 5.0) -> bool:
        """Block until the latest state has been rendered by every renderer (tests, benchmarks)."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while self._rendered != self._version and not self._closed:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._cond.wait(remaining)
            return True

    def close(self) -> None:
        """Stop the worker and drop the renderers (the client left)."""
        with self._cond:
            self._closed = True
            self._subscribers.clear()
            self._refused.clear()
            self._cond.notify_all()

    def join(self, timeout: float = 10.0) -> None:
        """After ``close``: wait until a render in progress has finished (its elements may then go)."""
        if threading.current_thread() is not self._thread:
            self._thread.join(timeout)

    def _due(self) -> list[_Subscriber] | None:
        """The subscribers to render now, or None to wait (called with the lock held)."""
        if self._rendered == self._version:
            return None
        owed = [s for s in self._subscribers if s.version != self._version]
        if not owed:  # no renderer (yet): the state is still checked, and counts as rendered
            return []
        now = time.monotonic()
        slowest = self._slowest()
        due = [s for s in owed if now - s.last >= self._every(s, slowest)]
        return due or None

    def _wait_time(self) -> float | None:
        """Seconds until a throttled renderer falls due, or None (wait for a change)."""
        now, slowest = time.monotonic(), self._slowest()
        owed = [
            s.last + self._every(s, slowest) - now for s in self._subscribers if s.version != self._version
        ]
        return max(0.0, min(owed)) if owed and self._rendered != self._version else None

    @staticmethod
    def _every(s: _Subscriber, slowest: float) -> float:
        return max(s.every, slowest) if s.sheds else s.every

    def _run(self) -> None:
        while True:
            with self._cond:
                due = None if self._closed else self._due()
                while not self._closed and due is None:
                    self._cond.wait(self._wait_time())
                    due = self._due()
                if self._closed or due is None:
                    return
                state, version = self._state, self._version
                refused = list(self._refused)
            # What every change shows goes out first; the throttled side tabs, when due, in a window of
            # their own after it (the torque numbers do not wait for them).
            primary = [s.render for s in due if not s.every]
            side = [s.render for s in due if s.every]
            try:
                start = time.perf_counter()
                readout = checked_read(state)
                if primary or not side:
                    self._render(readout, primary, start, self.render_seconds)
                    start = time.perf_counter()
                if side:
                    if primary:  # hand the GIL to the event loop: the window just flushed goes out now
                        time.sleep(0)
                        start = time.perf_counter()
                    self._render(readout, side, start, self.side_seconds)
            except NotShown as exc:
                self._go_back(state, str(exc), refused)
                due = list(self._subscribers)  # nothing of this state is to be shown
            except Exception:  # a bug: logged; the worker goes on with the next state
                log.exception("render of %r failed", state)
            with self._cond:
                now = time.monotonic()
                for s in due:
                    s.version, s.last = version, now
                if all(s.version == version for s in self._subscribers):
                    self._rendered = version
                self._cond.notify_all()

    def _render(
        self,
        readout: Readout,
        renderers: list[Renderer],
        start: float,
        seconds: list[float],
    ) -> None:
        """One pass: ``renderers`` in one atomic block, then flushed; its time appended to ``seconds``."""
        with self._atomic():
            for render in renderers:
                try:
                    render(readout)
                except Exception:  # a broken panel must not stop the others from updating
                    log.exception("render failed in %s", getattr(render, "__qualname__", render))
        self._flush()
        with self._cond:
            self._valid = readout.state
        seconds.append(time.perf_counter() - start)
        del seconds[:-1000]

    def _go_back(self, state: ArmState, why: str, refused: list[Refused]) -> None:
        """``state`` cannot be shown: make the last valid state current again and say why."""
        with self._cond:
            kept = self._valid
            if self._state is state and kept is not state:  # newer states get their own check
                self._state = kept
                self._version += 1
                self._cond.notify_all()
        for listener in refused:
            try:
                listener(state, kept, why)
            except Exception:
                log.exception("refused-state listener failed")
