"""Markup typed into the page comes back as text: script, style and Markdown payloads typed into every
text input of every panel create nothing and hide nothing, in a tab of its own and with ``--shared``
(where one student's text reaches every tab).

Each payload fits in the 40 characters a number box's message quotes, so the whole payload is shown.
"""

from __future__ import annotations

import pytest

from app.inputs import MAX_CHARS
from dynamics import GLOSSARY, PARAM_GROUPS

from .conftest import HIDE_NOTIFICATIONS, free_port
from .test_page import GAMMA1, input_labelled

PAYLOADS = [
    '<img src=x onerror="window.__pwn=1">',
    "<style>body{display:none}.pwn{}</style>",
    "<b id=pwn>bold</b><u id=pwn>u</u>",
    "[click](javascript:window.__pwn=2)",
    "![i](http://127.0.0.1:9/pwn.png)",
    "**pwn** _pwn_ www.pwn.example",
    "<svg onload=window.__pwn=3><b id=pwn>",
    '<iframe srcdoc="<b id=pwn>x</b>">',
    "<a href=//pwn.example>x</a> `pwn`",
]
assert all(len(p) <= MAX_CHARS for p in PAYLOADS)

# Whatever a payload could make: a script that ran, an element it carries, a style rule, a link, Markdown.
HARM = """() => ({
  ran: window.__pwn === undefined ? null : window.__pwn,
  images: document.querySelectorAll('img[src="x"], img[src*="pwn"]').length,
  ids: document.querySelectorAll('#pwn').length,
  styles: [...document.querySelectorAll('style')].filter(s => s.textContent.includes('.pwn')).length,
  links: [...document.querySelectorAll('a')].filter(a => /javascript:|pwn/.test(a.getAttribute('href') || ''))
    .length,
  svg: document.querySelectorAll('svg[onload]').length,
  iframes: document.querySelectorAll('iframe').length,
  markdown: [...document.querySelectorAll('strong, em, code')].filter(e => e.textContent === 'pwn').length,
  hidden: getComputedStyle(document.body).display === 'none',
})"""
HARMLESS = {
    "ran": None, "images": 0, "ids": 0, "styles": 0, "links": 0, "svg": 0, "iframes": 0, "markdown": 0,
    "hidden": False,
}  # fmt: skip
DESIGN, MONTE_CARLO, IDENTIFY = "Design the trajectory", "Run the Monte Carlo", "Identify the recording"
# label -> (name in its message, the value to put back so that the next box's message shows, the button)
LAB_BOXES = {
    "torque limit Γ1 [N·m]": ("torque limit Γ1", "none", DESIGN),
    "torque limit Γ2 [N·m]": ("torque limit Γ2", "none", DESIGN),
    "robot seed": ("robot seed", "0", DESIGN),
    "noise seed": ("noise seed", "0", DESIGN),
    "encoder [counts/motor rev]": ("encoder", "4096", DESIGN),
    "cutoff [Hz]": ("cutoff", "auto", DESIGN),
    "position noise [deg]": ("position noise", "1e-3", DESIGN),
    "torque noise σ1 [N·m]": ("torque noise σ1", "0.05", DESIGN),
    "torque noise σ2 [N·m]": ("torque noise σ2", "0.02", DESIGN),
    "energy interval [s]": ("energy interval", "0.03", DESIGN),
    "repetitions": ("repetitions", "100", MONTE_CARLO),
    "l1 [m]": ("l1", "0.25", IDENTIFY),  # the recording's constants (after the example is loaded)
    "g [m/s²]": ("g", "9.81", IDENTIFY),
    "n1 (gear ratio)": ("n1", "50", IDENTIFY),
    "n2 (gear ratio)": ("n2", "50", IDENTIFY),
}
LAB_FOLDERS = (
    "2. True robot and measurements", "3. From measurements to W", "5. Is σ honest? Monte Carlo",
    "6. Your own data, and a real robot",
)  # fmt: skip


def assert_harmless(page) -> None:
    assert page.evaluate(HARM) == HARMLESS
    assert page.get_by_role("tab", name="Torques and equations").is_visible()  # the page still shows


def shown(page, text: str) -> None:
    """Wait until the page's text includes ``text``."""
    page.wait_for_function("t => document.body.textContent.includes(t)", arg=text, timeout=20_000)


def shown_as_text(page, messages: list[str]) -> None:
    """Each message, payload included, is on the page as text (so the test saw what it checks)."""
    text = page.evaluate("() => document.body.textContent")
    assert all(m in text for m in messages), [m for m in messages if m not in text]


def visible_input(page, label: str):
    """The text box of a label among those on screen (the lab's l1 and the Parameters tab's share one)."""
    return (
        page.locator("label:visible", has_text=label)
        .locator("xpath=ancestor::div[.//input][1]")
        .locator("input")
        .first
    )


def open_tab(page, name: str) -> None:
    page.get_by_role("tab", name=name).click()


def expand(page, folder: str) -> None:
    page.get_by_text(folder, exact=True).click()


def type_into_every_box(page, others: list) -> None:
    """Every text input of every panel, each given a payload, each payload in each panel."""
    # Parameters: every number box (one folder starts collapsed).
    open_tab(page, "Parameters")
    expand(page, "Geometry")
    names = [name for group in PARAM_GROUPS.values() for name in group]
    messages = []
    for i, name in enumerate(names):
        payload = PAYLOADS[i % len(PAYLOADS)]
        input_labelled(page, f"{name} [{GLOSSARY[name].unit}]").fill(payload)
        shown(page, f"⚠️ {name}: '")  # its message is there, whatever became of the payload
        messages.append(f"{name}: '{payload}' is not a number")
    assert_harmless(page)
    shown_as_text(page, messages)
    open_tab(page, "Arm")
    page.get_by_role("button", name="Reset to defaults").click()  # clears those messages
    page.wait_for_function("() => !document.body.textContent.includes('⚠️ m2:')")
    # The lab: each knob's message quotes it when a job is asked for (one folder of knobs at a time).
    page.get_by_role("tab", name="Identification lab").click()
    for folder in LAB_FOLDERS:
        expand(page, folder)
    page.get_by_role("button", name="Load the real-robot example").click()  # its constants' boxes next
    shown(page, "Recording identified")
    for i, (label, (name, good, button)) in enumerate(LAB_BOXES.items()):
        payload = PAYLOADS[(i + 3) % len(PAYLOADS)]
        box = visible_input(page, label)
        box.fill(payload)
        page.get_by_role("button", name=button).click()
        shown(page, f"⚠️ {name}: '")
        assert_harmless(page)
        shown_as_text(page, [f"{name}: '{payload}' is not a number"])
        box.fill(good)
    # Lessons: every exercise box of the first lesson, checked.
    page.get_by_role("tab", name="Lessons").click()
    checks = page.get_by_role("button", name="Check")
    boxes = page.locator("label", has_text=" =").locator("xpath=ancestor::div[.//input][1]").locator("input")
    for i in range(checks.count()):
        before = page.locator("[data-result]").count()
        boxes.nth(i).fill(PAYLOADS[i % len(PAYLOADS)])
        checks.nth(i).click()
        page.wait_for_function(f"() => document.querySelectorAll('[data-result]').length > {before}")
    assert page.locator("[data-result=refused]").count() == checks.count() > 0
    for p in (page, *others):
        assert_harmless(p)


def test_typed_markup_is_shown_as_text_in_a_tab_of_its_own(open_page):
    page = open_page()
    type_into_every_box(page, [])
    page.reload()  # and nothing was kept that would run in a tab opened later
    page.wait_for_selector(GAMMA1, timeout=30_000)
    assert_harmless(page)


@pytest.fixture(scope="module")
def shared():
    from app.server import start

    app = start(port=free_port(), shared=True)
    yield app
    app.stop()


def test_typed_markup_is_shown_as_text_in_every_tab_when_shared(browser, shared):
    pages = []
    for _ in range(2):
        page = browser.new_context(viewport={"width": 1400, "height": 900}).new_page()
        page.goto(f"http://127.0.0.1:{shared.server.get_port()}")
        page.wait_for_selector(GAMMA1, timeout=30_000)
        page.add_style_tag(content=HIDE_NOTIFICATIONS)
        pages.append(page)
    try:
        type_into_every_box(pages[0], pages[1:])
        late = browser.new_context().new_page()  # a tab that joins afterwards gets the messages too
        pages.append(late)
        late.goto(f"http://127.0.0.1:{shared.server.get_port()}")
        late.wait_for_selector(GAMMA1, timeout=30_000)
        late.add_style_tag(content=HIDE_NOTIFICATIONS)
        open_tab(late, "Identification lab")  # the lab's last message is still there for it
        expand(late, LAB_FOLDERS[-1])
        last = len(LAB_BOXES) - 1
        name = list(LAB_BOXES.values())[last][0]
        shown(late, f"⚠️ {name}: '")
        assert_harmless(late)
        shown_as_text(late, [f"{name}: '{PAYLOADS[(last + 3) % len(PAYLOADS)]}' is not a number"])
    finally:
        for page in pages:
            page.context.close()
