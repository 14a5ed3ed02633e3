"""The side panels' equations on the real page fit their column, in every tab that shows some, at the
usual screen sizes, with presentation mode (larger text) off and on; and nothing scrolls sideways, the
page or a panel. Ḣ − 2C's entry 12 ran past the Properties panel's edge at 1400 x 900, Newton–Euler's Γ
was 1412 px wide in a 530 px column, and in presentation mode Γ1's parts were drawn under their values."""

from __future__ import annotations

from typing import Any

import pytest

from app.panels.readouts.equations import inertia_mathml, shown_parts
from app.panels.readouts.properties import CORIOLIS_POWERS, formula_mathml
from dynamics.model.newton_euler import STEPS

from .conftest import ARTIFACTS, HIDE_NOTIFICATIONS
from .layout import equations_cut, sideways_scrolls

TABS = {  # tab: how many displayed equations it shows (the default switches: gravity and friction on)
    "Torques and equations": 2 * len(shown_parts(True, True)) + len(inertia_mathml()),
    "Newton–Euler": len(STEPS),
    "Properties": len(formula_mathml()) + len(CORIOLIS_POWERS) + 1,  # the matrices, powers, balance
    "Identification lab": 0,
    "Control": 0,
}
VIEWPORTS = ((1280, 720), (1400, 900), (1920, 1080))
SHOWN = """n => [...document.querySelectorAll('.idm-eq')]
  .filter(d => d.getClientRects().length && d.querySelector('math')).length >= n"""
LARGER = "() => parseFloat(getComputedStyle(document.documentElement).fontSize) > 16"


@pytest.fixture(scope="module")
def pages(browser, served) -> Any:
    """One page per (viewport, presentation mode), opened on first use, kept for every tab's test."""
    opened: dict[tuple[tuple[int, int], bool], Any] = {}

    def page_for(viewport: tuple[int, int], presentation: bool) -> Any:
        if (viewport, presentation) not in opened:
            context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
            page = context.new_page()
            page.goto(f"http://127.0.0.1:{served.server.get_port()}")
            page.wait_for_selector('[data-quantity="Gamma1"]', timeout=30_000)
            page.add_style_tag(content=HIDE_NOTIFICATIONS)
            if presentation:
                page.get_by_label("Presentation mode (larger text)").check()
                page.wait_for_function(LARGER)
            opened[viewport, presentation] = page
        return opened[viewport, presentation]

    yield page_for
    for page in opened.values():
        page.context.close()


@pytest.mark.parametrize("presentation", [False, True], ids=["normal", "presentation"])
@pytest.mark.parametrize("viewport", VIEWPORTS, ids=[f"{w}x{h}" for w, h in VIEWPORTS])
@pytest.mark.parametrize("tab", TABS)
def test_the_panels_equations_fit_and_nothing_scrolls_sideways(pages, tab, viewport, presentation):
    page = pages(viewport, presentation)
    page.get_by_role("tab", name=tab).click()
    page.wait_for_function(SHOWN, arg=TABS[tab])
    page.evaluate("() => document.fonts.ready")  # widths measured in the math font, not a fallback
    if viewport == (1400, 900):
        ARTIFACTS.mkdir(exist_ok=True)
        mode = "presentation" if presentation else "normal"
        page.screenshot(path=str(ARTIFACTS / f"panel-{tab.split()[0].lower()}-{mode}.png"))
    assert equations_cut(page) == [], tab  # the equations cut off or drawn under their values, in px
    assert sideways_scrolls(page) == [], tab  # what scrolls sideways: the page or a panel, its widths
