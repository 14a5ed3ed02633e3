"""The torques in words for a screen reader: a polite live region (WCAG 4.1.3), for who asks for it.

What it says is the breakdown the table shows (the same ``Readout``, no second computation), in the
page's language: "joint 1: gravity 3.1 N·m dominates; joint 2: inertial −0.4 N·m dominates", the part
of largest magnitude at each joint, to 0.1 N·m. A screen reader reads a polite region when the reader
is idle; numbers that changed 40 times a second would never be finished, so the server sends new words
at most once every ``INTERVAL`` (2 s), only when they differ from the last words sent, and the last words
of a burst once that interval is over (a trailing update: the region ends on the state shown).

The contract with the page's client patch (``app/serving/client_patch.js``): the server's element is
``<div data-live-source>TEXT</div>`` (TEXT escaped), nothing else. viser replaces an HTML element's
``innerHTML`` at each update, and a live region that is created anew may not be announced, so the patch
keeps ONE persistent element with ``role="status" aria-live="polite"`` in the page and copies into it the
text of ``[data-live-source]`` whenever that text changes (an empty content: the student turned it off,
nothing is copied).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

from lessons.i18n import Translator

from ...readout import PARTS, Readout
from ...safe_text import text_html
from .parts import spoken

INTERVAL = 2.0  # s: at most one new description this often
QUIET = 0.05  # N·m: below, a joint carries no torque worth saying (the words round to 0.1)


def spoken_number(value: float) -> str:
    """A torque as the words say it: one decimal, a decimal point (as the page writes numbers), a true
    minus sign (a screen reader says "minus"; a hyphen it may skip)."""
    return f"{value:.1f}".replace("-", "−")


def words(tr: Translator, r: Readout) -> str:
    """The torque state of ``r`` in a sentence of the page's language."""
    joints = []
    for j in (0, 1):
        values = {p: float(r.parts[p][j]) for p in PARTS}
        part = max(PARTS, key=lambda p: abs(values[p]))
        if abs(values[part]) < QUIET:
            joints.append(tr._("joint {j}: no torque", j=j + 1))
        else:
            joints.append(
                tr._(
                    "joint {j}: {part} {value} N·m dominates",
                    j=j + 1,
                    part=spoken(tr, part),
                    value=spoken_number(values[part]),
                )
            )
    return tr._("{joint1}; {joint2}", joint1=joints[0], joint2=joints[1])


def source_html(text: str) -> str:
    """The element the client patch mirrors into the page's live region."""
    return f"<div data-live-source>{text_html(text)}</div>" if text else ""


def _timer(delay: float, action: Callable[[], None]) -> Callable[[], None]:
    """Run ``action`` in ``delay`` s on a daemon thread; returns what cancels it."""
    timer = threading.Timer(delay, action)
    timer.daemon = True
    timer.start()
    return timer.cancel


class LiveRegion:
    """Rate-limited words, sent to ``show(html)`` (the HTML element's content setter).

    ``clock`` and ``later(delay, action) -> cancel`` are the wall clock and a timer; tests pass their own."""

    def __init__(
        self,
        show: Callable[[str], None],
        interval: float = INTERVAL,
        clock: Callable[[], float] = time.monotonic,
        later: Callable[[float, Callable[[], None]], Callable[[], None]] = _timer,
    ) -> None:
        self._show, self._interval, self._clock, self._later = show, interval, clock, later
        self._lock = threading.Lock()
        self._sent: str | None = None  # the words on the page (None: nothing)
        self._at = -float("inf")  # when they were sent
        self._pending: str | None = None
        self._cancel: Callable[[], None] | None = None
        self._closed = False

    @property
    def sent(self) -> str | None:
        return self._sent

    def say(self, text: str) -> None:
        """Put ``text`` on the page now if the last words are ``interval`` old, else when they are."""
        with self._lock:
            if self._closed:
                return
            if text == self._sent:
                self._pending = None  # back to what is shown: nothing new to say
                return
            now = self._clock()
            if now - self._at >= self._interval:
                self._send(text, now)
                return
            self._pending = text
            if self._cancel is None:
                self._cancel = self._later(self._at + self._interval - now, self._flush)

    def _flush(self) -> None:
        with self._lock:
            self._cancel = None
            if self._closed or self._pending is None:
                return
            text, self._pending = self._pending, None
            if text != self._sent:
                self._send(text, self._clock())

    def _send(self, text: str, now: float) -> None:
        self._sent, self._at = text, now
        self._show(source_html(text))

    def clear(self) -> None:
        """Say nothing more (the student turned it off): the element is emptied."""
        with self._lock:
            self._stop_timer()
            self._pending, self._sent, self._at = None, None, -float("inf")
            self._show("")

    def close(self) -> None:
        with self._lock:
            self._closed = True
            self._stop_timer()

    def _stop_timer(self) -> None:
        if self._cancel is not None:
            self._cancel()
            self._cancel = None
