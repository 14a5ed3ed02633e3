"""Hostile uploads against one server in this process, printed: ``python -m tests.benchmarks.uploads``.

- ``stalled``: ``--shared``; ``--clients`` clients each start a 5 MB upload to the lab's button, send 9
  of its 10 parts and stall. Printed: how many starts the server kept, the bytes of parts viser holds
  and the server's RSS while they stall, then again ``--wait`` s later (the server drops a stalled
  upload after ``app.serving.transfers.UPLOAD_IDLE_S``), and after the clients have left; and meanwhile what
  that one address holds of the server's uploads, and whether a 5 MB upload from another address
  (127.0.0.2) is taken.
- ``hijack``: ``--lecture``; the teacher uploads a recording in two parts; a follower that has the
  transfer's id (heard in an acknowledgement, if the server sends it one) sends its own part 1 first.
  Printed: the acknowledgements the follower heard, and whose bytes the lab read.

Only what every version of the server has is used (``app.server.start``, viser's own upload state), so
that the same command measures a tree before and after a change.

    python -m tests.benchmarks.uploads --scenario stalled --clients 40 --wait 35
    python -m tests.benchmarks.uploads --scenario hijack
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import sys
import time
from typing import Any

import numpy as np

from app.serving.ingress import UPLOAD_CHUNK
from tests.benchmarks import results as recorded
from tests.support.chromium import free_port
from tests.support.viser_client import ViserClient

CHUNK = UPLOAD_CHUNK  # the page's part size
SIZE = 5_000_000  # a 5 MB recording: 10 parts
BUTTON = "Upload a recording (CSV)"
OTHER_ADDRESS = "127.0.0.2"  # loopback too (127.0.0.0/8): the server sees another address's tab


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 1e6


def held_bytes(app: Any) -> int:
    """The bytes of the parts viser keeps for uploads under way, on every GUI of the server."""
    guis = [app.server.gui, *(c.gui for c in app.server.get_clients().values())]
    states = [s for gui in guis for s in list(gui._current_file_upload_states.values())]
    return sum(len(p) for s in states for p in list(s["parts"].values()))


async def until(predicate: Any, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return False
        await asyncio.sleep(0.05)
    return True


async def client_with_button(url: str, local_address: str | None = None) -> tuple[ViserClient, str]:
    """A client whose whole page has arrived (the lab's callbacks attached), and the lab's upload button."""
    from tests.benchmarks.load import ready_client

    client = await ready_client(url, local_address=local_address)
    return client, client.find("GuiUploadButtonMessage", BUTTON)


async def start_upload(client: ViserClient, button: str, transfer: str, size: int, name: str = "") -> None:
    """Send the message a page sends to begin an upload of ``size`` bytes (named ``name``)."""
    await client.send_raw({
        "type": "FileTransferStartUpload", "source_component_uuid": button, "transfer_uuid": transfer,
        "filename": name or f"{transfer}.csv", "mime_type": "text/csv", "part_count": -(-size // CHUNK),
        "size_bytes": size,
    })  # fmt: skip


async def send_part(client: ViserClient, button: str, transfer: str, index: int, content: bytes) -> None:
    """Send part ``index`` of ``content`` as the page cuts it."""
    await client.send_raw({
        "type": "FileTransferPart", "source_component_uuid": button, "transfer_uuid": transfer,
        "part_index": index, "content": content[index * CHUNK : (index + 1) * CHUNK],
    })  # fmt: skip


async def stalled(n: int, wait: float) -> None:
    from app.server import start

    app = start(port=free_port(), shared=True)
    url = f"ws://127.0.0.1:{app.server.get_port()}"
    try:
        print(f"server up: RSS {rss_mb():.0f} MB")
        clients = [await client_with_button(url) for _ in range(n)]
        before = rss_mb()
        blob = bytes(SIZE)
        for i, (client, button) in enumerate(clients):
            await start_upload(client, button, f"stall-{i}", SIZE)
            for index in range(9):
                await send_part(client, button, f"stall-{i}", index, blob)
        expected = 9 * CHUNK
        await until(lambda: held_bytes(app) % expected == 0 and held_bytes(app) > 0, 60)
        await asyncio.sleep(2.0)  # the last parts still on their way in: let them land
        kept = held_bytes(app)
        print(
            f"{n} clients, 9 of 10 parts each: {kept // expected} uploads kept, {kept / 1e6:.0f} MB of parts "
            f"held, RSS {rss_mb():.0f} MB ({rss_mb() - before:+.0f} MB since they connected)"
        )
        states = app.server.gui._current_file_upload_states  # --shared: the lab's button is the hall's
        declared = sum(int(s["total_bytes"]) for s in list(states.values()))
        print(f"one address (127.0.0.1) holds {declared / 1e6:.0f} MB of the server's uploads, declared")
        other, other_button = await client_with_button(url, local_address=OTHER_ADDRESS)
        await start_upload(other, other_button, "other-address", SIZE)
        taken = await until(lambda: "other-address" in states, 3.0)
        outcome = "taken" if taken else "refused"
        print(f"a 5 MB upload from another address ({OTHER_ADDRESS}) meanwhile: {outcome}")
        await other.close()
        started = time.monotonic()
        await until(lambda: held_bytes(app) == 0, wait)
        print(
            f"{time.monotonic() - started:.1f} s later: {held_bytes(app) / 1e6:.0f} MB held, "
            f"RSS {rss_mb():.0f} MB"
        )
        for client, _ in clients:
            await client.close()
        await until(lambda: not app.server.get_clients(), 30)
        print(f"after they left: {held_bytes(app) / 1e6:.0f} MB held, RSS {rss_mb():.0f} MB")
    finally:
        app.stop()


async def hijack() -> None:
    from app.server import start
    from dynamics.identification import csv_text, make_trajectory, measure, sample_times
    from dynamics.identification.pipeline import LabConfig

    token = "bench-uploads-token-7Qx2"
    app = start(port=free_port(), lecture=True, token=token)
    base = f"ws://127.0.0.1:{app.server.get_port()}"
    config = LabConfig(trajectory="random", seed=1)
    rng = np.random.default_rng(0)
    content = csv_text(measure(make_trajectory(config, sample_times(10.0, 1000.0)), config.robot,
                               config.measurement, rng)).encode()  # fmt: skip
    rest = len(content) - CHUNK
    evil = content[:CHUNK] + (b"\nEVIL-FOLLOWER,0,0,0,0" * rest)[:rest]
    try:
        teacher, button = await client_with_button(f"{base}/teach/{token}")
        follower, _ = await client_with_button(base)
        heard: list[dict[str, Any]] = []
        follower.on_message = lambda m: heard.append(m) if m.get("type") == "FileTransferPartAck" else None
        transfer = "teacher-upload"
        await start_upload(teacher, button, transfer, len(content))
        await send_part(teacher, button, transfer, 0, content)
        await until(lambda: bool(heard), 3.0)
        ids = {m["transfer_uuid"] for m in heard}
        await send_part(follower, button, transfer, 1, evil)  # the id it heard, or was told
        await asyncio.sleep(1.0)
        await send_part(teacher, button, transfer, 1, content)
        upload = app.views[-1].identification.recording.gui_upload
        await until(lambda: upload.value is not None and upload.value.name == f"{transfer}.csv", 10)
        read = upload.value.content if upload.value is not None and upload.value.name else b""
        whose = "the teacher's" if read == content else "the follower's" if read == evil else "nothing"
        print(f"the follower heard {len(heard)} acknowledgement(s) of the teacher's upload: {sorted(ids)}")
        print(f"the lab read {whose} bytes")
        for c in (teacher, follower):
            with contextlib.suppress(Exception):
                await c.close()
    finally:
        app.stop()


def main(argv: list[str] | None = None) -> int:
    title = (__doc__ or "").splitlines()[0]
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.uploads", description=title)
    ap.add_argument("--scenario", choices=("stalled", "hijack"), default="stalled")
    ap.add_argument("--clients", type=int, default=40)
    ap.add_argument("--wait", type=float, default=35.0, help="s to wait for the stalled uploads to go")
    args = ap.parse_args(argv)
    if args.scenario == "stalled":
        asyncio.run(stalled(args.clients, args.wait))
    else:
        asyncio.run(hijack())
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("uploads", main))
