"""A size limit on an upload button, and where the server says what became of an upload to it.

viser 1.1.1 buffers every part of an upload in memory and only then calls the button's callback, so a
check in the callback comes after the memory is spent. :func:`limit_upload` records the button's limit
and its notice (what the button's section shows beside it) on the GUI that holds it: the server's
message check (``app.serving.ingress``, with ``app.serving.transfers``) refuses a start beyond the
limit and says so
there, before a byte is kept. Its own guard, on viser's handlers, drops a transfer for the button as
soon as its declared size, or the bytes received so far, pass the limit (viser then ignores the rest of
its parts and the callback never runs): the same limit where no check is installed. It reaches into
viser's upload state (``GuiApi._current_file_upload_states``), which is why viser is pinned; the tests
drive it with the real messages, so an upgrade that moves that state fails loudly.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import viser

from dynamics.model.text import Text

from . import viser_private as vp

BUTTONS = "_idm2r_upload_buttons"  # on a GuiApi: button uuid -> its Limit


@dataclass(frozen=True)
class Limit:
    """What an upload button takes, and how its section is told (plain text) of an upload refused."""

    max_bytes: int
    notice: Callable[[str], None]


def limit_of(api: viser.GuiApi, button: str) -> Limit | None:
    """The limit recorded for the upload button ``button`` of ``api`` (None: none recorded)."""
    buttons: dict[str, Limit] = getattr(api, BUTTONS, {})
    return buttons.get(button)


def notice_for(api: viser.GuiApi, button: str) -> Callable[[str], None] | None:
    limit = limit_of(api, button)
    return None if limit is None else limit.notice


def limit_upload(
    gui: viser.GuiApi,
    button: viser.GuiUploadButtonHandle,
    max_bytes: int,
    notice: Callable[[str], None],
) -> Callable[[], None]:
    """Refuse uploads to ``button`` larger than ``max_bytes``; ``notice(words)`` says why, beside it.

    Returns the guard's release: call it when the button's view closes while its client stays (the
    guard's handlers hold the view until then)."""
    uuid = vp.handle_state(button).uuid
    states = vp.upload_states(gui)
    interface = vp.gui_interface(gui)
    buttons: dict[str, Limit] = gui.__dict__.setdefault(BUTTONS, {})
    buttons[uuid] = Limit(max_bytes, notice)

    def refused(filename: str, size: int) -> None:
        notice(
            Text(
                "⚠️ {name} is {size:.1f} MB; this button takes at most {most:g} MB. Nothing was loaded.",
                name=filename[:80], size=size / 1e6, most=max_bytes / 1e6,
            )
        )  # fmt: skip

    def on_start(_client: object, message: vp.FileTransferStartUpload) -> None:
        if message.source_component_uuid == uuid and message.size_bytes > max_bytes:
            states.pop(message.transfer_uuid, None)
            refused(message.filename, int(message.size_bytes))

    def on_part(_client: object, message: vp.FileTransferPart) -> None:
        state = states.get(message.transfer_uuid)
        # A client that declared less than it sends: dropped as soon as the bytes pass the limit.
        if (
            message.source_component_uuid == uuid
            and state is not None
            and state["transferred_bytes"] > max_bytes
        ):
            states.pop(message.transfer_uuid, None)
            refused(state["filename"], int(state["transferred_bytes"]))

    interface.register_handler(vp.FileTransferStartUpload, on_start)
    interface.register_handler(vp.FileTransferPart, on_part)

    def release() -> None:
        buttons.pop(uuid, None)
        handlers = vp.handlers(interface)
        if on_start in handlers.get(vp.FileTransferStartUpload, []):
            interface.unregister_handler(vp.FileTransferStartUpload, on_start)
        if on_part in handlers.get(vp.FileTransferPart, []):
            interface.unregister_handler(vp.FileTransferPart, on_part)

    return release
