"""A player thread on the wall clock: what the Motion and Control tabs use to show a timed sequence.

``show(clock, due)`` is called at up to ``fps`` frames a second with the instant to show, in seconds from
the start. The clock is the wall clock since ``play``: a frame that comes late shows the instant it is
late for, so a sequence keeps real time and drops frames rather than slowing down. ``every`` names the
dearer parts of a frame (the sliders, the charts) and how often they follow; ``due`` holds those whose
turn it is (all of them at the last frame). At the end the player stops, or starts over when
``loop()`` says so. ``pause()`` returns once no frame is being shown, so nothing a frame writes lands
after the caller's own change. A frame that raises is logged and the player pauses: the thread lives on.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Mapping

log = logging.getLogger(__name__)
Show = Callable[[float, frozenset[str]], None]


class Player:
    """Plays ``show`` over ``[0, duration()]`` seconds; one thread per player."""

    def __init__(
        self,
        show: Show,
        duration: Callable[[], float],
        fps: float,
        name: str,
        every: Mapping[str, float] | None = None,
        loop: Callable[[], bool] = lambda: False,
    ) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be positive (got {fps})")
        self._show, self._duration, self._loop = show, duration, loop
        self.fps = fps
        self.every = dict(every or {})
        self.clock = 0.0  # s: the instant shown last
        self._anchor = (time.monotonic(), 0.0)  # (wall clock, instant) the clock runs from
        self._playing = threading.Event()
        self.lock = threading.RLock()  # held while a frame is shown (pause() waits for it); hold it to change
        # what frames read
        self._closed = threading.Event()
        # Told True when the player starts and False when it stops (paused, at the end, a frame failed);
        # from the caller's or the player's thread: keep it short, and take no lock a frame holds.
        self.on_playing: Callable[[bool], None] = lambda _: None
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    @property
    def playing(self) -> bool:
        return self._playing.is_set()

    def play(self, start: float = 0.0) -> None:
        """Play from the instant ``start`` (s)."""
        with self.lock:
            self.clock = start
            self._anchor = (time.monotonic(), start)
        self._playing.set()
        self.on_playing(True)

    def pause(self) -> None:
        """Stop playing; returns once no frame is being shown."""
        was_playing = self._playing.is_set()
        self._playing.clear()
        with self.lock:
            pass
        if was_playing:  # a pause of a paused player (every slider move asks for one) tells nobody
            self.on_playing(False)

    def close(self) -> None:
        """Stop the thread for good (the tab left)."""
        self._closed.set()
        self._playing.set()

    def now(self) -> float:
        """The instant the wall clock has reached: wrapped at the end when looping, else held there."""
        wall, start = self._anchor
        now = start + time.monotonic() - wall
        end = self._duration()
        if now <= end:
            return now
        if self._loop() and end > 0:
            now %= end
            self._anchor = (time.monotonic(), now)
            return now
        return end

    def _run(self) -> None:
        last = dict.fromkeys(self.every, -1.0)
        while not self._closed.is_set():
            if not self._playing.is_set():
                last = dict.fromkeys(self.every, -1.0)  # the first frame after a pause shows everything
            self._playing.wait()
            if self._closed.is_set():
                return
            start = time.monotonic()
            at_end = failed = False
            with self.lock:
                if not self._playing.is_set():  # paused while this frame waited
                    continue
                try:
                    self.clock = self.now()
                    at_end = self.clock >= self._duration()
                    due = frozenset(k for k, dt in self.every.items() if at_end or start - last[k] >= dt)
                    self._show(self.clock, due)
                    last.update(dict.fromkeys(due, start))
                except Exception:
                    log.exception("a frame at %.3f s failed: the player pauses", self.clock)
                    self._playing.clear()
                    failed = True
            if at_end:
                self._playing.clear()
            if at_end or failed:
                self.on_playing(False)
            time.sleep(max(0.0, 1.0 / self.fps - (time.monotonic() - start)))
