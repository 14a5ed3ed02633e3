"""Start-up: from the command typed to a page that really works, the app against a bare viser page.

``python -m tests.benchmarks.startup [--rounds N] [--json]`` starts, each round and alternately, a fresh
process of ``python -m app`` and one serving the bare viser page of ``tests.benchmarks.bare`` (two sliders, a
torque cell, three boxes), and drives each in headless Chromium (launched once, before the clock starts):
the clock runs from the process's start to the moment the page works, i.e. its torque cell is shown, a
real key press on the first slider has changed the torque's number and the moving node (the app's link
1, the bare page's first box) has turned. Printed: each round, then per page the median and the spread
(min-max), and the ratio app / bare of the medians (issue 27 asks for at most 3). The figures go to
``tests/benchmarks/results.json`` (``tests.benchmarks.results``), as ``startup``, or ``startup-cold`` with
``--cold``: the app started with an empty cache folder each time, as a fresh clone's first start.

The bare process imports ``tests.benchmarks.bare`` (viser and the app's player constants: ~0.07 s more than
viser alone), so its baseline is if anything a little slower than a page of viser only.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from tests.support.chromium import CHROMIUM_ARGS, browser_tools, free_port

from .results import record

ROOT = Path(__file__).resolve().parents[2]
CELL = '[data-quantity="Gamma1"]'
MOVING = {"app": "/arm/link1", "bare": "/box0"}

_NODE = "(node) => window.__viserMutable?.nodeRefFromName?.[node] !== undefined"
# Resolves once the torque cell's text and the moving node's rotation both differ from what they were
# when armed (the key press comes after), to true.
_ARM = """([cell, node]) => { window.__worked = new Promise(resolve => {
  const text = () => document.querySelector(cell).innerText;
  const turn = () => window.__viserMutable.nodeRefFromName[node].quaternion.toArray().join();
  const t0 = text(), q0 = turn();
  const look = () => (text() !== t0 && turn() !== q0) ? resolve(true)
    : requestAnimationFrame(look);
  look();
}); }"""


def command(name: str, port: int) -> list[str]:
    """The command a person types for that page (the bare page: a one-line script of the same kind)."""
    if name == "app":
        return [sys.executable, "-m", "app", "--port", str(port)]
    serve = (
        f"from tests.benchmarks.bare import serve; import threading; serve({port}); threading.Event().wait()"
    )
    return [sys.executable, "-c", serve]


def listening(port: int, process: subprocess.Popen[bytes], timeout: float = 120.0) -> None:
    """Return once 127.0.0.1:``port`` accepts a connection (what a person's browser retries for)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"the server exited with {process.returncode} before listening")
        with socket.socket() as sock:
            if sock.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.02)  # a person's browser retries about as often; this is a benchmark's poll
    raise TimeoutError(f"nothing listened on {port} within {timeout} s")


def one_start(browser, name: str, cold: bool = False) -> dict[str, float]:
    """One fresh process of ``name``: s to listening, to the torques shown, to the scene holding the moving
    node, to the page working."""
    port = free_port()
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    page = context.new_page()
    env = dict(os.environ)
    if cold:  # a fresh clone's first start: an empty cache folder (dynamics.model.cache), nothing derived yet
        env["IDM2R_CACHE"] = tempfile.mkdtemp(prefix="idm2r-cold-")
    start = time.perf_counter()
    process = subprocess.Popen(
        command(name, port), cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    try:
        listening(port, process)
        listened = time.perf_counter() - start
        page.goto(f"http://127.0.0.1:{port}")
        page.wait_for_selector(CELL, timeout=120_000)
        shown = time.perf_counter() - start
        page.wait_for_function(_NODE, arg=MOVING[name], timeout=120_000)  # the 3D scene holds the arm
        scene = time.perf_counter() - start
        slider = page.get_by_role("slider").nth(0)
        slider.focus()
        page.evaluate(_ARM, [CELL, MOVING[name]])
        slider.press("ArrowRight")
        page.evaluate("() => window.__worked")
        worked = time.perf_counter() - start
    finally:
        context.close()
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
        if cold:
            shutil.rmtree(env["IDM2R_CACHE"], ignore_errors=True)
    return {"listening": listened, "shown": shown, "scene": scene, "working": worked}


def summary(values: list[float]) -> dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tests.benchmarks.startup", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--rounds", type=int, default=5, help="fresh starts of each page (default 5)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON as well")
    parser.add_argument(
        "--cold",
        action="store_true",
        help="start the app with an empty cache each time (a fresh clone's first start)",
    )
    parser.add_argument("--no-record", action="store_true", help="do not write tests/benchmarks/results.json")
    args = parser.parse_args(argv)
    if not 1 <= args.rounds <= 50:
        parser.error(f"--rounds must be between 1 and 50, got {args.rounds}")
    chromium, sync_playwright = browser_tools(parser)
    runs: dict[str, list[dict[str, float]]] = {"bare": [], "app": []}
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        try:
            for r in range(args.rounds):
                for name in ("bare", "app") if r % 2 == 0 else ("app", "bare"):  # alternate: load hits both
                    run = one_start(browser, name, cold=args.cold)
                    runs[name].append(run)
                    print(f"round {r + 1} {name:>4}: " + "  ".join(f"{k} {v:5.2f} s" for k, v in run.items()))
        finally:
            browser.close()
    figures: dict[str, Any] = {
        name: {key: summary([run[key] for run in rs]) for key in rs[0]} for name, rs in runs.items()
    }
    medians = {n: {k: statistics.median(run[k] for run in rs) for k in rs[0]} for n, rs in runs.items()}
    figures["ratio"] = {k: medians["app"][k] / medians["bare"][k] for k in medians["app"]}
    figures["rounds"] = args.rounds
    figures["cores"] = os.cpu_count()
    figures["load_average"] = os.getloadavg()  # what else ran meanwhile (others' work shares the cores)
    print(f"\ncommand typed -> ..., median (min-max) over {args.rounds} fresh starts each:")
    for key in medians["app"]:
        row = "  ".join(
            f"{n} {f['median']:5.2f} s ({f['min']:.2f}-{f['max']:.2f})"
            for n in ("bare", "app")
            for f in [figures[n][key]]
        )
        print(f"  {key:>9}: {row}  ratio {figures['ratio'][key]:.2f}x")
    print(f"issue 27: the page working within 3x the bare page's time; load average {os.getloadavg()[0]:.1f}")
    if not args.no_record:
        record(
            "startup-cold" if args.cold else "startup",
            figures,
            "python -m tests.benchmarks.startup " + " ".join(argv or sys.argv[1:]),
        )
    if args.json:
        print(json.dumps(figures, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
