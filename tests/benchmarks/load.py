"""A hall of simulated students against one server, printed: ``python -m tests.benchmarks.load``.

Each student is a lightweight websocket client (``tests.support.viser_client``), not a browser. The server
runs in a process of its own (``python -m app``), so the clients' own decoding does not share its
interpreter. Figures:

- ``sliders``: N clients, each moving its θ1 slider at ``--rate`` Hz; round trip = from the send to the
  torque table's update arriving back (p50/p95/max, and how many never came back within 5 s), the
  server's CPU per update and the share of a core it and the clients' decoding took. The server's
  memory (RSS) and threads before, with everyone connected (per client) and after all left.
- ``lecture``: ``python -m app --lecture``; one teacher (the token's address) moves θ1 alone, then with
  N followers (each follower's latency to the torque table's update, the teacher's own round trip and
  its ratio to alone), and the same again with the followers' decoding deferred until the teacher's
  update is back (in a hall each device decodes on its own cores; here the simulated ones share the
  server's and the teacher's two); then ``--explorers`` of them explore and move their own θ1 at ``--rate`` Hz
  while the others follow; then the teacher alone again once all left (the machine's drift over the
  run, and the ratio to both alones); memory per follower and per explorer, threads and RSS after all
  left.
  The teacher's page is a process of its own, as in a hall (the students' devices decode their copies,
  not the teacher's browser): with ``--teacher-in-process`` it shares the followers' event loop and
  waits behind their decoding too (a bound of the benchmark, not of the server). Both figures are taken
  with the server quiet (start-up work done, every follower's page built), the teacher's moves 0.2-0.5 s
  apart at random (not in step with the side tabs' 4 Hz renders); ``--halls`` halls come and leave.
- ``tabs``: one tab moving its slider, alone and then with N other tabs open and idle: its round trip
  and the server's CPU time per update (what one update costs the server whatever else is connected).
- ``memory``: the lecture's server in this process (``--app-dir`` does not apply), ``--halls`` halls
  in a process of their own come, explore and leave; after each: Python's allocated blocks and
  objects, views, threads and RSS.
- ``heavy``: the same slider clients, then ``--heavy-clients`` others press "Design the trajectory"
  (or "Run the identification", ``--heavy run``) together; the slider round trips are split into before
  the press (the bare baseline of the same run) and while heavy jobs are in flight, with their ratio,
  and each heavy job's time to its final message.

    python -m tests.benchmarks.load --clients 10 50 100
    python -m tests.benchmarks.load --scenario heavy --clients 20 --heavy-clients 10 --seconds 30
    python -m tests.benchmarks.load --scenario heavy --server-arg=--job-threads   # heavy work in the server
    python -m tests.benchmarks.load --scenario connect --cycles 300      # quick connect-and-close cycles
    python -m tests.benchmarks.load --scenario lecture --clients 100 --explorers 30   # a hall in lecture mode
    python -m tests.benchmarks.load --scenario tabs --clients 50 --rate 10  # one tab moving, 50 others open
    python -m tests.benchmarks.load --scenario memory --clients 100 --halls 4   # what halls leave alive

``--app-dir`` serves another checkout (its ``python -m app``), e.g. to measure before and after a change.
Loops are bounded: every scenario stops by itself. Latencies move with whatever else runs on the machine
(its load average is printed before each figure); the server's CPU time per update does much less so.

The pieces are meant to be reused by other scenarios: :func:`serve`, :func:`connect_all`,
:func:`slider_round_trips`, :func:`press_heavy` and ``tests.support.viser_client.ViserClient``.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import itertools
import multiprocessing
import os
import random
import subprocess
import sys
import time
import urllib.request
from collections.abc import Awaitable, Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from app.serving import callback_pool, memory
from tests.benchmarks import results as recorded
from tests.support.chromium import free_port
from tests.support.viser_client import GuiElement, ViserClient

REPO = Path(__file__).resolve().parents[2]
TORQUE_TABLE = 'data-quantity="Gamma1"'
THETA1 = "θ1 [deg]"
HEAVY_BUTTONS = {"design": "Design the trajectory", "run": "Run the identification"}
# Final messages of the lab (the panel's own words): a finished design, a finished run, a failure.
HEAVY_DONE = ("Trajectory ready", "Done.", "⚠️")
REPLY_TIMEOUT = 5.0


def update_of(uuid: str) -> Callable[[dict], bool]:
    """Whether a message received is an update of element ``uuid`` (what a round trip waits for)."""
    return lambda m: m.get("type") == "GuiUpdateMessage" and m.get("uuid") == uuid


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))] if ordered else float("nan")


def summary(values_ms: list[float]) -> str:
    if not values_ms:
        return "no samples"
    return (
        f"p50 {percentile(values_ms, 0.5):6.1f} ms  p95 {percentile(values_ms, 0.95):6.1f} ms  "
        f"max {max(values_ms):6.1f} ms  ({len(values_ms)} round trips)"
    )


# -- the server under test ----------------------------------------------------------------------------


@dataclass
class ServerProcess:
    """``python -m app`` in a child process, on a free loopback port."""

    process: subprocess.Popen
    port: int

    @property
    def url(self) -> str:
        return f"ws://127.0.0.1:{self.port}"

    def status(self) -> dict[str, int]:
        """RSS (kB) and threads of the server process, and the RSS of its child processes (job workers)."""
        return {**_proc_status(self.process.pid), "children_rss_kb": _children_rss_kb(self.process.pid)}

    def cpu_seconds(self) -> float:
        """CPU time the server process has used so far (user + system), its job workers not included.

        Unlike a latency, it does not grow when other programs take the cores: the figure to compare."""
        with open(f"/proc/{self.process.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _proc_status(pid: int) -> dict[str, int]:
    out = {}
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            key, _, value = line.partition(":")
            if key == "VmRSS":
                out["rss_kb"] = int(value.split()[0])
            elif key == "Threads":
                out["threads"] = int(value)
    return out


def _children_rss_kb(pid: int) -> int:
    total = 0
    for task in Path(f"/proc/{pid}/task").iterdir():
        with contextlib.suppress(OSError):
            for child in (task / "children").read_text().split():
                with contextlib.suppress(OSError, KeyError):
                    total += _proc_status(int(child))["rss_kb"] + _children_rss_kb(int(child))
    return total


@contextlib.contextmanager
def serve(app_dir: Path = REPO, extra: tuple[str, ...] = ()) -> Iterator[ServerProcess]:
    """Start ``python -m app`` from ``app_dir`` and wait until it answers; stop it on exit."""
    port = free_port()
    env = {**os.environ, "PYTHONPATH": str(app_dir)}
    process = subprocess.Popen(
        [sys.executable, "-m", "app", "--port", str(port), *extra],
        cwd=app_dir,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 60
        while True:
            if process.poll() is not None:
                raise RuntimeError(f"the server exited with status {process.returncode}")
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=1):
                    break
            except OSError:
                if time.monotonic() > deadline:
                    raise RuntimeError("the server did not answer within 60 s") from None
                time.sleep(0.2)
        yield ServerProcess(process, port)
    finally:
        process.terminate()
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


# -- clients ------------------------------------------------------------------------------------------


async def ready_client(url: str, timeout: float = 60.0, local_address: str | None = None) -> ViserClient:
    """A connected client whose whole GUI has arrived (the torque table, and the lab built last);
    ``local_address`` (another loopback address, "127.0.0.2") makes it another address's tab."""
    client = ViserClient(url, local_address=local_address)
    await client.connect()
    await client.wait_for(lambda: _has(client, "GuiHtmlMessage", contains=TORQUE_TABLE), timeout)
    run = HEAVY_BUTTONS["run"]  # in English, or as the tests' pseudo-language shows it (lessons.i18n)
    await client.wait_for(
        lambda: any(_has(client, "GuiButtonMessage", label=label) for label in (run, f"⟦{run}⟧")), timeout
    )
    await asyncio.sleep(0.5)  # the lab's callbacks are attached just after its last button is sent
    return client


def _has(client: ViserClient, kind: str, **which: str) -> bool:
    try:
        client.find(kind, **which)
    except KeyError:
        return False
    return True


async def connect_all(url: str, n: int, at_once: int = 4) -> list[ViserClient]:
    """``n`` ready clients, ``at_once`` connecting at a time (as a hall arrives, not in one instant)."""
    gate = asyncio.Semaphore(at_once)

    async def one() -> ViserClient:
        async with gate:
            return await ready_client(url)

    return list(await asyncio.gather(*(one() for _ in range(n))))


async def close_all(clients: list[ViserClient]) -> None:
    await asyncio.gather(*(c.close() for c in clients), return_exceptions=True)


async def slider_round_trips(
    client: ViserClient,
    rate: float,
    seconds: float,
    stamps: list[tuple[float, float]],
    own: set[str] | None = None,
) -> int:
    """Move θ1 at ``rate`` Hz for ``seconds``; append (send time, round trip ms) to ``stamps``.

    ``own``: only these uuids are the client's (an explorer's own view beside the lecture's).
    Returns the number of moves whose torque update did not come back within REPLY_TIMEOUT."""
    slider, table = own_controls(client, own)
    rng = random.Random(id(client))
    await asyncio.sleep(rng.random() / rate)  # students do not move in step
    # From where the slider is (an explorer's starts at the lecture's θ1): a move to the same value
    # changes nothing and would wait for an answer that never comes.
    lost, value, end = 0, client.elements[slider].value, time.perf_counter() + seconds
    while (start := time.perf_counter()) < end:
        value = rng.choice([v for v in range(0, 171, 5) if v != value])  # cos θ1 is one-to-one here
        waiting = asyncio.ensure_future(client.wait_message(update_of(table), REPLY_TIMEOUT))
        await asyncio.sleep(0)  # the waiter is registered before the send
        await client.send(slider, float(value))
        try:
            arrived = await waiting
            stamps.append((start, 1e3 * (arrived - start)))
        except (TimeoutError, ConnectionError):
            lost += 1
        await asyncio.sleep(max(0.0, start + 1.0 / rate - time.perf_counter()))
    return lost


def own_controls(client: ViserClient, own: set[str] | None = None) -> tuple[str, str]:
    """(θ1 slider, torque table) of a client, among the uuids ``own`` when given."""
    if own is None:
        return client.find("GuiSliderMessage", THETA1), client.find("GuiHtmlMessage", contains=TORQUE_TABLE)

    def pick(kind: str, ok: Callable[[GuiElement], bool]) -> str:
        return next(u for u, e in client.elements.items() if u in own and e.kind == kind and ok(e))

    return (
        pick("GuiSliderMessage", lambda e: e.props.get("label") == THETA1),
        pick("GuiHtmlMessage", lambda e: TORQUE_TABLE in e.text),
    )


async def press_heavy(client: ViserClient, which: str, timeout: float, own: set[str] | None = None) -> float:
    """Press the lab's design/run button; seconds until the lab's final message (nan if none came).

    ``own``: only these uuids are the client's (an explorer's own view beside the lecture's)."""
    mine = lambda uuid: own is None or uuid in own  # noqa: E731
    button = next(
        u
        for u, el in client.elements.items()
        if mine(u) and el.kind == "GuiButtonMessage" and el.props.get("label") == HEAVY_BUTTONS[which]
    )
    messages = [
        uuid
        for uuid, el in client.elements.items()
        if mine(uuid) and (el.kind == "GuiMarkdownMessage" or el.kind == "GuiHtmlMessage")
    ]

    def final(m: dict) -> bool:
        if m.get("type") != "GuiUpdateMessage" or m.get("uuid") not in messages:
            return False
        updates = m.get("updates", {})
        text = str(updates.get("content", updates.get("_markdown", "")))
        return any(marker in text for marker in HEAVY_DONE)

    start = time.perf_counter()
    waiting = asyncio.ensure_future(client.wait_message(final, timeout))
    await asyncio.sleep(0)
    await client.send(button, True)
    try:
        return await waiting - start
    except (TimeoutError, ConnectionError):
        return float("nan")


# -- scenarios ----------------------------------------------------------------------------------------


def _mb(kb: int) -> float:
    return kb / 1024


async def sliders(server: ServerProcess, n: int, rate: float, seconds: float) -> None:
    before = server.status()
    t0 = time.perf_counter()
    clients = await connect_all(server.url, n)
    connected = time.perf_counter() - t0
    await asyncio.sleep(1.0)
    during = server.status()
    stamps: list[tuple[float, float]] = []
    cpu, ours = server.cpu_seconds(), time.process_time()
    lost = await asyncio.gather(*(slider_round_trips(c, rate, seconds, stamps) for c in clients))
    cpu, ours = server.cpu_seconds() - cpu, time.process_time() - ours
    await close_all(clients)
    await asyncio.sleep(3.0)
    after = server.status()
    per_client = _mb(during["rss_kb"] - before["rss_kb"]) / n
    print(
        f"{n:4d} clients at {rate:g} Hz: {summary([ms for _, ms in stamps])}, "
        f"{len(stamps) / seconds:5.0f} updates/s, {sum(lost)} lost; "
        f"server CPU {1e3 * cpu / max(1, len(stamps)):.2f} ms per update ({cpu / seconds:.0%} of a core; "
        f"the clients' decoding {ours / seconds:.0%})"
    )
    print(
        f"      connect {connected:5.1f} s; RSS {_mb(before['rss_kb']):.0f} -> "
        f"{_mb(during['rss_kb']):.0f} MB "
        f"({per_client:.2f} MB/client) -> {_mb(after['rss_kb']):.0f} MB after all left; threads "
        f"{before['threads']} -> {during['threads']} -> {after['threads']}"
    )


async def quiet_cpu_rate(server: ServerProcess, window: float = 2.0, timeout: float = 90.0) -> float:
    """The server's CPU rate (s per s) once its start-up work (sympy, the control lab's warm-up) and the
    views just built are done: the lowest of successive windows, after two alike."""
    rates: list[float] = []
    deadline = time.perf_counter() + timeout
    while time.perf_counter() < deadline:
        cpu = server.cpu_seconds()
        await asyncio.sleep(window)
        rates.append((server.cpu_seconds() - cpu) / window)
        if len(rates) >= 2 and rates[-1] < 0.2 and abs(rates[-1] - rates[-2]) < 0.02:
            break
    return min(rates)


async def idle_tabs(server: ServerProcess, n: int, rate: float, seconds: float) -> None:
    """One tab moving its slider at ``rate`` Hz, alone and then with ``n`` other tabs connected (idle):
    its round trip and the server's CPU time per update, both ways, and their ratios."""
    mover = await ready_client(server.url)
    figures = {}
    others: list[ViserClient] = []
    for label, count in (("alone", 0), (f"with {n} tabs", n)):
        if count:
            others = await connect_all(server.url, count)
        idle = await quiet_cpu_rate(server)  # what the server spends with nobody moving, CPU s per s
        stamps: list[tuple[float, float]] = []
        cpu, t0 = server.cpu_seconds(), time.perf_counter()
        lost = await slider_round_trips(mover, rate, seconds, stamps)
        cpu = server.cpu_seconds() - cpu - idle * (time.perf_counter() - t0)
        ms = [m for _, m in stamps]
        figures[label] = (percentile(ms, 0.5), 1e3 * cpu / max(1, len(stamps)))
        print(f"  one tab at {rate:g} Hz, {label:>13}: {summary(ms)}, {lost} lost; server CPU "
              f"{figures[label][1]:.2f} ms per update (idle {1e3 * idle:.0f} ms/s taken out)")  # fmt: skip
    (a50, acpu), (b50, bcpu) = figures.values()
    print(f"  ratio with/alone: round trip p50 {b50 / a50:.2f}x, server CPU per update {bcpu / acpu:.2f}x")
    await close_all([mover, *others])


async def heavy(
    server: ServerProcess, n: int, heavy_clients: int, which: str, rate: float, seconds: float
) -> None:
    movers = await connect_all(server.url, n)
    pressers = await connect_all(server.url, heavy_clients)
    await asyncio.sleep(1.0)
    stamps: list[tuple[float, float]] = []
    warmup = 4.0
    loops = [asyncio.ensure_future(slider_round_trips(c, rate, warmup + seconds, stamps)) for c in movers]
    await asyncio.sleep(warmup)
    pressed, cpu = time.perf_counter(), server.cpu_seconds()
    times = await asyncio.gather(*(press_heavy(c, which, seconds) for c in pressers))
    finished, cpu = time.perf_counter(), server.cpu_seconds() - cpu
    workers_mb = _mb(server.status()["children_rss_kb"])
    lost = await asyncio.gather(*loops)
    await close_all(movers + pressers)
    base = [ms for t, ms in stamps if t < pressed]
    busy = [ms for t, ms in stamps if pressed <= t < finished]
    done = sorted(t for t in times if t == t)
    print(f"{n} clients moving sliders at {rate:g} Hz, {heavy_clients} pressing {HEAVY_BUTTONS[which]!r}:")
    print(f"  before the press     {summary(base)}")
    print(f"  heavy jobs in flight {summary(busy)}")
    if base and busy:
        ratio = percentile(busy, 0.95) / percentile(base, 0.95)
        print(f"  p95 ratio in flight / before: {ratio:.2f}; {sum(lost)} slider moves lost")
    if done:
        print(
            f"  heavy jobs finished: {len(done)} of {heavy_clients}, first after {done[0]:.1f} s, "
            f"median {percentile(done, 0.5):.1f} s, last {done[-1]:.1f} s"
        )
    else:
        print(f"  no heavy job finished within {seconds:g} s")
    print(
        f"  server process CPU while jobs were in flight: {cpu:.1f} s in {finished - pressed:.1f} s "
        f"(job worker processes: {workers_mb:.0f} MB RSS in all)"
    )


async def connect_cycles(server: ServerProcess, cycles: int) -> None:
    """Open a tab and close it at once, ``cycles`` times in two halves: what is left behind?

    A leak grows with each half; the first-use costs (viser's thread pool, caches) only come once."""
    before = server.status()
    after = []
    for half in (cycles // 2, cycles - cycles // 2):
        for _ in range(half):
            client = ViserClient(server.url)
            await client.connect()
            await client.close()
        await asyncio.sleep(8.0)  # let the server finish building (and freeing) the last views
        after.append(server.status())
    print(
        f"{cycles} connect-and-close cycles, two halves: threads {before['threads']} -> "
        f"{after[0]['threads']} -> {after[1]['threads']}, RSS {_mb(before['rss_kb']):.0f} -> "
        f"{_mb(after[0]['rss_kb']):.0f} -> {_mb(after[1]['rss_kb']):.0f} MB"
    )


LECTURE_TOKEN = "bench-lecture-token-0123456789"
# After a hall has left: the callback pool's idle threads have gone and the memory trim has run.
SETTLE = callback_pool.IDLE_SECONDS + memory.QUIET_SECONDS + 1.0


Move = Callable[[float], Awaitable[tuple[float, float | None]]]  # θ1 in deg -> (sent, arrived | None)


def in_process_move(teacher: ViserClient) -> Move:
    """The teacher's slider move, from a client of this process: (send time, torque update's arrival)."""
    slider, table = own_controls(teacher)

    async def move(value: float) -> tuple[float, float | None]:
        waiting = asyncio.ensure_future(teacher.wait_message(update_of(table), REPLY_TIMEOUT))
        await asyncio.sleep(0)  # the waiter is registered before the send
        start = time.perf_counter()
        await teacher.send(slider, value)
        try:
            return start, await waiting
        except (TimeoutError, ConnectionError):
            return start, None

    return move


def _teacher_process(url: str, conn: Any) -> None:
    async def serve_moves() -> None:
        teacher = await ready_client(url)
        move = in_process_move(teacher)
        loop = asyncio.get_running_loop()
        conn.send("ready")
        while (value := await loop.run_in_executor(None, conn.recv)) is not None:
            conn.send(await move(value))
        await teacher.close()

    asyncio.run(serve_moves())


class TeacherProcess:
    """The teacher's page as a process of its own, moving θ1 when told (``perf_counter`` is the
    machine's monotonic clock: its send times compare with this process's arrival times)."""

    def __init__(self, url: str) -> None:
        context = multiprocessing.get_context("spawn")
        self._conn, child = context.Pipe()
        self._process = context.Process(target=_teacher_process, args=(url, child), daemon=True)
        self._process.start()

    async def ready(self, timeout: float = 90.0) -> None:
        loop = asyncio.get_running_loop()
        if not await loop.run_in_executor(None, self._conn.poll, timeout):
            raise RuntimeError(f"the teacher's process was not ready within {timeout:g} s")
        assert self._conn.recv() == "ready"

    async def move(self, value: float) -> tuple[float, float | None]:
        self._conn.send(value)
        return await asyncio.get_running_loop().run_in_executor(None, self._conn.recv)

    async def close(self) -> None:
        with contextlib.suppress(OSError):  # it may have gone already
            self._conn.send(None)
        await asyncio.get_running_loop().run_in_executor(None, self._process.join, 10)
        if self._process.is_alive():
            self._process.terminate()


async def teacher_moves(
    move: Move,
    table: str,
    followers: list[ViserClient],
    moves: int,
    steps: Iterator[int],
    defer: bool = False,
) -> tuple[list, list]:
    """The teacher moves θ1 ``moves`` times, one at a time, to the angles ``steps`` numbers: (teacher's
    round trips, followers' latencies) in ms, each from the send to the torque table's (uuid ``table``)
    update arriving. ``defer``: the followers keep what arrives undecoded (with its arrival time) until
    the teacher's update has come back, so that their decoding does not take the cores the server and
    the teacher's page share: in a hall each student's device decodes on its own."""
    mine, theirs = [], []
    pause = random.Random(moves)
    for _ in range(moves):
        waits = [asyncio.ensure_future(c.wait_message(update_of(table), REPLY_TIMEOUT)) for c in followers]
        if defer:
            for c in followers:
                c.hold()
        await asyncio.sleep(0)
        start, arrived = await move(float(5 * (next(steps) % 30) + 5))
        if defer:
            for c in followers:
                await c.release()
        if arrived is not None:
            mine.append(1e3 * (arrived - start))
        for t in await asyncio.gather(*waits, return_exceptions=True):
            if isinstance(t, float):
                theirs.append(1e3 * (t - start))
        await asyncio.sleep(0.2 + 0.3 * pause.random())  # not in step with any periodic work
    return mine, theirs


async def lecture(
    server: ServerProcess,
    n: int,
    explorers: int,
    rate: float,
    seconds: float,
    moves: int,
    in_process: bool,
    halls: int,
) -> None:
    base = server.status()
    url = f"{server.url}/teach/{LECTURE_TOKEN}"
    # The lecture's torque table has one uuid on every page: a follower's copy names the teacher's.
    probe = await ready_client(server.url)
    table = own_controls(probe)[1]
    await probe.close()
    teacher: ViserClient | TeacherProcess
    if in_process:
        teacher = await ready_client(url)
        move = in_process_move(teacher)
    else:
        teacher = TeacherProcess(url)
        await teacher.ready()
        move = teacher.move
    where = "in the followers' process" if in_process else "a process of its own"
    steps = itertools.count()  # one sequence over all the teacher's moves: each differs from the last
    await teacher_moves(move, table, [], 5, steps)  # first renders (caches, the side tabs) are not the figure
    await quiet_cpu_rate(server)  # the server's start-up work (the control lab's warm-up) is done
    alone, _ = await teacher_moves(move, table, [], moves, steps)
    print(f"teacher ({where}) alone {summary(alone)}")
    before = server.status()
    followers = await connect_all(server.url, n)
    await quiet_cpu_rate(server)  # the hall has arrived: every follower's page is built and disabled
    during = server.status()
    cpu, ours = server.cpu_seconds(), time.process_time()
    with_hall, latencies = await teacher_moves(move, table, followers, moves, steps)
    cpu, ours = server.cpu_seconds() - cpu, time.process_time() - ours
    print(f"{n} followers, per follower   {summary(latencies)}")
    print(f"teacher with {n} followers    {summary(with_hall)}")
    if alone and with_hall:
        ratio = percentile(with_hall, 0.5) / percentile(alone, 0.5)
        print(
            f"  teacher's median round trip with the hall / alone: {ratio:.2f}; CPU per teacher move: "
            f"server {1e3 * cpu / moves:.1f} ms, the {n} followers {1e3 * ours / moves:.1f} ms"
        )
    # The same, the followers decoding only once the teacher's update is back: what the laptop
    # itself (server and teacher's page) makes of the hall, without the simulated devices' work.
    deferred, latencies = await teacher_moves(move, table, followers, moves, steps, defer=True)
    print(f"  {n} followers, decoding deferred: per follower {summary(latencies)}")
    print(f"  teacher, the followers' decoding deferred {summary(deferred)}")
    if alone and deferred:
        ratio = percentile(deferred, 0.5) / percentile(alone, 0.5)
        print(f"  teacher's median, decoding deferred / alone: {ratio:.2f}")
    print(
        f"  RSS {_mb(before['rss_kb']):.0f} -> {_mb(during['rss_kb']):.0f} MB with {n} followers "
        f"({_mb(during['rss_kb'] - before['rss_kb']) / n:.2f} MB per follower); threads "
        f"{before['threads']} -> {during['threads']}"
    )
    # Some step out to explore and move their own sliders while the others follow.
    out = followers[:explorers]
    owns = await explore_all(out)
    await asyncio.sleep(2.0)
    explored = server.status()
    stamps: list[tuple[float, float]] = []
    cpu, ours = server.cpu_seconds(), time.process_time()
    lost = await asyncio.gather(
        *(slider_round_trips(c, rate, seconds, stamps, own) for c, own in zip(out, owns, strict=True))
    )
    cpu, ours = server.cpu_seconds() - cpu, time.process_time() - ours
    print(
        f"{explorers} explorers at {rate:g} Hz, {n - explorers} following: "
        f"{summary([ms for _, ms in stamps])}, "
        f"{sum(lost)} lost; RSS {_mb(explored['rss_kb']):.0f} MB "
        f"({_mb(explored['rss_kb'] - during['rss_kb']) / max(1, explorers):.2f} MB per explorer's own view)\n"
        f"  server CPU {1e3 * cpu / max(1, len(stamps)):.2f} ms per update ({cpu / seconds:.0%} of a core; "
        f"the clients' decoding {ours / seconds:.0%})"
    )
    # Ten explorers press "Design the trajectory" together while the other explorers move sliders.
    designers = min(10, explorers // 2)
    if designers:
        stamps = []
        movers = list(zip(out[designers:], owns[designers:], strict=True))
        loops = [
            asyncio.ensure_future(slider_round_trips(c, rate, 4.0 + 30.0, stamps, own)) for c, own in movers
        ]
        await asyncio.sleep(4.0)
        pressed = time.perf_counter()
        times = await asyncio.gather(
            *(
                press_heavy(c, "design", 30.0, own)
                for c, own in zip(out[:designers], owns[:designers], strict=True)
            )
        )
        finished = time.perf_counter()
        await asyncio.gather(*loops)
        busy = [ms for t, ms in stamps if pressed <= t < finished]
        done = sorted(t for t in times if t == t)
        print(
            f"{designers} explorers designing a trajectory, {len(movers)} moving sliders: "
            f"{summary(busy)}; designs done {len(done)} of {designers}"
            + (f", last after {done[-1]:.1f} s" if done else "")
        )
    await close_all(followers)
    # The teacher alone once more, the hall gone: how far the machine drifted over the run (the ratio
    # above compares two measurements minutes apart on shared cores).
    await asyncio.sleep(8.0)
    await quiet_cpu_rate(server)
    again, _ = await teacher_moves(move, table, [], moves, steps)
    print(f"teacher alone again, the hall gone {summary(again)}")
    if alone and with_hall and again:
        ratio = percentile(with_hall, 0.5) / percentile(alone + again, 0.5)
        print(f"  teacher's median with the hall / alone before and after: {ratio:.2f}")
    if alone and deferred and again:
        ratio = percentile(deferred, 0.5) / percentile(alone + again, 0.5)
        print(f"  teacher's median, decoding deferred / alone before and after: {ratio:.2f}")
    await teacher.close()
    await asyncio.sleep(SETTLE)
    after = [server.status()]
    # More halls come, explore and leave: what one left behind keeps growing hall after hall if it
    # leaked; viser's callback pool (up to 32 idle threads) and the allocator's arenas stay once grown.
    for _ in range(halls - 1):
        hall = await connect_all(server.url, n)
        await explore_all(hall[:explorers])
        await close_all(hall)
        await asyncio.sleep(SETTLE)
        after.append(server.status())
    print(
        f"  after all left: RSS {_mb(base['rss_kb']):.0f} MB at start, {_mb(before['rss_kb']):.0f} with "
        f"the teacher only, after each hall "
        + " -> ".join(f"{_mb(a['rss_kb']):.0f}" for a in after)
        + f" MB; threads {base['threads']}, {before['threads']}, after each hall "
        + " -> ".join(str(a["threads"]) for a in after)
    )


def _hall_process(url: str, n: int, explorers: int) -> None:
    async def visit() -> None:
        hall = await connect_all(url, n)
        await explore_all(hall[:explorers])
        await asyncio.sleep(1.0)
        await close_all(hall)

    asyncio.run(visit())


def memory_halls(n: int, explorers: int, halls: int) -> None:
    """The lecture's server in this process, halls in a process of their own (each: ``n`` come,
    ``explorers`` explore, all leave): after each, once quiet, what is still allocated in Python
    (``sys.getallocatedblocks``, objects the collector tracks), the views and threads, and the RSS.
    What a hall left alive grows hall after hall; the allocator's arenas, grown once, do not."""
    import gc
    import warnings

    from app.__main__ import CLOSED_CONNECTION
    from app.server import start

    warnings.filterwarnings("ignore", CLOSED_CONNECTION, UserWarning)  # as python -m app does

    port = free_port()
    app = start(port=port, lecture=True, token=LECTURE_TOKEN)
    context = multiprocessing.get_context("spawn")

    def measure(label: str) -> None:
        time.sleep(SETTLE)  # the trim and the idle threads
        gc.collect()
        status = _proc_status(os.getpid())
        print(
            f"  {label:14s} Python blocks {sys.getallocatedblocks():8d}, objects {len(gc.get_objects()):7d}, "
            f"views {len(app.views)}, threads {status['threads']:3d}, RSS {_mb(status['rss_kb']):4.0f} MB"
        )

    try:
        app.warming.join()  # the control lab's warm-up is not what a hall leaves
        measure("at start")
        for k in range(halls):
            hall = context.Process(target=_hall_process, args=(f"ws://127.0.0.1:{port}", n, explorers))
            hall.start()
            hall.join()
            measure(f"after hall {k + 1}")
    finally:
        app.stop()


async def explore_all(clients: list[ViserClient]) -> list[set[str]]:
    """Each follower presses "Explore on my own"; once every own view has arrived whole, their uuids."""
    known = [set(c.elements) for c in clients]
    for c in clients:
        await c.send(c.find("GuiButtonMessage", "Explore on my own"), True)
    for c, k in zip(clients, known, strict=True):
        await c.wait_for(lambda c=c, k=k: _own_view(c, k), 60)
    return [set(c.elements) - k for c, k in zip(clients, known, strict=True)]


def _own_view(client: ViserClient, known: set[str]) -> bool:
    """Whether an explorer's own view has arrived whole (its torque table, and the lab built last)."""
    new = [e for u, e in client.elements.items() if u not in known]
    return any(TORQUE_TABLE in e.text for e in new) and any(
        e.kind == "GuiButtonMessage" and e.props.get("label") == HEAVY_BUTTONS["run"] for e in new
    )


def main(argv: list[str] | None = None) -> int:
    title = (__doc__ or "").split("\n\n")[0]
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.load", description=title)
    ap.add_argument(
        "--scenario", choices=("sliders", "heavy", "connect", "tabs", "lecture", "memory"), default="sliders"
    )
    ap.add_argument("--clients", type=int, nargs="+", default=[10, 50, 100], help="slider clients")
    ap.add_argument("--rate", type=float, default=5.0, help="slider moves per second per client (5)")
    ap.add_argument("--seconds", type=float, default=10.0, help="length of each measurement, s (10)")
    ap.add_argument("--heavy", choices=tuple(HEAVY_BUTTONS), default="design")
    ap.add_argument("--heavy-clients", type=int, default=10)
    ap.add_argument("--cycles", type=int, default=300, help="connect scenario: connect-and-close cycles")
    ap.add_argument("--explorers", type=int, default=30, help="lecture scenario: followers who explore")
    ap.add_argument("--moves", type=int, default=20, help="lecture scenario: the teacher's slider moves")
    ap.add_argument(
        "--teacher-in-process",
        action="store_true",
        help="lecture scenario: the teacher's client in the followers' event loop (its round trip then "
        "includes waiting behind their decoding)",
    )
    ap.add_argument("--halls", type=int, default=3, help="lecture scenario: halls that come and leave (3)")
    ap.add_argument("--app-dir", type=Path, default=REPO, help="checkout whose `python -m app` is served")
    ap.add_argument("--server-arg", action="append", default=[], help="extra argument for python -m app")
    a = ap.parse_args(argv)
    if any(n < 1 for n in a.clients) or a.rate <= 0 or a.seconds <= 0 or a.halls < 1 or a.moves < 1:
        ap.error("--clients, --rate, --seconds, --halls and --moves must be positive")
    if a.explorers < 0 or a.heavy_clients < 0:
        ap.error("--explorers and --heavy-clients must be 0 or more")
    if a.scenario == "memory":
        n = a.clients[0]
        print(
            f"the lecture's server in this process; {a.halls} halls of {n}, {min(a.explorers, n)} exploring"
        )
        memory_halls(n, min(a.explorers, n), a.halls)
        return 0
    print(f"server: python -m app from {a.app_dir} {' '.join(a.server_arg)}; {os.cpu_count()} cores")
    for n in a.clients if a.scenario != "connect" else [0]:
        # Other programs on the machine take cores too: their load is printed beside each figure.
        print(f"  (load average before: {os.getloadavg()[0]:.1f})")
        extra = tuple(a.server_arg)
        if a.scenario == "lecture":
            extra += ("--lecture", "--token", LECTURE_TOKEN)
        with serve(a.app_dir, extra) as server:
            if a.scenario == "sliders":
                asyncio.run(sliders(server, n, a.rate, a.seconds))
            elif a.scenario == "tabs":
                asyncio.run(idle_tabs(server, n, a.rate, a.seconds))
            elif a.scenario == "heavy":
                seconds = max(a.seconds, 30.0)  # long enough for some designs to finish
                asyncio.run(heavy(server, n, a.heavy_clients, a.heavy, a.rate, seconds))
            elif a.scenario == "lecture":
                explorers = min(a.explorers, n)
                asyncio.run(
                    lecture(server, n, explorers, a.rate, a.seconds, a.moves, a.teacher_in_process, a.halls)
                )
            else:
                asyncio.run(connect_cycles(server, a.cycles))
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("load", main))
