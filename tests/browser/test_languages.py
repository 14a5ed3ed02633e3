"""In Chromium: a page opens in its browser's language or in the one its address names, and the selector
switches a page's language with its arm and its lesson progress kept (a real click, a real key press)."""

from __future__ import annotations

import re

import pytest

from app.panels.arm.joints import JOINT_SLIDERS
from tests.support.waiting import page_built, until

pytestmark = pytest.mark.browser


def _page(browser, served, path: str = "/", locale: str = "en-US"):
    context = browser.new_context(viewport={"width": 1400, "height": 900}, locale=locale)
    page = context.new_page()
    page.goto(f"http://127.0.0.1:{served.server.get_port()}{path}")
    page.wait_for_selector('[data-quantity="Gamma1"]', timeout=60_000)
    return context, page


def served_torque(view) -> str | None:
    """Γ1 as the server last sent it to the page (the torque table's cell)."""
    found = re.search(r'data-quantity="Gamma1"[^>]*><b>([^<]*)</b>', view.torques.gui_table.content)
    return found.group(1) if found else None


def page_torque(page) -> str:
    return page.locator('[data-quantity="Gamma1"]').first.inner_text().strip()


def _lang(page) -> str:
    return page.evaluate("document.documentElement.lang")  # set when served, then by the client patch


def test_the_page_follows_the_browsers_language_and_the_address_wins(browser, served):
    context, page = _page(browser, served, "/", locale="de-DE")
    try:
        assert _lang(page) == "de"
        assert page.get_by_role("tab", name="Momente und Gleichungen").count() == 1
    finally:
        context.close()
    context, page = _page(browser, served, "/?lang=fr", locale="de-DE")
    try:
        assert page.url.endswith("/fr/") or "/fr/?" in page.url
        assert _lang(page) == "fr"
        assert page.get_by_role("tab", name="Couples et équations").count() == 1
    finally:
        context.close()


def test_the_selector_switches_the_language_and_keeps_the_arm(browser, served):
    context, page = _page(browser, served, "/?lang=fr")
    try:
        slider = page.get_by_role("slider").first
        slider.focus()
        before = float(slider.get_attribute("aria-valuenow") or "0")
        for _ in range(5):
            page.keyboard.press("ArrowRight")
        page.wait_for_function(
            "v => Number(document.querySelector('[role=slider]').getAttribute('aria-valuenow')) === v",
            arg=before + 5, timeout=20_000,
        )  # fmt: skip
        # Γ1 at that state, as the server computed it: the page shows it once its update has arrived
        # (the slider's value moves on the page first)
        step = JOINT_SLIDERS["q"][4]
        view = page_built(page, served)
        assert until(lambda: view.controls.sliders["q", 0].value == before + 5 * step, 20)
        assert until(lambda: (torque := served_torque(view)) is not None and page_torque(page) == torque, 20)
        torque = served_torque(view)
        page.get_by_label("Langue").first.click()
        page.get_by_role("option", name="English").click()
        page.wait_for_function("document.documentElement.lang === 'en'", timeout=60_000)
        page.wait_for_selector('[data-quantity="Gamma1"]', timeout=60_000)
        page.wait_for_function(
            "v => Number(document.querySelector('[role=slider]').getAttribute('aria-valuenow')) === v",
            arg=before + 5, timeout=20_000,
        )  # fmt: skip
        assert page.get_by_role("tab", name="Torques and equations").count() == 1
        page.wait_for_function(
            "t => document.querySelector('[data-quantity=\"Gamma1\"]').innerText === t",
            arg=torque,
            timeout=20_000,
        )
    finally:
        context.close()


NOTICE_TITLED = (
    "t => [...document.querySelectorAll('.mantine-Notification-title')].some(e => e.textContent === t)"
)

# The names (aria-label) of viser's own controls on the page, and the text of its tooltip shown.
VISER_NAMES = """() => [...document.querySelectorAll('button[aria-label], [role=button][aria-label]')]
  .map(el => el.getAttribute('aria-label'))"""


def test_viser_own_controls_are_named_in_the_pages_language(browser, served):
    """viser's dock writes English names and tooltips (client_patch.VISER_WORDS): a French page shows
    them in French, the ones that appear after a click too, and after a switch in German."""
    from app.serving.client_patch import VISER_WORDS
    from lessons.i18n import translator

    fr, de = translator("fr"), translator("de")
    named = 'n => document.querySelector(`[aria-label="${n}"]`) !== null'
    tipped = "t => [...document.querySelectorAll('.mantine-Tooltip-tooltip')].some(e => e.textContent === t)"
    context, page = _page(browser, served, "/fr/")
    try:
        page.wait_for_function(named, arg=fr._("Collapse panel area"), timeout=20_000)
        english = set(page.evaluate(VISER_NAMES)) & set(VISER_WORDS)
        assert not english, f"English on a French page: {english}"
        # viser's own notice of a software renderer (Chromium here draws without a GPU), in French
        title = fr._("Software WebGL rendering detected")
        page.wait_for_function(NOTICE_TITLED, arg=title, timeout=20_000)
        chevron = page.locator('[data-dock-region-collapse="right"]')
        chevron.hover()  # its tooltip, after viser's 300 ms
        page.wait_for_function(tipped, arg=fr._("Collapse"), timeout=10_000)
        chevron.click()  # the right panels fold into a rail, with a control of its own
        rail = page.locator('[data-dock-region="right"] [data-dock-minimize-all]')
        rail.wait_for(timeout=10_000)
        page.wait_for_function(
            "([el, words]) => words.includes(el.getAttribute('aria-label'))",
            arg=[rail.element_handle(), [fr._(w) for w in VISER_WORDS if w.startswith("Expand")]],
            timeout=10_000,
        )
        rail.click()
        page.get_by_label(fr._("Language")).first.click()
        page.get_by_role("option", name="Deutsch").click()
        page.wait_for_function("document.documentElement.lang === 'de'", timeout=60_000)
        page.wait_for_function(named, arg=de._("Collapse panel area"), timeout=20_000)
        names = set(page.evaluate(VISER_NAMES))
        assert not names & {fr._(w) for w in VISER_WORDS} and not names & set(VISER_WORDS), names
    finally:
        context.close()
