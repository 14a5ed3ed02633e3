"""In Chromium: the torques in words reach one persistent polite live region (the client patch copies
the server's words into it), in the page's language; and a page that prefers reduced motion tells the
server so (localStorage, read by the control lab)."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.browser


def test_the_torques_in_words_reach_a_polite_live_region_in_the_pages_language(browser, served):
    context = browser.new_context(viewport={"width": 1400, "height": 900}, reduced_motion="reduce")
    page = context.new_page()
    try:
        page.goto(f"http://127.0.0.1:{served.server.get_port()}/?lang=de")
        page.wait_for_selector('[data-quantity="Gamma1"]', timeout=60_000)
        region = page.locator('[data-live-region][role="status"][aria-live="polite"]')
        assert region.count() == 1 and region.inner_text() == ""  # nothing said until asked
        page.get_by_label("Die Momente in Worten beschreiben (Bildschirmleser)").first.check()
        page.wait_for_function(
            "document.querySelector('[data-live-region]').textContent.length > 0", timeout=30_000
        )
        said = region.text_content() or ""
        assert "Gelenk 1" in said and "Gelenk 2" in said and "N·m" in said, said
        assert page.evaluate("localStorage.getItem('idm2r-reduced-motion')") == "1"
    finally:
        context.close()
