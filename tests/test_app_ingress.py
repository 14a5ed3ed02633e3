"""Crafted messages over a real websocket, as anyone can send them: the server checks every value against
the bounds and options the page shows, caps what one client may send, refuses the share tunnel and
pages from other origins -- and keeps serving the others."""

from __future__ import annotations

import asyncio
import math
import time

import pytest
import viser

from tests.benchmarks.load import TORQUE_TABLE, ready_client
from tests.support.aio import run_async
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

# Clients here leave abruptly (a closed flooder, a refused origin): viser warns when something is still
# queued for them, and says it drops it.
pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")


def url(app) -> str:
    return f"ws://127.0.0.1:{app.server.get_port()}"


async def connect(app) -> tuple[ViserClient, object]:
    """A client with its whole GUI, and the server's view of it."""
    known = set(app.views)
    client = await ready_client(url(app))
    await eventually(lambda: set(app.views) - known, timeout=10)
    (view_id,) = set(app.views) - known
    return client, app.views[view_id]


async def round_trip(client: ViserClient, value: float) -> None:
    """Move θ1 and wait for the torque table to come back: every earlier message has been handled."""
    slider = client.find("GuiSliderMessage", "θ1 [deg]")
    table = client.find("GuiHtmlMessage", contains=TORQUE_TABLE)
    waiting = asyncio.ensure_future(
        client.wait_message(lambda m: m.get("type") == "GuiUpdateMessage" and m.get("uuid") == table, 10)
    )
    await asyncio.sleep(0)  # pause: one turn of the loop, so that the waiter listens before the send
    await client.send(slider, value)
    await waiting


CRAFTED = [
    # (label of the input, message type, updates): each one the page could never send.
    ("duration [s]", "GuiSliderMessage", {"value": 10000.0}),  # the lab would allocate gigabytes
    ("duration [s]", "GuiSliderMessage", {"value": -3.0}),
    ("duration [s]", "GuiSliderMessage", {"value": "10"}),
    ("duration [s]", "GuiSliderMessage", {"max": 1e6}),  # widen the bounds, then...
    ("duration [s]", "GuiSliderMessage", {"value": 20.0, "update_cb": []}),  # ...or unhook the panel
    ("harmonics", "GuiSliderMessage", {"value": 7.5}),
    ("θ2 [deg]", "GuiSliderMessage", {"value": math.nan}),
    ("θ2 [deg]", "GuiSliderMessage", {"value": math.inf}),
    ("θ̇1 [rad/s]", "GuiSliderMessage", {"value": 1e9}),
    ("trajectory", "GuiDropdownMessage", {"value": "<img src=x onerror=alert(1)>"}),
    ("noise seed", "GuiTextMessage", {"value": "7" * 100_000}),
    ("Vertical plane (gravity)", "GuiCheckboxMessage", {"value": "yes"}),
]


def _value(view, label: str):
    handles = {
        "duration [s]": view.identification.gui_duration,
        "harmonics": view.identification.gui_harmonics,
        "θ2 [deg]": view.controls.sliders["q", 1],
        "θ̇1 [rad/s]": view.controls.sliders["qd", 0],
        "trajectory": view.identification.gui_kind,
        "noise seed": view.identification.gui_seed,
        "Vertical plane (gravity)": view.controls.gui_vertical,
    }
    h = handles[label]
    return h.value, getattr(h, "max", None), len(h._impl.update_cb)


def test_values_outside_what_the_page_offers_are_refused(served):
    async def main():
        client, view = await connect(served)
        try:
            for i, (label, kind, updates) in enumerate(CRAFTED):
                before = _value(view, label)
                uuid = client.find(kind, label)
                await client.send_raw({"type": "GuiUpdateMessage", "uuid": uuid, "updates": updates})
                await round_trip(client, 5.0 * (i + 1))  # handled in order: the crafted one came first
                assert _value(view, label) == before, (label, updates)
            assert view.session.state.qd[0] == 0.0 and math.isfinite(view.session.state.q[1])
            refused = [why for _, kind, why in served.gate.recent if kind == "GuiUpdateMessage"]
            assert len(refused) >= len(CRAFTED)
            assert any("outside [2.0, 30.0]" in why for why in refused)
            assert any("only a value may be sent" in why for why in refused)
            assert any("not one of the options" in why for why in refused)
        finally:
            await client.close()

    run_async(main())


def test_a_disabled_button_cannot_be_pressed(served):
    async def main():
        client, view = await connect(served)
        try:
            lab = view.identification
            lab.gui_run.disabled = True  # as while a run is in flight
            await client.send(client.find("GuiButtonMessage", "Run the identification"), True)
            await round_trip(client, 12.0)
            assert not lab.busy
        finally:
            await client.close()

    run_async(main())


def test_the_share_tunnel_is_refused(served):
    asked = []
    served.server.request_share_url = lambda *a, **k: asked.append(a)  # what viser's handler would call

    async def main():
        client, _ = await connect(served)
        try:
            await client.send_raw({"type": "ShareUrlRequest"})
            await round_trip(client, 14.0)
            await asyncio.sleep(0.5)  # pause: viser's handler runs in its thread pool; a crash would show
        finally:
            await client.close()

    try:
        run_async(main())
    finally:
        del served.server.request_share_url
    assert asked == [] and served.server._share_tunnel is None
    assert served.gate.refused["ShareUrlRequest"] >= 1


def test_one_flooding_client_is_slowed_and_the_others_keep_being_served(served):
    limits = served.gate.limits

    async def main():
        flooder, flooded = await connect(served)
        other, _ = await connect(served)
        try:
            seen = []
            flooded.session.subscribe(lambda r: seen.append(r.state.q[0]))
            slider = flooder.find("GuiSliderMessage", "θ1 [deg]")
            start = time.monotonic()
            for i in range(2000):  # 2000 distinct values, as fast as the socket takes them
                await flooder.send(slider, float(-170 + (i % 340)))
            await round_trip(other, 20.0)  # served meanwhile
            elapsed = time.monotonic() - start
            accepted = flooded.session._version
            return accepted, elapsed
        finally:
            await asyncio.gather(flooder.close(), other.close())

    accepted, elapsed = run_async(main())
    # Each accepted update bumps the session's version once; a few more come from building the view.
    assert accepted <= limits.input_burst + limits.input_rate * elapsed + 20


def test_a_huge_message_closes_only_its_sender(served):
    async def main():
        sender, view = await connect(served)
        other, _ = await connect(served)
        try:
            box = sender.find("GuiTextMessage", "noise seed")
            before = view.identification.gui_seed.value
            await sender.send(box, "9" * 1_000_000)
            await sender.wait_for(lambda: sender.closed_reason is not None, 10)
            assert sender.closed_reason.startswith("1009")  # websockets: message too big
            assert view.identification.gui_seed.value == before
            await round_trip(other, 25.0)
        finally:
            await asyncio.gather(sender.close(), other.close())

    run_async(main())


def test_a_page_from_another_origin_cannot_connect(served):
    port = served.server.get_port()

    async def main():
        before = set(served.views)
        evil = ViserClient(url(served), origin="http://evil.example")
        await evil.connect()
        await evil.wait_for(lambda: evil.closed_reason is not None, 10)
        assert evil.closed_reason.startswith("1008")
        await asyncio.sleep(0.5)  # pause: time for a wrongly admitted client's view to appear
        assert not set(served.views) - before and not evil.elements  # no view was built for it
        own = ViserClient(url(served), origin=f"http://127.0.0.1:{port}")
        await own.connect()
        await own.wait_for(lambda: any(TORQUE_TABLE in e.text for e in own.elements.values()), 30)
        await eventually(lambda: set(served.views) - before, timeout=30)  # its view built before it leaves
        await own.close()

    run_async(main())


@pytest.fixture(scope="module")
def gui(served):
    """Inputs of kinds the app does not use yet: the checks are generic, from each handle's own props."""
    return served.server.gui


@pytest.mark.parametrize(
    ("make", "good", "bad"),
    [
        (lambda g: g.add_button_group("g", ("Check", "Hint")), "Hint", ["Solution", True]),
        (lambda g: g.add_number("n", 1.0, min=0.0), 1e6, [-1.0, math.nan, "1", [1.0]]),
        (lambda g: g.add_number("i", 3, min=0, max=10, step=1), 7, [7.5, 11, True]),
        (
            lambda g: g.add_vector3("v", (0.0, 0.0, 0.0), min=(-1, -1, -1), max=(1, 1, 1)),
            [0.5, 0, -1],
            [[2, 0, 0], [0, 0]],
        ),
        (lambda g: g.add_rgb("c", (10, 20, 30)), [255, 0, 0], [[256, 0, 0], [1.5, 0, 0]]),
        (lambda g: g.add_multi_slider("m", 0, 10, 1, (2, 5)), [3, 4], [[3, 40], [3]]),
        (lambda g: g.add_progress_bar(10.0), None, [50.0]),
        (lambda g: g.add_upload_button("u"), None, [{"name": "x"}]),
    ],
)
def test_each_kind_of_input_is_checked_against_its_own_props(gui, make, good, bad):
    from app.serving.ingress import update_refusal

    handle = make(gui)
    try:
        if good is not None:
            assert update_refusal(handle, {"value": good}) is None
        for value in bad:
            assert update_refusal(handle, {"value": value}) is not None, value
        if good is not None and not isinstance(handle, viser.GuiButtonGroupHandle):  # those cannot be
            handle.disabled = True
            assert update_refusal(handle, {"value": good}) == "disabled"
    finally:
        handle.remove()


def test_a_hidden_control_is_refused_like_a_disabled_one_itself_or_in_a_hidden_folder_or_tab_group(gui):
    """A page shows no hidden control, so nobody clicks it; a script may ("Back to the lecture" while
    following): refused, whether the control, its folder, or the tab group of its tab is hidden."""
    from app.serving.ingress import update_refusal

    folder = gui.add_folder("outer")
    with folder:
        inner = gui.add_folder("inner")
        with inner:
            in_folder = gui.add_button("in a folder")
    tabs = gui.add_tab_group()
    with tabs.add_tab("a tab"):
        in_tab = gui.add_slider("in a tab", 0.0, 1.0, 0.1, 0.5)
    alone = gui.add_checkbox("alone", False)
    cases = [(alone, alone, False), (in_folder, folder, True), (in_folder, inner, True), (in_tab, tabs, 0.2)]
    try:
        for handle, container, value in cases:
            assert update_refusal(handle, {"value": value}) is None
            container.visible = False
            assert update_refusal(handle, {"value": value}) == "hidden", (handle.label, container)
            container.visible = True
            assert update_refusal(handle, {"value": value}) is None
    finally:
        for h in (alone, folder, tabs):
            h.remove()


def test_an_upload_as_the_page_sends_it_arrives_and_crafted_ones_do_not(served):
    from app.serving.ingress import UPLOAD_CHUNK

    async def start(client, uuid: str, transfer: str, size: int, parts: int) -> None:
        await client.send_raw({
            "type": "FileTransferStartUpload", "source_component_uuid": uuid, "transfer_uuid": transfer,
            "filename": f"{transfer}.csv", "mime_type": "text/csv", "part_count": parts, "size_bytes": size,
        })  # fmt: skip

    async def upload(client, uuid: str, transfer: str, content: bytes) -> None:
        n = -(-len(content) // UPLOAD_CHUNK)
        await start(client, uuid, transfer, len(content), n)
        for i in range(n):
            part = content[i * UPLOAD_CHUNK : (i + 1) * UPLOAD_CHUNK]
            await client.send_raw({
                "type": "FileTransferPart", "source_component_uuid": uuid, "transfer_uuid": transfer,
                "part_index": i, "content": part,
            })  # fmt: skip

    async def main():
        client, view = await connect(served)
        try:
            button = client.find("GuiUploadButtonMessage", "Upload a recording (CSV)")
            box = client.find("GuiTextMessage", "noise seed")
            uploaded = view.identification.recording.gui_upload
            content = b"t_s,q1_rad\n" + b"0.0,0.0\n" * 80_000  # 640 kB: two parts, as the page cuts it
            await start(client, button, "crafted-parts", len(content), 100_000)  # parts of 6 bytes
            await upload(client, box, "not-a-button", content)
            await upload(client, button, "fine", content)
            await round_trip(client, 33.0)
            await eventually(lambda: uploaded.value is not None and uploaded.value.name == "fine.csv", 10)
            assert uploaded.value is not None and uploaded.value.content == content
            refused = [why for _, kind, why in served.gate.recent if kind == "FileTransferStartUpload"]
            assert "parts of the page's size" in refused and "not an upload button of this page" in refused
        finally:
            await client.close()

    run_async(main())


def test_the_tabs_of_one_ipv6_network_count_as_one_address():
    """An IPv6 client picks any address of its /64: counted one by one, a script's 200 tabs from one
    phone would be 200 addresses, each with its own connections and its own share of the uploads."""
    import ipaddress

    from app.serving.ingress import network_of

    one = [f"2001:db8:1:2:{i:x}::{i + 1:x}" for i in range(200)]
    assert {network_of(a) for a in one} == {network_of("2001:db8:1:2::1")}
    assert network_of("2001:db8:1:3::1") != network_of("2001:db8:1:2::1")  # the next /64: someone else
    for a in one[:5]:
        assert ipaddress.ip_address(a) in ipaddress.ip_network(network_of(a))
    assert network_of("::ffff:192.0.2.7") == network_of("192.0.2.7") == "192.0.2.7"
    assert network_of("192.0.2.7") != network_of("192.0.2.8")  # IPv4: one address each
    assert network_of("fe80::1%eth0") == network_of("fe80::2")
