"""The lessons' equations on the real page at 1400 x 900: each fits its column whole, and its equation
number stands beside it, never over it (eq. (23) was cut off, "(23)" drawn over its first row)."""

from __future__ import annotations

import lessons

from .conftest import ARTIFACTS
from .layout import equations_cut


def test_every_lessons_equations_fit_and_their_numbers_stand_clear(open_page):
    page = open_page()  # 1400 x 900, the size the issue was seen at
    page.get_by_role("tab", name="Lessons").click()
    bad = {}
    for lesson in lessons.catalog():
        page.get_by_role("combobox", name="Lesson").click()
        page.get_by_role("option", name=f"{lesson.number}. {lesson.title}", exact=True).click()
        count = sum(b.kind == "math" for b in lesson.blocks)
        page.wait_for_selector(f"text={lesson.number}. {lesson.title}")
        page.wait_for_function(
            "n => [...document.querySelectorAll('div.idm-eq')]"
            ".filter(d => d.offsetParent && d.querySelector('math')).length >= n",
            arg=count,
        )
        if lesson.id == "idm":
            ARTIFACTS.mkdir(exist_ok=True)
            page.locator("div.idm-eq", has_text="(23)").first.scroll_into_view_if_needed()
            page.screenshot(path=str(ARTIFACTS / "lesson7.png"))
        found = equations_cut(page)
        if found:
            bad[lesson.number] = found
    assert bad == {}, bad  # lesson number: the equations cut off or overlapped, with their widths in px
