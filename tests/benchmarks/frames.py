"""What each part of the 3D scene costs a browser without a GPU, per frame:
``python -m tests.benchmarks.frames``.

In headless Chromium with software WebGL (SwiftShader), the page's main thread waits at every frame in
``GLES2::ReadPixels`` until the frame is drawn: that wait is the scene's drawing cost, and it is what a
slider step or a motion frame pays when the canvas is shown. This program serves the app and the bare
viser page of ``tests.benchmarks.bare``, records a Chromium trace over ``--steps`` real key presses on
the first
slider of each, and prints the median wait per frame and the keydown → torque text latency; then, for
the app, the same with one more group of scene nodes hidden at a time (the floor grid, the labels, the
frames R0-R2, the dial tracks, the markers, the gravity arrow), so that each group's share shows as a
difference. Then, for both pages, the same trace during ``--playback`` seconds of the motion player
with the canvas shown: frames a second and, per frame, the ReadPixels wait, the animation-frame
callbacks (where the page applies the updates it was sent: React's GUI work and three.js) and
layout + paint. Frames vary by a few ms between runs: compare within one run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

from app.panels.arm.motion import DURATION
from app.panels.arm.scene import DIALS, marker_node
from app.readout import PARTS
from tests.benchmarks import results as recorded
from tests.benchmarks.page import _COUNT_UPDATES, _FIND_TIME_SLIDER, MOVING, _open, _press
from tests.support.chromium import CHROMIUM_ARGS, browser_tools, free_port

GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("floor grid", ("/floor",)),
    ("labels", ("/gravity/label", "/arm/link1/G1/label", "/arm/link1/link2/G2/label")),
    ("frames R0-R2", ("/arm/R0", "/arm/link1/R1", "/arm/link1/link2/R2")),
    ("dial tracks", tuple(f"{dial}/tracks" for dial in DIALS)),
    ("dial markers", tuple(marker_node(j, k) for j in (0, 1) for k in range(len(PARTS) + 1))),
    ("gravity arrow", ("/gravity",)),
)


def main_thread_events(trace: Path) -> list[dict]:
    """The complete events of the renderer's main thread in a Chromium trace."""
    data = json.loads(trace.read_text())
    events = data["traceEvents"] if isinstance(data, dict) else data
    names = {
        (e["pid"], e["tid"]): e["args"]["name"]
        for e in events
        if e.get("ph") == "M" and e.get("name") == "thread_name"
    }
    main = {key for key, name in names.items() if name == "CrRendererMain"}
    return [e for e in events if e.get("ph") == "X" and "dur" in e and (e.get("pid"), e.get("tid")) in main]


def frame_waits(trace: Path) -> list[float]:
    """ms the renderer's main thread waited in ``GLES2::ReadPixels``, one entry per frame."""
    return [e["dur"] / 1e3 for e in main_thread_events(trace) if e["name"] == "GLES2::ReadPixels"]


def playback_costs(browser, page, label: str, seconds: float, node: str, out: Path) -> None:
    """Trace ``seconds`` of the page's motion player (canvas shown) and print its per-frame costs."""
    page.evaluate(_FIND_TIME_SLIDER, DURATION)
    page.get_by_role("button", name="Play from the current state").click()
    time.sleep(1.0)
    trace = out / f"{len(list(out.iterdir()))}.json"
    browser.start_tracing(page=page, path=str(trace), categories=["devtools.timeline", "gpu"])
    page.evaluate(_COUNT_UPDATES, [seconds, node])
    browser.stop_tracing()
    page.get_by_role("button", name="Pause").click()
    events = main_thread_events(trace)
    span = (max(e["ts"] + e["dur"] for e in events) - min(e["ts"] for e in events)) / 1e6
    total: dict[str, float] = {}
    for e in events:
        total[e["name"]] = total.get(e["name"], 0.0) + e["dur"] / 1e3
    waits = [e["dur"] / 1e3 for e in events if e["name"] == "GLES2::ReadPixels"]
    n = max(1, len(waits))
    layout = sum(total.get(k, 0.0) for k in ("Layout", "UpdateLayoutTree", "Paint", "PrePaint"))
    print(
        f"  {label:<28} playing: {len(waits) / span:4.1f} frames/s; per frame ReadPixels "
        f"{statistics.median(waits) if waits else float('nan'):5.1f} ms, animation callbacks "
        f"{total.get('FireAnimationFrame', 0.0) / n:5.1f} ms, layout + paint {layout / n:4.1f} ms",
        flush=True,
    )


def measure(browser, page, steps: int, label: str, out: Path) -> None:
    page.get_by_role("slider").nth(0).focus()
    trace = out / f"{len(list(out.iterdir()))}.json"
    browser.start_tracing(page=page, path=str(trace), categories=["devtools.timeline", "gpu"])
    latencies = [_press(page, i) for i in range(steps)]
    browser.stop_tracing()
    waits = frame_waits(trace)
    wait = statistics.median(waits) if waits else float("nan")
    print(
        f"  {label:<44} wait per frame {wait:5.1f} ms over {len(waits):3d} frames; "
        f"keydown -> torque text median {statistics.median(latencies):5.0f} ms",
        flush=True,
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m tests.benchmarks.frames", description=(__doc__ or "").split("\n\n")[0]
    )
    ap.add_argument("--steps", type=int, default=12, help="key presses per measurement (12)")
    ap.add_argument("--playback", type=float, default=3.0, help="seconds of playback traced (3)")
    a = ap.parse_args(argv)
    if a.steps < 3:
        ap.error("--steps must be at least 3")
    if not 0.5 <= a.playback <= 60:
        ap.error("--playback must be between 0.5 and 60 seconds")
    chromium, sync_playwright = browser_tools(ap)

    from app.server import start
    from tests.benchmarks.bare import serve

    app, bare = start(port=free_port()), serve(free_port())
    try:
        with sync_playwright() as pw, tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp)
            browser = pw.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
            context, page = _open(browser, f"http://127.0.0.1:{bare.get_port()}")
            time.sleep(3.0)  # the 3D scene arrives after the GUI
            measure(browser, page, a.steps, "bare viser (three boxes)", out)
            playback_costs(browser, page, "bare viser", a.playback, MOVING["bare"], out)
            context.close()
            context, page = _open(browser, f"http://127.0.0.1:{app.server.get_port()}")
            time.sleep(3.0)
            client = list(app.server.get_clients().values())[-1]
            scene = app.views.all()[client.client_id].scene.scene
            measure(browser, page, a.steps, "the app", out)
            page.get_by_role("tab", name="Motion").click()
            playback_costs(browser, page, "the app", a.playback, MOVING["app"], out)
            page.get_by_role("tab", name="Arm").click()
            hidden: list[str] = []
            for name, nodes in GROUPS:
                for node in nodes:
                    handle = scene._handle_from_node_name.get(node)
                    if handle is not None:
                        handle.visible = False
                client.flush()
                time.sleep(1.0)
                hidden.append(name)
                measure(browser, page, a.steps, "the app without " + ", ".join(hidden), out)
            context.close()
            browser.close()
    finally:
        app.stop()
        bare.stop()
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("frames", main))
