"""The Homework tab in a real page: the teacher's link opens the student's variant, an answer is checked,
and "Download my submission" gives the browser the file to hand in."""

from __future__ import annotations

import json
from pathlib import Path

from lessons.homework import keys, load, make_code, variant

from .conftest import HIDE_NOTIFICATIONS
from .test_page import input_labelled

SECRET = b"the browser test's secret"
STUDENT = "s0007"


def test_the_link_opens_the_variant_and_the_submission_downloads(browser, served):
    code = make_code("torques", keys.set_key(SECRET, "torques"))
    mine = variant(load("torques"), keys.set_key(SECRET, "torques"), STUDENT)
    context = browser.new_context(viewport={"width": 1400, "height": 900}, accept_downloads=True)
    try:
        page = context.new_page()
        page.goto(f"http://127.0.0.1:{served.server.get_port()}/homework/{code}/{STUDENT}")
        page.wait_for_selector('[data-quantity="Gamma1"]', timeout=30_000)
        page.add_style_tag(content=HIDE_NOTIFICATIONS)
        page.get_by_role("tab", name="Homework").click()
        H11 = mine.get("torques.H11")
        shown = page.locator('[data-exercise="torques.H11"]')
        shown.wait_for(timeout=30_000)
        for name, x in H11.values:
            assert f"= {x:g}" in shown.inner_text(), name
        box = input_labelled(page, "H11 =")
        box.fill(f"{H11.answer:.6g}")
        row = page.locator("label", has_text="H11").nth(1).locator("xpath=ancestor::div[.//button][1]")
        row.get_by_role("button", name="Check").click()
        page.locator('[data-result="right"]').first.wait_for(timeout=30_000)
        with page.expect_download(timeout=30_000) as info:
            page.get_by_role("button", name="Download my submission").click()
        download = info.value
        assert download.suggested_filename == f"torques-{STUDENT}.json"
        data = json.loads(Path(download.path()).read_text(encoding="utf-8"))
        assert data == {"set": "torques", "student": STUDENT, "answers": {"torques.H11": f"{H11.answer:.6g}"}}
    finally:
        context.close()
