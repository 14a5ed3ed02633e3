"""A lightweight client that speaks viser 1.1.1's websocket protocol, for load measurements and tests.

A browser is ~300 MB and a core; a hall of students is simulated with these instead: each one opens
the websocket as the page does (subprotocol ``viser-v<version>``), decodes the server's message windows
(8-byte sizes, a zstd-compressed msgpack body, raw binary buffers after it), keeps the GUI it was sent
(uuid -> type and props) and sends what the page sends: a camera message first (viser counts a client
as connected from then on), then ``GuiUpdateMessage`` values. It answers localStorage reads with
"nothing stored", as a new browser would, and a capture request with an empty image (the page's own
answer when it could not capture).

Everything here is asyncio: hundreds of clients share one event loop in one process.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import msgspec.msgpack
import viser
import websockets
import zstandard

SUBPROTOCOL = f"viser-v{viser.__version__}"
CAMERA = {
    "type": "ViewerCameraMessage",
    "wxyz": (1.0, 0.0, 0.0, 0.0),
    "position": (0.2, -0.78, 0.22),
    "fov": 1.0,
    "near": 0.01,
    "far": 100.0,
    "image_height": 480,
    "image_width": 640,
    "look_at": (0.2, 0.0, 0.02),
    "up_direction": (0.0, 0.0, 1.0),
}


def decode_window(raw: bytes, zstd: zstandard.ZstdDecompressor) -> list[dict[str, Any]]:
    """The messages of one server window (binary buffers are left out: a load client never reads them)."""
    inner_size = int.from_bytes(raw[0:8], "little")
    compressed_size = int.from_bytes(raw[8:16], "little")
    inner = zstd.decompress(raw[16 : 16 + compressed_size], max_output_size=inner_size)
    return list(msgspec.msgpack.decode(inner)["messages"])


@dataclass
class GuiElement:
    """One GUI element as the server described it: its message type and its current props."""

    kind: str  # e.g. "GuiSliderMessage"
    props: dict[str, Any]
    value: Any = None
    updated: float = 0.0  # time.perf_counter() of the last update received
    content_updates: int = 0

    @property
    def text(self) -> str:
        """What an HTML or Markdown element shows (its source)."""
        return str(self.props.get("content", self.props.get("_markdown", "")))


@dataclass
class ViserClient:
    """One simulated tab. ``await client.connect()``; then ``find``/``send``/``wait_update``; ``close``."""

    url: str
    origin: str | None = None
    local_address: str | None = None  # e.g. "127.0.0.2": the server sees the tab come from that address
    elements: dict[str, GuiElement] = field(default_factory=dict)
    received: int = 0  # messages decoded
    closed_reason: str | None = None
    on_message: Callable[[dict[str, Any]], None] | None = None
    headers: dict[str, str] | None = None  # more request headers (e.g. Accept-Language)

    def __post_init__(self) -> None:
        self._ws: Any = None
        self._reader: asyncio.Task | None = None
        self._zstd = zstandard.ZstdDecompressor()
        self._waiters: list[tuple[Callable[[dict[str, Any]], bool], asyncio.Future]] = []
        self._held = self._draining = False
        self._backlog: deque[tuple[float, bytes]] = deque()

    async def connect(self, camera: bool = True, open_timeout: float = 30.0) -> None:
        headers = {**({"Origin": self.origin} if self.origin else {}), **(self.headers or {})} or None
        # Passed on to loop.create_connection: the socket binds to that address before it connects.
        local: dict[str, Any] = {"local_addr": (self.local_address, 0)} if self.local_address else {}
        self._ws = await websockets.connect(
            self.url,
            subprotocols=[websockets.Subprotocol(SUBPROTOCOL)],
            max_size=None,
            compression=None,
            open_timeout=open_timeout,
            additional_headers=headers,
            ping_interval=None,
            **local,
        )
        self._reader = asyncio.create_task(self._read())
        if camera:
            with contextlib.suppress(websockets.ConnectionClosed):  # refused at once: closed_reason says
                await self.send_raw(CAMERA)

    async def close(self) -> None:
        if self._ws is not None:
            await self._ws.close()
        if self._reader is not None:
            self._reader.cancel()
            await asyncio.gather(self._reader, return_exceptions=True)

    async def send_raw(self, message: dict[str, Any]) -> None:
        await self._ws.send(msgspec.msgpack.encode(message))

    async def send(self, uuid: str, value: Any) -> None:
        """What the page sends when an input changes (a button click is ``value=True``)."""
        await self.send_raw({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})

    def find(self, kind: str, label: str | None = None, contains: str | None = None) -> str:
        """The uuid of the element of message type ``kind`` with this label, or whose content contains."""
        for uuid, el in self.elements.items():
            if el.kind != kind:
                continue
            if label is not None and el.props.get("label") != label:
                continue
            if contains is not None and contains not in el.text:
                continue
            return uuid
        raise KeyError(f"no {kind} labelled {label!r} containing {contains!r}")

    async def wait_for(self, predicate: Callable[[], bool], timeout: float) -> None:
        """Until ``predicate()`` holds after a message (or TimeoutError)."""
        if predicate():
            return
        future = asyncio.get_running_loop().create_future()
        self._waiters.append((lambda _: predicate(), future))
        try:
            await asyncio.wait_for(future, timeout)
        finally:
            self._drop(future)

    async def wait_message(self, predicate: Callable[[dict[str, Any]], bool], timeout: float) -> float:
        """Until a message matching ``predicate`` arrives; returns time.perf_counter() at its arrival."""
        future = asyncio.get_running_loop().create_future()
        self._waiters.append((predicate, future))
        try:
            return await asyncio.wait_for(future, timeout)
        finally:
            self._drop(future)

    def _drop(self, future: asyncio.Future) -> None:
        self._waiters = [(p, f) for p, f in self._waiters if f is not future]

    def hold(self) -> None:
        """Keep the windows that arrive, with their arrival times, undecoded until :meth:`release`: a
        student's device decodes on its own cores, not on the ones a benchmark shares with the server."""
        self._held = True

    async def release(self) -> None:
        """Decode what arrived while held, in order, each message handled at its arrival time."""
        self._held, self._draining = False, True
        try:
            while self._backlog:
                now, raw = self._backlog.popleft()
                await self._window(raw, now)
        finally:
            self._draining = False

    async def _read(self) -> None:
        try:
            async for raw in self._ws:
                now = time.perf_counter()
                if self._held or self._draining:  # behind what is held (a release is decoding it)
                    self._backlog.append((now, raw))
                    continue
                await self._window(raw, now)
        except websockets.ConnectionClosed as exc:
            self.closed_reason = f"{exc.rcvd.code if exc.rcvd else '?'} {exc.rcvd.reason if exc.rcvd else ''}"
        finally:
            if self.closed_reason is None:
                self.closed_reason = "closed"
            for predicate, future in self._waiters:
                if future.done():
                    continue
                if predicate({"type": "closed"}):  # waiting for the close itself
                    future.set_result(time.perf_counter())
                else:
                    future.set_exception(ConnectionError(f"connection closed: {self.closed_reason}"))

    async def _window(self, raw: bytes, now: float) -> None:
        for message in decode_window(raw, self._zstd):
            self.received += 1
            await self._handle(message, now)

    async def _handle(self, message: dict[str, Any], now: float) -> None:
        kind = message.get("type", "")
        uuid = message.get("uuid")
        if kind == "LocalStorageGetItemRequestMessage":
            await self.send_raw(
                {
                    "type": "LocalStorageGetItemResponseMessage",
                    "value": None,
                    "error": None,
                    "request_uuid": message["request_uuid"],
                }
            )
        elif kind == "GetRenderRequestMessage":
            await self.send_raw(
                {"type": "GetRenderResponseMessage", "payload": b"", "render_uuid": message["render_uuid"]}
            )
        elif kind.startswith("Gui") and "props" in message and isinstance(uuid, str):
            self.elements[uuid] = GuiElement(kind, dict(message["props"]), message.get("value"), now)
        elif kind == "GuiUpdateMessage" and uuid in self.elements:
            el = self.elements[uuid]
            updates = message.get("updates", {})
            if "value" in updates:
                el.value = updates["value"]
            for key, value in updates.items():
                if key != "value":
                    el.props[key] = value
            if "content" in updates or "_markdown" in updates:
                el.content_updates += 1
            el.updated = now
        elif kind == "GuiRemoveMessage" and uuid in self.elements:
            del self.elements[uuid]
        if self.on_message is not None:
            self.on_message(message)
        for predicate, future in list(self._waiters):
            if not future.done() and predicate(message):
                future.set_result(now)
