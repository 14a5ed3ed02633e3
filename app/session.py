"""One arm's state and the single worker that renders it, so the page never shows a stale result.

viser runs plain callbacks concurrently in a thread pool and they may finish out of order. So callbacks
here only *record* a change; one worker thread per session re-reads the latest state and renders it, and
renders again if the state moved meanwhile. Whatever the burst of changes, the last render is of the
last state. A callback that reads its handle's ``.value`` (set by viser before the callback is queued)
records the latest value even when it runs late.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from .readout import Readout, read
from .state import ArmState

log = logging.getLogger(__name__)
Renderer = Callable[[Readout], None]


class Session:
    """The state shown by one tab (or by every tab with ``--shared``) and its render worker."""

    def __init__(self, state: ArmState | None = None, flush: Callable[[], None] | None = None) -> None:
        self._cond = threading.Condition()
        self._state = state or ArmState()
        self._version = 1
        self._rendered = 0
        self._renderers: list[Renderer] = []
        self._flush = flush or (lambda: None)
        self._closed = False
        self.render_seconds: list[float] = []  # server-side time of each render, for the benchmark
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

    def subscribe(self, renderer: Renderer) -> None:
        """Call ``renderer(readout)`` on every render, in subscription order."""
        with self._cond:
            self._renderers.append(renderer)
            self._version += 1
            self._cond.notify_all()

    def wait_rendered(self, timeout: float = 5.0) -> bool:
        """Block until the latest state has been rendered (tests, benchmarks)."""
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
            self._renderers.clear()
            self._cond.notify_all()

    def _run(self) -> None:
        while True:
            with self._cond:
                while self._rendered == self._version and not self._closed:
                    self._cond.wait()
                if self._closed:
                    return
                state, version, renderers = self._state, self._version, list(self._renderers)
            start = time.perf_counter()
            readout = read(state)  # state is always valid (panels refuse bad input), so this cannot fail
            for render in renderers:
                try:
                    render(readout)
                except Exception:  # a broken panel must not stop the others from updating
                    log.exception("render failed in %s", getattr(render, "__qualname__", render))
            self._flush()
            self.render_seconds.append(time.perf_counter() - start)
            del self.render_seconds[:-1000]
            with self._cond:
                self._rendered = version
                self._cond.notify_all()
