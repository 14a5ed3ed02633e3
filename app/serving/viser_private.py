"""The one door to viser's private internals: every private name of viser the app uses, by name.

viser 1.1.1 offers no hook for what a classroom server must do: check every incoming message before
viser acts on it (``app.serving.ingress``), refuse an upload before its bytes are kept
(``app.serving.uploads``), encode
a broadcast once for a hundred pages (``app.serving.broadcast``), send one page a message of its own
(``app.serving.first_paint``, the lecture). So the app reaches into viser, here and nowhere else
(``tests/test_viser_private.py`` scans the rest of ``app`` for a private name of viser, and checks every
name and signature used here against the installed viser). These are the private names of one viser
release: on any other, importing this module raises :class:`ViserVersionError`, and the server, whose
message gate stands on them, does not start (a gate that silently fails open is worse than none).

The small upstream changes that would let each use go (see the report of issue 27):
- an incoming-message filter hook on ``WebsockServer`` (a callable given each raw message and its client,
  returning whether to pass it on): ``live_websocket``, ``decode``, the wrapped ``recv`` of
  ``app.serving.ingress``;
- ``disabled``/``visible`` per client (``ClientHandle.gui.set_prop(handle, ...)``): ``queue_to`` and
  ``gui_update`` in the lecture, ``handle_state``'s props read by the gate;
- ``max_bytes=`` on ``add_upload_button`` (checked on the declared size and the parts received):
  ``upload_states``, ``gui_interface``, ``handlers``;
- an encode-once broadcast in viser's producer (a window's bytes shared by the clients that are sent
  it): ``replace_message_producer``, ``append_aligned_buffers``, ``broadcast_buffer``;
- ``ViserServer(executor=...)``: ``replace_callback_executor``;
- the four ``npt.NDArray`` aliases of ``_cast_value_recursive`` built once: ``replace_cast_value``;
- a public ``GuiTabGroupHandle.active_tab`` and ``GuiApi.top_level_handles()``: ``tab_group_update``,
  ``tab_labels``, ``top_level``; ``GetRenderRequestMessage`` without awaiting its answer: ``queue_to``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser
from viser import _assignable_props_api, _messages
from viser.infra import WebsockClientConnection, WebsockServer, _infra

VISER_VERSION = "1.1.1"  # the release whose private names are used below (pyproject pins it too)


class ViserVersionError(RuntimeError):
    """The installed viser is not the release whose internals the server's gate is built on."""


def check_version(installed: str = viser.__version__) -> None:
    """Raise :class:`ViserVersionError` unless ``installed`` is :data:`VISER_VERSION`."""
    if installed != VISER_VERSION:
        raise ViserVersionError(
            f"idm2r's server checks every message through viser {VISER_VERSION}'s internals, but viser "
            f"{installed} is installed: the server does not start without its gate. Install the version "
            f"it was built for: pip install viser=={VISER_VERSION} (or pip install -e . in the checkout)."
        )


check_version()

# -- the messages (viser's wire format) -----------------------------------------------------------------

Message = _messages.Message
GuiUpdateMessage = _messages.GuiUpdateMessage
ViewerCameraMessage = _messages.ViewerCameraMessage
LocalStorageGetItemResponseMessage = _messages.LocalStorageGetItemResponseMessage
GetRenderRequestMessage = _messages.GetRenderRequestMessage
GetRenderResponseMessage = _messages.GetRenderResponseMessage
FileTransferStartUpload = _messages.FileTransferStartUpload
FileTransferPart = _messages.FileTransferPart
FileTransferPartAck = _messages.FileTransferPartAck
RemoveNotificationMessage = _messages.RemoveNotificationMessage
SHARE_URL_MESSAGES = (_messages.ShareUrlRequest, _messages.ShareUrlDisconnect)


def decode(raw: bytes) -> Any:
    """A client's raw message as viser's handlers would be given it (raises on anything else)."""
    return _messages.Message.deserialize(raw)


# -- the server ---------------------------------------------------------------------------------------


def websocket_server(server: viser.ViserServer) -> WebsockServer:
    """The server's websocket layer (viser.infra's public class, held privately by ``ViserServer``)."""
    return server._websock_server


def live_websocket(server: viser.ViserServer, client_id: int) -> Any:
    """The ``websockets`` connection of ``client_id`` (its request, address, state), or None."""
    return server._websock_server._live_connections.get(client_id)


def connected_client(server: viser.ViserServer, client_id: int) -> viser.ClientHandle | None:
    """The client handle of ``client_id`` once viser has made it, else None."""
    return server._connected_clients.get(client_id)


def broadcast_buffer(server: viser.ViserServer) -> Any:
    """The buffer every client's broadcast windows are read from (``message_counter``,
    ``generator_cursors``, ``window_generator``, ``done``, ``event_loop``)."""
    return server._websock_server._broadcast_buffer


def handlers(interface: Any) -> dict[type, list[Callable[..., Any]]]:
    """The message handlers registered on a websocket interface (server or client), by message type."""
    return interface._incoming_handlers


def drop_share_url(server: viser.ViserServer) -> None:
    """Unregister viser's share-tunnel handlers (a classroom server never publishes itself)."""
    ws = server._websock_server
    for share in SHARE_URL_MESSAGES:
        if share in ws._incoming_handlers:
            ws.unregister_handler(share)


def callback_executor(server: viser.ViserServer) -> Any:
    """The pool viser runs the server's callbacks in."""
    return server._thread_executor


def replace_callback_executor(server: viser.ViserServer, pool: Any) -> None:
    """Run the callbacks of ``server`` (its own, its GUI's and scene's) in ``pool``."""
    server._thread_executor = pool
    for api in (server.gui, server.scene):
        api._thread_executor = pool


VISER_MESSAGE_PRODUCER = _infra._message_producer  # the per-client producer of viser, as installed


def replace_message_producer(producer: Callable[..., Any]) -> None:
    """Every client connecting from now on is sent its broadcast windows by ``producer`` (same signature
    as :data:`VISER_MESSAGE_PRODUCER`)."""
    _infra._message_producer = producer


def append_aligned_buffers(parts: list[bytes | memoryview], buffers: list[memoryview], offset: int) -> None:
    """viser's window format: the binary buffers after the compressed messages, aligned."""
    _infra._append_aligned_buffers(parts, buffers, offset)


def is_viser_http_handler(process_request: Any) -> bool:
    """Whether ``process_request`` is viser's own (the one that serves its page and files)."""
    return getattr(process_request, "__module__", None) == _infra.__name__


# -- a client -----------------------------------------------------------------------------------------


def client_connection(client: viser.ClientHandle) -> WebsockClientConnection:
    """The client's own message queue (``queue_message``, ``get_message_buffer``)."""
    return client._websock_connection


def queue_to(client: viser.ClientHandle, message: Any) -> None:
    """Send ``message`` to this client only, without waiting for an answer."""
    client._websock_connection.queue_message(message)


def client_gone(client: viser.ClientHandle) -> bool:
    """Whether viser has marked the client's message buffer done (its tab closed)."""
    return client._websock_connection.get_message_buffer().done


# -- a GUI and its handles ----------------------------------------------------------------------------


def input_handles(gui: viser.GuiApi) -> dict[str, Any]:
    """The inputs of ``gui`` by uuid (a copy: viser's dict changes as elements come and go)."""
    return dict(gui._gui_input_handle_from_uuid)


def input_handle(gui: viser.GuiApi, uuid: str) -> Any:
    """The input ``uuid`` of ``gui``, or None."""
    return gui._gui_input_handle_from_uuid.get(uuid)


def top_level(gui: viser.GuiApi) -> dict[str, Any]:
    """The elements of ``gui`` at the top of its page (its root's children and its panels), by uuid."""
    return {**gui._container_handle_from_uuid["root"]._children, **gui._panel_handle_from_uuid}


def container(gui: viser.GuiApi, uuid: str) -> Any:
    """The container ``uuid`` of ``gui`` (raises ``KeyError`` when it is gone)."""
    return gui._resolve_container_handle(uuid)


def upload_states(gui: viser.GuiApi) -> dict[str, Any]:
    """viser's uploads in progress on ``gui``, by transfer uuid (the parts it keeps in memory)."""
    return gui._current_file_upload_states


def gui_interface(gui: viser.GuiApi) -> Any:
    """The websocket interface (server or client) ``gui``'s handlers are registered on."""
    return gui._websock_interface


def handle_state(handle: Any) -> Any:
    """A GUI handle's state (``uuid``, ``gui_api``, ``value``, ``props``, ``parent_container_id``,
    ``removed``), or None for a handle without one (a tab)."""
    return getattr(handle, "_impl", None)


def tab_group_of(tab: Any) -> Any:
    """The tab group a tab is in, or None."""
    return getattr(tab, "_parent", None)


TAB_GROUP_PROPS = ("_tab_labels", "_tab_icons_html", "_tab_container_ids")  # one entry per tab


Tabbed = viser.GuiTabGroupHandle | viser.PanelHandle  # both hold their tabs the same way (a mixin of viser)


def tab_labels(tabs: Tabbed) -> tuple[str, ...]:
    return tuple(tabs._tab_labels)


ONLY_MARK = "idm-one-tab"  # a prop no component reads: see tab_group_update


def tab_group_update(tabs: Tabbed, only: int | None = None) -> Any:
    """The message that sends a page ``tabs`` with its tab ``only`` (all of them when None).

    viser's buffers keep only the newest of two updates of one element with the same set of props (the
    older is dropped if not yet sent): the group with one tab, then whole, would be sent whole only to a
    page its event loop reached late (a loaded server), and that page's tab would not change. The one-tab
    update carries one more prop (:data:`ONLY_MARK`, which the client keeps and no component reads), so
    the two never stand for each other."""
    props: dict[str, Any] = {k: tuple(getattr(tabs, k)) for k in TAB_GROUP_PROPS}
    if only is not None:
        props = {k: (v[only],) for k, v in props.items()} | {ONLY_MARK: True}
    return _messages.GuiUpdateMessage(tabs._impl.uuid, props)


# -- a property's cast --------------------------------------------------------------------------------

VISER_CAST_VALUE = _assignable_props_api.AssignablePropsBase._cast_value_recursive
colors_to_uint8 = _assignable_props_api.colors_to_uint8


def replace_cast_value(cast: Callable[[Any, Any, Any, str], Any]) -> None:
    """Every handle's property assignment casts its value with ``cast`` (same signature as
    :data:`VISER_CAST_VALUE`)."""
    _assignable_props_api.AssignablePropsBase._cast_value_recursive = cast  # type: ignore[method-assign]


def cast_value() -> Callable[..., Any]:
    """The cast installed now (viser's or a replacement)."""
    return _assignable_props_api.AssignablePropsBase._cast_value_recursive


# -- a panel's width on one page ----------------------------------------------------------------------


def panel_width_to(client: viser.ClientHandle, panel: viser.PanelHandle, width: float) -> None:
    """Set ``panel``'s width (px) on this client's page only. viser's ``set_width`` goes to every page
    of the GUI the panel is on (the shared one of ``--shared``); this is the same message, stamped by the
    client's own GUI (its layout counter and run id: the page applies it as a fresh command, and each
    later one, counted higher, after it)."""
    api = client.gui
    queue_to(
        client,
        _messages.GuiSetPanelWidthMessage(
            panel._impl.uuid, float(width), counter=api._next_layout_counter(), run_id=api._layout_run_id
        ),
    )
