"""The one door to viser's internals holds: every private name it uses is there, nobody else uses one.

``app.serving.viser_private`` is the only module of the app that reaches into viser's private names (the
gate, the broadcast, the uploads stand on them). Here: the installed viser has each name it uses, with
the signature it calls it with (checked on a real server and a real websocket client, not on a
description); a viser of another version stops the server from starting, in words naming both; no other
module of app touches a private attribute of viser (an AST scan) or imports a private module of viser
(the import-linter contract ``viser-private``, whose list of viser's private modules is checked here).
"""

from __future__ import annotations

import ast
import asyncio
import inspect
import subprocess
import sys
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import msgspec.msgpack
import pytest
import viser
from viser import _assignable_props_api
from viser.infra import WebsockClientConnection, WebsockServer, _infra

from app.serving import broadcast, viser_speedups
from app.serving import viser_private as vp
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually, until

ROOT = Path(__file__).resolve().parents[1]
DOOR = ROOT / "app" / "serving" / "viser_private.py"


def parameters(f) -> list[tuple[str, object]]:
    return [(p.name, p.default) for p in inspect.signature(f).parameters.values()]


EMPTY = inspect.Parameter.empty
# The private callables the door calls or replaces, with the parameters it gives them (or its
# replacement takes): a change of any of them in viser fails here, before a client can find it.
SIGNATURES = {
    "_message_producer": (
        _infra._message_producer,
        [("websocket", EMPTY), ("buffer", EMPTY), ("client_id", EMPTY), ("backlog_done_message", None)],
    ),
    "_append_aligned_buffers": (
        _infra._append_aligned_buffers,
        [("parts", EMPTY), ("binary_buffers", EMPTY), ("current_offset", EMPTY)],
    ),
    "_cast_value_recursive": (
        vp.VISER_CAST_VALUE,
        [("self", EMPTY), ("hint", EMPTY), ("value", EMPTY), ("prop_name", EMPTY)],
    ),
    "_resolve_container_handle": (
        viser.GuiApi._resolve_container_handle,
        [("self", EMPTY), ("container_uuid", EMPTY)],
    ),
    "_next_layout_counter": (viser.GuiApi._next_layout_counter, [("self", EMPTY)]),
}
# The other private names the door reads (attributes of real objects), each checked in
# test_every_private_name_is_there_on_a_real_server.
ATTRIBUTES = {
    "_websock_server", "_live_connections", "_connected_clients", "_broadcast_buffer", "_incoming_handlers",
    "_thread_executor", "_websock_connection", "_gui_input_handle_from_uuid", "_container_handle_from_uuid",
    "_children", "_panel_handle_from_uuid", "_current_file_upload_states", "_websock_interface", "_impl",
    "_parent", "_tab_labels", "_tab_icons_html", "_tab_container_ids", "_layout_run_id",
}  # fmt: skip


def private_names(tree: ast.AST) -> dict[str, int]:
    """Private (``_x``, not dunder) names a module reads as attributes or by getattr & co, with a line."""
    found: dict[str, int] = {}
    for node in ast.walk(tree):
        name = None
        if isinstance(node, ast.Attribute):
            if isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"):
                continue
            name = node.attr
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id in ("getattr", "setattr", "hasattr", "delattr")
            and len(node.args) >= 2
            and isinstance(node.args[1], ast.Constant)
            and isinstance(node.args[1].value, str)
        ):
            name = node.args[1].value
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value.isidentifier():
            name = node.value  # a name given as data (the tab group's props)
        if name and len(name) > 1 and name.startswith("_") and not name.startswith("__"):
            found.setdefault(name, node.lineno)  # type: ignore[attr-defined]
    return found


def test_the_door_uses_only_the_names_checked_here():
    used = set(private_names(ast.parse(DOOR.read_text())))
    used -= {"_messages", "_infra", "_assignable_props_api"}  # the modules, imported by name (the contract)
    assert used == set(SIGNATURES) | ATTRIBUTES, "checked here, not used: add or drop them"


@pytest.mark.parametrize("name", sorted(SIGNATURES))
def test_each_private_callable_keeps_its_signature(name: str):
    f, expected = SIGNATURES[name]
    assert parameters(f) == expected


def test_the_replacements_take_what_viser_gives():
    assert parameters(broadcast._producer) == parameters(vp.VISER_MESSAGE_PRODUCER)
    assert parameters(viser_speedups.cast_value_recursive) == parameters(vp.VISER_CAST_VALUE)
    assert (
        vp.VISER_MESSAGE_PRODUCER is _infra._message_producer
        or _infra._message_producer is broadcast._producer
    )


def test_another_viser_version_is_refused_in_words_naming_both():
    with pytest.raises(
        vp.ViserVersionError, match=r"viser 1\.1\.1.*viser 1\.2\.0 is installed.*viser==1\.1\.1"
    ):
        vp.check_version("1.2.0")
    vp.check_version(vp.VISER_VERSION)
    assert viser.__version__ == vp.VISER_VERSION


def test_the_server_does_not_start_on_another_viser():
    code = "import viser; viser.__version__ = '1.2.0'; import app.server"
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert result.returncode != 0
    assert "ViserVersionError" in result.stderr and "viser 1.2.0 is installed" in result.stderr, result.stderr


@pytest.fixture(scope="module")
def hall():
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    gui = server.gui
    with gui.add_folder("Folder") as folder:
        slider = gui.add_slider("θ1", min=-1.0, max=1.0, step=0.1, initial_value=0.0)
    tabs = gui.add_tab_group()
    first, second = tabs.add_tab("First"), tabs.add_tab("Second")
    upload = gui.add_upload_button("Upload")
    yield server, folder, slider, tabs, first, second, upload
    server.stop()


def test_every_private_name_is_there_on_a_real_server(hall):
    server, folder, slider, tabs, first = hall[:5]
    gui = server.gui
    ws = vp.websocket_server(server)  # _websock_server
    assert isinstance(ws, WebsockServer)
    assert vp.gui_interface(gui) is ws  # _websock_interface
    assert vp.GuiUpdateMessage in vp.handlers(ws)  # _incoming_handlers
    buffer = vp.broadcast_buffer(server)  # _broadcast_buffer
    assert isinstance(buffer.message_counter, int) and isinstance(buffer.generator_cursors, dict)
    assert parameters(buffer.window_generator) == [("client_id", EMPTY), ("backlog_done_message", None)]
    assert buffer.done is False and buffer.event_loop.is_running()
    assert isinstance(vp.callback_executor(server), ThreadPoolExecutor)  # _thread_executor
    state = vp.handle_state(slider)  # _impl
    assert (state.value, state.props.min, state.props.max, state.removed) == (0.0, -1.0, 1.0, False)
    assert state.gui_api is gui and state.parent_container_id == vp.handle_state(folder).uuid
    assert vp.input_handle(gui, state.uuid) is slider and vp.input_handles(gui)[state.uuid] is slider
    assert vp.container(gui, state.parent_container_id) is folder  # _resolve_container_handle
    top = vp.top_level(gui)  # _container_handle_from_uuid, _children, _panel_handle_from_uuid
    assert top[vp.handle_state(folder).uuid] is folder and top[vp.handle_state(tabs).uuid] is tabs
    assert vp.handle_state(first) is None and vp.tab_group_of(first) is tabs  # _parent
    assert vp.tab_labels(tabs) == ("First", "Second")  # _tab_labels
    whole, only = vp.tab_group_update(tabs), vp.tab_group_update(tabs, only=1)  # _tab_icons_html, ...
    assert set(whole.updates) == set(vp.TAB_GROUP_PROPS) and only.updates["_tab_labels"] == ("Second",)
    assert only.updates["_tab_container_ids"] == (tuple(tabs._tab_container_ids)[1],)
    # viser's buffers keep only the newest of two updates with one key: the one-tab update must survive
    # the whole one queued after it, or a late page never opens the tab (app.lecture.hall.show_tab)
    assert only.redundancy_key() != whole.redundancy_key()
    buffer = vp.broadcast_buffer(server)
    start = buffer.message_counter
    for message in (only, whole, vp.tab_group_update(tabs, only=0), vp.tab_group_update(tabs)):
        buffer.push(message)
    kept = [m for i, m in buffer.message_from_id.items() if i >= start]
    assert [m.updates["_tab_labels"] for m in kept] == [("First",), ("First", "Second")]  # the newest of each
    assert vp.upload_states(gui) == {}  # _current_file_upload_states
    raw = msgspec.msgpack.encode({"type": "GuiUpdateMessage", "uuid": state.uuid, "updates": {"value": 0.5}})
    assert vp.decode(raw) == vp.GuiUpdateMessage(state.uuid, {"value": 0.5})  # what the page sends
    with pytest.raises(Exception):  # noqa: B017  # viser's decoder refuses what it does not know
        vp.decode(msgspec.msgpack.encode({"type": "NoSuchMessage"}))
    installed = _assignable_props_api.AssignablePropsBase._cast_value_recursive
    assert vp.cast_value() is installed and installed in (
        vp.VISER_CAST_VALUE,
        viser_speedups.cast_value_recursive,
    )


def test_a_real_client_is_found_through_the_door(hall):
    server = hall[0]

    async def scenario() -> None:
        client = ViserClient(f"ws://127.0.0.1:{server.get_port()}")
        await client.connect()
        await eventually(lambda: server.get_clients(), timeout=10)
        (client_id, handle) = next(iter(server.get_clients().items()))
        assert vp.connected_client(server, client_id) is handle  # _connected_clients
        websocket = vp.live_websocket(server, client_id)  # _live_connections
        assert websocket.request.path == "/" and websocket.remote_address[0] == "127.0.0.1"
        assert isinstance(vp.client_connection(handle), WebsockClientConnection)  # _websock_connection
        assert vp.client_gone(handle) is False
        uuid = vp.handle_state(hall[2]).uuid  # the slider
        await client.wait_for(lambda: uuid in client.elements, 10)  # the page has been sent the GUI
        seen = len(client.elements)
        vp.queue_to(handle, vp.GuiUpdateMessage(uuid, {"visible": False}))
        await client.wait_for(lambda: client.elements[uuid].props.get("visible") is False, 10)
        assert len(client.elements) == seen
        assert hall[2].visible is True  # sent to this page only: the handle is unchanged
        await client.close()
        await eventually(lambda: vp.client_gone(handle), timeout=10)
        await asyncio.sleep(0)  # pause: one turn of the loop, for the close to be handled

    run_async(scenario())
    assert until(lambda: not server.get_clients(), timeout=10)


def viser_private_names() -> set[str]:
    """Every private name viser's own source defines or reads (attributes, methods, fields, modules)."""
    names: set[str] = set()
    for path in Path(viser.__file__).parent.rglob("*.py"):
        if path.name == "_icons_enum.py":  # generated: 280 kB of icon names, no attribute
            names.add(path.stem)
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute):
                names.add(node.attr)
            elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                names.add(node.name)
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                names.add(node.target.id)
        names.add(path.stem)
    return {n for n in names if len(n) > 1 and n.startswith("_") and not n.startswith("__")}


def app_modules() -> list[Path]:
    return [p for p in sorted((ROOT / "app").rglob("*.py")) if p != DOOR]


def test_no_other_module_of_app_touches_a_private_name_of_viser():
    private = viser_private_names()
    assert {"_impl", "_websock_server", "_messages"} <= private  # the scan sees viser's names
    found = []
    for path in app_modules():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for name, line in private_names(tree).items():
            if name in private:
                found.append(f"{path.relative_to(ROOT)}:{line}: {name}")
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("viser"):
                parts = [*(node.module or "").split("."), *(a.name for a in node.names)]
                if any(p.startswith("_") for p in parts):
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno}: from {node.module} import ...")
    assert not found, "go through app.serving.viser_private:\n" + "\n".join(found)


def test_the_contract_forbids_every_private_module_of_viser():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
    (contract,) = [c for c in config["contracts"] if c["id"] == "viser-private"]
    folder = Path(viser.__file__).parent
    modules = {
        ".".join(("viser", *p.relative_to(folder).with_suffix("").parts)) for p in folder.rglob("*.py")
    }
    installed = {
        m for m in modules if any(part.startswith("_") and part != "__init__" for part in m.split(".")[1:])
    }
    installed -= {m for m in modules if m.endswith("__main__")}
    assert set(contract["forbidden_modules"]) == installed
