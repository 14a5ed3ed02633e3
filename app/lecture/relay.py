"""Messages for one client that must arrive after the broadcast, and the followers' controls kept
disabled: the lecture's GUI is one broadcast, a follower's read-only look is sent to it alone.

viser sends a client's own messages and the broadcast ones from two producers, in no set order, and a
page drops an update of an element it has not been sent yet: so each message waits for the broadcast
as it was when the message was queued (:class:`Relay`)."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

import viser

from ..serving import viser_private as vp

RELAY_TICK = 0.05  # s between the relay's looks at what each client has received


class Relay:
    """Per-client messages that must arrive after what the broadcast has sent so far.

    Each message waits until the client's broadcast cursor has passed the broadcast as it was when the
    message was queued (and one tick more, for the window to be written)."""

    def __init__(self, server: viser.ViserServer) -> None:
        self._buffer = vp.broadcast_buffer(server)
        self._cond = threading.Condition()
        self._pending: dict[int, list[tuple[int, float | None, list[Any], Any]]] = {}
        self._closed = False
        self._thread = threading.Thread(target=self._run, name="lecture-relay", daemon=True)
        self._thread.start()

    def send(self, client: viser.ClientHandle, messages: list[Any]) -> None:
        target = self._buffer.message_counter - 1
        with self._cond:
            self._pending.setdefault(client.client_id, []).append((target, None, messages, client))
            self._cond.notify()

    def drop(self, client_id: int) -> None:
        with self._cond:
            self._pending.pop(client_id, None)

    def close(self) -> None:
        with self._cond:
            self._closed = True
            self._pending.clear()
            self._cond.notify()

    def idle(self) -> bool:
        with self._cond:
            return not any(self._pending.values())

    def _run(self) -> None:
        while True:
            with self._cond:
                while not self._closed and not self._pending:
                    self._cond.wait()
                if self._closed:
                    return
                ready = []
                now = time.monotonic()
                for cid, items in list(self._pending.items()):
                    cursor = self._buffer.generator_cursors.get(cid, -1)
                    keep = []
                    for target, seen, messages, client in items:
                        if cursor < target:
                            keep.append((target, None, messages, client))
                        elif seen is None:
                            keep.append((target, now, messages, client))  # written by the next tick
                        else:
                            ready.append((client, messages))
                    if keep:
                        self._pending[cid] = keep
                    else:
                        del self._pending[cid]
            for client, messages in ready:
                for message in messages:
                    vp.queue_to(client, message)
            time.sleep(RELAY_TICK)


def input_uuids(gui: viser.GuiApi) -> list[str]:
    """The uuids of a GUI's elements that a person could change (those with a ``disabled`` prop)."""
    return [
        uuid
        for uuid, handle in vp.input_handles(gui).items()
        if hasattr(vp.handle_state(handle).props, "disabled") and not vp.handle_state(handle).removed
    ]


def disable(uuids: list[str]) -> list[Any]:
    """The messages that disable these elements (on the page they are sent to)."""
    return [vp.GuiUpdateMessage(uuid, {"disabled": True}) for uuid in uuids]


def keep_disabled(
    server: viser.ViserServer, relay: Relay, followers: Callable[[], list[viser.ClientHandle]]
) -> None:
    """From now on, every lecture input the broadcast creates or enables is disabled again for each of
    ``followers()`` (their page's look; the gate refuses what they send anyway)."""
    ws = vp.websocket_server(server)
    queue = ws.queue_message

    def queue_and_disable(message: Any) -> None:
        queue(message)
        uuid = enabled_input(message)
        if uuid is not None:
            for client in followers():
                relay.send(client, disable([uuid]))

    ws.queue_message = queue_and_disable  # type: ignore[method-assign]


def enabled_input(message: Any) -> str | None:
    """The uuid of a lecture input this broadcast message creates or enables, if it does."""
    if isinstance(message, vp.GuiUpdateMessage):
        return message.uuid if message.updates.get("disabled") is False else None
    uuid = getattr(message, "uuid", None)
    props = getattr(message, "props", None)
    return uuid if isinstance(uuid, str) and hasattr(props, "disabled") else None
