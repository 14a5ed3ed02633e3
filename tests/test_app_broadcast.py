"""The lecture's broadcast windows: encoded once for every page, and sent to the leading page first.

viser's own message buffer and our producer, with websockets that only record what they are sent."""

from __future__ import annotations

import asyncio

import zstandard
from viser import _messages
from viser.infra._async_message_buffer import AsyncMessageBuffer

from app.serving import broadcast
from tests.support.aio import run_async
from tests.support.viser_client import decode_window
from tests.support.waiting import eventually


class RecordingSocket:
    def __init__(self, client_id: int, sent: list[tuple[int, bytes]]) -> None:
        self.client_id, self.sent = client_id, sent

    async def send(self, data: bytes) -> None:
        self.sent.append((self.client_id, data))


async def producers(leader: int, clients: int, scenario) -> list[tuple[int, bytes]]:
    """A producer per client (the leader's started last) on one buffer; ``scenario(buffer, cache, sent)``
    pushes messages; returns who was sent what, in order."""
    buffer = AsyncMessageBuffer(asyncio.get_running_loop(), persistent_messages=True)
    cache = broadcast.WindowCache(leads=lambda cid: cid == leader)
    setattr(buffer, broadcast.CACHE_ATTRIBUTE, cache)
    sent: list[tuple[int, bytes]] = []
    order = [c for c in range(clients) if c != leader] + [leader]
    tasks = [asyncio.ensure_future(broadcast._producer(RecordingSocket(c, sent), buffer, c)) for c in order]
    await asyncio.sleep(0.05)  # pause: every producer starts and waits for a message
    await scenario(buffer, cache, sent)
    buffer.set_done()
    await asyncio.wait_for(asyncio.gather(*tasks), 5)
    return sent


async def until(condition, timeout: float = 5.0) -> None:
    await eventually(condition, timeout, every=0.005)


def table(text: str) -> _messages.GuiUpdateMessage:
    return _messages.GuiUpdateMessage("torque-table", {"content": text})


def sends_after_one_change(leader: int, clients: int) -> list[tuple[int, bytes]]:
    """One change pushed and flushed: who got what."""

    async def scenario(buffer, cache, sent) -> None:
        buffer.push(table("Γ1 = 1.0 N·m"))
        buffer.flush()
        await until(lambda: len(sent) == clients)

    return run_async(producers(leader, clients, scenario))


def test_the_leading_page_is_sent_the_window_before_every_follower():
    sent = sends_after_one_change(leader=7, clients=12)
    assert sent[0][0] == 7
    assert sorted(cid for cid, _ in sent) == list(range(12))


def test_every_page_is_sent_the_same_bytes_encoded_once():
    sent = sends_after_one_change(leader=0, clients=5)
    assert len({data for _, data in sent}) == 1


def cell(i: int) -> _messages.GuiUpdateMessage:
    return _messages.GuiUpdateMessage(f"cell-{i}", {"content": f"{i}"})


N = 200  # messages in the fan-out test


def test_followers_get_every_message_once_and_in_order_through_one_fan_out():
    """Five messages before anyone connects (the replay), then more in bursts; a follower arrives in
    the middle. Each follower is sent all of them once, in order, and every follower ends up reading
    the fan-out's one generator, its cursor at what it has been written."""

    async def main() -> tuple[dict[int, list[str]], set[int], dict[int, int], int]:
        buffer = AsyncMessageBuffer(asyncio.get_running_loop(), persistent_messages=True)
        cache = broadcast.WindowCache(leads=lambda cid: cid == 0)
        setattr(buffer, broadcast.CACHE_ATTRIBUTE, cache)
        cache.fan_out = broadcast.FanOut(buffer, cache)
        sent: list[tuple[int, bytes]] = []
        replayed = _messages.GuiUpdateMessage("replayed", {})  # viser's end-of-replay marker
        for i in range(5):
            buffer.push(cell(i))

        def connect(c: int) -> asyncio.Future:
            return asyncio.ensure_future(broadcast._producer(RecordingSocket(c, sent), buffer, c, replayed))

        tasks = [connect(c) for c in range(4)]
        for i in range(5, N):
            buffer.push(cell(i))
            if i % 3 == 0:
                buffer.flush()
            await asyncio.sleep(0.001 * (i % 3))  # pause: joins happen while messages keep coming
            if i == N // 2:
                tasks.append(connect(4))

        def received() -> dict[int, list[str]]:
            out: dict[int, list[str]] = {}
            zstd = zstandard.ZstdDecompressor()
            for c, data in sent:
                out.setdefault(c, []).extend(m["uuid"] for m in decode_window(data, zstd))
            return out

        await until(
            lambda: all(r[-1:] == [f"cell-{N - 1}"] for r in received().values()) and len(received()) == 5
        )
        await asyncio.sleep(0.05)  # pause: nothing more comes
        members = set(cache.fan_out.members)
        cursors = {c: buffer.generator_cursors.get(c, -1) for c in members}
        last = buffer.message_counter - 1
        cache.fan_out._task.cancel()
        buffer.set_done()
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, cache.fan_out._task, return_exceptions=True)
        return received(), members, cursors, last

    received, members, cursors, last = run_async(main())
    expected = [f"cell-{i}" for i in range(N)]
    for c in range(5):
        assert [u for u in received[c] if u != "replayed"] == expected, c
        assert received[c].count("replayed") == 1
    assert members == {1, 2, 3, 4}  # the leader reads its own generator
    assert all(cursor == last for cursor in cursors.values())


class StuckSocket:
    """A page that takes nothing: its sends never finish until it is closed."""

    def __init__(self) -> None:
        self.stuck = False  # takes its replay, then nothing
        self.closed: tuple[int, str] | None = None
        self._gone = asyncio.Event()

    async def send(self, data: bytes) -> None:
        if self.stuck:
            await self._gone.wait()
        if self.closed is not None:
            raise ConnectionError("closed")

    async def close(self, code: int, reason: str) -> None:
        self.closed = (code, reason)
        self._gone.set()


def test_a_follower_that_takes_nothing_is_dropped_once_too_far_behind(monkeypatch):
    monkeypatch.setattr(broadcast, "MAX_BEHIND", 5)

    async def main() -> tuple[tuple[int, str] | None, set[int], list[int]]:
        buffer = AsyncMessageBuffer(asyncio.get_running_loop(), persistent_messages=True)
        cache = broadcast.WindowCache(leads=lambda cid: cid == 0)
        setattr(buffer, broadcast.CACHE_ATTRIBUTE, cache)
        cache.fan_out = broadcast.FanOut(buffer, cache)
        sent: list[tuple[int, bytes]] = []
        stuck = StuckSocket()
        tasks = [asyncio.ensure_future(broadcast._producer(RecordingSocket(1, sent), buffer, 1))]
        tasks.append(asyncio.ensure_future(broadcast._producer(stuck, buffer, 2)))
        buffer.push(cell(0))
        await until(lambda: set(cache.fan_out.members) == {1, 2})
        stuck.stuck = True
        for i in range(1, 20):
            buffer.push(cell(i))
            buffer.flush()
            await asyncio.sleep(0.01)  # pause: a message every 10 ms, which the stuck client cannot take
        await until(lambda: stuck.closed is not None)
        members = set(cache.fan_out.members)
        zstd = zstandard.ZstdDecompressor()
        healthy = [int(m["uuid"][5:]) for c, data in sent if c == 1 for m in decode_window(data, zstd)]
        cache.fan_out._task.cancel()
        buffer.set_done()
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, cache.fan_out._task, return_exceptions=True)
        return stuck.closed, members, healthy

    closed, members, healthy = run_async(main())
    assert closed is not None and closed[0] == 1013  # its page reconnects and replays the lecture
    assert members == {1}
    assert healthy == list(range(20))  # the others are not held back by it


class GatedSocket(RecordingSocket):
    """The leading page's socket: a send finishes when the test lets it."""

    def __init__(self, client_id: int, sent: list[tuple[int, bytes]]) -> None:
        super().__init__(client_id, sent)
        self.open = asyncio.Event()
        self.open.set()

    async def send(self, data: bytes) -> None:
        await self.open.wait()
        await super().send(data)


async def hall(scenario) -> list[tuple[int, bytes]]:
    """A leader (0, gated socket) and three followers that have joined the fan-out; ``scenario``."""
    buffer = AsyncMessageBuffer(asyncio.get_running_loop(), persistent_messages=True)
    cache = broadcast.WindowCache(leads=lambda cid: cid == 0)
    setattr(buffer, broadcast.CACHE_ATTRIBUTE, cache)
    cache.fan_out = broadcast.FanOut(buffer, cache)
    sent: list[tuple[int, bytes]] = []
    leader = GatedSocket(0, sent)
    sockets = [leader] + [RecordingSocket(c, sent) for c in (1, 2, 3)]
    tasks = [asyncio.ensure_future(broadcast._producer(s, buffer, s.client_id)) for s in sockets]
    buffer.push(cell(0))
    await until(lambda: set(cache.fan_out.members) == {1, 2, 3})
    sent.clear()
    try:
        await scenario(buffer, cache.fan_out, leader, sent)
    finally:
        cache.fan_out._task.cancel()
        buffer.set_done()
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, cache.fan_out._task, return_exceptions=True)
    return sent


def test_the_hall_waits_while_the_teachers_change_is_in_flight():
    async def scenario(buffer, fan_out, leader, sent) -> None:
        fan_out.lead_input(0)  # the teacher moved a slider...
        leader.open.clear()  # ...and its answer takes a while to go out
        buffer.push(cell(1))
        buffer.flush()
        await asyncio.sleep(broadcast.LEAD_HOLD / 5)  # pause: within the teacher's hold
        assert sent == []  # nobody has it before the teacher
        leader.open.set()
        await until(lambda: len(sent) == 4)
        assert sent[0][0] == 0

    run_async(hall(scenario))


def test_the_hall_waits_no_longer_than_the_hold_when_the_teacher_is_sent_nothing():
    async def scenario(buffer, fan_out, leader, sent) -> None:
        fan_out.lead_input(0)
        echo = cell(1)
        echo.excluded_self_client = 0  # the echo of the teacher's own slider: not for the teacher
        start = asyncio.get_running_loop().time()
        buffer.push(echo)
        buffer.flush()
        await until(lambda: len(sent) == 3)
        waited = asyncio.get_running_loop().time() - start
        assert {c for c, _ in sent} == {1, 2, 3}
        assert broadcast.LEAD_HOLD * 0.8 <= waited < broadcast.LEAD_HOLD + 1.0

    run_async(hall(scenario))


def test_an_input_of_a_follower_holds_nothing():
    async def scenario(buffer, fan_out, leader, sent) -> None:
        fan_out.lead_input(2)  # a follower's own input (its explorer's view): not the teacher's
        leader.open.clear()
        buffer.push(cell(1))
        buffer.flush()
        await until(lambda: len(sent) == 3)  # the followers do not wait for the teacher's socket
        leader.open.set()
        await until(lambda: len(sent) == 4)

    run_async(hall(scenario))
