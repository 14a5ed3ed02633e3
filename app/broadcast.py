"""One encoding of a broadcast window for every client that is sent the same window.

viser 1.1.1 sends each client its broadcast messages from a producer of its own, and each producer
encodes its window itself (msgpack, then zstd): a hall of a hundred followers costs a hundred encodings
of each change. The windows are mostly the same messages (the clients' producers wake on the same
push), so here the producers of a registered server share their encodings: a window made of the very
same message objects as one encoded a moment ago is sent as those bytes. The wire format is viser's own
(``viser.infra._infra._message_producer``, which is why viser is pinned); servers not registered keep
viser's producer.

The page that leads (the lecture's teacher) is sent each window first, so that its own round trip
does not grow with the hall behind it: the other producers wait a couple of turns of the event loop
before sending a window.
"""

from __future__ import annotations

import asyncio
import time
from collections import OrderedDict
from collections.abc import Callable, Sequence
from typing import Any

import msgspec.msgpack
import viser
import zstandard
from viser.infra import _infra

CACHED_WINDOWS = 32  # the last windows encoded; a client more than that behind encodes its own
# Turns of the event loop a follower's producer waits before sending a window: the producers woken by
# one flush run in the same turn, so one is enough for the leading page's to go out first; two leave a
# margin for a producer woken a turn late.
LEAD_TURNS = 2


def _nobody(client_id: int) -> bool:
    return False


class WindowCache:
    """The bytes of the last windows encoded for one broadcast buffer, by the identity of their messages."""

    def __init__(self, leads: Callable[[int], bool] = _nobody) -> None:
        self.leads = leads  # whether a client's windows go out before the others' (asked once per client)
        self._zstd = zstandard.ZstdCompressor(level=1)  # producers share one event loop: one at a time
        self._windows: OrderedDict[tuple[int, ...], tuple[tuple[Any, ...], bytes]] = OrderedDict()
        self.hits = 0
        self.misses = 0

    def encode(self, outgoing: Sequence[Any]) -> bytes:
        key = tuple(id(m) for m in outgoing)
        entry = self._windows.get(key)
        if entry is not None and all(a is b for a, b in zip(entry[0], outgoing, strict=True)):
            self._windows.move_to_end(key)
            self.hits += 1
            return entry[1]
        self.misses += 1
        data = self._encode(outgoing)
        self._windows[key] = (tuple(outgoing), data)  # the messages are kept: their ids stay theirs
        while len(self._windows) > CACHED_WINDOWS:
            self._windows.popitem(last=False)
        return data

    def _encode(self, outgoing: Sequence[Any]) -> bytes:
        """viser's window format: sizes, zstd-compressed msgpack, then the aligned binary buffers."""
        binary_buffers: list[memoryview] = []
        serialized = tuple(message.as_serializable_dict(binary_buffers) for message in outgoing)
        inner = msgspec.msgpack.encode(
            {
                "messages": serialized,
                "timestampSec": time.perf_counter(),
                "binaryBufferLengths": tuple(b.nbytes for b in binary_buffers),
            }
        )
        compressed = self._zstd.compress(inner)
        parts: list[bytes | memoryview] = [
            len(inner).to_bytes(8, "little"),
            len(compressed).to_bytes(8, "little"),
            compressed,
        ]
        _infra._append_aligned_buffers(parts, binary_buffers, 16 + len(compressed))
        return b"".join(parts)


CACHE_ATTRIBUTE = "_idm2r_window_cache"  # on the broadcast buffer (a dataclass, not hashable)
_viser_producer = _infra._message_producer


async def _producer(websocket: Any, buffer: Any, client_id: int, backlog_done_message: Any = None) -> None:
    cache = getattr(buffer, CACHE_ATTRIBUTE, None)
    if cache is None:
        await _viser_producer(websocket, buffer, client_id, backlog_done_message)
        return
    windows = buffer.window_generator(client_id, backlog_done_message=backlog_done_message)
    turns = 0 if cache.leads(client_id) else LEAD_TURNS
    try:
        while not buffer.done:
            try:
                outgoing = await windows.__anext__()
            except StopAsyncIteration:
                break
            for _ in range(turns):
                await asyncio.sleep(0)
            await websocket.send(cache.encode(outgoing))
    finally:
        await windows.aclose()  # as viser does: the generator's cleanup runs now


def share_encodings(server: viser.ViserServer, leads: Callable[[int], bool] | None = None) -> WindowCache:
    """Encode each broadcast window of ``server`` once for all its clients (call before they connect);
    ``leads(client_id)``: whether that client's windows go out first (asked as it connects, in the
    event loop: it must not wait for a lock; None keeps the one given before)."""
    _infra._message_producer = _producer  # type: ignore[assignment]
    buffer = server._websock_server._broadcast_buffer
    cache = getattr(buffer, CACHE_ATTRIBUTE, None)
    if cache is None:
        cache = WindowCache()
        setattr(buffer, CACHE_ATTRIBUTE, cache)
    if leads is not None:
        cache.leads = leads
    return cache
