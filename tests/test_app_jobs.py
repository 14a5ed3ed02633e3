"""The job runner: heavy work in worker processes, bounded per server and per client, queued in order,
reporting progress, results and failures through the panel's callbacks."""

from __future__ import annotations

import os
import threading
import time
from pathlib import Path

import pytest

from app.serving.jobs import JobRefused, JobRunner
from tests.benchmarks.load import close_all, ready_client
from tests.support.aio import run_async
from tests.support.waiting import until


def slow_square(x: float, seconds: float, progress) -> float:
    """A job: reports progress, takes ``seconds``, returns x² and the worker's pid."""
    for i in range(4):
        progress("working", i / 4)
        time.sleep(seconds / 4)  # pause: the job's work
    return x * x, os.getpid()


def fail_with(kind: str, progress) -> None:
    if kind == "memory":
        raise MemoryError
    raise ValueError("no such motion")


class Recorder:
    """The callbacks of one job, recorded in the order they came."""

    def __init__(self) -> None:
        self.events: list[tuple] = []
        self.finished = threading.Event()

    def callbacks(self) -> dict:
        return {
            "on_queued": lambda place: self.events.append(("queued", place)),
            "on_start": lambda: self.events.append(("start",)),
            "on_progress": lambda step, f: self.events.append(("progress", step, f)),
            "on_done": self._done,
            "on_error": self._error,
        }

    def _done(self, result) -> None:
        self.events.append(("done", result))
        self.finished.set()

    def _error(self, exc) -> None:
        self.events.append(("error", exc))
        self.finished.set()

    def kinds(self) -> list[str]:
        return [e[0] for e in self.events]


@pytest.fixture(scope="module")
def processes():
    runner = JobRunner(workers=1, per_owner=1)
    yield runner
    runner.close()


def test_a_job_runs_in_a_worker_process_and_reports_progress_then_its_result(processes):
    rec = Recorder()
    processes.owner("a").submit(slow_square, 3.0, 0.2, **rec.callbacks())
    assert rec.finished.wait(60)
    (kind, (value, pid)) = rec.events[-1]
    assert kind == "done" and value == 9.0
    assert pid != os.getpid()  # not in the server's interpreter: the GIL is not shared
    assert rec.kinds()[0] == "start" and "progress" in rec.kinds()


def test_failures_reach_the_panel_as_exceptions(processes):
    for kind, expected in (("memory", MemoryError), ("value", ValueError)):
        rec = Recorder()
        processes.owner("a").submit(fail_with, kind, **rec.callbacks())
        assert rec.finished.wait(60)
        assert rec.events[-1][0] == "error" and isinstance(rec.events[-1][1], expected)


def test_one_job_per_client_and_the_queue_says_each_place():
    runner = JobRunner(workers=1, per_owner=1, processes=False)
    try:
        recs = [Recorder() for _ in range(4)]
        for i, rec in enumerate(recs):
            runner.owner(i).submit(slow_square, float(i), 0.2, **rec.callbacks())
        with pytest.raises(JobRefused, match="already have a computation"):
            runner.owner(2).submit(slow_square, 1.0, 0.0)
        assert runner.stats() == {"running": 1, "queued": 3, "workers": 1}
        for rec in recs:
            assert rec.finished.wait(30)
        # Client 3 waited third in line, then second, then first, then ran.
        places = [e[1] for e in recs[3].events if e[0] == "queued"]
        assert places == [3, 2, 1]
        assert recs[0].events[0] == ("start",) and recs[3].kinds()[-1] == "done"
        finished_order = sorted(range(4), key=lambda i: recs[i].events[-1][1][0])  # results are i²
        assert finished_order == [0, 1, 2, 3]
    finally:
        runner.close()


def test_the_server_bound_holds_and_a_full_queue_is_refused():
    runner = JobRunner(workers=2, per_owner=1, max_queued=2, processes=False)
    try:
        running = []
        lock = threading.Lock()
        peak = [0]

        def counted(progress):
            with lock:
                running.append(1)
                peak[0] = max(peak[0], len(running))
            time.sleep(0.2)  # pause: the job's work, long enough for the others to overlap
            with lock:
                running.pop()

        recs = [Recorder() for _ in range(4)]
        for i, rec in enumerate(recs):
            runner.owner(i).submit(counted, **rec.callbacks())
        with pytest.raises(JobRefused, match="busy"):
            runner.owner(99).submit(counted)
        for rec in recs:
            assert rec.finished.wait(30)
        assert peak[0] == 2
    finally:
        runner.close()


def test_a_client_that_leaves_has_its_queued_jobs_dropped():
    runner = JobRunner(workers=1, per_owner=1, processes=False)
    try:
        first, second = Recorder(), Recorder()
        runner.owner("stays").submit(slow_square, 1.0, 0.3, **first.callbacks())
        runner.owner("leaves").submit(slow_square, 2.0, 0.0, **second.callbacks())
        runner.owner("leaves").cancel()
        assert first.finished.wait(30)
        time.sleep(0.2)  # pause: a cancelled job, wrongly started, would say so meanwhile
        assert "start" not in second.kinds() and not second.finished.is_set()
        assert runner.stats()["queued"] == 0
        runner.owner("leaves").submit(slow_square, 2.0, 0.0, **second.callbacks())  # may come back
        assert second.finished.wait(30)
    finally:
        runner.close()


def _worker_pids(pid: int) -> list[int]:
    """The server's child processes (the job workers and multiprocessing's resource tracker)."""
    children: list[int] = []
    for task in os.listdir(f"/proc/{pid}/task"):
        with open(f"/proc/{pid}/task/{task}/children") as f:
            children += [int(c) for c in f.read().split()]
    return children


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="reads the process tree from /proc")
@pytest.mark.parametrize("stop", ["SIGTERM", "SIGKILL"])
def test_no_job_worker_outlives_the_server(stop):
    """Stopped by a service manager (SIGTERM) or killed outright, the server leaves no worker running."""
    import signal
    import subprocess
    import sys
    import urllib.request

    from tests.support.chromium import free_port

    port = free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "app", "--port", str(port), "--workers", "2"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:

        def answers() -> bool:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=1):
                    return True
            except OSError:
                return server.poll() is not None  # it exited: no use waiting

        assert until(answers, timeout=90) and server.poll() is None, "the server did not start"
        # A first page (a tab that stays until its GUI is whole), after which the two workers start
        # (app.warming), and multiprocessing's tracker.
        run_async(close_all([run_async(ready_client(f"ws://127.0.0.1:{port}"))]))
        assert until(lambda: len(_worker_pids(server.pid)) >= 3, timeout=60), "no worker processes"
        workers = _worker_pids(server.pid)
        time.sleep(2.0)  # pause: each has imported what it needs and is waiting for work
        server.send_signal(getattr(signal, stop))
        assert server.wait(30) == (0 if stop == "SIGTERM" else -signal.SIGKILL)
        if not until(lambda: not any(_alive(w) for w in workers), timeout=15):
            left = [w for w in workers if _alive(w)]
            names = [Path(f"/proc/{w}/cmdline").read_text().replace("\0", " ")[:120] for w in left]
            raise AssertionError(f"processes left running after {stop}: {names}")
    finally:
        if server.poll() is None:
            server.kill()
            server.wait()


def held(gate: threading.Event, name: str, progress) -> str:
    """A job that runs until the test lets it finish (threads: the event is shared)."""
    gate.wait(30)
    return name


def started(rec: Recorder) -> bool:
    return "start" in rec.kinds()


def test_the_lecture_s_job_starts_at_once_on_its_worker_whatever_the_explorers_queued():
    """Six explorers each start a long job (one worker: one runs, five wait); the teacher's starts at
    once, on the worker kept for the lecture, and none of the explorers' queued ones starts with it."""
    runner = JobRunner(workers=1, per_owner=1, processes=False, lead=("shared",))
    gate = threading.Event()
    try:
        explorers = [Recorder() for _ in range(6)]
        for i, rec in enumerate(explorers):
            runner.owner(i).submit(held, gate, f"explorer {i}", **rec.callbacks())
        assert until(lambda: started(explorers[0]))
        teacher = Recorder()
        runner.owner("shared").submit(held, gate, "lecture", **teacher.callbacks())
        assert until(lambda: started(teacher))
        assert runner.stats() == {"running": 2, "queued": 5, "workers": 1}
        assert not any(started(rec) for rec in explorers[1:])
        with pytest.raises(JobRefused, match="already have a computation"):  # one at a time, in words
            runner.owner("shared").submit(held, gate, "again")
        gate.set()
        assert all(rec.finished.wait(30) for rec in (*explorers, teacher))
    finally:
        gate.set()
        runner.close()


def test_without_a_free_worker_the_lecture_s_job_is_first_in_line():
    runner = JobRunner(workers=1, per_owner=1, processes=False, lead=("shared",), reserve=0)
    gates = {name: threading.Event() for name in ("a", "b", "c", "shared")}
    try:
        recs = {name: Recorder() for name in gates}
        for name in ("a", "b", "c"):
            runner.owner(name).submit(held, gates[name], name, **recs[name].callbacks())
        runner.owner("shared").submit(held, gates["shared"], "shared", **recs["shared"].callbacks())
        assert until(lambda: ("queued", 1) in recs["shared"].events)  # ahead of b and c
        assert until(lambda: recs["c"].events[-1] == ("queued", 3))  # told it moved back a place
        gates["a"].set()
        assert until(lambda: started(recs["shared"]))
        assert not started(recs["b"]) and not started(recs["c"])
        for gate in gates.values():
            gate.set()
        assert all(rec.finished.wait(30) for rec in recs.values())
    finally:
        for gate in gates.values():
            gate.set()
        runner.close()


def test_the_queue_is_round_robin_between_clients():
    """Client a has two jobs queued before b's one: b's runs between a's (a has had its turn)."""
    runner = JobRunner(workers=1, per_owner=3, processes=False)
    order: list[str] = []

    def note(name: str, progress) -> None:
        order.append(name)

    gate = threading.Event()
    try:
        first = Recorder()
        runner.owner("a").submit(held, gate, "a0", **first.callbacks())
        assert until(lambda: started(first))
        last = Recorder()
        runner.owner("a").submit(note, "a1")
        runner.owner("a").submit(note, "a2")
        runner.owner("b").submit(note, "b1")
        runner.owner("c").submit(note, "c1", **last.callbacks())
        gate.set()
        assert until(lambda: len(order) == 4)
        assert order == ["b1", "c1", "a1", "a2"]
    finally:
        gate.set()
        runner.close()


def test_a_student_can_withdraw_a_queued_job_and_the_others_move_up():
    runner = JobRunner(workers=1, per_owner=1, processes=False)
    gate = threading.Event()
    try:
        recs = [Recorder() for _ in range(3)]
        jobs = [runner.owner(i).submit(held, gate, str(i), **rec.callbacks()) for i, rec in enumerate(recs)]
        assert until(lambda: started(recs[0]) and recs[2].events[-1:] == [("queued", 2)])
        assert not runner.owner(2).withdraw(jobs[1])  # not its job
        assert runner.owner(1).withdraw(jobs[1]) and jobs[1].state == "cancelled"
        assert until(lambda: recs[2].events[-1] == ("queued", 1))
        assert not runner.owner(0).withdraw(jobs[0])  # running: not withdrawn
        runner.owner(1).submit(held, gate, "again", **Recorder().callbacks())  # may queue again at once
        gate.set()
        assert recs[2].finished.wait(30) and not started(recs[1])
    finally:
        gate.set()
        runner.close()


@pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
def test_a_student_in_line_sees_their_place_and_can_leave_the_queue(served):
    """Over a real websocket: with every worker busy, the lab says the place in line and shows "Leave
    the queue"; pressing it takes the job out (it never starts) and says so."""
    from tests.benchmarks.load import HEAVY_BUTTONS, ready_client
    from tests.support.aio import run_async

    busy = [Recorder() for _ in range(served.jobs.workers)]

    async def scenario() -> None:
        client = await ready_client(f"ws://127.0.0.1:{served.server.get_port()}")
        try:
            for i, rec in enumerate(busy):  # every worker taken by other clients for a while
                served.jobs.owner(f"other-{i}").submit(slow_square, 1.0, 8.0, **rec.callbacks())
            assert until(lambda: all(started(rec) for rec in busy), timeout=30)
            leave = client.find("GuiButtonMessage", "Leave the queue")
            assert client.elements[leave].props.get("visible") is False
            await client.send(client.find("GuiButtonMessage", HEAVY_BUTTONS["run"]), True)
            await client.wait_for(lambda: client.elements[leave].props.get("visible") is True, 20)
            said = [e.text for e in client.elements.values() if "in line" in e.text]
            assert said and "Queued: number 1 in line" in said[0]
            assert served.jobs.stats()["queued"] == 1
            await client.send(leave, True)
            await client.wait_for(
                lambda: any("You left the queue" in e.text for e in client.elements.values()), 20
            )
            assert served.jobs.stats()["queued"] == 0 and client.elements[leave].props.get("visible") is False
        finally:
            await client.close()

    run_async(scenario())
    assert all(rec.finished.wait(30) for rec in busy)
