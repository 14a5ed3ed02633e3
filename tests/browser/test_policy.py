"""A link to the classroom's server that names another server's websocket runs nothing of that server in
the classroom's origin (issue 28, item 5; app.serving.http_headers), and the page still works under its
policy.

The other server is a plain viser server in a process of its own (none of this app in it) whose page
holds an ``<iframe srcdoc>`` with a script that writes a marker into ``localStorage`` and into the top
window. Opened directly, its page runs that script (in its own origin): the payload is real.
"""

from __future__ import annotations

import io
import subprocess
import sys
import threading
from collections.abc import Iterator

import numpy as np
import pytest
from PIL import Image

from app.serving import http_headers
from app.theme import torque
from dynamics import Params, idm
from tests.support.waiting import until

from .conftest import HIDE_NOTIFICATIONS, free_port

GAMMA1 = '[data-quantity="Gamma1"]'
MARKER = "() => [localStorage.getItem('pwned'), window.__pwned === 1]"
PAYLOAD = (
    "<iframe srcdoc=\"<script>localStorage.setItem('pwned', 'yes'); top.__pwned = 1;</script>\"></iframe>"
)
FOREIGN = """
import sys, time, viser
server = viser.ViserServer(host="127.0.0.1", port=int(sys.argv[1]), verbose=False)
server.on_client_connect(lambda client: print("connected", flush=True))
server.gui.add_html(sys.argv[2])
print("ready", server.get_port(), flush=True)
while True:
    time.sleep(3600)  # pause: the served script idles until the test stops it
"""


class Foreign:
    """The other server: its port and what it printed (a line "connected" per page that connected)."""

    def __init__(self) -> None:
        self.process = subprocess.Popen(
            [sys.executable, "-c", FOREIGN, str(free_port()), PAYLOAD], stdout=subprocess.PIPE, text=True
        )
        self.lines: list[str] = []
        threading.Thread(target=self._read, daemon=True).start()
        assert until(lambda: any(line.startswith("ready") for line in self.lines), 60), self.lines
        self.port = int(next(line for line in self.lines if line.startswith("ready")).split()[1])

    def _read(self) -> None:
        assert self.process.stdout is not None
        for line in self.process.stdout:
            self.lines.append(line.strip())

    def connections(self) -> int:
        return self.lines.count("connected")


@pytest.fixture(scope="module")
def foreign() -> Iterator[Foreign]:
    server = Foreign()
    yield server
    server.process.terminate()
    server.process.wait(timeout=30)


def pumped(page, predicate) -> bool:
    """``predicate()`` within 20 s, Playwright's events handled between looks (the log's reports)."""
    return until(lambda: page.evaluate("0") == 0 and predicate(), 20)


def test_the_other_servers_page_runs_its_script_in_its_own_origin(browser, foreign):
    """The control: where no policy stops it, the payload runs and the page connects."""
    before = foreign.connections()
    page = browser.new_context().new_page()
    page.goto(f"http://127.0.0.1:{foreign.port}/")
    page.wait_for_function(f"() => ({MARKER})()[0] === 'yes' && ({MARKER})()[1]", timeout=30_000)
    assert until(lambda: foreign.connections() == before + 1, 10)
    page.context.close()


def test_a_link_naming_the_other_server_opens_this_servers_page(browser, served, foreign):
    before = foreign.connections()
    page = browser.new_context().new_page()
    port = served.server.get_port()
    page.goto(f"http://127.0.0.1:{port}/?websocket=ws://127.0.0.1:{foreign.port}")
    page.wait_for_selector(GAMMA1, timeout=30_000)  # this server's page, connected to this server
    assert page.url == f"http://127.0.0.1:{port}/"
    # The page opened one websocket, to this server: nothing of the other one ran.
    assert page.evaluate(MARKER) == [None, False] and foreign.connections() == before
    page.context.close()


def test_the_policy_alone_keeps_the_page_from_the_other_server(
    browser, served, foreign, monkeypatch, policy_violations
):
    """Without the redirect (as if a link got past it), the page's policy refuses the other server."""
    monkeypatch.setattr(http_headers, "foreign_websocket", lambda path, host: False)
    before = foreign.connections()
    page = browser.new_context().new_page()
    address = f"ws://127.0.0.1:{foreign.port}"
    page.goto(f"http://127.0.0.1:{served.server.get_port()}/?websocket={address}")
    refused = (
        f"Connecting to '{address}/' violates the following Content Security Policy directive: \"connect-src"
    )
    assert pumped(page, lambda: any(v.startswith(refused) for v in policy_violations)), policy_violations
    assert page.evaluate(MARKER) == [None, False] and foreign.connections() == before
    assert page.locator(GAMMA1).count() == 0  # it shows nothing of either server
    assert all(v.startswith(refused) for v in policy_violations), policy_violations  # and nothing else
    policy_violations.clear()
    page.context.close()


def test_the_page_works_under_its_policy(open_page):
    """Sliders, torques, the math font, the 3D scene: all there, and the policy refused nothing."""
    page = open_page()
    policy = page.evaluate("async () => (await fetch('/')).headers.get('content-security-policy')")
    assert policy is not None and "connect-src 'self'" in policy  # the page in front of us has it
    page.get_by_role("slider").nth(0).focus()
    for _ in range(10):
        page.keyboard.press("ArrowRight")
    expected = torque(idm(np.deg2rad([10.0, 0.0]), [0, 0], [0, 0], Params())[0])
    page.wait_for_function(
        "([sel, text]) => document.querySelector(sel).innerText.trim() === text", arg=[GAMMA1, expected]
    )
    # The equations are set in the math font the server sends as a data: URL (font-src).
    page.wait_for_function(
        "() => [...document.fonts].some((f) => f.family.includes('STIX Two Math') && f.status === 'loaded')",
        timeout=15_000,
    )
    # The scene drew the arm: its node is there and the canvas is not blank.
    page.wait_for_function("() => window.__viserMutable.nodeRefFromName['/arm/link1'] !== undefined")
    page.add_style_tag(content=HIDE_NOTIFICATIONS)
    shot = Image.open(io.BytesIO(page.locator("canvas").first.screenshot())).convert("RGB")
    assert len(shot.getcolors(1 << 24) or []) > 50  # a blank canvas has one colour
    page.get_by_role("tab", name="Lessons").click()
    page.get_by_role("combobox", name="Lesson").wait_for()  # (the policy's refusals: checked after it)
