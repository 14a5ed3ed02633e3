"""Accessibility of the page, with and without the client patch (``app.serving.client_patch``), measured in
the same run: axe-core's WCAG 2.2 A/AA violations and the page's load time.

``python -m tests.benchmarks.a11y [--lang L] [--loads N] [--details] [--json]`` serves the app and a bare
viser page (one slider, one number box, one button, viser's defaults otherwise: the logo shown) on
loopback and drives both in Debian's Chromium. Both pass through the app's serving (it wraps every viser
server the process starts), so both are patched; "without" is viser's own page served by the same
servers in the same run (:func:`unpatched`).

Printed: per rule and impact, the elements that fail on the bare page and over every tab of the app's
page (each tab opened in turn, the left panel's and the right panel's; an element counted once), without
and with the patch; then the page load (navigation to the torque cell and a slider painted), alternating
loads without and with the patch.
"""

from __future__ import annotations

import argparse
import contextlib
import gzip
import json
import statistics
import sys
import time
from collections.abc import Iterator
from typing import Any

import viser

from app.serving import http_headers
from tests.benchmarks import results as recorded
from tests.support import axe
from tests.support.chromium import CHROMIUM_ARGS, browser_tools, free_port

CELL = '[data-quantity="Gamma1"]'
# window.__painted: ms from navigation to the first frame painted with the torque cell and a slider.
PAINTED = """(() => { const obs = new MutationObserver(() => {
  if (!document.querySelector('[data-quantity="Gamma1"]') || !document.querySelector('[role=slider]')) return;
  obs.disconnect();
  requestAnimationFrame(() => setTimeout(() => { window.__painted = performance.now(); }, 0));
}); obs.observe(document, {subtree: true, childList: true}); })();"""


def bare(port: int) -> viser.ViserServer:
    """A bare viser page: one slider, one number box, one button, viser's defaults (its logo shown)."""
    server = viser.ViserServer(host="127.0.0.1", port=port, label="bare viser", verbose=False)
    server.gui.add_slider("angle", min=-180.0, max=180.0, step=1.0, initial_value=0.0)
    server.gui.add_number("mass", initial_value=1.0)
    server.gui.add_button("Reset")
    return server


@contextlib.contextmanager
def unpatched() -> Iterator[None]:
    """Inside: this process's servers send viser's page as viser has it (no patch, no marker), through the
    same serving otherwise. (A browser's request routing would do it without touching the server, but
    Playwright's routing breaks the websocket that viser's worker opens: measured, 1006 at every try.)"""
    own = http_headers._page_bytes
    raw = http_headers.CLIENT_INDEX.read_bytes()
    http_headers._page_bytes = lambda lang, gzipped: gzip.compress(raw) if gzipped else raw  # type: ignore[assignment]
    try:
        yield
    finally:
        http_headers._page_bytes = own  # type: ignore[assignment]


def opened(browser: Any, url: str, patch: bool, ready: str, init: str | None = None) -> tuple[Any, Any]:
    """(context, page): ``url`` loaded until ``ready`` shows, served with or without the patch."""
    ctx = browser.new_context(viewport={"width": 1400, "height": 900})
    if init:
        ctx.add_init_script(init)
    page = ctx.new_page()
    with contextlib.nullcontext() if patch else unpatched():
        page.goto(url)
    page.wait_for_selector(ready, timeout=60_000)
    return ctx, page


Nodes = dict[tuple[str, str], set[str]]


def _add(found: Nodes, violations: list[dict[str, Any]]) -> None:
    for v in violations:
        for node in v["nodes"]:
            found.setdefault((v["id"], v["impact"]), set()).add(" ".join(map(str, node["target"])))


def audit_bare(browser: Any, url: str, patch: bool, details: bool) -> Nodes:
    ctx, page = opened(browser, url, patch, "[role=slider]")
    page.wait_for_selector(".mantine-Notification-root", timeout=30_000)  # the "Software WebGL" notice
    found: Nodes = {}
    violations = axe.audit(page)
    _add(found, violations)
    if details:
        print(f"--- bare page, {'with' if patch else 'without'} the patch\n{axe.describe(violations, 20)}")
    ctx.close()
    return found


def audit_app(browser: Any, url: str, patch: bool, details: bool) -> tuple[Nodes, float]:
    """The app's violations over every tab; and the seconds axe took, per audit."""
    ctx, page = opened(browser, url, patch, CELL)
    page.wait_for_selector(".mantine-Notification-root", timeout=30_000)
    found: Nodes = {}
    spent: list[float] = []
    for strip, n in enumerate(axe.tab_count(page)):
        for i in range(n):
            tab = axe.tab(page, strip, i)
            tab.click()
            page.wait_for_function(
                "(t) => t.getAttribute('aria-selected') === 'true'", arg=tab.element_handle()
            )
            page.wait_for_timeout(500)  # the tab's content mounts
            t0 = time.perf_counter()
            violations = axe.audit(page, None if (strip, i) == (0, 0) else axe.tab_panel(page, strip))
            spent.append(time.perf_counter() - t0)
            _add(found, violations)
            if details:
                print(f"--- {tab.inner_text().strip()}, {'with' if patch else 'without'} the patch")
                print(axe.describe(violations, 20))
    ctx.close()
    return found, statistics.median(spent)


def load_seconds(browser: Any, url: str, patch: bool) -> float:
    ctx, page = opened(browser, url, patch, CELL, PAINTED)
    page.wait_for_function("() => window.__painted !== undefined", timeout=60_000)
    seconds = page.evaluate("() => window.__painted") / 1e3
    ctx.close()
    return seconds


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="axe-core and the load time, without and with the patch.")
    parser.add_argument("--lang", default="en", help="the app page's language (?lang=)")
    parser.add_argument("--loads", type=int, default=5, help="page loads without and with the patch, each")
    parser.add_argument("--details", action="store_true", help="print every failing element")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON too")
    args = parser.parse_args(argv)
    chromium, sync_playwright = browser_tools(parser)
    from app.server import start

    app = start(port=free_port())
    plain = bare(free_port())  # after the app: served through its serving, patched
    app_url = f"http://127.0.0.1:{app.server.get_port()}/?lang={args.lang}"
    bare_url = f"http://127.0.0.1:{plain.get_port()}/"
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
            table: dict[str, dict[str, int]] = {}
            axe_seconds = {}
            for patch in (False, True):
                column = "with" if patch else "without"
                for page_name, found in (
                    ("bare", audit_bare(browser, bare_url, patch, args.details)),
                    ("app", (app_found := audit_app(browser, app_url, patch, args.details))[0]),
                ):
                    for (rule, impact), targets in found.items():
                        table.setdefault(f"{rule} ({impact})", {})[f"{page_name} {column}"] = len(targets)
                axe_seconds[column] = app_found[1]
            loads: dict[bool, list[float]] = {False: [], True: []}
            load_seconds(browser, app_url, True)  # a first load warms the server's caches
            for _ in range(args.loads):
                for patch in (False, True):
                    loads[patch].append(load_seconds(browser, app_url, patch))
            browser.close()
    finally:
        plain.stop()
        app.stop()
    columns = ("bare without", "bare with", "app without", "app with")
    print(f"axe-core WCAG 2.2 A/AA violations, elements per rule (app: every tab, lang={args.lang})")
    print(f"  {'rule (impact)':<42}" + "".join(f"{c:>14}" for c in columns))
    for rule in sorted(table):
        print(f"  {rule:<42}" + "".join(f"{table[rule].get(c, 0):>14}" for c in columns))
    blocking = {
        c: sum(n.get(c, 0) for r, n in table.items() if r.endswith(("(critical)", "(serious)")))
        for c in columns
    }
    print(f"  {'critical + serious':<42}" + "".join(f"{blocking[c]:>14}" for c in columns))
    print(
        f"  axe per tab audit, median: {axe_seconds['without']:.1f} s without, "
        f"{axe_seconds['with']:.1f} s with"
    )
    for patch in (False, True):
        xs = loads[patch]
        print(
            f"page load {'with' if patch else 'without'} the patch: median {statistics.median(xs):.2f} s, "
            f"min {min(xs):.2f} s, max {max(xs):.2f} s ({len(xs)} loads, alternating)"
        )
    if args.json:
        print(json.dumps({"violations": table, "loads": {"without": loads[False], "with": loads[True]}}))
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("a11y", main))
