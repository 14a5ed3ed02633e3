"""One encoding of a broadcast window for every client that is sent the same window.

viser 1.1.1 sends each client its broadcast messages from a producer of its own, and each producer
encodes its window itself (msgpack, then zstd): a hall of a hundred followers costs a hundred encodings
of each change. The windows are mostly the same messages (the clients' producers wake on the same
push), so here the producers of a registered server share their encodings: a window made of the very
same message objects as one encoded a moment ago is sent as those bytes. The wire format is viser's own
(``viser.infra._infra._message_producer``); servers not registered keep
viser's producer.

The page that leads (the lecture's teacher) is sent each window first, so that its own round trip
does not grow with the hall behind it: the other producers wait a couple of turns of the event loop
before sending a window. And once a follower has been sent the lecture so far, it stops reading a
generator of its own and is sent the windows of one generator shared by every follower (``FanOut``):
each change then wakes two generators (the leader's and the fan-out's) instead of one per page.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections import OrderedDict
from collections.abc import Callable, Sequence
from typing import Any

import msgspec.msgpack
import viser
import zstandard

from . import viser_private as vp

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
        self.fan_out: FanOut | None = None  # the followers' one generator (share_encodings)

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
        vp.append_aligned_buffers(parts, binary_buffers, 16 + len(compressed))
        return b"".join(parts)


CACHE_ATTRIBUTE = "_idm2r_window_cache"  # on the broadcast buffer (a dataclass, not hashable)


FAN_OUT_ID = -2  # the fan-out's cursor in the buffer (client ids are 0 and up)
LEAD_HOLD = 0.05  # s the hall waits at most for the leading page's change to be sent to it
MAX_BEHIND = 1000  # windows a follower may have queued before it is disconnected (its page reconnects)


class FanOut:
    """One window generator for every page that follows: what a hall costs the leading page.

    viser wakes each client's window generator at every message pushed and every flush: with a hundred
    followers, a hundred generators run before the leading page's window can go out (measured with the
    lecture benchmark: 1.8-2.7 ms after each of the teacher's changes). Here a follower reads its own
    generator only until it has been sent everything the fan-out has delivered (its replay of the
    lecture included); it then joins the fan-out, whose single generator is woken beside the leader's,
    and is sent the fan-out's windows, in order, from a queue of its own. Each member's cursor in the
    buffer is moved when its window has been written, as viser's own generator would.

    While the leading page has a change in flight (from its input, ``lead_input``, to the next window
    sent to it, ``lead_sent``; ``LEAD_HOLD`` at most), the fan-out holds the hall's windows: the echo
    of the teacher's slider and its hundred sends would otherwise share the event loop and the GIL
    with the render of the teacher's change.
    """

    def __init__(self, buffer: Any, cache: WindowCache) -> None:
        self.buffer, self.cache = buffer, cache
        self.delivered = -1  # the last message id handed to every member
        self.members: dict[int, tuple[asyncio.Queue, Any]] = {}  # client id -> (its queue, websocket)
        self._task: asyncio.Task | None = None
        self._closing: set[asyncio.Future] = set()  # members' websockets being closed
        self._lead_quiet = asyncio.Event()  # no change of the leading page in flight
        self._lead_quiet.set()

    def lead_input(self, client_id: int) -> None:
        """A page sent an input (in the event loop): if it leads, hold the hall until its answer is out."""
        if self.cache.leads(client_id):
            self._lead_quiet.clear()

    def lead_sent(self) -> None:
        """The leading page has been sent a window (in the event loop)."""
        self._lead_quiet.set()

    def start(self) -> None:
        """Start the fan-out's generator (in the event loop; it replays the lecture to itself first)."""
        if self._task is None:
            self._task = asyncio.ensure_future(self._run())

    def close(self, timeout: float = 2.0) -> None:
        """Stop the fan-out before its event loop stops (call from another thread; members get None)."""

        async def stop() -> None:
            if self._task is not None:
                self._task.cancel()
                await asyncio.gather(self._task, return_exceptions=True)

        with contextlib.suppress(Exception):  # the loop may be gone already
            asyncio.run_coroutine_threadsafe(stop(), self.buffer.event_loop).result(timeout)

    def may_join(self, cursor: int) -> bool:
        """Whether a follower whose generator has reached ``cursor`` can switch to the fan-out now: the
        fan-out holds no window it has not handed out, and the follower has had all it handed out."""
        return cursor == self.delivered == self.buffer.generator_cursors.get(FAN_OUT_ID, -1)

    async def _run(self) -> None:
        windows = self.buffer.window_generator(FAN_OUT_ID)
        destroyed = False
        try:
            while not self.buffer.done:
                try:
                    outgoing = await windows.__anext__()
                except StopAsyncIteration:
                    break
                cursor = self.buffer.generator_cursors.get(FAN_OUT_ID, -1)
                if self.members:
                    for _ in range(LEAD_TURNS):  # the leading page's window goes out first
                        await asyncio.sleep(0)
                    if not self._lead_quiet.is_set():
                        with contextlib.suppress(TimeoutError):
                            await asyncio.wait_for(self._lead_quiet.wait(), LEAD_HOLD)
                    data = self.cache.encode(outgoing)
                    for client_id, (queue, websocket) in list(self.members.items()):
                        if queue.qsize() >= MAX_BEHIND:  # its page takes nothing: let it reconnect
                            del self.members[client_id]
                            queue.put_nowait(None)
                            closing = asyncio.ensure_future(websocket.close(1013, "too far behind"))
                            self._closing.add(closing)
                            closing.add_done_callback(self._closing.discard)
                        else:
                            queue.put_nowait((data, cursor))
                self.delivered = cursor
        except GeneratorExit:  # the task is destroyed with its loop: nothing may be awaited now
            destroyed = True
            raise
        finally:
            for queue, _ in self.members.values():
                queue.put_nowait(None)
            if not destroyed:
                await windows.aclose()

    def join(self, client_id: int, websocket: Any) -> asyncio.Queue:
        """Make ``client_id`` a member from the next window on (call with no await since ``may_join``)."""
        queue: asyncio.Queue = asyncio.Queue()
        self.members[client_id] = (queue, websocket)
        return queue

    async def serve(self, websocket: Any, client_id: int, queue: asyncio.Queue) -> None:
        """Send a member the fan-out's windows until it leaves (or is dropped, ``MAX_BEHIND`` behind)."""
        try:
            while True:
                item = await queue.get()
                if item is None:
                    return
                data, cursor = item
                await websocket.send(data)
                self.buffer.generator_cursors[client_id] = cursor
        finally:
            if self.members.get(client_id, (None,))[0] is queue:
                del self.members[client_id]


async def _producer(websocket: Any, buffer: Any, client_id: int, backlog_done_message: Any = None) -> None:
    cache = getattr(buffer, CACHE_ATTRIBUTE, None)
    if cache is None:
        await vp.VISER_MESSAGE_PRODUCER(websocket, buffer, client_id, backlog_done_message)
        return
    leads = cache.leads(client_id)
    fan_out = cache.fan_out
    if not leads and fan_out is not None:
        fan_out.start()
    windows = buffer.window_generator(client_id, backlog_done_message=backlog_done_message)
    turns = 0 if leads else LEAD_TURNS
    replayed = backlog_done_message is None
    joined: asyncio.Queue | None = None
    cursor = -1  # where this page's generator is, when it joins the fan-out
    try:
        while not buffer.done:
            try:
                outgoing = await windows.__anext__()
            except StopAsyncIteration:
                break
            for _ in range(turns):
                await asyncio.sleep(0)
            await websocket.send(cache.encode(outgoing))
            if leads and fan_out is not None:
                fan_out.lead_sent()
            replayed = replayed or any(m is backlog_done_message for m in outgoing)
            if (
                not leads
                and replayed
                and fan_out is not None
                and fan_out.may_join(cursor := buffer.generator_cursors.get(client_id, -2))
            ):
                joined = fan_out.join(client_id, websocket)
                break
    finally:
        await windows.aclose()  # as viser does: the generator's cleanup runs now
    if joined is not None and fan_out is not None:
        buffer.generator_cursors[client_id] = cursor  # what it has been sent (aclose dropped it)
        await fan_out.serve(websocket, client_id, joined)


def share_encodings(server: viser.ViserServer, leads: Callable[[int], bool] | None = None) -> WindowCache:
    """Encode each broadcast window of ``server`` once for all its clients (call before they connect);
    ``leads(client_id)``: whether that client's windows go out first (asked as it connects, in the
    event loop: it must not wait for a lock; None keeps the one given before)."""
    vp.replace_message_producer(_producer)
    buffer = vp.broadcast_buffer(server)
    cache = getattr(buffer, CACHE_ATTRIBUTE, None)
    if cache is None:
        cache = WindowCache()
        setattr(buffer, CACHE_ATTRIBUTE, cache)
    if leads is not None:
        cache.leads = leads
        if cache.fan_out is None:
            cache.fan_out = FanOut(buffer, cache)
    return cache
