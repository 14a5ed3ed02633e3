"""Uploads over real websockets, as the page (or anyone) sends them: a transfer is its sender's alone (a
follower cannot write into the teacher's file, nor hear of it), a stalled one is dropped and its memory
freed, the server's open uploads have a budget, one address a share of it and a tab one upload at a
time, and the page's upload toast never stays to call a file a success: what became of it is said
beside the button."""

from __future__ import annotations

import time

import numpy as np
import pytest

from app.server import start
from app.serving.ingress import UPLOAD_CHUNK, Limits
from app.serving.transfers import toast_id
from dynamics.identification import csv_text, make_trajectory, measure, sample_times
from dynamics.identification.pipeline import LabConfig
from tests.benchmarks.load import ready_client
from tests.benchmarks.uploads import send_part, start_upload
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
TOKEN = "uploads-test-token-Hq2Zk7"
BUTTON = "Upload a recording (CSV)"


def recording_bytes() -> bytes:
    """A real recording of the lab's format, 10 s at 1 kHz: two parts of the page's size."""
    config = LabConfig(trajectory="random", seed=1)
    data = measure(make_trajectory(config, sample_times(10.0, 1000.0)), config.robot, config.measurement,
                   np.random.default_rng(0))  # fmt: skip
    content = csv_text(data).encode()
    assert UPLOAD_CHUNK < len(content) <= 2 * UPLOAD_CHUNK
    return content


def acks(log: list[dict]) -> list[dict]:
    return [m for m in log if m.get("type") == "FileTransferPartAck"]


def listen(client: ViserClient) -> list[dict]:
    log: list[dict] = []
    client.on_message = log.append
    return log


# -- a follower cannot write into the teacher's upload --------------------------------------------------


@pytest.fixture(scope="module", params=["lecture", "shared"])
def hall(request):
    """A server whose lab (and its upload button) is on the GUI every tab shares; the lead's address."""
    port = free_port()
    lecture = request.param == "lecture"
    a = start(port=port, lecture=lecture, shared=not lecture, token=TOKEN if lecture else None)
    base = f"ws://127.0.0.1:{port}"
    yield a, (f"{base}/teach/{TOKEN}" if lecture else base), base
    a.stop()


def test_a_follower_cannot_write_into_the_leads_upload_nor_hear_of_it(hall):
    """The hall's button is acknowledged to everyone in viser: a follower that sends parts for the id it
    hears first had them kept, and the lab read its bytes ("'EVIL-FOLLOWER' is not a number")."""
    app, lead_url, other_url = hall
    content = recording_bytes()
    rest = len(content) - UPLOAD_CHUNK  # the follower's part 1 is as long as the lead's: viser keeps it
    evil = content[:UPLOAD_CHUNK] + (b"\nEVIL-FOLLOWER,0,0,0,0" * rest)[:rest]
    section = app.views[-1].identification.recording

    async def scenario() -> None:
        lead = await ready_client(lead_url)
        other = await ready_client(other_url)
        heard_by_lead, heard_by_other = listen(lead), listen(other)
        try:
            button = lead.find("GuiUploadButtonMessage", BUTTON)
            assert other.find("GuiUploadButtonMessage", BUTTON) == button  # the hall's one button
            transfer = "lead-transfer-1"
            await start_upload(lead, button, transfer, len(content), "lead.csv")
            await send_part(lead, button, transfer, 0, content)
            await eventually(lambda: len(acks(heard_by_lead)) == 1)
            # The follower knows the id (in viser it was told it) and sends the file's rest, then all of it.
            for index in (1, 0):
                await send_part(other, button, transfer, index, evil)
            refused = lambda: [w for _, k, w in app.gate.recent if k == "FileTransferPart"]  # noqa: E731
            states = app.server.gui._current_file_upload_states
            await eventually(lambda: len(refused()) >= 2 or 1 in states.get(transfer, {}).get("parts", {}))
            await send_part(lead, button, transfer, 1, content)
            upload = section.gui_upload
            await eventually(lambda: upload.value is not None and upload.value.name == "lead.csv")
            assert upload.value.content == content  # the lab reads the lead's bytes
            assert "another client's upload" in refused()
            await eventually(lambda: section.upload_notice.text.startswith("✓ lead.csv: 10000 samples"), 60)
            assert [a["transferred_bytes"] for a in acks(heard_by_lead)] == [UPLOAD_CHUNK, len(content)]
            assert acks(heard_by_other) == []  # the follower never hears of the lead's transfer
        finally:
            await lead.close()
            await other.close()

    run_async(scenario())


def test_a_start_with_an_id_under_way_is_refused(hall):
    """viser would hand the transfer (and its parts so far) to whoever started it last (``--shared``; in a
    lecture a follower's start is refused before its id is read)."""
    app, lead_url, other_url = hall
    lecture = app.lecture is not None
    why = "only the teacher changes the lecture" if lecture else "an upload with this id is already under way"
    said = lambda: sum(1 for _, _, w in app.gate.recent if w == why)  # noqa: E731

    async def scenario() -> None:
        lead = await ready_client(lead_url)
        other = await ready_client(other_url)
        try:
            button = lead.find("GuiUploadButtonMessage", BUTTON)
            before = said()
            await start_upload(lead, button, "lead-transfer-2", 3 * UPLOAD_CHUNK)
            await start_upload(other, button, "lead-transfer-2", 10)
            await eventually(lambda: said() > before)
            state = app.server.gui._current_file_upload_states["lead-transfer-2"]
            assert state["total_bytes"] == 3 * UPLOAD_CHUNK and state["filename"] == "lead-transfer-2.csv"
            assert app.gate.transfers.held_bytes == 3 * UPLOAD_CHUNK
        finally:
            await lead.close()
            await other.close()
        await eventually(lambda: app.gate.transfers.held_bytes == 0)  # the lead left: its upload goes with it

    run_async(scenario())


# -- stalls and the budget ------------------------------------------------------------------------------

IDLE = 0.6  # s: the test's stall timeout (the server's is 30 s)
STALLED = 4_900_000  # bytes declared by each stalled client: 10 parts, as a 5 MB recording is sent


@pytest.fixture(scope="module")
def tabs():
    """One arm per tab, a short stall timeout and a budget of two such uploads."""
    a = start(port=free_port(), limits=Limits(upload_idle_s=IDLE, upload_budget_bytes=2 * STALLED + 1000))
    yield a
    a.stop()


async def tab(app) -> tuple[ViserClient, object]:
    known = set(app.views)
    client = await ready_client(f"ws://127.0.0.1:{app.server.get_port()}")
    await eventually(lambda: bool(set(app.views) - known))
    (view_id,) = set(app.views) - known
    return client, app.views[view_id]


def test_stalled_uploads_are_dropped_and_a_start_beyond_the_budget_is_refused_in_words(tabs):
    """Before: 40 clients that sent 9 of 10 parts held their bytes until they left."""
    transfers = tabs.gate.transfers
    blob = bytes(STALLED)

    async def scenario() -> None:
        clients = [await tab(tabs) for _ in range(3)]
        heard = [listen(c) for c, _ in clients]
        try:
            started = time.monotonic()
            for i, (client, _) in enumerate(clients[:2]):
                button = client.find("GuiUploadButtonMessage", BUTTON)
                await start_upload(client, button, f"stall-{i}", STALLED, "slow.csv")
                for index in range(9):
                    await send_part(client, button, f"stall-{i}", index, blob)
            guis = [view.identification.gui for _, view in clients]

            def held() -> int:  # the bytes of the parts viser keeps
                states = [s for gui in guis for s in gui._current_file_upload_states.values()]
                return sum(len(p) for s in states for p in s["parts"].values())

            await eventually(lambda: held() == 2 * 9 * UPLOAD_CHUNK)
            assert transfers.held_bytes == 2 * STALLED
            # A third start would pass the budget: refused, said beside its button, the page's upload ended.
            third, third_view = clients[2]
            button = third.find("GuiUploadButtonMessage", BUTTON)
            await start_upload(third, button, "third", 1_000_000, "mine.csv")
            notice = third_view.identification.recording.upload_notice
            await eventually(lambda: "the server is receiving other files just now" in notice.text)
            assert (
                notice.text.startswith("⚠️ mine.csv was not taken") and "Try again in a minute" in notice.text
            )
            ended = ["RemoveNotificationMessage", "FileTransferPartAck"]
            await eventually(lambda: [m.get("type") for m in heard[2][-2:]] == ended)
            assert (
                heard[2][-2]["uuid"] == toast_id("third") and heard[2][-1]["transferred_bytes"] == 1_000_000
            )
            # The stalled ones are dropped after IDLE s: the memory is freed and each page told.
            await eventually(lambda: transfers.held_bytes == 0 and held() == 0, 10 * IDLE)
            assert time.monotonic() - started >= IDLE and transfers.stalled >= 2
            for (_, view), log in zip(clients[:2], heard[:2], strict=True):
                said = view.identification.recording.upload_notice.text
                assert "slow.csv stopped arriving (9 of 10 parts" in said and "Nothing was loaded" in said
                assert not view.identification.gui._current_file_upload_states
                await eventually(lambda log=log: acks(log) and acks(log)[-1]["transferred_bytes"] == STALLED)
            # With room again, the third one's start is taken.
            await start_upload(third, button, "third-again", 1_000_000, "mine.csv")
            await eventually(lambda: transfers.held_bytes == 1_000_000)
        finally:
            for client, _ in clients:
                await client.close()
        await eventually(lambda: transfers.held_bytes == 0)

    run_async(scenario())


# -- one address's share, one upload per tab -------------------------------------------------------------

FILE = 4 * UPLOAD_CHUNK  # bytes each start declares (4 parts); none is sent: the uploads stay open
OTHER_ADDRESS = "127.0.0.2"  # loopback as well (127.0.0.0/8): the server sees another address's tab


@pytest.fixture(scope="module")
def shares():
    """One arm per tab, a budget of four such uploads, two of them for one address (no stall in a test)."""
    a = start(port=free_port(), limits=Limits(upload_budget_bytes=4 * FILE, upload_address_bytes=2 * FILE))
    yield a
    a.stop()


async def tab_from(app, address: str | None = None) -> tuple[ViserClient, object, list[dict], str]:
    """A ready tab (from ``address``), its view, what it hears from now on, and its lab's upload button."""
    known = set(app.views)
    client = await ready_client(f"ws://127.0.0.1:{app.server.get_port()}", local_address=address)
    await eventually(lambda: bool(set(app.views) - known))
    (view_id,) = set(app.views) - known
    return client, app.views[view_id], listen(client), client.find("GuiUploadButtonMessage", BUTTON)


def ended_on_page(heard: list[dict], transfer: str) -> bool:
    """The page was told its upload ``transfer`` is over: its toast removed, then its last ack."""
    ours = [m for m in heard if m.get("uuid") == toast_id(transfer) or m.get("transfer_uuid") == transfer]
    return [m.get("type") for m in ours] == ["RemoveNotificationMessage", "FileTransferPartAck"]


def test_one_address_holds_at_most_its_share_and_another_address_still_uploads(shares):
    """Before: tabs of one address, each declaring 5 MB and stalling, held the whole budget (20 tabs for
    100 MB) and every other address's upload was refused until they stopped."""
    transfers = shares.gate.transfers

    async def scenario() -> None:
        tabs = [await tab_from(shares) for _ in range(3)] + [await tab_from(shares, OTHER_ADDRESS)]
        (first, *_), (third, third_view, third_heard, third_button) = tabs[0], tabs[2]
        here = first._ws.local_address[0]
        assert {shares.gate.addresses[c] for c in shares.server.get_clients()} == {here, OTHER_ADDRESS}
        try:
            for i, (client, _, _, button) in enumerate(tabs[:2]):
                await start_upload(client, button, f"share-{i}", FILE)
            await eventually(lambda: transfers.held_by(here) == 2 * FILE)
            # A third tab of the same address: beyond its share, though the server has room for two more.
            await start_upload(third, third_button, "share-2", FILE, "mine.csv")
            notice = third_view.identification.recording.upload_notice
            await eventually(lambda: "other tabs on your network" in notice.text)
            assert (
                notice.text.startswith("⚠️ mine.csv was not taken") and "Try again in a minute" in notice.text
            )
            assert f"{2 * FILE / 1e6:.0f} MB of the {2 * FILE / 1e6:g} MB one address may send" in notice.text
            await eventually(lambda: ended_on_page(third_heard, "share-2"))
            assert transfers.held_by(here) == 2 * FILE
            assert "share-2" not in third_view.identification.gui._current_file_upload_states
            # Another address uploads all the same: viser keeps its transfer, its page told of its part.
            other, other_view, _, other_button = tabs[3]
            content = recording_bytes()
            await start_upload(other, other_button, "elsewhere", len(content), "theirs.csv")
            await eventually(lambda: transfers.held_by(OTHER_ADDRESS) == len(content))
            for index in range(2):
                await send_part(other, other_button, "elsewhere", index, content)
            upload = other_view.identification.recording.gui_upload
            await eventually(lambda: upload.value is not None and upload.value.name == "theirs.csv")
            assert upload.value.content == content
            await eventually(lambda: transfers.held_by(OTHER_ADDRESS) == 0)  # its last ack: no longer open
            assert transfers.held_by(here) == 2 * FILE
        finally:
            for client, *_ in tabs:
                await client.close()
        await eventually(lambda: transfers.held_bytes == 0)

    run_async(scenario())


def test_a_second_upload_from_a_tab_sending_one_is_refused_in_words(shares):
    """Before: refused without a word, the page's second upload left showing its toast."""
    transfers = shares.gate.transfers

    async def scenario() -> None:
        client, view, heard, button = await tab_from(shares)
        try:
            await start_upload(client, button, "first", FILE, "first.csv")
            await eventually(lambda: transfers.held_bytes == FILE)
            await start_upload(client, button, "second", UPLOAD_CHUNK, "second.csv")
            notice = view.identification.recording.upload_notice
            await eventually(lambda: "this tab is still sending first.csv" in notice.text)
            assert (
                notice.text.startswith("⚠️ second.csv was not taken") and "Nothing was loaded" in notice.text
            )
            await eventually(lambda: ended_on_page(heard, "second"))
            assert transfers.held_bytes == FILE and not ended_on_page(heard, "first")
            assert set(view.identification.gui._current_file_upload_states) == {"first"}
        finally:
            await client.close()
        await eventually(lambda: transfers.held_bytes == 0)

    run_async(scenario())


def test_a_finished_upload_hides_the_pages_success_toast_before_its_last_ack(tabs):
    """viser's page turns its upload toast into "File uploaded successfully." at the last ack; the
    server removes that toast first: whether the file was any good is said beside the button."""
    content = b"t_s,q1_rad\n0,1\n"

    async def scenario() -> None:
        client, view = await tab(tabs)
        heard = listen(client)
        try:
            button = client.find("GuiUploadButtonMessage", BUTTON)
            await start_upload(client, button, "small", len(content), "bad.csv")
            await send_part(client, button, "small", 0, content)
            await eventually(lambda: bool(acks(heard)))
            kinds = [
                m.get("type") for m in heard if "transfer_uuid" in m or m.get("uuid") == toast_id("small")
            ]
            assert kinds == ["RemoveNotificationMessage", "FileTransferPartAck"]
            notice = view.identification.recording.upload_notice
            await eventually(lambda: notice.text.startswith("⚠️ bad.csv was not used: missing column(s)"), 30)
        finally:
            await client.close()

    run_async(scenario())


def test_the_readme_states_the_servers_own_upload_settings():
    """The README's 30 s and 100 MB are the constants the server uses, not figures typed apart."""
    from pathlib import Path

    from app.serving.transfers import UPLOAD_ADDRESS_BYTES, UPLOAD_BUDGET_BYTES, UPLOAD_IDLE_S

    readme = " ".join((Path(__file__).resolve().parents[1] / "README.md").read_text().split())
    assert f"stops arriving for {UPLOAD_IDLE_S:g} s is dropped" in readme
    assert f"share a budget of {UPLOAD_BUDGET_BYTES / 1e6:g} MB" in readme
    assert f"at most {UPLOAD_ADDRESS_BYTES / 1e6:g} MB of it from one address" in readme


def test_an_empty_file_ends_on_the_page_and_is_explained(tabs):
    """A zero-byte file has no parts: viser finishes it at its start, and the toast goes all the same."""

    async def scenario() -> None:
        client, view = await tab(tabs)
        heard = listen(client)
        try:
            button = client.find("GuiUploadButtonMessage", BUTTON)
            await start_upload(client, button, "empty", 0, "empty.csv")
            await eventually(lambda: bool(acks(heard)))
            ours = [m for m in heard if m.get("uuid") == toast_id("empty") or "transfer_uuid" in m]
            assert [m.get("type") for m in ours] == ["RemoveNotificationMessage", "FileTransferPartAck"]
            assert tabs.gate.transfers.held_bytes == 0
            notice = view.identification.recording.upload_notice
            await eventually(lambda: notice.text == "⚠️ empty.csv was not used: the file is empty", 30)
        finally:
            await client.close()

    run_async(scenario())
