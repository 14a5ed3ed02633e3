"""What the 3D view's words cost the server beside the arm's drawing: ``python -m tests.benchmarks.layout``.

The shared view of ``python -m app --shared`` (no client connected: viser's sending left out). First each
render alone over a run of θ1 changes, this thread's CPU ms a change (medians of the rounds): the scene's
(``ArmScene.render``: the arm's drawing) and the description's (``SceneDescription.render``: the words,
the tip's position, the HTML when they changed), unpaced. Then a drag as the session runs it: ``--rate``
changes a second for ``--seconds`` s, counting the scene's renders and the description's renders and
sends (paced at ``app.panels.arm.description.EVERY``), and the CPU ms the description took in all.

    python -m tests.benchmarks.layout --rounds 5 --states 200 [--json]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import sys
import time

from app.readout import Readout
from app.server import start
from app.session import checked_read
from app.state import ArmState
from tests.support.chromium import free_port


def per_state(render, states: list[ArmState]) -> float:
    """CPU ms of this thread per state: the readout, then ``render``."""
    t = time.thread_time()
    for state in states:
        render(checked_read(state))
    return 1e3 * (time.thread_time() - t) / len(states)


def main(argv: list[str] | None = None) -> int:
    title = (__doc__ or "").split("\n\n")[0]
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.layout", description=title)
    ap.add_argument("--rounds", type=int, default=5, help="rounds of the measurement (5)")
    ap.add_argument("--states", type=int, default=200, help="θ1 changes per measurement (200)")
    ap.add_argument("--rate", type=float, default=40.0, help="changes a second of the drag (40)")
    ap.add_argument("--seconds", type=float, default=3.0, help="length of the drag, s (3)")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    a = ap.parse_args(argv)
    if a.rounds < 1 or a.states < 2 or a.rate <= 0 or a.seconds <= 0:
        ap.error("--rounds >= 1, --states >= 2, --rate and --seconds > 0")
    app = start(port=free_port(), shared=True)
    try:
        app.warming.join()  # the control lab's warm-up would share the GIL
        view = app.views[-1]
        view.session.wait_rendered()
        rest = ArmState(qd=(0.5, -0.2))
        states = [dataclasses.replace(rest, q=(0.1 + 0.01 * i, 0.3)) for i in range(a.states)]
        loop = lambda _: None  # noqa: E731  # the readout alone, taken out of both
        timed = {"loop": loop, "scene": view.scene.render, "description": view.description.render}
        for render in timed.values():
            per_state(render, states)  # warm
        ms: dict[str, list[float]] = {name: [] for name in timed}
        for _ in range(a.rounds):  # alternating, in one run: the machine's load is shared by all three
            for name, render in timed.items():
                ms[name].append(per_state(render, states))
        median = {name: statistics.median(v) for name, v in ms.items()}
        spread = {name: (min(v), max(v)) for name, v in ms.items()}

        counts = {"scene": 0, "description": 0, "sent": 0}
        cpu = [0.0]
        scene_render, describe = view.scene.render, view.description.render

        def counted_scene(r: Readout) -> None:
            counts["scene"] += 1
            scene_render(r)

        def counted_description(r: Readout) -> None:
            t = time.thread_time()
            counts["description"] += 1
            before = view.description.text
            describe(r)
            counts["sent"] += view.description.text != before
            cpu[0] += time.thread_time() - t

        view.session.unsubscribe(scene_render)
        view.session.unsubscribe(describe)
        view.session.subscribe(counted_scene)
        view.session.subscribe(counted_description, every=0.5)
        n = round(a.rate * a.seconds)
        start_at = time.monotonic()
        for i in range(n):
            view.session.update(lambda s, i=i: dataclasses.replace(s, q=(0.01 * i, 0.3)))
            time.sleep(max(0.0, start_at + (i + 1) / a.rate - time.monotonic()))  # the drag's pace
        view.session.wait_rendered()
        elapsed = time.monotonic() - start_at
    finally:
        app.stop()
    figures = {
        "ms_per_change": {k: round(v - median["loop"], 4) for k, v in median.items() if k != "loop"},
        "readout_ms": round(median["loop"], 4),
        "spread_ms": {k: [round(x, 4) for x in v] for k, v in spread.items()},
        "drag": {
            "changes": n,
            "seconds": round(elapsed, 2),
            **counts,
            "description_cpu_ms": round(1e3 * cpu[0], 2),
        },
    }
    if a.json:
        print(json.dumps(figures, indent=2))
        return 0
    print(f"{a.states} θ1 changes, {a.rounds} rounds, medians of this thread's CPU ms per change (min-max):")
    for name in ("scene", "description"):
        low, high = spread[name]
        print(f"  {name:12s} {median[name] - median['loop']:7.4f}   ({low:.4f}-{high:.4f} with the readout)")
    print(f"  the readout  {median['loop']:7.4f}")
    d = figures["drag"]
    print(
        f"a drag of {n} changes in {d['seconds']} s: the scene rendered {d['scene']} times, the description "
        f"{d['description']} times ({d['sent']} sent), {d['description_cpu_ms']} CPU ms in all"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
