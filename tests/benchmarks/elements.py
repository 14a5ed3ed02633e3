"""What each element of a playing frame costs the page's main thread: ``python -m tests.benchmarks.elements``.

Serves the app, opens it in headless Chromium on the Motion tab, and updates one kind of element at a
time from the server, at the rate the motion player updates it (the torque table, the equations'
values, the scene at 40 a second; the charts' cursor 4, the time slider 10, the joint sliders 2),
along a made-up motion. The page's main-thread time is read from Chromium's
``Performance.getMetrics`` (``TaskDuration``), and the idle page's rate, measured just before each
element, is taken off: what is left, per update, is that element's own cost (with the scene, its
frame's drawing too). Figures move by a ms or so between runs, more for the rare updates: compare
within one run, and measure before changing what a frame sends.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from app.panels.arm.motion import with_cursor
from app.readout import read
from app.state import ArmState
from tests.benchmarks import results as recorded
from tests.benchmarks.page import _open, _task_seconds
from tests.support.chromium import CHROMIUM_ARGS, browser_tools, free_port


def _state(start: ArmState, k: int) -> ArmState:
    """The k-th frame (25 ms apart) of a motion that moves every part of the torques."""
    t = 0.025 * k
    return replace(
        start,
        q=(0.7 * np.sin(2 * t), 1.0 * np.sin(3 * t)),
        qd=(1.4 * np.cos(2 * t), 3.0 * np.cos(3 * t)),
        qdd=(-2.8 * np.sin(2 * t), -9.0 * np.sin(3 * t)),
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m tests.benchmarks.elements", description=(__doc__ or "").split("\n\n")[0]
    )
    ap.add_argument("--seconds", type=float, default=4.0, help="length of each measurement, s (4)")
    ap.add_argument("--rounds", type=int, default=2, help="rounds over every element (2)")
    a = ap.parse_args(argv)
    if not 1.0 <= a.seconds <= 60.0:
        ap.error("--seconds must be between 1 and 60")
    if not 1 <= a.rounds <= 20:
        ap.error("--rounds must be between 1 and 20")
    chromium, sync_playwright = browser_tools(ap)

    from app.server import start

    app = start(port=free_port())
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
            _, page = _open(browser, f"http://127.0.0.1:{app.server.get_port()}")
            time.sleep(4.0)  # the rest of the view and the 3D scene arrive after the numbers
            client = list(app.server.get_clients().values())[-1]
            view = app.views.all()[client.client_id]
            page.get_by_role("tab", name="Motion").click()
            view.motion.compute()
            plots, start_state = view.motion._plots, view.session.state
            cdp = page.context.new_cdp_session(page)
            cdp.send("Performance.enable")

            def busy(rate: float, update: Callable[[int], None]) -> tuple[float, float, int]:
                """(main-thread s, wall s, updates) over ``--seconds`` of ``update`` at ``rate`` Hz."""
                n = int(a.seconds * rate)
                t0, w0 = _task_seconds(cdp), time.perf_counter()
                for k in range(n):
                    update(k)
                    client.flush()
                    time.sleep(1.0 / rate)
                time.sleep(0.3)  # the last update's work
                return _task_seconds(cdp) - t0, time.perf_counter() - w0, n

            def charts(k: int) -> None:
                for j, handle in enumerate(view.motion.gui_plot):
                    handle.data = with_cursor(plots[f"torque{j}"], 0.25 * (k % 40))

            elements: tuple[tuple[str, float, Callable[[int], None]], ...] = (
                ("torque table", 40, lambda k: view.torques.render(read(_state(start_state, k)))),
                ("equations' values", 40, lambda k: view.equations.render(read(_state(start_state, k)))),
                ("scene (and its frame)", 40, lambda k: view.scene.render(read(_state(start_state, k)))),
                ("charts' cursor", 4, charts),
                (
                    "time slider",
                    10,
                    lambda k: setattr(view.motion.gui_time, "value", round(0.1 * (k % 100), 2)),
                ),
                ("joint sliders", 2, lambda k: view.controls.show(_state(start_state, 20 * k))),
            )
            for _ in range(a.rounds):
                for name, rate, update in elements:
                    idle, idle_wall, _n = busy(10, lambda k: None)  # just before: the idle rate drifts
                    spent, wall, n = busy(rate, update)
                    extra = spent - idle / idle_wall * wall
                    print(
                        f"  {name:<22} {rate:3.0f}/s: {1e3 * extra / n:6.2f} ms an update, "
                        f"{1e3 * extra / wall:6.1f} ms a second (idle page {1e3 * idle / idle_wall:3.0f} ms "
                        "a second)",
                        flush=True,
                    )
            browser.close()
    finally:
        app.stop()
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("elements", main))
