"""The lecture's broadcast windows: encoded once for every page, and sent to the leading page first.

viser's own message buffer and our producer, with websockets that only record what they are sent."""

from __future__ import annotations

import asyncio

from viser import _messages
from viser.infra._async_message_buffer import AsyncMessageBuffer

from app import broadcast
from tests.aio import run_async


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
    await asyncio.sleep(0.05)  # every producer waits for a message
    await scenario(buffer, cache, sent)
    buffer.set_done()
    await asyncio.wait_for(asyncio.gather(*tasks), 5)
    return sent


async def until(condition, timeout: float = 5.0) -> None:
    deadline = asyncio.get_running_loop().time() + timeout
    while not condition():
        assert asyncio.get_running_loop().time() < deadline, "timed out"
        await asyncio.sleep(0.005)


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
