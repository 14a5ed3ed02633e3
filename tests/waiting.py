"""Waiting in a test for something another thread does."""

from __future__ import annotations

import time
from collections.abc import Callable


def until(predicate: Callable[[], object], timeout: float = 5.0) -> bool:
    """Whether ``predicate()`` held within ``timeout`` seconds (polled every 10 ms, once more at the end)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.01)
    return bool(predicate())
