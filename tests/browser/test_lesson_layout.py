"""The lessons' equations on the real page at 1400 x 900: each fits its column whole, and its equation
number stands beside it, never over it (eq. (23) was cut off, "(23)" drawn over its first row)."""

from __future__ import annotations

import lessons

from .conftest import ARTIFACTS

# Per displayed equation in view: whether the formula is cut off (its box clips or scrolls it) and
# whether its equation number overlaps what the formula draws (its first child, which overflows).
MEASURE = """() => [...document.querySelectorAll('div.idm-eq')].filter(d => d.offsetParent).map(d => {
  const math = d.querySelector('math');
  const box = d.querySelector('.idm-eq-formula') || d;
  const label = d.querySelector('.idm-eq-label') || d.querySelector(':scope > span');
  const drawn = (math.firstElementChild || math).getBoundingClientRect(), outer = box.getBoundingClientRect();
  let overlap = false;
  if (label) {
    const l = label.getBoundingClientRect();
    overlap = l.left < drawn.right && drawn.left < l.right && l.top < drawn.bottom && drawn.top < l.bottom;
  }
  return {text: (label ? label.innerText : '') + ' ' + math.textContent.slice(0, 30),
          cut: box.scrollWidth > box.clientWidth + 1 || drawn.right > outer.right + 1, overlap,
          widths: [box.scrollWidth, box.clientWidth]};
})"""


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
        found = [s for s in page.evaluate(MEASURE) if s["cut"] or s["overlap"]]
        if found:
            bad[lesson.number] = found
    assert bad == {}, bad  # lesson number: the equations cut off or overlapped, with their widths in px
