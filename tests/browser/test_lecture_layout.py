"""The lecture's two pages, the teacher's and a follower's, at 1280 x 720 and 1920 x 1080: nothing
scrolls sideways, no equation is cut or drawn under its value, no tab strip wraps into more rows than
at the usual text size; presentation mode is each page's own (a follower got the teacher's large text,
its checkbox greyed); and a follower answers the open lesson's exercise in the lecture, counted for
the teacher. Pages are opened once per viewport; 105 s for the three tests on 2 busy cores (marked slow)."""

from __future__ import annotations

from typing import Any

import pytest

import lessons
from app.lecture.tally import exercise_label
from app.panels.presentation import LABEL

from .conftest import ARTIFACTS, HIDE_NOTIFICATIONS, free_port
from .layout import equations_cut, sideways_scrolls

pytestmark = pytest.mark.slow
TOKEN = "browser-lecture-layout-token-4Rt"
VIEWPORTS = ((1280, 720), (1920, 1080))
FONT = "() => parseFloat(getComputedStyle(document.documentElement).fontSize)"
# Per tab strip in view: its labels and how many rows its tabs stand in.
TAB_ROWS = """() => [...document.querySelectorAll('[role=tablist]')].filter(t => t.getClientRects().length)
  .map(t => { const tabs = [...t.querySelectorAll('[role=tab]')];
    return [tabs.map(e => e.innerText.trim()).join('|'),
            new Set(tabs.map(e => Math.round(e.getBoundingClientRect().top))).size]; })"""
USUAL: dict[Any, float] = {}  # page -> its root font size (px) with presentation mode off


@pytest.fixture(scope="module")
def lecture():
    from app.server import start

    app = start(port=free_port(), lecture=True, token=TOKEN)
    yield app
    app.stop()


@pytest.fixture(scope="module")
def pages(browser, lecture) -> Any:
    """pages(viewport) -> (teacher's page, a follower's page) at that size, opened on first use."""
    opened: dict[tuple[int, int], tuple[Any, Any]] = {}

    def pages_for(viewport: tuple[int, int]) -> tuple[Any, Any]:
        if viewport not in opened:
            pair = []
            for path in (f"/teach/{TOKEN}", "/"):
                context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
                page = context.new_page()
                page.goto(f"http://127.0.0.1:{lecture.server.get_port()}{path}")
                page.wait_for_selector('[data-quantity="Gamma1"]', timeout=30_000)
                page.add_style_tag(content=HIDE_NOTIFICATIONS)
                USUAL[page] = page.evaluate(FONT)  # viser's root size, presentation mode off
                pair.append(page)
            pair[1].get_by_text("Following the lecture").wait_for(timeout=20_000)
            pair[1].get_by_text("Your answers", exact=True).wait_for(timeout=20_000)
            opened[viewport] = (pair[0], pair[1])
        return opened[viewport]

    yield pages_for
    for pair in opened.values():
        for page in pair:
            page.context.close()


def set_presentation(page: Any, on: bool) -> None:
    box = page.get_by_label(LABEL)
    assert box.count() == 1 and box.is_enabled()  # one checkbox, the page's own, never greyed
    box.set_checked(on)
    page.wait_for_function(f"() => ({FONT})() {'>' if on else '=='} {USUAL[page]}")


def usual_rows(page: Any) -> dict[str, int]:
    return dict(page.evaluate(TAB_ROWS))


@pytest.mark.parametrize("viewport", VIEWPORTS, ids=[f"{w}x{h}" for w, h in VIEWPORTS])
def test_nothing_overflows_and_presentation_mode_is_each_pages_own(pages, viewport):
    teacher, follower = pages(viewport)
    for page in (teacher, follower):
        set_presentation(page, False)
    rows = {id(page): usual_rows(page) for page in (teacher, follower)}
    for large in (teacher, follower):  # one page in presentation mode, the other not
        small = follower if large is teacher else teacher
        set_presentation(small, False)
        set_presentation(large, True)
        assert small.evaluate(FONT) == USUAL[small]  # the other page keeps its own size
        for page in (teacher, follower):
            page.evaluate("() => document.fonts.ready")
            who = "teacher" if page is teacher else "follower"
            mode = "presentation" if page is large else "normal"
            ARTIFACTS.mkdir(exist_ok=True)
            page.screenshot(path=str(ARTIFACTS / f"lecture-{who}-{mode}-{viewport[0]}.png"))
            assert sideways_scrolls(page) == [], (who, mode)  # the page or a panel, with its widths
            assert equations_cut(page) == [], (who, mode)  # eq. (24)'s rows, with their widths
            # The tab strips stand in as many rows as at the usual size (the left one wrapped into 3).
            assert usual_rows(page) == rows[id(page)], (who, mode)
        set_presentation(large, False)


def test_a_follower_answers_the_open_lessons_exercise_and_the_teacher_counts_it(pages, lecture):
    teacher, follower = pages(VIEWPORTS[0])
    ex = lessons.catalog()[0].exercises[0]  # the lesson the lecture has open
    before = lecture.lecture.tally.row(ex.id)[0]
    mine = follower.locator("label", has_text=f"{ex.quantity} =").locator("xpath=ancestor::div[.//input][1]")
    box = mine.locator("input").locator("visible=true").first
    assert box.is_enabled()  # the follower's own box (the lesson's on the left is the teacher's)
    box.fill(lessons.solution(ex.id).text)
    follower.get_by_role("button", name="Check").locator("visible=true").first.click()
    follower.locator("[data-result=correct]").wait_for(timeout=10_000)
    row = teacher.locator(f'tr[data-exercise="{ex.id}"]')
    row.get_by_text(str(before + 1), exact=True).wait_for(timeout=10_000)
    assert row.locator("td").first.inner_text() == exercise_label(ex)
    assert teacher.locator("[data-result=correct]").count() == 0  # the verdict is the follower's alone
