"""axe-core (bundled by ``axe-playwright-python``) on a page, and the page's tabs: the accessibility test
and benchmark audit the same rules the same way.

The rules are WCAG 2.2's A and AA ones (axe's tags below, issue 26); a violation that blocks someone is
``critical`` or ``serious`` in axe's impact. The tabs are found by position in their tab lists, never by
their English names: the same code opens them on the French and German pages.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

TAGS = ("wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22aa")
BLOCKING = ("critical", "serious")
TAB_LISTS = "[role=tablist][data-dock-strip]"  # viser's panels' tab strips: the left and the right panel


def audit(page: Any, within: str | None = None) -> list[dict[str, Any]]:
    """axe's violations of :data:`TAGS` on ``page`` (only inside what the selector ``within`` selects)."""
    from axe_playwright_python.sync_playwright import Axe

    options = {"runOnly": {"type": "tag", "values": list(TAGS)}, "resultTypes": ["violations"]}
    return (
        Axe()
        .run(page, context={"include": [within]} if within else None, options=options)
        .response["violations"]
    )


def blocking(violations: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [v for v in violations if v["impact"] in BLOCKING]


def nodes(violations: list[dict[str, Any]]) -> Counter[tuple[str, str]]:
    """How many elements fail each (rule, impact)."""
    return Counter({(v["id"], v["impact"]): len(v["nodes"]) for v in violations})


def describe(violations: list[dict[str, Any]], per_rule: int = 4) -> str:
    """Each violation's rule, impact, help and (up to ``per_rule``) failing elements, one line each."""
    lines = []
    for v in violations:
        lines.append(f"{v['id']} ({v['impact']}, {len(v['nodes'])} elements): {v['help']}")
        for node in v["nodes"][:per_rule]:
            summary = " ".join(node.get("failureSummary", "").split())[:160]
            lines.append(f"    {' '.join(map(str, node['target']))} {node['html'][:120]!r}: {summary}")
    return "\n".join(lines)


def tab_count(page: Any) -> list[int]:
    """The number of tabs in each of the page's panels' tab lists (left panel first)."""
    return page.eval_on_selector_all(
        TAB_LISTS, "lists => lists.map(l => l.querySelectorAll('[role=tab]').length)"
    )


def tab(page: Any, strip: int, index: int) -> Any:
    """The ``index``-th tab of the ``strip``-th tab list (a Playwright locator)."""
    return page.locator(TAB_LISTS).nth(strip).locator("[role=tab]").nth(index)


def tab_panel(page: Any, strip: int) -> str:
    """A CSS selector of the ``strip``-th panel (its tab list, its open tab's content): axe's ``within``."""
    group = page.locator(TAB_LISTS).nth(strip).get_attribute("data-dock-strip")
    return f'[data-dock-group="{group}"]'
