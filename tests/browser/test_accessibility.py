"""axe-core on every tab of the default page, in each language: no critical and no serious violation of
WCAG 2.2's A/AA rules (issue 26, "Accessible"; the rules and the tabs: tests/support/axe.py).

One page per language, its tabs switched in it: the left panel's and the right panel's tabs are opened in
pairs (the k-th of each, while the right panel has one), and axe audits the panels whose tab changed (the
whole page the first time: the title bar, the notification, the scene's labels). The "Software WebGL"
notification is left shown, so that its close button is audited too.
Before the lead's language routing lands, ``/?lang=fr`` is the English page: these still run.
"""

from __future__ import annotations

import pytest

from tests.support import axe
from tests.support.waiting import page_built

CELL = '[data-quantity="Gamma1"]'
SETTLED = "() => !document.documentElement.hasAttribute('data-a11y-pending')"  # the patch's pass is done


def settle(page, tab=None) -> None:
    """Wait for ``tab`` (a locator) to be open and for the client patch to have seen the page."""
    if tab is not None:
        page.wait_for_function("(t) => t.getAttribute('aria-selected') === 'true'", arg=tab.element_handle())
    page.wait_for_function(SETTLED, timeout=10_000)


@pytest.mark.slow  # 7 audits of two panels each: 15-40 s a language on 2 busy cores
@pytest.mark.parametrize("lang", ["en", "fr", "de"])
def test_every_tab_has_no_critical_or_serious_violation(browser, served, lang):
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    try:
        page = context.new_page()
        page.goto(f"http://127.0.0.1:{served.server.get_port()}/?lang={lang}")
        page.wait_for_selector(CELL, timeout=60_000)
        page.wait_for_selector(".mantine-Notification-root", timeout=30_000)  # the "Software WebGL" notice
        page_built(page, served)
        counts = axe.tab_count(page)
        assert len(counts) == 2 and counts[0] >= 6 and counts[1] == 3, f"tab lists: {counts}"
        failures, seen = [], []
        for k in range(max(counts)):
            opened = [(strip, k) for strip, n in enumerate(counts) if k < n]  # the panels whose tab changes
            for strip, i in opened:
                axe.tab(page, strip, i).click()
            for strip, i in opened:
                settle(page, axe.tab(page, strip, i))
            names = [axe.tab(page, strip, i).inner_text().strip() for strip, i in opened]
            seen.append(names)
            within = None if k == 0 else ", ".join(axe.tab_panel(page, strip) for strip, _ in opened)
            found = axe.blocking(axe.audit(page, within))
            if found:
                failures.append(f"with the tabs {' + '.join(names)} open:\n{axe.describe(found)}")
        assert sum(map(len, seen)) == sum(counts)  # every tab was opened and audited
        assert not failures, f"axe-core, lang={lang}:\n" + "\n".join(failures)
        # The page says its language, the one its marker names (the lead's routing makes it ``lang``).
        marker = page.get_attribute("[data-page-lang]", "data-page-lang")
        assert page.evaluate("document.documentElement.lang") == marker and marker in ("en", "fr", "de")
    finally:
        context.close()
