"""Browser tests: Debian's Chromium driven by Playwright against the app served on 127.0.0.1.

Never downloads a browser: the Debian package ``chromium`` is installed here on a fresh machine (as
root, through apt-get) and Playwright is pointed at it. Every test in this folder is marked ``browser``
(slow: seconds each); ``pytest -m "not browser"`` skips them.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.support.chromium import CHROMIUM_ARGS, free_port

ARTIFACTS = Path(__file__).resolve().parents[1] / "artifacts"
HIDE_NOTIFICATIONS = ".mantine-Notifications-root{display:none!important}"  # "Software WebGL" notice


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    here = Path(__file__).parent
    for item in items:
        if here in Path(item.fspath).parents:
            item.add_marker(pytest.mark.browser)


def ensure_chromium() -> str:
    """Path of Debian's chromium, installing the package first if this machine lacks it."""
    found = shutil.which("chromium")
    if found:
        return found
    if os.geteuid() != 0:
        pytest.fail("the browser tests need Debian's chromium: sudo apt-get install -y chromium")
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for cmd in (["apt-get", "update", "-qq"], ["apt-get", "install", "-y", "-qq", "chromium"]):
        result = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=900)
        if result.returncode != 0:
            pytest.fail(f"{' '.join(cmd)} failed:\n{result.stdout[-2000:]}\n{result.stderr[-2000:]}")
    found = shutil.which("chromium")
    if not found:
        pytest.fail("apt-get installed chromium but it is not on PATH")
    return found


# Every Content-Security-Policy violation of any page of any test (app.serving.http_headers): the page's own
# event (its frames included) and Chromium's log, which alone reports those of the page's workers.
VIOLATIONS: list[str] = []
REPORT_VIOLATIONS = """document.addEventListener('securitypolicyviolation', (e) => window.__policyViolated(
    `${e.violatedDirective} refused ${e.blockedURI} (${e.sourceFile}:${e.lineNumber})`));"""


def watched(context: Any) -> Any:
    """``context``, each of its pages reporting into VIOLATIONS what the page's policy refused."""
    context.add_init_script(REPORT_VIOLATIONS)
    context.expose_binding("__policyViolated", lambda source, text: VIOLATIONS.append(text))
    new_page = context.new_page

    def watched_page() -> Any:
        page = new_page()
        log = context.new_cdp_session(page)
        log.on("Log.entryAdded", lambda event: _logged(event["entry"]["text"]))
        log.send("Log.enable")
        return page

    context.new_page = watched_page
    return context


def _logged(text: str) -> None:
    if "Content Security Policy" in text:
        VIOLATIONS.append(text)


@pytest.fixture(scope="session")
def browser() -> Iterator[object]:
    from playwright.sync_api import sync_playwright

    path = ensure_chromium()
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=path, args=CHROMIUM_ARGS)
        new_context = b.new_context
        b.new_context = lambda **kwargs: watched(new_context(**kwargs))  # every test's pages are watched
        yield b
        b.close()


@pytest.fixture(autouse=True)
def policy_violations() -> Iterator[list[str]]:
    """What the page's policy refused during the test: nothing, or the test fails (a test that provokes
    a refusal on purpose reads and clears this list)."""
    VIOLATIONS.clear()
    yield VIOLATIONS
    assert not VIOLATIONS, f"the page's Content-Security-Policy refused: {VIOLATIONS}"


@pytest.fixture(scope="module")
def served() -> Iterator[object]:
    """The app, one arm per tab, on a free port of 127.0.0.1."""
    from app.server import start

    app = start(port=free_port())
    yield app
    app.stop()


@pytest.fixture
def open_page(browser, served):
    """open_page() -> a new page (its own context: a new tab of a new user) with the GUI loaded."""
    contexts = []

    def _open(viewport=(1400, 900)):
        context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
        contexts.append(context)
        page = context.new_page()
        page.goto(f"http://127.0.0.1:{served.server.get_port()}")
        page.wait_for_selector('[data-quantity="Gamma1"]', timeout=30_000)
        page.add_style_tag(content=HIDE_NOTIFICATIONS)
        return page

    yield _open
    for context in contexts:
        context.close()
