"""A size limit on an upload button, enforced by the server while the file arrives.

viser 1.1.1 buffers every part of an upload in memory and only then calls the button's callback, so a
check in the callback comes after the memory is spent. This guard drops a transfer for one button as
soon as its declared size, or the bytes received so far, pass the limit: viser then ignores the rest of
its parts (they no longer match a transfer) and the callback never runs. It reaches into viser's upload
state (``GuiApi._current_file_upload_states``), which is why viser is pinned; the tests drive it with the
real messages, so an upgrade that moves that state fails loudly.
"""

from __future__ import annotations

from collections.abc import Callable

import viser
from viser import _messages


def limit_upload(
    gui: viser.GuiApi,
    button: viser.GuiUploadButtonHandle,
    max_bytes: int,
    refused: Callable[[str, int], None],
) -> Callable[[], None]:
    """Drop uploads to ``button`` larger than ``max_bytes``; ``refused(filename, size)`` is told.

    Returns the guard's release: call it when the button's view closes while its client stays (the
    guard's handlers hold the view until then)."""
    uuid = button._impl.uuid
    states = gui._current_file_upload_states
    interface = gui._websock_interface

    def on_start(_client: object, message: _messages.FileTransferStartUpload) -> None:
        if message.source_component_uuid == uuid and message.size_bytes > max_bytes:
            states.pop(message.transfer_uuid, None)
            refused(message.filename, int(message.size_bytes))

    def on_part(_client: object, message: _messages.FileTransferPart) -> None:
        state = states.get(message.transfer_uuid)
        # A client that declared less than it sends: dropped as soon as the bytes pass the limit.
        if (
            message.source_component_uuid == uuid
            and state is not None
            and state["transferred_bytes"] > max_bytes
        ):
            states.pop(message.transfer_uuid, None)
            refused(state["filename"], int(state["transferred_bytes"]))

    interface.register_handler(_messages.FileTransferStartUpload, on_start)
    interface.register_handler(_messages.FileTransferPart, on_part)

    def release() -> None:
        handlers = interface._incoming_handlers
        if on_start in handlers.get(_messages.FileTransferStartUpload, []):
            interface.unregister_handler(_messages.FileTransferStartUpload, on_start)
        if on_part in handlers.get(_messages.FileTransferPart, []):
            interface.unregister_handler(_messages.FileTransferPart, on_part)

    return release
