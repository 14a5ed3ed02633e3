"""The warm-up waits for the first page (``app.warming``), and the server serves before it has run."""

from __future__ import annotations

import threading

from app.warming import Warming
from tests.support.chromium import free_port
from tests.support.waiting import until


def test_the_tasks_wait_until_the_first_page_is_served_then_run_in_order():
    ran: list[str] = []
    warming = Warming([lambda: ran.append("a"), lambda: ran.append("b")], fallback=60.0)
    warming.start()
    assert not until(lambda: ran, timeout=0.3)  # a pause is what is tested here: nothing runs unasked
    warming.served()
    assert until(warming.done.is_set, timeout=10.0)
    assert ran == ["a", "b"]


def test_nobody_coming_warms_after_the_fallback_and_a_failing_task_stops_no_other():
    ran: list[str] = []

    def broken() -> None:
        raise RuntimeError("a warm-up that fails")

    warming = Warming([broken, lambda: ran.append("after")], fallback=0.05)
    warming.start()
    assert until(warming.done.is_set, timeout=10.0)
    assert ran == ["after"]


def test_join_warms_at_once():
    started = threading.Event()
    warming = Warming([started.set], fallback=600.0)
    warming.start()
    warming.join(timeout=10.0)
    assert started.is_set()


def test_the_server_listens_before_the_checker_and_the_labs_are_warm():
    from app.server import start

    app = start(port=free_port(), job_processes=False, workers=1)
    try:
        assert app.warming.is_alive() and not app.warming.done.is_set()  # waits for a first page
        assert app.server.get_port() > 0
    finally:
        app.stop()
