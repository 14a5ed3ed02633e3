"""The memory a hall frees goes back to the system once it has finished leaving: one trim a few
seconds after the last departure of a burst, not one per tab; none on a system without glibc."""

from __future__ import annotations

import threading
import time

import pytest

from app.serving import memory
from tests.support.aio import run_async
from tests.support.viser_client import ViserClient
from tests.support.waiting import until


class Calls:
    def __init__(self) -> None:
        self.times: list[float] = []
        self.done = threading.Event()

    def __call__(self, pad: int) -> int:
        assert pad == 0
        self.times.append(time.monotonic())
        self.done.set()
        return 1


def test_a_burst_of_departures_is_trimmed_once_after_the_last():
    calls = Calls()
    trim = memory.Trim(quiet=0.2, trim=calls)
    last = 0.0
    for _ in range(10):  # a hall leaving over half a second
        trim.left()
        last = time.monotonic()
        time.sleep(0.05)  # pause: the departures spread over half a second
    assert calls.done.wait(5)
    time.sleep(0.4)  # pause: a second trim, wrongly, would come meanwhile
    assert len(calls.times) == 1 and calls.times[0] >= last + 0.2
    assert trim.trims == 1
    trim.left()  # a later departure: another trim
    assert until(lambda: len(calls.times) == 2)


def test_closing_cancels_a_pending_trim_and_no_glibc_means_nothing_to_do():
    calls = Calls()
    trim = memory.Trim(quiet=0.2, trim=calls)
    trim.left()
    trim.close()
    time.sleep(0.4)  # pause: past the quiet time, when a trim would wrongly come
    assert calls.times == []
    nothing = memory.Trim(quiet=0.01, trim=None)
    nothing.left()
    assert until(lambda: not any(t.name == "memory-trim" for t in threading.enumerate()))
    assert nothing.trims == 0


def test_a_failing_trim_is_logged_not_raised(caplog):
    def broken(_: int) -> int:
        raise OSError("no")

    trim = memory.Trim(quiet=0.01, trim=broken)
    trim.left()
    assert until(lambda: "malloc_trim failed" in caplog.text)
    assert trim.trims == 0


@pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
def test_this_machine_has_malloc_trim_and_a_closed_tab_schedules_it(served, monkeypatch):
    assert memory.MALLOC_TRIM is not None  # Linux with glibc, as CI
    assert memory.MALLOC_TRIM(0) in (0, 1)
    calls = Calls()
    monkeypatch.setattr(served.trim, "_trim", calls)
    monkeypatch.setattr(served.trim, "quiet", 0.1)

    async def visit() -> None:
        client = ViserClient(f"ws://127.0.0.1:{served.server.get_port()}")
        await client.connect()
        await client.close()

    run_async(visit())
    assert calls.done.wait(10)
