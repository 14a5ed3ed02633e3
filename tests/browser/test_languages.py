"""In Chromium: a page opens in its browser's language or in the one its address names, and the selector
switches a page's language with its arm and its lesson progress kept (a real click, a real key press)."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.browser


def _page(browser, served, path: str = "/", locale: str = "en-US"):
    context = browser.new_context(viewport={"width": 1400, "height": 900}, locale=locale)
    page = context.new_page()
    page.goto(f"http://127.0.0.1:{served.server.get_port()}{path}")
    page.wait_for_selector('[data-quantity="Gamma1"]', timeout=60_000)
    return context, page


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
        torque = page.locator('[data-quantity="Gamma1"]').first.inner_text()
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
