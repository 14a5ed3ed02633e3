"""Whether the server is busy, from the share of a core its own threads use.

A hall's server is bound by one interpreter: past ~70% of a core, the students' round trips grow
fast (30 explorers moving sliders at 5 Hz: p95 16 ms at 65% of a core, 155 ms at 87%, the same code
on the same machine minutes apart). :class:`Busy` watches the process's CPU time twice a second; the
sessions ask it whether to let the tabs beside the torques (Newton–Euler, Properties: half of each
change's work, most often not on screen) follow more slowly, as they do while a player plays.
Hysteresis keeps it from flapping: busy above ``above`` of a core, calm again below ``below``.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

BUSY_ABOVE = 0.6  # share of one core, over the last period
CALM_BELOW = 0.35
PERIOD = 0.5  # s


class Busy:
    """``busy()`` says whether the server is busy now; ``start()`` the watch, ``close()`` to stop it."""

    def __init__(
        self,
        above: float = BUSY_ABOVE,
        below: float = CALM_BELOW,
        period: float = PERIOD,
        cpu: Callable[[], float] = time.process_time,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if not 0 < below < above:
            raise ValueError("need 0 < below < above")
        self.above, self.below, self.period = above, below, period
        self._cpu, self._clock = cpu, clock
        self._busy = False
        self.changes = 0  # how often it turned busy or calm (logs, tests)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="busy-watch", daemon=True)

    def __call__(self) -> bool:
        return self._busy

    def step(self, share: float) -> bool:
        """Take one period's share of a core into account; whether the server is busy now."""
        if (self._busy and share < self.below) or (not self._busy and share > self.above):
            self._busy = not self._busy
            self.changes += 1
        return self._busy

    def start(self) -> None:
        self._thread.start()

    def _watch(self) -> None:
        cpu, then = self._cpu(), self._clock()
        while not self._stop.wait(self.period):
            cpu_now, now = self._cpu(), self._clock()
            if now > then:
                self.step((cpu_now - cpu) / (now - then))
            cpu, then = cpu_now, now

    def close(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(2 * self.period)
