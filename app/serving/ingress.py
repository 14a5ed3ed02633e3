"""Every message a client sends, checked on the server before viser acts on it.

The page is not a guard: anyone can open the websocket and send what they like. In viser 1.1.1 every
incoming message of a client is read by one loop (``infra._message_consumer``) that awaits
``connection.recv()`` and hands each message to the handlers. :func:`install` wraps that ``recv`` of
each connection as it opens (an infra-level connect callback runs before the loop starts), so every
message passes here first, whichever panel it is for:

- a message type the app does not use is refused: viser's share-tunnel request among them (a
  classroom server never publishes itself), forms, scene clicks;
- a GUI update may only carry a ``value``, for an input the page can edit and that is neither disabled
  nor hidden (itself or a folder it is in: "Back to the lecture" while following), checked against
  the handle's own bounds: a number finite and within ``min``/``max`` (an integer where the value is
  one), a choice among ``options``, text of at most ``Limits.max_text`` characters, a button's
  ``True``. viser itself would set any attribute named in the message;
- numbers in a camera message are finite; a localStorage answer is text; a capture's answer (the page
  answers ``app.serving.first_paint``'s; nothing awaits it and viser drops it) is at most a few kilobytes;
- an upload is for an upload button the page shows (not disabled), of a declared size within
  ``Limits.max_upload_bytes`` in parts of the page's size, one at a time per client, at most
  ``Limits.upload_address_bytes`` open from one address (a button's own, smaller limit is
  ``app.serving.uploads``'; these and the server's budget are ``app.serving.transfers``');
- one address (an IPv6 address's whole /64: :func:`network_of`) has at most
  ``Limits.max_connections_per_address`` tabs open (a script opening
  thousands is closed with 1013); its views are built a few at a time (``app.serving.presence``);
- each client has a rate (token buckets, one for inputs, one for the camera): beyond it, its messages
  wait, so one client flooding the server slows only itself; messages beyond ``max_message_bytes`` close
  its connection (websockets' own limit, lowered from viser's 50 MB);
- a browser page from another origin (its ``Origin`` header is not this server's ``Host``) may not
  connect: another site open in a student's browser cannot drive the app. (viser calls
  ``websockets.serve`` itself, with no way to pass ``origins=`` or a second ``process_request``; the
  check runs in the connect callback instead, before any message is read, and closes with 1008.)

Refused messages are dropped, counted and logged (a few per client): a real page never sends them.
"""

from __future__ import annotations

import asyncio
import ipaddress
import logging
import math
import time
from collections import Counter, deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any
from urllib.parse import urlsplit

import msgspec.msgpack
import viser

from lessons.i18n import negotiate

from . import viser_private as vp
from .first_paint import MAX_ANSWER_BYTES
from .http_headers import split_language
from .transfers import UPLOAD_ADDRESS_BYTES, UPLOAD_BUDGET_BYTES, UPLOAD_IDLE_S, Transfers
from .uploads import limit_of

log = logging.getLogger(__name__)

# What the page sends in this app (anything else is refused).
CAMERA = "ViewerCameraMessage"
GUI_UPDATE = "GuiUpdateMessage"
STORAGE_ANSWER = "LocalStorageGetItemResponseMessage"
RENDER_ANSWER = "GetRenderResponseMessage"  # the page's answer to app.serving.first_paint's capture
UPLOAD_START, UPLOAD_PART = "FileTransferStartUpload", "FileTransferPart"
ALLOWED = frozenset({CAMERA, GUI_UPDATE, STORAGE_ANSWER, RENDER_ANSWER, UPLOAD_START, UPLOAD_PART})
UPLOAD_CHUNK = 512 * 1024  # what the page sends an upload in (viser 1.1.1's client)
# The inputs a page lets a person change (a progress bar or an upload button is not edited by a value).
EDITABLE = (
    viser.GuiCheckboxHandle, viser.GuiTextHandle, viser.GuiNumberHandle, viser.GuiSliderHandle,
    viser.GuiMultiSliderHandle, viser.GuiRgbHandle, viser.GuiRgbaHandle, viser.GuiVector2Handle,
    viser.GuiVector3Handle, viser.GuiButtonHandle, viser.GuiButtonGroupHandle, viser.GuiDropdownHandle,
)  # fmt: skip
LOGGED_PER_CLIENT = 20


@dataclass(frozen=True)
class Limits:
    """What one client may send. The page sends at most 20 input messages a second per panel (its own
    throttle: a slider dragged without pause) and 50 camera messages a second; a person drives one
    control at a time. A page never waits; a flood costs the server what 20 inputs a second cost."""

    max_message_bytes: int = UPLOAD_CHUNK + 64 * 1024  # an upload's part is the largest message
    max_text: int = 2000  # characters in a text box (a lesson answer is refused beyond 500 with a message)
    input_rate: float = 20.0  # input messages per second, sustained...
    input_burst: float = 60.0  # ...and in a burst
    camera_rate: float = 100.0
    camera_burst: float = 200.0
    max_upload_bytes: int = 50_000_000  # one upload, declared; each button has its own limit below it
    upload_rate: float = 32.0  # 64 KiB units per second: 2 MB/s sustained...
    upload_burst: float = 160.0  # ...10 MB in a burst
    upload_budget_bytes: int = UPLOAD_BUDGET_BYTES  # all open uploads of the server, declared
    upload_address_bytes: int = UPLOAD_ADDRESS_BYTES  # ...of one address (a class behind a NAT: a quarter)
    upload_idle_s: float = UPLOAD_IDLE_S  # an upload with no part for this long is dropped
    max_connections_per_address: int = 200  # open websockets of one address (a lab room's NAT: 1 each)


class TokenBucket:
    """``delay()`` takes one token and says how long to wait until it was there (0 when it was)."""

    def __init__(self, rate: float, burst: float) -> None:
        self.rate, self.burst = rate, burst
        self.tokens, self.last = burst, time.monotonic()

    def delay(self, cost: float = 1.0, now: float | None = None) -> float:
        now = time.monotonic() if now is None else now
        self.tokens = min(self.burst, self.tokens + (now - self.last) * self.rate)
        self.last = now
        self.tokens -= cost
        return 0.0 if self.tokens >= 0 else -self.tokens / self.rate


# -- checks (pure functions: the tests call them on real handles) --------------------------------------


def update_refusal(handle: Any, updates: Any, limits: Limits = Limits()) -> str | None:
    """Why this GUI update must not be applied to ``handle`` (None: it may)."""
    if not isinstance(updates, dict) or list(updates) != ["value"]:
        shown = sorted(str(k)[:20] for k in updates)[:4] if isinstance(updates, dict) else type(updates)
        return f"only a value may be sent, not {shown}"
    if not isinstance(handle, EDITABLE):
        return f"{type(handle).__name__} is not edited from the page"
    impl = vp.handle_state(handle)
    if getattr(impl.props, "disabled", False):  # the props: the handle's own lookup is much slower
        return "disabled"
    if hidden(handle):
        return "hidden"
    new = updates["value"]
    if isinstance(handle, viser.GuiButtonHandle):
        return None if new is True else "a button sends true"
    return value_refusal(handle, impl.value, new, limits)


def hidden(handle: Any, depth: int = 64) -> bool:
    """Whether ``handle`` or a folder, tab group or panel it sits in is hidden (``visible`` false): the
    page shows no such control, so nobody clicks it (a script may). Tabs are followed to their group."""
    for _ in range(depth):
        impl = vp.handle_state(handle)
        if impl is None:  # a tab (viser's GuiTabHandle has no props): its group decides
            handle = vp.tab_group_of(handle)
            if handle is None:
                return False
            continue
        if getattr(impl.props, "visible", True) is False:
            return True
        parent = getattr(impl, "parent_container_id", "root")
        if parent == "root":
            return False
        try:
            handle = vp.container(impl.gui_api, parent)
        except KeyError:  # its container is gone (being removed)
            return False
    return False


def value_refusal(handle: Any, current: Any, new: Any, limits: Limits) -> str | None:
    """Why ``new`` cannot replace ``current`` as the value of ``handle`` (None: it can)."""
    props = vp.handle_state(handle).props
    options = getattr(props, "options", None)
    if isinstance(current, bool):
        return None if isinstance(new, bool) else "expected true or false"
    if isinstance(current, str):
        if not isinstance(new, str):
            return "expected text"
        if options is not None:
            return None if new in options else "not one of the options"
        return None if len(new) <= limits.max_text else f"text longer than {limits.max_text} characters"
    low, high = getattr(props, "min", None), getattr(props, "max", None)
    if isinstance(handle, viser.GuiRgbHandle | viser.GuiRgbaHandle):
        low, high = 0, 255
    if isinstance(current, int | float):
        return number_refusal(new, low, high, integer=isinstance(current, int))
    if isinstance(current, tuple):
        if not isinstance(new, list | tuple) or len(new) != len(current):
            return f"expected {len(current)} numbers"
        for i, (c, v) in enumerate(zip(current, new, strict=True)):
            why = number_refusal(v, _at(low, i), _at(high, i), integer=isinstance(c, int))
            if why is not None:
                return f"[{i}]: {why}"
        return None
    return f"values of type {type(current).__name__} are not accepted"


def number_refusal(value: Any, low: Any = None, high: Any = None, integer: bool = False) -> str | None:
    """Why ``value`` is not a finite number within [low, high] (an integer if ``integer``)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return "expected a number"
    try:
        x = float(value)
    except OverflowError:
        return "not a finite number"
    if not math.isfinite(x):
        return "not a finite number"
    if integer and not x.is_integer():
        return "expected a whole number"
    if (low is not None and x < low) or (high is not None and x > high):
        return f"{x:g} is outside [{low}, {high}]"
    return None


def _at(bound: Any, i: int) -> Any:
    return bound[i] if isinstance(bound, tuple | list) else bound


def _finite_numbers(obj: Any) -> bool:
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return True
    if isinstance(obj, int | float):
        return number_refusal(obj) is None
    if isinstance(obj, list | tuple):
        return all(_finite_numbers(x) for x in obj)
    return False


def network_of(host: str) -> str:
    """The address that one person's tabs share, as the per-address limits count it: an IPv4 address,
    or an IPv6 address's /64 (a home or a phone is given a whole /64 and may pick any address in it:
    counted one by one, a script's tabs would each be an address of their own).

    >>> network_of("10.0.0.5"), network_of("::ffff:10.0.0.5")
    ('10.0.0.5', '10.0.0.5')
    >>> network_of("2001:db8:1:2:aaaa::1"), network_of("2001:db8:1:2:bbbb::2")
    ('2001:db8:1:2::/64', '2001:db8:1:2::/64')
    """
    try:
        ip = ipaddress.ip_address(host.split("%", 1)[0])  # "fe80::1%eth0": the zone is no part of it
    except ValueError:
        return host[:100]
    if isinstance(ip, ipaddress.IPv6Address):
        if ip.ipv4_mapped is not None:  # a dual-stack server sees IPv4 clients so
            return str(ip.ipv4_mapped)
        return str(ipaddress.IPv6Network((ip, 64), strict=False))
    return str(ip)


def same_origin(origin: str | None, host: str | None) -> bool:
    """A page's websocket may connect only from this server's own pages (``Origin`` == ``Host``).

    No ``Origin`` header: not a browser (browsers always send it), which no other site can use.

    >>> same_origin("http://10.0.0.5:8080", "10.0.0.5:8080")
    True
    >>> same_origin("http://evil.example", "10.0.0.5:8080"), same_origin("null", "10.0.0.5:8080")
    (False, False)
    """
    if origin is None:
        return True
    parts = urlsplit(origin)
    return parts.scheme in ("http", "https") and host is not None and parts.netloc.lower() == host.lower()


# -- the gate -----------------------------------------------------------------------------------------


class Gate:
    """The checks installed on one server (see :func:`install`); counts what it refused."""

    def __init__(self, server: viser.ViserServer, limits: Limits, check_origin: bool) -> None:
        self.server, self.limits, self.check_origin = server, limits, check_origin
        self.refused: Counter[str] = Counter()  # reason kind -> count
        self.paths: dict[int, str] = {}  # client -> its websocket's request path (the lecture's token)
        # client -> the language its page asked for: its path's (/fr/...), else its browser's
        # (Accept-Language)
        self.languages: dict[int, str] = {}
        self.addresses: dict[int, str] = {}  # client -> the address it connected from (counted below)
        self.per_address: Counter[str] = Counter()  # open connections of each address
        # In lecture mode: whether a client may change the GUI every client shares (the teacher may),
        # and what to call (in the event loop, with the client's id) when a client's input is let in.
        self.may_change_server_gui: Callable[[int], bool] | None = None
        self.on_input: Callable[[int], None] | None = None
        self.recent: deque[tuple[int, str, str]] = deque(maxlen=200)  # (client, kind, reason)
        self._logged: Counter[int] = Counter()
        self._send: dict[int, Callable[[Any], None]] = {}  # client -> its own queue (not the hall's)
        self.transfers = Transfers(
            self._send_to, limits.upload_budget_bytes, limits.upload_idle_s, limits.upload_address_bytes
        )

    def _send_to(self, client_id: int, message: Any) -> None:
        send = self._send.get(client_id)
        if send is not None:
            send(message)

    def route(self, queue: Callable[[Any], None]) -> Callable[[Any], None]:
        """``queue`` with upload acknowledgements sent to their transfer's sender only."""
        transfers = self.transfers

        def queue_message(message: Any) -> None:
            if isinstance(message, vp.FileTransferPartAck):
                transfers.route(message)
            else:
                queue(message)

        return queue_message

    async def on_connect(self, conn: Any) -> None:
        """Runs for each new websocket before viser reads its first message."""
        client_id = conn.client_id
        connection = vp.live_websocket(self.server, client_id)
        if connection is None or connection.request is None:
            return
        headers = connection.request.headers
        asked, path = split_language(str(connection.request.path)[:1000])
        self.paths[client_id] = path
        language = asked or negotiate(headers.get("Accept-Language"))
        if language is not None:
            self.languages[client_id] = language
        if self.check_origin and not same_origin(headers.get("Origin"), headers.get("Host")):
            self._refuse(client_id, "origin", f"page from {headers.get('Origin')!r} refused")
            await connection.close(1008, "this page's origin may not connect")
            return
        address = network_of(str(connection.remote_address[0])) if connection.remote_address else "?"
        if self.per_address[address] >= self.limits.max_connections_per_address:
            self._refuse(client_id, "address", f"{address} has {self.per_address[address]} tabs open")
            await connection.close(1013, "too many tabs open from this address: close some and reload")
            return
        self.per_address[address] += 1
        self.addresses[client_id] = address
        connection.protocol.max_message_size = self.limits.max_message_bytes
        self._send[client_id] = conn.queue_message
        conn.queue_message = self.route(conn.queue_message)  # the client's own GUI's acknowledgements
        inputs = TokenBucket(self.limits.input_rate, self.limits.input_burst)
        camera = TokenBucket(self.limits.camera_rate, self.limits.camera_burst)
        uploads = TokenBucket(self.limits.upload_rate, self.limits.upload_burst)
        receive = connection.recv

        async def checked_recv(*args: Any, **kwargs: Any) -> Any:
            while True:
                raw = await receive(*args, **kwargs)
                kind, why = self.check(client_id, raw)
                bucket = camera if kind == CAMERA else uploads if kind == UPLOAD_PART else inputs
                wait = bucket.delay(1.0 + len(raw) / 65536)
                if wait > 0:
                    await asyncio.sleep(wait)
                if why is None:
                    if kind == GUI_UPDATE and self.on_input is not None:
                        self.on_input(client_id)
                    return raw
                self._refuse(client_id, kind, why)

        connection.recv = checked_recv

    def check(self, client_id: int, raw: Any) -> tuple[str, str | None]:
        """(message type, why it is refused or None) for one raw message of ``client_id``."""
        if not isinstance(raw, bytes):
            return "text", "not a binary message"
        try:
            mapping = msgspec.msgpack.decode(raw)
        except Exception:  # not msgpack, or nested beyond what the decoder takes
            return "?", "not msgpack"
        kind = str(mapping.get("type"))[:60] if isinstance(mapping, dict) else "?"
        if kind not in ALLOWED:
            return kind, "not a message this app accepts"
        if kind == GUI_UPDATE:  # the frequent one: checked on the decoded mapping, as viser will read it
            if set(mapping) != {"type", "uuid", "updates"} or not isinstance(mapping["uuid"], str):
                return kind, "malformed (fields)"
            handle = self._handle(client_id, mapping["uuid"])
            if (
                handle is None or vp.handle_state(handle).removed
            ):  # e.g. typed as its lesson closed: viser drops it
                return kind, None
            if not self._may_change(client_id, handle):
                return kind, "only the teacher changes the lecture"
            return kind, update_refusal(handle, mapping["updates"], self.limits)
        try:
            message = vp.decode(raw)
        except Exception as exc:  # missing or unknown fields, wrong shapes: viser's own decoder says no
            return kind, f"malformed ({type(exc).__name__})"
        if isinstance(message, vp.ViewerCameraMessage):
            m = message
            numbers = [m.wxyz, m.position, m.fov, m.near, m.far, m.look_at, m.up_direction]
            numbers += [m.image_height, m.image_width]
            return kind, None if _finite_numbers(numbers) else "camera numbers must be finite"
        if isinstance(message, vp.FileTransferStartUpload):
            return kind, self._upload_refusal(client_id, message)
        if isinstance(message, vp.FileTransferPart):
            ok = isinstance(message.content, bytes) and len(message.content) <= UPLOAD_CHUNK
            ok = ok and isinstance(message.part_index, int) and isinstance(message.transfer_uuid, str)
            if not ok:
                return kind, "an upload's part is at most the page's part size"
            return kind, self.transfers.part(client_id, message)
        if isinstance(message, vp.LocalStorageGetItemResponseMessage):
            texts = (message.value, message.error, message.request_uuid)
            ok = all(isinstance(x, str | None) for x in texts)
            return kind, None if ok else "localStorage answers are text"
        if isinstance(message, vp.GetRenderResponseMessage):
            ok = isinstance(message.payload, bytes) and len(message.payload) <= MAX_ANSWER_BYTES
            ok = ok and isinstance(message.render_uuid, str) and len(message.render_uuid) <= 100
            return kind, None if ok else f"a capture's answer is at most {MAX_ANSWER_BYTES} bytes"
        return kind, "not a message this app accepts"

    def _upload_refusal(self, client_id: int, m: vp.FileTransferStartUpload) -> str | None:
        api, handle = self._api_handle(client_id, m.source_component_uuid)
        if not isinstance(handle, viser.GuiUploadButtonHandle) or handle.disabled:
            return "not an upload button of this page"
        if not self._may_change(client_id, handle):
            return "only the teacher changes the lecture"
        texts = (m.transfer_uuid, m.filename, m.mime_type)
        if not all(isinstance(x, str) and len(x) <= 255 for x in texts):
            return "names of at most 255 characters"
        sizes = (m.size_bytes, m.part_count)
        if not all(isinstance(x, int) and not isinstance(x, bool) and x >= 0 for x in sizes):
            return "sizes are whole numbers"
        if m.size_bytes > self.limits.max_upload_bytes:
            return f"an upload of {m.size_bytes} bytes (at most {self.limits.max_upload_bytes})"
        if m.part_count != -(-m.size_bytes // UPLOAD_CHUNK):
            return "parts of the page's size"
        assert api is not None
        limit = limit_of(api, m.source_component_uuid)
        max_bytes = self.limits.max_upload_bytes if limit is None else limit.max_bytes
        return self.transfers.start(client_id, self.addresses.get(client_id, "?"), m, api, max_bytes)

    def _may_change(self, client_id: int, handle: Any) -> bool:
        """In lecture mode, a handle of the shared GUI is changed by the teacher only."""
        if self.may_change_server_gui is None:
            return True
        if vp.input_handle(self.server.gui, vp.handle_state(handle).uuid) is not handle:
            return True  # the client's own element
        return self.may_change_server_gui(client_id)

    def _apis(self, client_id: int) -> list[viser.GuiApi]:
        apis = [self.server.gui]
        client = vp.connected_client(self.server, client_id)
        if client is not None:
            apis.append(client.gui)
        return apis

    def _handle(self, client_id: int, uuid: Any) -> Any:
        return self._api_handle(client_id, uuid)[1]

    def _api_handle(self, client_id: int, uuid: Any) -> tuple[viser.GuiApi | None, Any]:
        """The GUI (the server's or the client's own) that holds input ``uuid``, and its handle."""
        if not isinstance(uuid, str):
            return None, None
        for api in self._apis(client_id):
            handle = vp.input_handle(api, uuid)
            if handle is not None:
                return api, handle
        return None, None

    async def on_disconnect(self, conn: Any) -> None:
        self._logged.pop(conn.client_id, None)
        self._send.pop(conn.client_id, None)
        self.transfers.leave(conn.client_id)
        self.paths.pop(conn.client_id, None)
        self.languages.pop(conn.client_id, None)
        address = self.addresses.pop(conn.client_id, None)
        if address is not None:
            self.per_address[address] -= 1
            if self.per_address[address] <= 0:
                del self.per_address[address]

    def _refuse(self, client_id: int, kind: str, why: str) -> None:
        self.refused[kind] += 1
        self.recent.append((client_id, kind, why))
        self._logged[client_id] += 1
        n = self._logged[client_id]
        if n <= LOGGED_PER_CLIENT or n % 1000 == 0:
            log.warning("client %d: refused %s (%s); %d refused from this client", client_id, kind, why, n)


def install(server: viser.ViserServer, limits: Limits = Limits(), check_origin: bool = True) -> Gate:
    """Check every message of every client of ``server`` from now on (call before clients connect)."""
    gate = Gate(server, limits, check_origin)
    ws = vp.websocket_server(server)
    ws.on_client_connect(gate.on_connect)  # after viser's own: they run before any message is read
    ws.on_client_disconnect(gate.on_disconnect)
    ws.queue_message = gate.route(ws.queue_message)  # type: ignore[method-assign]  # the hall's GUI's
    vp.drop_share_url(server)  # refused above already; and nothing left to answer it
    return gate
