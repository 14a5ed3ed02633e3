"""Whether a client is still there, and at most a few views built at once for one address.

viser 1.1.1 sees a tab close in its event loop at once (the websocket's state, then its message buffer
marked done), but runs the app's disconnect callback in the callback pool, behind every callback queued
before it. A script that opens hundreds of tabs and closes each at once had the server build a whole
view for every one of them, long gone, while the other tabs' sliders waited behind the builds. So a
view is built only for a client that is still connected, checked again between its heavy stages
(:func:`connected`), and one address has at most ``per_address`` views built at once; its other tabs
wait in its own line, holding no thread, and each is built when its turn comes, if its tab is still
open then (:class:`Builds`).
"""

from __future__ import annotations

import logging
import threading
from collections import deque
from collections.abc import Callable

import viser
from websockets.protocol import State

from . import viser_private as vp

log = logging.getLogger(__name__)
BUILDS_PER_ADDRESS = 2  # views built at once for one address (a student opens one tab, a lab room one each)


class ClientGone(Exception):
    """The client left while its view was being built: what was built is closed, the rest not built."""


def connected(server: viser.ViserServer, client: viser.ClientHandle) -> bool:
    """Whether ``client``'s websocket is still open (False as soon as the server has read its close)."""
    if vp.client_gone(client):
        return False
    connection = vp.live_websocket(server, client.client_id)
    return connection is not None and connection.state is State.OPEN


class Builds:
    """Runs each address's builds at most ``per_address`` at a time, the others queued in order.

    ``run(address, build)`` builds at once when the address has room, else queues ``build`` and returns:
    the thread that finishes one of that address's builds runs the next (so a storm holds at most
    ``per_address`` callback threads whatever its size). ``build`` checks for itself whether its client
    is still there."""

    def __init__(self, per_address: int = BUILDS_PER_ADDRESS) -> None:
        if per_address < 1:
            raise ValueError("per_address must be at least 1")
        self.per_address = per_address
        self._lock = threading.Lock()
        self._running: dict[str, int] = {}
        self._waiting: dict[str, deque[Callable[[], None]]] = {}

    def run(self, address: str, build: Callable[[], None]) -> None:
        with self._lock:
            if self._running.get(address, 0) >= self.per_address:
                self._waiting.setdefault(address, deque()).append(build)
                return
            self._running[address] = self._running.get(address, 0) + 1
        next_build: Callable[[], None] | None = build
        while next_build is not None:
            try:
                next_build()
            except Exception:  # one tab's failed build must not stop the line behind it
                log.exception("building a view failed")
            with self._lock:
                line = self._waiting.get(address)
                if line:
                    next_build = line.popleft()
                    if not line:
                        del self._waiting[address]
                else:
                    next_build = None
                    self._running[address] -= 1
                    if not self._running[address]:
                        del self._running[address]

    def state(self, address: str) -> tuple[int, int]:
        """(builds running, builds waiting) for one address."""
        with self._lock:
            return self._running.get(address, 0), len(self._waiting.get(address, ()))
