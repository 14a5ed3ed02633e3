"""Hand the memory a hall has freed back to the system.

When tabs close, Python frees their views, but glibc's malloc keeps the freed pages of its heaps for
later: after a hall of a hundred tabs has come and gone the server's resident memory stays tens of MB
above where it started, though nothing is alive to use it. ``malloc_trim(0)`` returns those free pages
(Dask's workers do the same for the same reason). :class:`Trim` calls it once clients have stopped
leaving for a few seconds, in a thread of its own (ctypes lets go of the GIL for the call: the clients
still connected do not wait for it). Where there is no glibc (macOS, Windows, musl) it does nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import logging
import threading
from collections.abc import Callable

log = logging.getLogger(__name__)

QUIET_SECONDS = 5.0  # after the last departure of a burst (a hall leaves over a few seconds)


def _malloc_trim() -> Callable[[int], int] | None:
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        trim = libc.malloc_trim
    except (OSError, AttributeError):
        return None
    trim.argtypes, trim.restype = [ctypes.c_size_t], ctypes.c_int
    return trim


MALLOC_TRIM = _malloc_trim()


class Trim:
    """``left()`` at each departure; the trim runs ``quiet`` seconds after the last one."""

    def __init__(self, quiet: float = QUIET_SECONDS, trim: Callable[[int], int] | None = MALLOC_TRIM) -> None:
        self.quiet, self._trim = quiet, trim
        self._lock = threading.Lock()
        self._timer: threading.Timer | None = None
        self.trims = 0

    def left(self) -> None:
        if self._trim is None:
            return
        with self._lock:
            if self._timer is not None:
                self._timer.cancel()
            self._timer = threading.Timer(self.quiet, self._run)
            self._timer.name, self._timer.daemon = "memory-trim", True
            self._timer.start()

    def _run(self) -> None:
        with self._lock:
            self._timer = None
        if self._trim is None:
            return
        try:
            self._trim(0)
            self.trims += 1
        except Exception:  # never worth a traceback for the hall
            log.exception("malloc_trim failed")

    def close(self) -> None:
        with self._lock:
            if self._timer is not None:
                self._timer.cancel()
                self._timer = None
