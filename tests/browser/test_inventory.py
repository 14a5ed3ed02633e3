"""The self-study concept inventory in the real page: a student opens it in the Lessons tab and takes
the pre-test, each real click replacing the item by the next; the rest of the test is answered on the
server (the websocket test clicks through all of it), and the page shows the score per topic; at
1280x720 nothing scrolls sideways."""

from __future__ import annotations

import pytest

from app.panels.course.inventory import TITLE
from lessons import inventory

from .layout import sideways_scrolls

# 35-55 s here on 2 shared cores, most of it the page's load (the items: 0.5-1 s a click).
pytestmark = pytest.mark.slow
ITEM = '[data-inventory-item="{}"]'
CLICKED = 3  # items answered with real clicks


def test_a_student_takes_the_pre_test_with_real_clicks_and_reads_the_scores(open_page, served):
    page = open_page((1280, 720))
    page.get_by_role("tab", name="Lessons").click()
    page.get_by_text(TITLE, exact=True).click()
    page.get_by_role("button", name="pre-test", exact=True).click()
    items = inventory.items()
    for item in items[:CLICKED]:
        page.wait_for_selector(ITEM.format(item.id), timeout=10_000)
        assert sideways_scrolls(page) == []
        page.get_by_role("button", name=inventory.letter(item.answer), exact=True).click()
        page.wait_for_selector(ITEM.format(item.id), state="detached", timeout=10_000)
    page.wait_for_selector(ITEM.format(items[CLICKED].id), timeout=10_000)
    (panel,) = [v.inventory for v in served.views.all().values() if v.inventory.answers["pre"]]
    assert panel.answers["pre"] == {i.id: i.answer for i in items[:CLICKED]}
    for k in range(CLICKED, len(items)):
        panel.answer("pre", k, "Skip")
    table = page.wait_for_selector("[data-inventory-results]", timeout=10_000)
    row = table.query_selector("tr:last-child").inner_text()
    assert f"{CLICKED}/{len(items)} ({100 * CLICKED / len(items):.0f} %)" in row and "—" in row
    assert "v0, not yet validated" in page.get_by_text(TITLE, exact=True).inner_text()
    assert sideways_scrolls(page) == []
