"""What one client can do to everyone else, measured: ``python -m tests.benchmarks.attacks --scenario S``.

Each scenario measures the victim alone, then under the attack, in the same server; with
``--baseline DIR`` it runs first against the checkout in DIR (e.g. ``git archive`` of the commit
before a fix) and then against this one, so that before and after are taken in one run on the same
machine. Latencies on a shared machine are noisy: the load average is printed before each.

- ``toggle`` (``--lecture``): the teacher (a process of its own) moves θ1 ``--moves`` times alone, then
  while one follower clicks "Explore on my own" and "Back to the lecture" alternately, as fast as the
  gate lets it (20 a second, each a button the page may not be showing): the teacher's round trip
  (p50/p95/max, lost) both ways and the ratio of the p95s; the server's threads under the attack.
- ``storm`` (per tab): one tab moves its θ1 slider at 2 Hz; a script in another process opens
  ``--cycles`` tabs one after the other, each closed as soon as it has sent its camera message; the
  tab's round trips before and during the storm, and how long after the storm's end the server's CPU
  was quiet again (below a fifth of a core).
- ``jobs`` (``--lecture --workers 1``): ``--explorers`` followers explore and each start a Monte Carlo
  of ``--repetitions``; then the teacher presses "Run the identification": how long until the lab says
  it started (or what place in line it says, up to ``--seconds``).

    python -m tests.benchmarks.attacks --scenario toggle --baseline /tmp/before
    python -m tests.benchmarks.attacks --scenario storm --cycles 300 --baseline /tmp/before
    python -m tests.benchmarks.attacks --scenario jobs --explorers 6 --repetitions 2000 --baseline /tmp/before
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import itertools
import multiprocessing
import os
import sys
import time
from pathlib import Path
from typing import Any

from tests.benchmarks import results as recorded
from tests.benchmarks.load import (
    HEAVY_BUTTONS,
    LECTURE_TOKEN,
    REPO,
    ServerProcess,
    TeacherProcess,
    explore_all,
    own_controls,
    percentile,
    quiet_cpu_rate,
    ready_client,
    serve,
    slider_round_trips,
    summary,
    teacher_moves,
)
from tests.support.viser_client import ViserClient

EXPLORE, BACK = "Explore on my own", "Back to the lecture"
MONTE_CARLO = "Run the Monte Carlo"
QUIET = 0.2  # of a core: the server has drained what a storm left


def _p95(values: list[float]) -> float:
    return percentile(values, 0.95) if values else float("nan")


# -- toggle -------------------------------------------------------------------------------------------


async def toggle(server: ServerProcess, moves: int) -> None:
    await quiet_cpu_rate(server)  # as in storm
    probe = await ready_client(server.url)
    table = own_controls(probe)[1]
    await probe.close()
    teacher = TeacherProcess(f"{server.url}/teach/{LECTURE_TOKEN}")
    await teacher.ready()
    steps = itertools.count()
    await teacher_moves(teacher.move, table, [], 5, steps)  # first renders are not the figure
    await quiet_cpu_rate(server)
    alone, _ = await teacher_moves(teacher.move, table, [], moves, steps)
    student = await ready_client(server.url)
    labels = lambda: {e.props.get("label") for e in student.elements.values()}  # noqa: E731
    await student.wait_for(lambda: {EXPLORE, BACK} <= labels(), 30)  # the banner comes after the lecture
    explore, back = student.find("GuiButtonMessage", EXPLORE), student.find("GuiButtonMessage", BACK)
    clicks = 0
    stop = asyncio.Event()

    async def click_click() -> None:
        nonlocal clicks
        while not stop.is_set():
            await student.send(explore if clicks % 2 == 0 else back, True)
            clicks += 1
            await asyncio.sleep(1 / 20)  # the gate's sustained rate: more would only wait there

    attack = asyncio.ensure_future(click_click())
    await asyncio.sleep(3.0)  # the attack has taken hold
    threads = server.status()["threads"]
    t0 = time.perf_counter()
    during, _ = await teacher_moves(teacher.move, table, [], moves, steps)
    elapsed = time.perf_counter() - t0
    stop.set()
    await attack
    print(f"  teacher alone            {summary(alone)}, {moves - len(alone)} lost")
    print(f"  one follower toggling    {summary(during)}, {moves - len(during)} lost")
    print(
        f"  p95 ratio toggling/alone {_p95(during) / _p95(alone):.2f}; {clicks} clicks sent "
        f"({clicks / (elapsed + 3.0):.0f}/s); server threads under the attack {threads}"
    )
    await asyncio.gather(student.close(), teacher.close())


# -- storm --------------------------------------------------------------------------------------------


def _storm_process(url: str, cycles: int, conn: Any) -> None:
    async def storm() -> None:
        for _ in range(cycles):
            client = ViserClient(url)
            with contextlib.suppress(Exception):  # a refused or dropped tab: the next one
                await client.connect()
            await client.close()

    conn.recv()  # go
    start = time.perf_counter()
    asyncio.run(storm())
    conn.send((start, time.perf_counter()))


async def storm(server: ServerProcess, cycles: int) -> None:
    await quiet_cpu_rate(server)  # started: a tab that came earlier may have viser's own pool (fixed since)
    tab = await ready_client(server.url)
    await quiet_cpu_rate(server)
    before: list[tuple[float, float]] = []
    lost_before = await slider_round_trips(tab, 2.0, 6.0, before)
    context = multiprocessing.get_context("spawn")
    conn, child = context.Pipe()
    process = context.Process(target=_storm_process, args=(server.url, cycles, child), daemon=True)
    process.start()
    loop = asyncio.get_running_loop()
    conn.send("go")
    during: list[tuple[float, float]] = []
    lost_during = 0
    while not conn.poll():
        lost_during += await slider_round_trips(tab, 2.0, 2.0, during)
    start, end = conn.recv()
    await loop.run_in_executor(None, process.join, 10)
    # The backlog: how long after the storm's end until the server is quiet (1 s windows).
    drained = float("nan")
    while time.perf_counter() - end < 120:
        cpu = server.cpu_seconds()
        await asyncio.sleep(1.0)
        if server.cpu_seconds() - cpu < QUIET:
            drained = time.perf_counter() - end
            break
    during = [(t, ms) for t, ms in during if start <= t <= end]
    print(f"  the other tab before     {summary([ms for _, ms in before])}, {lost_before} lost")
    print(
        f"  during {cycles} cycles ({end - start:.1f} s) "
        f"{summary([ms for _, ms in during]) if during else 'no round trip'}, {lost_during} lost"
    )
    print(f"  server quiet again {drained:.1f} s after the storm's end")
    await tab.close()


# -- jobs ---------------------------------------------------------------------------------------------


async def jobs(server: ServerProcess, explorers: int, repetitions: int, seconds: float) -> None:
    teacher = await ready_client(f"{server.url}/teach/{LECTURE_TOKEN}")
    students = [await ready_client(server.url) for _ in range(explorers)]
    known = [set(s.elements) for s in students]
    await explore_all(students)
    started = 0
    for student, k in zip(students, known, strict=True):

        def own(kind: str, label: str, student: ViserClient = student, k: set[str] = k) -> str | None:
            return next(
                (u for u, e in student.elements.items() if u not in k and e.kind == kind
                 and e.props.get("label") == label),
                None,
            )  # fmt: skip

        await student.wait_for(lambda own=own: own("GuiButtonMessage", MONTE_CARLO) is not None, 60)
        box, button = own("GuiTextMessage", "repetitions"), own("GuiButtonMessage", MONTE_CARLO)
        assert box is not None and button is not None
        await student.send(box, str(repetitions))
        await student.send(button, True)
        started += 1
    await asyncio.sleep(2.0)  # every explorer's job is queued or running
    notices = [u for u, e in teacher.elements.items() if e.kind == "GuiHtmlMessage"]
    said: list[str] = []

    def told(m: dict) -> bool:
        if m.get("type") != "GuiUpdateMessage" or m.get("uuid") not in notices:
            return False
        text = str(m.get("updates", {}).get("content", ""))
        if "in line" in text:
            said.append(text[text.find("number") : text.find("in line") + 7])
        return "Starting" in text or ("…" in text and "Queued" not in text)

    run = teacher.find("GuiButtonMessage", HEAVY_BUTTONS["run"])
    waiting = asyncio.ensure_future(teacher.wait_message(told, seconds))
    await asyncio.sleep(0)
    pressed = time.perf_counter()
    await teacher.send(run, True)
    try:
        began = f"started after {await waiting - pressed:.1f} s"
    except TimeoutError:
        began = f"not started within {seconds:g} s"
    print(
        f"  {started} explorers each started a Monte Carlo of {repetitions}; the teacher's run {began}"
        f"{'; it was told ' + said[0] if said else ''}"
    )
    await asyncio.gather(*(s.close() for s in students), teacher.close())


# -- the command --------------------------------------------------------------------------------------


def run(a: argparse.Namespace, app_dir: Path) -> None:
    extra = tuple(a.server_arg)
    if a.scenario in ("toggle", "jobs"):
        extra += ("--lecture", "--token", LECTURE_TOKEN)
    if a.scenario == "jobs":
        extra += ("--workers", "1")
    print(f"{a.scenario}: python -m app from {app_dir} {' '.join(extra[:1])}; load average "
          f"{os.getloadavg()[0]:.1f}")  # fmt: skip
    with serve(app_dir, extra) as server:
        if a.scenario == "toggle":
            asyncio.run(toggle(server, a.moves))
        elif a.scenario == "storm":
            asyncio.run(storm(server, a.cycles))
        else:
            asyncio.run(jobs(server, a.explorers, a.repetitions, a.seconds))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m tests.benchmarks.attacks", description=(__doc__ or "").split("\n")[0]
    )
    ap.add_argument("--scenario", choices=("toggle", "storm", "jobs"), required=True)
    ap.add_argument("--baseline", type=Path, help="another checkout, measured first in the same run")
    ap.add_argument("--moves", type=int, default=30, help="toggle: the teacher's moves each way (30)")
    ap.add_argument("--cycles", type=int, default=300, help="storm: tabs opened and closed (300)")
    ap.add_argument("--explorers", type=int, default=6, help="jobs: explorers starting a Monte Carlo (6)")
    ap.add_argument("--repetitions", type=int, default=2000, help="jobs: each Monte Carlo's runs (2000)")
    ap.add_argument("--seconds", type=float, default=60.0, help="jobs: how long the teacher waits (60)")
    ap.add_argument("--server-arg", action="append", default=[], help="extra argument for python -m app")
    a = ap.parse_args(argv)
    if a.moves < 1 or a.cycles < 1 or a.explorers < 0 or a.repetitions < 2 or a.seconds <= 0:
        ap.error("--moves, --cycles and --seconds must be positive, --repetitions at least 2")
    print(f"{os.cpu_count()} cores")
    for app_dir in ([a.baseline] if a.baseline else []) + [REPO]:
        run(a, app_dir)
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("attacks", main))
