"""A hall voting on one server, printed: ``python -m tests.benchmarks.vote --voters 100 [--json]``.

``python -m app --lecture`` runs in a process of its own (``tests.benchmarks.load.serve``); the teacher who
moves θ1 is a process of its own too (``TeacherProcess``, as in a hall: the students' devices decode
their copies, not the teacher's browser), a second teacher's page in this process watches the panel's
live count, and ``--voters`` light clients (``tests.support.viser_client``) follow. Figures:

- the vote's latency: from a follower's vote sent to the teacher's panel showing it. The panel shows a
  count; the k-th vote sent is taken as shown when the count first reaches k (a vote overtaken by a
  later one is then charged the later one's wait: the figure is an upper bound). Each follower votes
  once in the first vote and once in the revote, at a random moment of ``--seconds`` each;
- ``sent``: the votes sent; ``counted``: the votes the panel counted at each vote's close, summed (one per
  tab per vote: equal to ``sent`` when none was lost);
- the followers' mirror latency (from the teacher's θ1 move to each follower's torque table update),
  with no vote open and then during the votes, in the same run, and their ratio.

Latencies move with whatever else runs on the machine: the load average is printed with the figures.
"""

from __future__ import annotations

import argparse
import asyncio
import itertools
import json
import os
import random
import re
import sys
import time

from tests.benchmarks import results as recorded
from tests.benchmarks.load import (
    LECTURE_TOKEN,
    ServerProcess,
    TeacherProcess,
    close_all,
    connect_all,
    own_controls,
    percentile,
    quiet_cpu_rate,
    ready_client,
    serve,
    teacher_moves,
)
from tests.support.viser_client import ViserClient

COUNT = re.compile(r"data-vote-count='(\d+)'")
PHASE = re.compile(r"data-vote-phase='(\w+)'")


def _stats(values: list[float]) -> dict[str, float]:
    return {
        "p50_ms": round(percentile(values, 0.5), 1),
        "p95_ms": round(percentile(values, 0.95), 1),
        "max_ms": round(max(values), 1) if values else float("nan"),
        "n": len(values),
    }


class Panel:
    """The teacher's panel as a page in this process: its buttons, and each count it showed, when."""

    def __init__(self, page: ViserClient) -> None:
        self.page = page
        self.round = page.find("GuiHtmlMessage", contains="data-vote-phase")
        self.shown: list[tuple[float, int]] = []  # (arrival, count) of each update of the round's html
        page.on_message = self._seen

    def _seen(self, message: dict) -> None:
        if message.get("type") == "GuiUpdateMessage" and message.get("uuid") == self.round:
            found = COUNT.search(str(message.get("updates", {}).get("content", "")))
            if found:
                self.shown.append((self.page.elements[self.round].updated, int(found.group(1))))

    def text(self) -> str:
        return self.page.elements[self.round].text

    async def press(self, label: str, phase: str) -> None:
        await self.page.send(self.page.find("GuiButtonMessage", label), True)
        await self.page.wait_for(lambda: f"data-vote-phase='{phase}'" in self.text(), 30)

    def counted(self) -> int:
        found = COUNT.search(self.text())
        return int(found.group(1)) if found else 0


async def _vote_box(follower: ViserClient) -> str:
    """The uuid of a follower's own "Your vote", once shown."""

    def shown() -> bool:
        try:
            return follower.elements[follower.find("GuiButtonGroupMessage", "Your vote")].props.get("visible")
        except KeyError:
            return False

    await follower.wait_for(shown, 30)
    return follower.find("GuiButtonGroupMessage", "Your vote")


async def _votes(followers: list[ViserClient], seconds: float, rng: random.Random) -> list[float]:
    """Each follower votes once at a random moment of ``seconds``; the send times, in order."""
    boxes = await asyncio.gather(*(_vote_box(f) for f in followers))
    start = time.perf_counter()
    sent: list[float] = []

    async def one(follower: ViserClient, box: str, at: float) -> None:
        await asyncio.sleep(max(0.0, start + at - time.perf_counter()))
        options = follower.elements[box].props.get("options") or ("A",)
        sent.append(time.perf_counter())
        await follower.send(box, rng.choice(list(options)))

    await asyncio.gather(*(one(f, b, rng.uniform(0, seconds)) for f, b in zip(followers, boxes, strict=True)))
    return sorted(sent)


def _latencies(sent: list[float], shown: list[tuple[float, int]]) -> list[float]:
    """The k-th vote sent against the first moment the panel counted k (ms); a vote never shown is left
    out (``counted`` says so)."""
    out = []
    for k, t in enumerate(sent, start=1):
        at = next((a for a, n in shown if n >= k and a >= t), None)
        if at is not None:
            out.append(1e3 * (at - t))
    return out


async def run(server: ServerProcess, voters: int, seconds: float, moves: int, seed: int) -> dict:
    url = f"{server.url}/teach/{LECTURE_TOKEN}"
    probe = await ready_client(server.url)
    table = own_controls(probe)[1]  # the lecture's torque table: one uuid on every page
    await probe.close()
    teacher = TeacherProcess(url)
    await teacher.ready()
    panel = Panel(await ready_client(url))
    followers = await connect_all(server.url, voters)
    steps = itertools.count()
    await teacher_moves(teacher.move, table, [], 5, steps)  # first renders are not the figure
    await quiet_cpu_rate(server)
    _, without = await teacher_moves(teacher.move, table, followers, moves, steps)
    rng = random.Random(seed)
    sent_all: list[float] = []
    latencies: list[float] = []
    counted = 0
    during: list[float] = []
    for label, phase, close_phase in (
        ("Open the vote", "voting", "closed"),
        ("Discuss with your neighbour, then revote", "revoting", "done"),
    ):
        await panel.press(label, phase)
        panel.shown.clear()
        # The teacher moves θ1 while the hall votes: the followers' mirror latency meanwhile.
        mirror = asyncio.ensure_future(
            teacher_moves(teacher.move, table, followers, max(3, moves // 2), steps)
        )
        sent = await _votes(followers, seconds, rng)
        expected = len(sent)
        await panel.page.wait_for(lambda expected=expected: panel.counted() >= expected, 10)
        latencies += _latencies(sent, panel.shown)
        sent_all += sent
        during += (await mirror)[1]
        await panel.press("Close the vote", close_phase)
        counted += panel.counted()
    await close_all([panel.page, *followers])
    await teacher.close()
    figures = {
        **{k: v for k, v in _stats(latencies).items() if k != "n"},
        "sent": len(sent_all),
        "counted": counted,
        "voters": voters,
        "seconds_per_vote": seconds,
        "mirror_without_votes": _stats(without),
        "mirror_during_votes": _stats(during),
        "load_average": os.getloadavg()[0],
    }
    if without and during:
        figures["mirror_p95_ratio"] = round(percentile(during, 0.95) / percentile(without, 0.95), 2)
    return figures


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.vote", description=__doc__.split("\n\n")[0])
    ap.add_argument("--voters", type=int, default=100, help="following tabs that vote (100)")
    ap.add_argument("--seconds", type=float, default=10.0, help="how long each vote stays open, s (10)")
    ap.add_argument("--moves", type=int, default=20, help="the teacher's θ1 moves without votes (20)")
    ap.add_argument("--seed", type=int, default=23)
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    a = ap.parse_args(argv)
    if a.voters < 1 or a.seconds <= 0 or a.moves < 1:
        ap.error("--voters, --seconds and --moves must be positive")
    with serve(extra=("--lecture", "--token", LECTURE_TOKEN)) as server:
        figures = asyncio.run(run(server, a.voters, a.seconds, a.moves, a.seed))
    if a.json:
        print(json.dumps(figures))
        return 0
    print(
        f"{a.voters} voters, each vote open {a.seconds:g} s (load average {figures['load_average']:.2f}):\n"
        f"  vote -> teacher's count: p50 {figures['p50_ms']} ms, p95 {figures['p95_ms']} ms, "
        f"max {figures['max_ms']} ms; sent {figures['sent']}, counted {figures['counted']}"
    )
    for key in ("mirror_without_votes", "mirror_during_votes"):
        s = figures[key]
        when = key[7:].replace("_", " ")
        print(f"  followers' mirror, {when}: p50 {s['p50_ms']} ms, p95 {s['p95_ms']} ms, "
              f"max {s['max_ms']} ms ({s['n']} latencies)")  # fmt: skip
    if "mirror_p95_ratio" in figures:
        print(f"  mirror p95 during the votes / without: {figures['mirror_p95_ratio']}")
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("vote", main))
