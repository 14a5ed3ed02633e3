"""Tabs that come and go: a tab closed right after it connects leaves nothing behind (no view, no
session or player thread, no client handle), whatever order viser runs the two callbacks in."""

from __future__ import annotations

import asyncio
import gc
import threading
import time

import pytest
import viser

from app.server import ArmView, Views
from app.serving import callback_pool
from app.session import Session
from tests.support.aio import run_async
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually, until

OURS = ("session-render", "motion-player", "lessons-restore")


def our_threads() -> list[str]:
    return [t.name for t in threading.enumerate() if t.name in OURS]


def alive(kind: type) -> int:
    gc.collect()
    return sum(isinstance(o, kind) for o in gc.get_objects())


def settle(app, threads: int = 0, timeout: float = 60.0) -> None:
    """Until every connect and disconnect callback has run and only ``threads`` of ours are left
    (other tests' servers may hold views of their own)."""
    until(lambda: len(app.views) == 0 and app.views.pending() == 0 and len(our_threads()) <= threads, timeout)


# The tabs close while their views are built: viser warns that it drops what is queued for them.
@pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
def test_quick_connect_and_close_cycles_leave_nothing_behind(served):
    settle(served, threads=len(our_threads()))
    baseline = {
        "threads": sorted(our_threads()),
        "views": alive(ArmView),
        "sessions": alive(Session),
        "clients": alive(viser.ClientHandle),
    }

    async def cycles(n: int) -> None:
        for i in range(n):
            client = ViserClient(f"ws://127.0.0.1:{served.server.get_port()}")
            await client.connect()  # the camera message: viser now calls our connect callback...
            if i % 3:
                await asyncio.sleep(0.02 * (i % 5))  # pause: ...and the tab closes mid-build
            await client.close()

    run_async(cycles(30))
    settle(served, threads=len(baseline["threads"]))
    assert len(served.views) == 0 and served.views.pending() == 0
    assert sorted(our_threads()) == baseline["threads"]
    # The last callback may still hold its view in a local for a moment after the bookkeeping said
    # done (it is closing it): give the views a few seconds to go, then they must be gone.
    # (The baseline may count another test's view on its way out: fewer than it is no leak.)
    until(lambda: alive(ArmView) <= baseline["views"], timeout=10.0)
    assert alive(ArmView) <= baseline["views"] and alive(Session) <= baseline["sessions"]
    assert alive(viser.ClientHandle) <= baseline["clients"]


class _View:
    """Stands in for an ArmView: records whether it was closed."""

    def __init__(self) -> None:
        self.closed = False

    def close(self) -> None:
        self.closed = True


@pytest.mark.parametrize(
    "order",
    [
        ("begin", "finish", "leave"),  # the usual order
        ("begin", "leave", "finish"),  # the tab closed while its view was being built
        ("leave", "begin", "finish"),  # the disconnect callback ran before the connect callback
    ],
)
def test_views_close_each_built_view_exactly_once_in_any_order(order):
    views, built, closed = Views(), _View(), []
    building = True
    for step in order:
        if step == "begin":
            building = views.begin(7)
        elif step == "finish":
            if building:
                stale = views.finish(7, built)
                if stale is not None:
                    closed.append(stale)
        else:
            left = views.leave(7)
            if left is not None:
                closed.append(left)
    assert closed in ([built], []) and (closed == [built]) == building
    assert len(views) == 0 and views.pending() == 0


@pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
def test_a_hall_that_leaves_leaves_none_of_the_callback_threads_it_started(served):
    """Tabs connecting together make viser's callbacks run side by side (each build in a thread of
    the pool); once they have all left and the pool has been idle, its threads are gone again."""
    pool = served.callbacks
    port = served.server.get_port()
    settle(served, threads=len(our_threads()))
    assert until(lambda: pool.threads == 0, timeout=callback_pool.IDLE_SECONDS + 10)

    async def hall(n: int) -> list[ViserClient]:
        clients = [ViserClient(f"ws://127.0.0.1:{port}") for _ in range(n)]
        await asyncio.gather(*(c.connect() for c in clients))
        return clients

    async def visit() -> int:
        clients = await hall(8)
        most = 0
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and served.views.pending() + len(served.views) < 8:
            most = max(most, pool.threads)
            await asyncio.sleep(0.01)  # pause: the pool's size is sampled while the views build
        await asyncio.sleep(0.5)  # pause: ...and a moment after, when its threads could still grow
        most = max(most, pool.threads)
        await asyncio.gather(*(c.close() for c in clients))
        return most

    most = run_async(visit())
    assert most >= 2  # the builds ran side by side, in threads of this pool
    settle(served)
    assert until(lambda: pool.threads == 0, timeout=callback_pool.IDLE_SECONDS + 10)


def test_the_warning_the_command_line_silences_is_viser_s_closed_tab_notice_only():
    """``python -m app`` hides viser's notice that something was queued for a closed tab (a hall that
    leaves while its views render would fill the terminal): the pattern is viser's wording."""
    import inspect
    import re

    from viser.infra._async_message_buffer import AsyncMessageBuffer

    from app.__main__ import CLOSED_CONNECTION

    assert 'f"Queued a {type(message).__name__} on a closed connection "' in inspect.getsource(
        AsyncMessageBuffer.push
    )
    assert re.match(CLOSED_CONNECTION, "Queued a GuiUpdateMessage on a closed connection (e.g. via a handle")
    assert not re.match(CLOSED_CONNECTION, "Queued a GuiUpdateMessage twice")


def _counting(monkeypatch, module, name: str) -> list[object]:
    """Replace ``module.name`` (a class) by a subclass that records each instance it makes."""
    made: list[object] = []
    base = getattr(module, name)

    class Counted(base):  # type: ignore[misc, valid-type]
        def __init__(self, *args, **kwargs) -> None:
            made.append(self)
            super().__init__(*args, **kwargs)

    monkeypatch.setattr(module, name, Counted)
    return made


def _hold_the_line(app, address: str = "127.0.0.1") -> threading.Event:
    """Take every build slot of ``address`` with builds that wait for the returned event."""
    release = threading.Event()
    for _ in range(app.builds.per_address):
        threading.Thread(target=app.builds.run, args=(address, lambda: release.wait(30)), daemon=True).start()
    assert until(lambda: app.builds.state(address)[0] == app.builds.per_address)
    return release


@pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
def test_a_tab_that_closed_before_its_turn_gets_no_view_built(served, monkeypatch):
    """A storm of tabs that open and close at once: their connect callbacks wait in their address's
    line; by their turn the tabs are gone, and not one view is built (each cost 1-3 s of CPU)."""
    import app.server as server_module

    settle(served, threads=len(our_threads()))
    made = _counting(monkeypatch, server_module, "ArmView")
    release = _hold_the_line(served)
    port = served.server.get_port()

    async def storm(n: int) -> None:
        for _ in range(n):
            client = ViserClient(f"ws://127.0.0.1:{port}")
            await client.connect()  # the camera message: viser queues our connect callback
            await client.close()

    try:
        before = len(served.server.get_clients())
        run_async(storm(12))
        assert until(lambda: len(served.server.get_clients()) == before)  # all gone
        # Their connects wait in line (a tab whose close was read before its camera message is never
        # counted as connected by viser: no connect callback at all).
        assert until(lambda: served.builds.state("127.0.0.1")[1] >= 6, timeout=20)
    finally:
        release.set()
    settle(served, threads=len(our_threads()))
    assert served.builds.state("127.0.0.1") == (0, 0)
    assert made == [] and len(served.views) == 0 and served.views.pending() == 0


@pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
def test_a_tab_that_closes_while_its_view_is_built_stops_the_build_at_the_next_stage(served, monkeypatch):
    import app.server as server_module

    settle(served, threads=len(our_threads()))
    scene = server_module.ArmScene
    reached, go_on = threading.Event(), threading.Event()

    def slow_scene(*args, **kwargs):
        reached.set()
        go_on.wait(30)  # the tab closes meanwhile
        return scene(*args, **kwargs)

    monkeypatch.setattr(server_module, "ArmScene", slow_scene)
    lessons_made = _counting(monkeypatch, server_module, "LessonPanel")
    stopped = served.views.gone_while_built
    port = served.server.get_port()

    async def visit() -> None:
        client = ViserClient(f"ws://127.0.0.1:{port}")
        await client.connect()
        await eventually(reached.is_set, every=0.01)
        await client.close()

    try:
        before = len(served.server.get_clients())
        run_async(visit())
        assert until(lambda: len(served.server.get_clients()) == before)
    finally:
        go_on.set()
    assert until(lambda: served.views.gone_while_built == stopped + 1, timeout=20)
    settle(served, threads=len(our_threads()))
    assert lessons_made == [] and len(served.views) == 0  # nothing after the scene was built


@pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
def test_an_address_with_too_many_tabs_open_is_told_so(served):
    from dataclasses import replace

    limits = served.gate.limits
    open_now = served.gate.per_address["127.0.0.1"]
    served.gate.limits = replace(limits, max_connections_per_address=open_now + 2)
    port = served.server.get_port()

    async def tabs() -> None:
        clients = [ViserClient(f"ws://127.0.0.1:{port}") for _ in range(3)]
        for c in clients:
            await c.connect(camera=False)
        await clients[2].wait_for(lambda: clients[2].closed_reason is not None, 10)
        assert clients[2].closed_reason.startswith("1013") and "too many tabs" in clients[2].closed_reason
        assert clients[0].closed_reason is None and clients[1].closed_reason is None
        await clients[0].close()
        await eventually(lambda: served.gate.per_address["127.0.0.1"] <= open_now + 1, timeout=10)
        again = ViserClient(f"ws://127.0.0.1:{port}")  # one closed: room for another
        await again.connect(camera=False)
        await again.wait_for(lambda: again.received > 0, 10)  # let in: a refused one is sent nothing
        assert again.closed_reason is None
        await asyncio.gather(again.close(), clients[1].close())

    try:
        run_async(tabs())
    finally:
        served.gate.limits = limits
    assert until(lambda: served.gate.per_address["127.0.0.1"] == open_now)
