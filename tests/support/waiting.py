"""Waiting in a test for something another thread does."""

from __future__ import annotations

import asyncio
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


async def eventually(predicate: Callable[[], object], timeout: float = 20.0, every: float = 0.02) -> None:
    """Wait in a coroutine until ``predicate()`` holds; TimeoutError after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise TimeoutError("condition not reached")
        await asyncio.sleep(every)


def page_built(page: object, served: object, timeout: float = 60.0) -> object:
    """Wait until the only page open on ``served`` shows the whole of its view; return the view.

    Its first cells show while the server still builds the rest and registers the view; after that, the
    messages still on their way reach the browser in order: a marker sent last and seen in the page
    says every earlier one has been applied (a loaded machine renders a panel's tabs seconds late)."""
    assert until(lambda: len(served.views) == 1, timeout), "one page open on this server"  # type: ignore[attr-defined]
    ((client_id, view),) = served.views.all().items()  # type: ignore[attr-defined]
    client = served.server.get_clients()[client_id]  # type: ignore[attr-defined]
    marker = client.gui.add_html('<span data-test-built=""></span>')
    try:
        page.wait_for_selector("[data-test-built]", state="attached", timeout=timeout * 1000)  # type: ignore[attr-defined]
    finally:
        marker.remove()
    return view
