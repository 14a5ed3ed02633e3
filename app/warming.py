"""What the server warms after its first page is served: the checker's preparation of every exercise, the
job worker processes, the control lab's reference and compiled loop (seconds of work, all of it also done
on demand: a student who asks before it is warm gets the answer computed then, not an error).

Run before listening, this work delayed the first page by as much (issue 27); run while the first view is
being built, it shared its cores and the GIL. So it waits until the first view has been built and sent
(``served``), or ``FALLBACK`` s after the server listens if nobody comes, then runs in one daemon thread.
What depends only on the code (the derivations, the course, the MathML) is not here: it is read from
``dynamics.model.cache`` before the server listens, in milliseconds.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Sequence

log = logging.getLogger(__name__)
FALLBACK = 10.0  # s after listening: warm anyway when no tab has come
SETTLE = 0.5  # s after the first view is built: its messages leave before the warm-up takes the GIL


class Warming(threading.Thread):
    """The warm-up tasks, in order, once the first page is served (``served()``) or after ``fallback`` s.

    ``join()`` (a benchmark that wants a warm server) starts them at once and waits for the end."""

    def __init__(self, tasks: Sequence[Callable[[], None]], fallback: float = FALLBACK) -> None:
        super().__init__(name="warm-up", daemon=True)
        self.tasks = tuple(tasks)
        self.fallback = fallback
        self._served = threading.Event()
        self._settle = SETTLE
        self.done = threading.Event()

    def served(self) -> None:
        """The first page is out: warm now (after ``SETTLE`` s)."""
        self._served.set()

    def join(self, timeout: float | None = None) -> None:
        self._settle = 0.0
        self._served.set()
        super().join(timeout)

    def run(self) -> None:
        if self._served.wait(self.fallback) and self._settle:
            threading.Event().wait(self._settle)
        for task in self.tasks:
            try:
                task()
            except Exception:  # a warm-up never stops the server: the first use says what is wrong
                log.exception("warm-up task %s failed", getattr(task, "__qualname__", task))
        self.done.set()
