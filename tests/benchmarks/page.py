"""Speed of the app's page in a real browser, against a bare viser page measured in the same run.

``python -m tests.benchmarks.page [--changes N] [--loads N] [--rounds N]`` serves the app and the bare page of
``tests.benchmarks.bare`` (two sliders, one HTML cell, three boxes that turn with the slider) on loopback and
drives both in Debian's Chromium (Playwright, the ``test`` extra). Printed, for each page and as the
ratio app / bare:

- page load, over fresh tabs: from navigation to the first frame painted with the torque cell and a
  slider in it (an init script: a MutationObserver sees both, then the next animation frame, then a task
  after it: that frame has been painted), the figure a student feels; and apart, to the moment
  Playwright sees the cell (its own polling, which waits while the page is busy mounting the rest);
- latency: from a real key press on the first slider (Playwright's keyboard; the timestamp is taken in
  the page at the keydown) to the moment the torque cell holds the new number (a MutationObserver that
  compares the text, so the first DOM change does not count), with the 3D canvas shown and hidden;
- main-thread time per slider step: Chromium's own count of the main thread's task time (CDP
  ``Performance.getMetrics``, TaskDuration) over a series of steps, less what the page spends idle for
  as long, and the long tasks (> 50 ms) it saw;
- playback: torque text updates and arm updates per second while the motion player plays (the bare
  page's player turns its boxes and rewrites its cell at the app's frame rate), and how far the
  player's clock advanced against the wall clock (1.00: it keeps real time);
- server: the time the session worker takes to recompute and push one update, with ``--tabs`` other
  tabs open on the app meanwhile (lightweight websocket clients, default 50); and apart, the passes of
  the Newton–Euler and Properties tabs, which follow the update in a window of their own at 4 Hz at most.

Rounds alternate the two pages so that a machine shared with other work penalises both alike. No GPU
here: the browser draws the 3D scene in software (SwiftShader) on the same cores.
"""

from __future__ import annotations

import argparse
import asyncio
import statistics
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from app.panels.arm.motion import DURATION
from tests.benchmarks import results as recorded
from tests.benchmarks.load import close_all, connect_all
from tests.support.chromium import CHROMIUM_ARGS, browser_tools, free_port

CELL = '[data-quantity="Gamma1"]'
HIDE_CANVAS = "canvas{display:none!important}"

# Arms window.__latency: a promise that resolves, after the next keydown, when the torque cell's text
# differs from what it was, to the time between the two (ms).
_ARM = """(cell) => { window.__latency = new Promise(resolve => {
  const read = () => { const el = document.querySelector(cell); return el ? el.innerText : null; };
  const before = read();
  let t0 = null;
  document.addEventListener('keydown', () => { t0 = performance.now(); }, {capture: true, once: true});
  const obs = new MutationObserver(() => {
    if (t0 !== null && read() !== before) { obs.disconnect(); resolve(performance.now() - t0); }
  });
  obs.observe(document.body, {subtree: true, childList: true, characterData: true});
}); }"""

# Sets window.__painted to the time (ms from navigation) of the first frame painted with the torque cell
# and a slider: seen in the DOM, then the next animation frame, then a task after that frame.
_PAINTED = """(() => { const obs = new MutationObserver(() => {
  if (!document.querySelector('[data-quantity="Gamma1"]') || !document.querySelector('[role=slider]')) return;
  obs.disconnect();
  requestAnimationFrame(() => setTimeout(() => { window.__painted = performance.now(); }, 0));
}); obs.observe(document, {subtree: true, childList: true}); })();"""

# Long tasks seen since the page loaded (PerformanceObserver, buffered).
_LONG_TASKS = """() => { window.__longTasks = []; new PerformanceObserver(list => {
  for (const e of list.getEntries()) window.__longTasks.push(e.duration); }).observe({type: 'longtask'}); }"""

# Counts, for ``seconds``, the changes of the torque text and of a moving node's rotation (polled each
# frame: link 1 in the app, a box in the bare page).
_COUNT_UPDATES = """async ([seconds, node]) => {
  const cell = () => document.querySelector('[data-quantity="Gamma1"]');
  const link = () => window.__viserMutable.nodeRefFromName[node];
  const time = () => parseFloat(document.querySelectorAll('[role=slider]')[window.__timeSlider]
    .getAttribute('aria-valuenow'));
  let text = cell().innerText, z = link().quaternion.z, texts = 0, arms = 0;
  const obs = new MutationObserver(() => {
    const t = cell().innerText; if (t !== text) { text = t; texts++; }
  });
  obs.observe(document.body, {subtree: true, childList: true, characterData: true});
  const clock0 = time(), t0 = performance.now();
  await new Promise(resolve => {
    const frame = () => {
      const zz = link().quaternion.z; if (zz !== z) { z = zz; arms++; }
      if (performance.now() - t0 < seconds * 1000) requestAnimationFrame(frame); else resolve();
    };
    requestAnimationFrame(frame);
  });
  obs.disconnect();
  const wall = (performance.now() - t0) / 1000;
  return {texts: texts / wall, arms: arms / wall, clock: (time() - clock0) / wall};
}"""


# The Motion tab's time slider: the visible slider whose maximum is the motion's duration.
_FIND_TIME_SLIDER = """(duration) => {
  const all = [...document.querySelectorAll('[role=slider]')];
  window.__timeSlider = all.findIndex(s => s.offsetParent !== null
    && parseFloat(s.getAttribute('aria-valuemax')) === duration);
}"""


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


@dataclass
class Figures:
    """What was measured on one page, over all rounds."""

    loads: list[float] = field(default_factory=list)  # s, navigation -> torques and a slider painted
    seen: list[float] = field(default_factory=list)  # s, navigation -> Playwright sees the torque cell
    shown: list[float] = field(default_factory=list)  # ms, keydown -> text, canvas shown
    hidden: list[float] = field(default_factory=list)  # ms, canvas hidden
    task_ms: list[float] = field(default_factory=list)  # main-thread ms per step, idle removed
    long_tasks: list[float] = field(default_factory=list)  # per step
    playback: dict[str, list[float]] = field(default_factory=dict)


def _open(browser, url: str):
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    page = context.new_page()
    page.goto(url)
    page.wait_for_selector(CELL, timeout=60_000)
    return context, page


def _loads(browser, url: str, n: int) -> tuple[list[float], list[float]]:
    """(s to the torques and a slider painted, s to Playwright seeing the cell), for ``n`` fresh tabs."""
    painted, seen = [], []
    for _ in range(n):
        context = browser.new_context(viewport={"width": 1400, "height": 900})
        context.add_init_script(_PAINTED)
        page = context.new_page()
        start = time.perf_counter()
        page.goto(url)
        page.wait_for_selector(CELL, timeout=60_000)
        seen.append(time.perf_counter() - start)
        page.wait_for_function("() => window.__painted !== undefined", timeout=60_000)
        painted.append(page.evaluate("() => window.__painted") / 1e3)
        context.close()
    return painted, seen


def _press(page, i: int) -> float:
    """One real key press on the focused slider; the latency to the new torque text, ms."""
    page.evaluate(_ARM, CELL)
    page.keyboard.press("ArrowRight" if (i // 10) % 2 == 0 else "ArrowLeft")
    value = float(page.evaluate("() => window.__latency"))
    time.sleep(0.06)  # viser's client sends at most one input per 50 ms
    return value


def _latencies(page, changes: int) -> list[float]:
    page.get_by_role("slider").nth(0).focus()
    return [_press(page, i) for i in range(changes)]


def _task_seconds(cdp) -> float:
    metrics = cdp.send("Performance.getMetrics")["metrics"]
    return next(m["value"] for m in metrics if m["name"] == "TaskDuration")


def _main_thread(page, steps: int) -> tuple[float, float]:
    """(main-thread ms per slider step with the idle rate removed, long tasks per step)."""
    cdp = page.context.new_cdp_session(page)
    cdp.send("Performance.enable")
    page.evaluate(_LONG_TASKS)
    t0, w0 = _task_seconds(cdp), time.perf_counter()
    time.sleep(2.0)
    idle_rate = (_task_seconds(cdp) - t0) / (time.perf_counter() - w0)
    page.get_by_role("slider").nth(0).focus()
    page.evaluate("() => { window.__longTasks = []; }")
    t1, w1 = _task_seconds(cdp), time.perf_counter()
    for i in range(steps):
        _press(page, i)
        time.sleep(0.15)  # let the step's work finish inside the window
    busy = _task_seconds(cdp) - t1 - idle_rate * (time.perf_counter() - w1)
    long_tasks = len(page.evaluate("() => window.__longTasks"))
    cdp.detach()
    return 1e3 * busy / steps, long_tasks / steps


def _measure(browser, url: str, fig: Figures, args: argparse.Namespace) -> None:
    painted, seen = _loads(browser, url, args.loads)
    fig.loads += painted
    fig.seen += seen
    context, page = _open(browser, url)
    time.sleep(1.0)  # the 3D scene arrives after the GUI
    fig.shown += _latencies(page, args.changes)
    task, long_tasks = _main_thread(page, args.steps)
    fig.task_ms.append(task)
    fig.long_tasks.append(long_tasks)
    page.add_style_tag(content=HIDE_CANVAS)
    fig.hidden += _latencies(page, args.changes)
    context.close()


MOVING = {"app": "/arm/link1", "bare": "/box0"}  # the node whose turns count as the arm's updates


def _playback(browser, url: str, fig: Figures, seconds: float, node: str) -> None:
    """Play the motion for ``seconds`` with the canvas shown, then hidden; count the updates."""
    context, page = _open(browser, url)
    time.sleep(1.0)
    if node == MOVING["app"]:
        page.get_by_role("tab", name="Motion").click()
    page.evaluate(_FIND_TIME_SLIDER, DURATION)
    for hidden in (False, True):
        if hidden:
            page.add_style_tag(content=HIDE_CANVAS)
        page.get_by_role("button", name="Play from the current state").click()
        time.sleep(0.5)
        r = page.evaluate(_COUNT_UPDATES, [seconds, node])
        page.get_by_role("button", name="Pause").click()
        suffix = "hidden" if hidden else "shown"
        for key, value in r.items():
            fig.playback.setdefault(f"{key} {suffix}", []).append(float(value))
    context.close()


class OpenTabs:
    """``n`` tabs kept open on ``url`` while the browser measures: lightweight websocket clients (one
    asyncio loop in a thread of its own), each with its whole view built on the server."""

    def __init__(self, url: str, n: int) -> None:
        self._loop = asyncio.new_event_loop()
        threading.Thread(target=self._loop.run_forever, name="open-tabs", daemon=True).start()
        self.clients = asyncio.run_coroutine_threadsafe(connect_all(url, n), self._loop).result() if n else []

    def close(self) -> None:
        if self.clients:
            asyncio.run_coroutine_threadsafe(close_all(self.clients), self._loop).result(timeout=30)
        self._loop.call_soon_threadsafe(self._loop.stop)


def _row(label: str, app: float, bare: float | None, unit: str, bound: str = "") -> str:
    ratio = f"{app / bare:6.2f}x" if bare else "      "
    bare_text = f"{bare:9.1f}" if bare is not None else "        —"
    return f"  {label:<44} {app:9.1f} {bare_text} {unit:<5} {ratio}  {bound}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description="The app's page against a bare viser page, in headless Chromium."
    )
    parser.add_argument("--changes", type=int, default=40, help="slider changes timed per round (default 40)")
    parser.add_argument("--loads", type=int, default=3, help="fresh tabs timed per round (default 3)")
    parser.add_argument(
        "--steps", type=int, default=10, help="slider steps for the main-thread time (default 10)"
    )
    parser.add_argument("--rounds", type=int, default=2, help="rounds, alternating the pages (default 2)")
    parser.add_argument("--playback", type=float, default=5.0, help="seconds of motion playback (default 5)")
    parser.add_argument(
        "--tabs", type=int, default=50, help="other tabs kept open on the app meanwhile (default 50)"
    )
    args = parser.parse_args(argv)
    for name in ("changes", "loads", "steps", "rounds"):
        if getattr(args, name) < 1:
            parser.error(f"--{name} must be a positive whole number")
    if args.tabs < 0:
        parser.error("--tabs must be 0 or more")
    if not args.playback > 0:
        parser.error("--playback must be a positive number of seconds")
    chromium, sync_playwright = browser_tools(parser)

    from app.server import start
    from tests.benchmarks.bare import serve

    app = start(port=free_port())
    bare = serve(free_port())
    urls = {"app": f"http://127.0.0.1:{app.server.get_port()}", "bare": f"http://127.0.0.1:{bare.get_port()}"}
    figures = {"app": Figures(), "bare": Figures()}
    server_ms: list[float] = []
    side_ms: list[float] = []
    tabs = OpenTabs(f"ws://127.0.0.1:{app.server.get_port()}", args.tabs)
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
            for _ in range(args.rounds):
                for name in ("app", "bare"):
                    known = set(app.views)
                    _measure(browser, urls[name], figures[name], args)
                    if name == "app":
                        for key in set(app.views) - known:
                            session = app.views[key].session
                            server_ms += [s * 1e3 for s in session.render_seconds]
                            side_ms += [s * 1e3 for s in session.side_seconds]
            for _ in range(args.rounds):
                for name in ("app", "bare"):
                    _playback(browser, urls[name], figures[name], args.playback, MOVING[name])
            browser.close()
    finally:
        tabs.close()
        app.stop()
        bare.stop()
    a, b = figures["app"], figures["bare"]
    med: Callable[[list[float]], float] = statistics.median
    print(f"{'':<46} {'app':>9} {'bare':>9} {'':<5} {'ratio':>7}  target")
    print(_row("page load to torques + sliders painted, median", med(a.loads), med(b.loads), "s", "<= 1.2x"))
    print(_row("  to Playwright seeing the torques, median", med(a.seen), med(b.seen), "s", ""))
    for label, xa, xb in (("canvas shown", a.shown, b.shown), ("canvas hidden", a.hidden, b.hidden)):
        print(_row(f"keydown -> torque text, {label}, median", med(xa), med(xb), "ms", "<= 1.2x"))
        print(
            _row(
                f"keydown -> torque text, {label}, p95",
                percentile(xa, 0.95),
                percentile(xb, 0.95),
                "ms",
                "<= 1.2x",
            )
        )
    print(_row("main-thread time per slider step", med(a.task_ms), med(b.task_ms), "ms", "<= 2x"))
    print(_row("long tasks (> 50 ms) per slider step", med(a.long_tasks), med(b.long_tasks), "", ""))
    for key, values in sorted(a.playback.items()):
        bound = {"texts hidden": ">= 30/s", "arms hidden": ">= 30/s", "texts shown": ">= 27/s (3x 9)"}.get(
            key, ""
        )
        if key.startswith("clock"):
            bound = "1.00: real time"
        print(_row(f"playback: {key} per second", med(values), med(b.playback[key]), "/s", bound))
    print(f"  (with {args.tabs} other tabs open on the app: light websocket clients, tests.benchmarks.load)")
    print(_row("server recompute + push per update, median", med(server_ms), None, "ms", "<= 3 ms"))
    print(_row("server recompute + push per update, p95", percentile(server_ms, 0.95), None, "ms", ""))
    # The Newton–Euler and Properties tabs follow at 4 Hz at most, after the update, in a window of their own.
    print(_row("  then the side tabs' pass (<= 4/s), median", med(side_ms), None, "ms", ""))
    print(_row("  side-tab passes per update", len(side_ms) / max(1, len(server_ms)), None, "", ""))
    n = f"{len(a.shown)} changes per page and canvas state; {len(a.loads)} loads per page"
    print(f"({args.rounds} rounds; {n})")
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("page", main))
