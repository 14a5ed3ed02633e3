"""What each panel's render costs the server per state change, printed: ``python -m tests.benchmarks.render``.

A hall's server is bound by its one interpreter (the GIL): every student's slider move costs it the
readout, the panels' renders and viser's messages, so the figure that says how many students one
laptop serves is the server's time per change. Here the shared view of ``python -m app --shared`` (no
client connected, so viser's sending is left out) renders a run of θ1 changes, each panel alone and
then the passes as the session runs them (the primary pass at every change; the side tabs, Newton–Euler
and Properties, at most 4 times a second). Then what ``app.serving.viser_speedups`` saves: the property
assignments each pass makes, and one cast timed with viser's code and with ours (small and exact,
where two passes timed on a shared machine differ by more than it).

    python -m tests.benchmarks.render --rounds 5 --states 200
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
import time
import timeit
from collections import Counter
from collections.abc import Callable
from typing import Any

from viser import _assignable_props_api as props_api

from app.readout import Readout
from app.server import start
from app.serving import viser_speedups
from app.session import checked_read
from app.state import ArmState
from tests.benchmarks import results as recorded
from tests.support.chromium import free_port

Render = Callable[[Readout], None]
COUNTED = 20  # changes over which the property assignments are counted


def per_state(renders: list[Render], states: list[ArmState]) -> float:
    """CPU ms of this thread per state: its readout, then every render of ``renders`` (the thread's own
    time: what other programs on the machine take, or other threads holding the GIL, is not in it)."""
    t = time.thread_time()
    for state in states:
        readout = checked_read(state)
        for render in renders:
            render(readout)
    return 1e3 * (time.thread_time() - t) / len(states)


def nothing(_: Readout) -> None:
    """A render that does nothing: the loop's own cost, taken out of each panel's."""


def casts_per_pass(renders: list[Render], states: list[ArmState]) -> list[Any]:
    """The type hint of every property assignment ``renders`` make over ``states``."""
    hints: list[Any] = []
    installed = props_api.AssignablePropsBase._cast_value_recursive

    def counting(self: Any, hint: Any, value: Any, prop_name: str) -> Any:
        hints.append(hint)
        return installed(self, hint, value, prop_name)

    props_api.AssignablePropsBase._cast_value_recursive = counting  # type: ignore[method-assign]
    try:
        per_state(renders, states)
    finally:
        props_api.AssignablePropsBase._cast_value_recursive = installed  # type: ignore[method-assign]
    return hints


def cast_seconds(cast: Callable[..., Any], hint: Any, n: int = 2000) -> float:
    """Seconds ``cast`` takes on one value of type ``hint`` (the best of five timings)."""
    value = {str: "<div>1.23</div>", float: 1.0, bool: True}.get(hint, (1.0, 0.0, 0.0, 0.0))
    holder: Any = type("Holder", (), {"_cast_value_recursive": cast})()  # its recursion calls the same
    return (
        min(timeit.repeat(lambda: holder._cast_value_recursive(hint, value, "content"), number=n, repeat=5))
        / n
    )


def main(argv: list[str] | None = None) -> int:
    title = (__doc__ or "").split("\n\n")[0]
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.render", description=title)
    ap.add_argument("--rounds", type=int, default=5, help="rounds of the measurement (5)")
    ap.add_argument("--states", type=int, default=200, help="θ1 changes per measurement (200)")
    a = ap.parse_args(argv)
    if a.rounds < 1 or a.states < 2:
        ap.error("--rounds must be at least 1 and --states at least 2")
    app = start(port=free_port(), shared=True)
    try:
        app.warming.join()  # the control lab's warm-up would share the GIL
        session = app.views[-1].session
        session.wait_rendered()  # its worker renders no more: the state does not change below
        subscribers = list(session._subscribers)
        primary = [s.render for s in subscribers if not s.every]
        side = [s.render for s in subscribers if s.every]
        rest = ArmState(qd=(0.5, -0.2))
        states = [dataclasses.replace(rest, q=(0.1 + 0.01 * i, 0.3)) for i in range(a.states)]
        per_state(primary + side, states)  # warm: caches, and every node at the run's angles
        median = statistics.median
        panels: dict[str, list[float]] = {}
        passes: dict[str, list[float]] = {"loop": [], "primary": [], "side": []}
        for _ in range(a.rounds):
            passes["loop"].append(per_state([nothing], states))
            passes["primary"].append(per_state(primary, states))
            passes["side"].append(per_state(side, states))
            for render in primary + side:
                panels.setdefault(getattr(render, "__qualname__", repr(render)), []).append(
                    per_state([render], states)
                )
        loop = median(passes["loop"])
        print(f"{a.states} θ1 changes, {a.rounds} rounds, medians of this thread's CPU ms per change:")
        for name, times in panels.items():
            print(f"  {name:32s} {median(times) - loop:6.3f}")
        print(f"  {'the readout (checked_read)':32s} {loop:6.3f}")
        print(
            f"  the primary pass {median(passes['primary']):.3f}, the side tabs' {median(passes['side']):.3f}"
        )
        print("viser's property cast, with its code and with ours (app.serving.viser_speedups):")
        counted = states[:COUNTED]
        for name, renders in (("primary", primary), ("side tabs", side)):
            hints = Counter(casts_per_pass(renders, counted))
            saved = sum(
                n
                * (
                    cast_seconds(viser_speedups.ORIGINAL, h)
                    - cast_seconds(viser_speedups.cast_value_recursive, h)
                )
                for h, n in hints.items()
            )
            print(
                f"  {name:9s} pass: {hints.total() / COUNTED:4.1f} a change, "
                f"~{1e3 * saved / COUNTED:.3f} ms saved by ours"
            )
    finally:
        app.stop()
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("render", main))
