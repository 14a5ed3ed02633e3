"""The uploads under way on one server: whose each one is, what they hold, and when one has stalled.

viser 1.1.1 keeps an upload's parts in memory until the last one arrives, takes a part for any transfer
id it knows whoever sends it, and acknowledges each part on the GUI the button belongs to: for a button
of the server-wide GUI (``--shared``, ``--lecture``) that is every client, each told the transfer's id.
A follower could then send parts for the teacher's id before the teacher did, and the lab would read the
follower's bytes. So ``app.serving.ingress`` asks this record about every upload message before viser sees it:

- a start is recorded with its sender, button, declared size and part count (a second start with an id
  already under way is refused: viser would hand the transfer to the new sender);
- a part is let through only from the transfer's sender, for its button, a part not yet sent and within
  the declared size;
- an acknowledgement goes to the transfer's sender only (:meth:`Transfers.route`), and the last one
  hides viser's "File uploaded successfully." toast: the page says beside the button what became of
  the file, which for a refused file is not a success;
- a transfer with no part for ``idle_s`` is dropped (its bytes freed), and while open uploads declare
  ``budget_bytes`` in all, a new start is refused: both said, in words, beside the upload button;
- one tab sends one upload at a time, and one address holds at most ``address_bytes`` of the budget
  (refused in words too): else a script of 20 tabs from one address, each declaring 5 MB and stalling,
  held the whole budget and nobody else could upload, renewed every ``idle_s``. One address may be a
  whole class behind a school's NAT, so its share is a quarter of the budget, not one upload: five
  files at a button's whole 5 MB at the same moment, more of the lab's smaller recordings, each held only
  while it is sent; three quarters stay for the other addresses. (Behind a proxy every tab is one
  address: start the server with ``Limits(upload_address_bytes=UPLOAD_BUDGET_BYTES)`` there.)
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import viser

from dynamics.model.text import Text

from . import viser_private as vp
from .uploads import notice_for

UPLOAD_IDLE_S = 30.0  # s without a part after which an upload is dropped (a page sends a part in ms)
UPLOAD_BUDGET_BYTES = 100_000_000  # what all open uploads may declare together: twenty 5 MB recordings
UPLOAD_ADDRESS_BYTES = UPLOAD_BUDGET_BYTES // 4  # what one address's open uploads may declare together


def toast_id(transfer_uuid: str) -> str:
    """The id of the notification viser's page shows for an upload (``UploadButton.tsx``)."""
    return "upload-" + transfer_uuid


@dataclass
class Transfer:
    """One upload under way, as its start declared it."""

    client_id: int
    address: str  # the address its client connected from
    button: str  # the upload button's uuid
    api: viser.GuiApi  # the GUI that holds the button, and viser's record of the upload
    filename: str
    size: int
    part_count: int
    last: float  # time.monotonic() of its start or its last part
    received: set[int] = field(default_factory=set)
    received_bytes: int = 0


Send = Callable[[int, Any], None]  # (client id, message): queued for that client only


class Transfers:
    """The server's open uploads (see the module's docstring). Called from the event loop (checks, the
    stall timer) and from any thread (acknowledgements), hence the lock."""

    def __init__(
        self,
        send: Send,
        budget_bytes: int = UPLOAD_BUDGET_BYTES,
        idle_s: float = UPLOAD_IDLE_S,
        address_bytes: int = UPLOAD_ADDRESS_BYTES,
    ) -> None:
        self.send, self.budget_bytes, self.idle_s = send, budget_bytes, idle_s
        self.address_bytes = address_bytes
        self._open: dict[str, Transfer] = {}
        self._lock = threading.Lock()
        self.stalled = 0  # transfers dropped for want of parts

    @property
    def held_bytes(self) -> int:
        """Bytes the open uploads declared: at most what viser holds for them."""
        with self._lock:
            return sum(t.size for t in self._open.values())

    def held_by(self, address: str) -> int:
        """Bytes the open uploads of one address declared."""
        with self._lock:
            return sum(t.size for t in self._open.values() if t.address == address)

    # -- what a client sends ------------------------------------------------------------------------

    def start(
        self,
        client_id: int,
        address: str,
        m: vp.FileTransferStartUpload,
        api: viser.GuiApi,
        max_bytes: int,
    ) -> str | None:
        """Record a start the other checks let through; why it is refused instead (None: recorded).

        A refusal a student can meet (one upload at a time, the button's limit, the address's share,
        the server's budget) is said beside the button, and the page's upload ended there (its button
        usable again, no toast left)."""
        size = int(m.size_bytes)
        with self._lock:
            if m.transfer_uuid in self._open:
                return "an upload with this id is already under way"
            own = next((t for t in self._open.values() if t.client_id == client_id), None)
            held = sum(t.size for t in self._open.values())
            here = sum(t.size for t in self._open.values() if t.address == address)
            fits = (
                size <= max_bytes and here + size <= self.address_bytes and held + size <= self.budget_bytes
            )
            if own is None and fits:
                self._open[m.transfer_uuid] = Transfer(
                    client_id, address, m.source_component_uuid, api, m.filename, size, int(m.part_count),
                    time.monotonic(),
                )  # fmt: skip
                self._watch(m.transfer_uuid)
                return None
        name = m.filename[:80]
        if own is not None:
            words = Text(
                "⚠️ {name} was not taken: this tab is still sending {other}, and a tab sends one file at "
                "a time. Wait until it has arrived (or reload the page), then upload again. Nothing was "
                "loaded.",
                name=name, other=own.filename[:80],
            )  # fmt: skip
            why = "one upload at a time per tab"
        elif size > max_bytes:
            words = Text(
                "⚠️ {name} is {size:.1f} MB; this button takes at most {most:g} MB. Nothing was loaded.",
                name=name, size=size / 1e6, most=max_bytes / 1e6,
            )  # fmt: skip
            why = "larger than its button takes"
        elif here + size > self.address_bytes:
            words = Text(
                "⚠️ {name} was not taken: other tabs on your network (the same address) are sending files "
                "just now ({held:.0f} MB of the {most:g} MB one address may send at once). Try again in a "
                "minute. Nothing was loaded.",
                name=name, held=here / 1e6, most=self.address_bytes / 1e6,
            )  # fmt: skip
            why = "beyond its address's share of the budget for open uploads"
        else:
            words = Text(
                "⚠️ {name} was not taken: the server is receiving other files just now ({held:.0f} MB of "
                "its {most:g} MB for uploads). Try again in a minute. Nothing was loaded.",
                name=name, held=held / 1e6, most=self.budget_bytes / 1e6,
            )  # fmt: skip
            why = "beyond the server's budget for open uploads"
        self._tell(api, m.source_component_uuid, words)
        self._end_on_page(client_id, m.source_component_uuid, m.transfer_uuid, size)
        return why

    def part(self, client_id: int, m: vp.FileTransferPart) -> str | None:
        """Why this part must not reach viser (None: it may, and it is counted)."""
        with self._lock:
            t = self._open.get(m.transfer_uuid)
            if t is None:
                return "not an upload under way"
            if t.client_id != client_id:
                return "another client's upload"
            if m.source_component_uuid != t.button:
                return "a part for another button than its start's"
            if not 0 <= m.part_index < t.part_count or m.part_index in t.received:
                return "a part out of range or sent twice"
            if t.received_bytes + len(m.content) > t.size:
                return "more bytes than the upload declared"
            t.received.add(m.part_index)
            t.received_bytes += len(m.content)
            t.last = time.monotonic()
        return None

    def leave(self, client_id: int) -> None:
        """A client has gone: its uploads are no longer watched (viser drops their parts itself)."""
        with self._lock:
            for transfer in [u for u, t in self._open.items() if t.client_id == client_id]:
                del self._open[transfer]

    # -- what the server sends ----------------------------------------------------------------------

    def route(self, message: vp.FileTransferPartAck) -> None:
        """An acknowledgement to the transfer's sender only; the last one first hides viser's toast."""
        with self._lock:
            t = self._open.get(message.transfer_uuid)
            last = t is not None and message.transferred_bytes >= message.total_bytes
            if last:
                del self._open[message.transfer_uuid]
        if t is None:
            return  # of a transfer dropped or never let in: nobody is told its id
        if last:
            self.send(t.client_id, vp.RemoveNotificationMessage(toast_id(message.transfer_uuid)))
        self.send(t.client_id, message)

    # -- stalls ------------------------------------------------------------------------------------

    def _watch(self, transfer_uuid: str, delay: float | None = None) -> None:
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:  # started outside the event loop (a test calling in): nothing to time it
            return
        loop.call_later(self.idle_s if delay is None else delay, self._check_stalled, transfer_uuid)

    def _check_stalled(self, transfer_uuid: str) -> None:
        with self._lock:
            t = self._open.get(transfer_uuid)
            if t is None:
                return
            quiet = time.monotonic() - t.last
            if quiet < self.idle_s:
                self._watch(transfer_uuid, self.idle_s - quiet)
                return
            del self._open[transfer_uuid]
            self.stalled += 1
        vp.upload_states(t.api).pop(transfer_uuid, None)  # viser's parts: freed
        self._tell(
            t.api, t.button,
            Text(
                "⚠️ {name} stopped arriving ({got} of {parts} parts in {idle:g} s): the connection may have "
                "dropped. Nothing was loaded; upload it again.",
                name=t.filename[:80], got=len(t.received), parts=t.part_count, idle=self.idle_s,
            ),
        )  # fmt: skip
        self._end_on_page(t.client_id, t.button, transfer_uuid, t.size)

    # -- the page ----------------------------------------------------------------------------------

    def _tell(self, api: viser.GuiApi, button: str, words: str) -> None:
        notice = notice_for(api, button)
        if notice is not None:
            notice(words)

    def _end_on_page(self, client_id: int, button: str, transfer_uuid: str, size: int) -> None:
        """The page's upload finished as far as its button knows (usable again), its toast hidden."""
        self.send(client_id, vp.RemoveNotificationMessage(toast_id(transfer_uuid)))
        self.send(client_id, vp.FileTransferPartAck(button, transfer_uuid, size, size))
