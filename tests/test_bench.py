"""The benchmarks' own pieces: the bare viser page they compare the app with plays (at the app's
player's rates, which it imports) and stops when told; a load client holds what arrives and decodes it
later at its arrival times; a Chromium trace is read on the renderer's main thread only; the render
benchmark times every panel."""

from __future__ import annotations

import asyncio
import json
import time

from tests.benchmarks import bare
from tests.benchmarks.frames import frame_waits, main_thread_events
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.viser_client import ViserClient


def test_the_bare_page_plays_and_pauses():
    server = bare.serve(free_port())

    async def session() -> tuple[int, int, float, int]:
        client = ViserClient(f"ws://127.0.0.1:{server.get_port()}")
        await client.connect()
        await client.wait_for(
            lambda: any(e.props.get("label") == "Pause" for e in client.elements.values()), 10
        )
        cell = client.find("GuiHtmlMessage", contains="Gamma1")
        clock = client.find("GuiSliderMessage", label="time [s]")
        frames = []
        client.on_message = lambda m: frames.append(m) if m.get("uuid") == cell else None
        await client.send(client.find("GuiButtonMessage", label="Play from the current state"), True)
        await asyncio.sleep(1.0)  # pause: a second of playback is what is counted
        played, shown_clock = len(frames), float(client.elements[clock].value)
        await client.send(client.find("GuiButtonMessage", label="Pause"), True)
        await asyncio.sleep(0.3)  # pause: the frames in flight arrive
        paused = len(frames)
        await asyncio.sleep(0.5)  # pause: none may follow once paused
        after = len(frames)
        await client.close()
        return played, paused, shown_clock, after

    try:
        played, paused, shown_clock, after = run_async(session())
    finally:
        server.stop()
    assert played >= 10  # at 40 frames a second, a second of play on a busy machine
    assert 0.5 <= shown_clock <= 1.2  # the time slider follows the wall clock
    assert after == paused  # paused: no more frames


def test_a_held_client_decodes_later_what_arrived_and_at_its_arrival_time():
    """The lecture benchmark's deferred decoding: what arrives while held is kept, then handled in
    order, each message stamped with the moment its window arrived (not the release)."""
    server = bare.serve(free_port())

    async def session() -> tuple[float, float, float, int, int]:
        client = ViserClient(f"ws://127.0.0.1:{server.get_port()}")
        await client.connect()
        await client.wait_for(lambda: _has_play(client), 10)
        cell = client.find("GuiHtmlMessage", contains="Gamma1")
        seen = []
        client.on_message = lambda m: seen.append(m) if m.get("uuid") == cell else None
        client.hold()
        sent = time.perf_counter()
        await client.send(client.find("GuiButtonMessage", label="Play from the current state"), True)
        await asyncio.sleep(0.5)  # pause: the client holds its messages this long
        held = len(seen)
        released = time.perf_counter()
        waiting = asyncio.ensure_future(client.wait_message(lambda m: m.get("uuid") == cell, 5))
        await asyncio.sleep(0)  # pause: one turn of the loop, so that the waiter listens first
        await client.release()
        first = await waiting
        await client.send(client.find("GuiButtonMessage", label="Pause"), True)
        await client.close()
        return sent, first, released, held, len(seen)

    try:
        sent, first, released, held, decoded = run_async(session())
    finally:
        server.stop()
    assert held == 0 and decoded >= 5  # nothing decoded while held; half a second of frames after
    assert sent < first < released  # the first update is stamped when it arrived, while held


def _has_play(client: ViserClient) -> bool:
    return any(e.props.get("label") == "Play from the current state" for e in client.elements.values())


def test_frame_waits_reads_the_renderers_main_thread_only(tmp_path):
    trace = tmp_path / "trace.json"
    meta = [
        {"ph": "M", "name": "thread_name", "pid": 1, "tid": 7, "args": {"name": "CrRendererMain"}},
        {"ph": "M", "name": "thread_name", "pid": 1, "tid": 8, "args": {"name": "Compositor"}},
    ]
    events = [
        {"ph": "X", "name": "GLES2::ReadPixels", "pid": 1, "tid": 7, "ts": 0, "dur": 25_000},
        {"ph": "X", "name": "GLES2::ReadPixels", "pid": 1, "tid": 8, "ts": 0, "dur": 99_000},
        {"ph": "X", "name": "FireAnimationFrame", "pid": 1, "tid": 7, "ts": 30_000, "dur": 4_000},
        {"ph": "B", "name": "GLES2::ReadPixels", "pid": 1, "tid": 7, "ts": 40_000},
    ]
    trace.write_text(json.dumps({"traceEvents": meta + events}))
    assert frame_waits(trace) == [25.0]
    assert [e["name"] for e in main_thread_events(trace)] == ["GLES2::ReadPixels", "FireAnimationFrame"]


def test_the_render_benchmark_times_every_panel_and_counts_the_casts(capsys):
    from tests.benchmarks import render

    assert render.main(["--rounds", "1", "--states", "3"]) == 0
    out = capsys.readouterr().out
    for panel in (
        "ArmScene.render",
        "TorquePanel.render",
        "NewtonEulerPanel.render",
        "PropertiesPanel.render",
    ):
        assert panel in out
    primary, side = (line for line in out.splitlines() if "saved by ours" in line)
    assert float(side.split("pass:")[1].split()[0]) > 0  # the side tabs assign properties at every change
    assert "primary" in primary
