"""The page from the keyboard alone (issue 26, "Accessible"; WCAG 2.1.1, 2.4.7): every tab opened with the
arrow keys and Enter on its tab list, Tab through every control of it with the focus visible at each stop,
and one control of each kind operated: a slider (ArrowRight: one step, and the camera stays where it
was), a number box (typed, Enter: the server has it), buttons (Enter, Space), a checkbox (Space), a
dropdown (arrows and Enter).
"""

from __future__ import annotations

import pytest

from app.panels.arm.joints import JOINT_SLIDERS
from tests.support import axe
from tests.support.waiting import page_built, until

CELL = '[data-quantity="Gamma1"]'
SETTLED = "() => !document.documentElement.hasAttribute('data-a11y-pending')"
FOCUSABLE = "a[href], button, input, select, textarea, [tabindex]:not([tabindex='-1'])"

# The focused element: a description, whether its focus is drawn (an outline or a box shadow), and the
# panel (dock group) it is in.
FOCUSED = """() => {
  const el = document.activeElement;
  if (!el || el === document.body) return null;
  const s = getComputedStyle(el);
  const drawn = (s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) > 0) || s.boxShadow !== 'none';
  const group = el.closest('[data-dock-group]');
  const text = (el.getAttribute('aria-label') || el.innerText || el.value || '').trim().slice(0, 40);
  return {what: `${el.tagName.toLowerCase()}[${el.getAttribute('role') || el.type || ''}] "${text}"`,
          drawn, group: group ? group.dataset.dockGroup : null, key: el.dataset.idmKey || null};
}"""

# Every control a keyboard should reach in one panel's open tab (its tab list's tabs apart), each marked
# with a key to recognise it by.
REACHABLE = """([group, focusable]) => {
  const panel = document.querySelector(`[data-dock-group="${group}"]`);
  const all = [...panel.querySelectorAll(focusable)].filter(el =>
    el.offsetParent !== null && !el.disabled && el.getAttribute('aria-hidden') !== 'true'
    && el.getAttribute('role') !== 'tab' && getComputedStyle(el).visibility !== 'hidden');
  all.forEach((el, i) => { el.dataset.idmKey = `${group}:${i}`; });
  return all.map(el => el.dataset.idmKey);
}"""

# The option an open dropdown highlights (Mantine marks it data-combobox-selected), in the dropdown's own
# list: its text, or null while the list has not rendered a highlight.
HIGHLIGHT = """(d) => {
  const list = document.getElementById(d.getAttribute('aria-controls'));
  const on = list && list.querySelector('[data-combobox-selected]');
  return on ? on.textContent.trim() : null;
}"""

# The camera's position (three.js, in viser's client).
CAMERA = "() => { const p = window.__viserMutable.camera.position; return [p.x, p.y, p.z]; }"
FRAMES = "(n) => new Promise(done => { const f = () => (n-- > 0 ? requestAnimationFrame(f) : done()); f(); })"


@pytest.fixture(scope="module")
def page(browser, served):
    context = browser.new_context(viewport={"width": 1400, "height": 900})
    page = context.new_page()
    page.goto(f"http://127.0.0.1:{served.server.get_port()}/")
    page.wait_for_selector(CELL, timeout=60_000)
    page.wait_for_function("() => window.__viserMutable && window.__viserMutable.camera", timeout=30_000)
    page_built(page, served)
    yield page
    context.close()


def view(served):
    """The page's view. Its first cells are on the page before the server has finished building the rest of
    it (and registered it): wait for that."""
    assert until(lambda: len(served.views) == 1, 60), "one page open on this module's server"
    return next(iter(served.views.all().values()))


def open_with_keyboard(page, strip: int, index: int) -> None:
    """Open the ``index``-th tab of tab list ``strip``: focus its open tab, arrows to it, Enter."""
    tabs = page.locator(axe.TAB_LISTS).nth(strip).locator("[role=tab]")
    current = next(i for i in range(tabs.count()) if tabs.nth(i).get_attribute("aria-selected") == "true")
    tabs.nth(current).focus()
    for _ in range(abs(index - current)):
        page.keyboard.press("ArrowRight" if index > current else "ArrowLeft")
    assert page.evaluate("() => document.activeElement.getAttribute('role')") == "tab"
    page.keyboard.press("Enter")
    page.wait_for_function(
        "(t) => t.getAttribute('aria-selected') === 'true'", arg=tabs.nth(index).element_handle()
    )
    page.wait_for_function(SETTLED, timeout=10_000)


def tab_through(page, group: str) -> tuple[list[str], list[str]]:
    """Tab from the panel's open tab until focus leaves the panel: (the stops' keys, stops without a
    visible focus)."""
    keys, hidden = [], []
    for _ in range(400):
        page.keyboard.press("Tab")
        focused = page.evaluate(FOCUSED)
        if focused is None or focused["group"] != group:
            break
        if not focused["drawn"]:
            hidden.append(focused["what"])
        if focused["key"]:
            keys.append(focused["key"])
    return keys, hidden


@pytest.mark.slow  # ~250 key presses over the ten tabs: 10-30 s on 2 busy cores
def test_every_tab_is_reached_and_shows_its_focus(page):
    counts = axe.tab_count(page)
    assert counts[0] >= 6 and counts[1] == 3
    problems = []
    for strip, n in enumerate(counts):
        group = page.locator(axe.TAB_LISTS).nth(strip).get_attribute("data-dock-strip")
        for index in range(n):
            open_with_keyboard(page, strip, index)
            name = axe.tab(page, strip, index).inner_text().strip()
            reachable = page.evaluate(REACHABLE, [group, FOCUSABLE])
            page.locator(axe.TAB_LISTS).nth(strip).locator("[role=tab]").nth(index).focus()
            keys, hidden = tab_through(page, group)
            missed = sorted(set(reachable) - set(keys))
            if hidden:
                problems.append(f"{name}: focus not drawn on {hidden[:5]}")
            if missed:
                what = [
                    page.locator(f'[data-idm-key="{k}"]').evaluate("e => e.outerHTML.slice(0, 90)")
                    for k in missed
                ]
                problems.append(f"{name}: Tab never reached {len(missed)} of {len(reachable)}: {what[:4]}")
    assert not problems, "\n".join(problems)


def test_a_slider_moves_one_step_and_the_camera_stays(page, served):
    open_with_keyboard(page, 1, 0)  # Arm
    slider = page.locator(axe.tab_panel(page, 1)).get_by_role("slider").first  # θ1
    slider.focus()
    before = float(slider.get_attribute("aria-valuenow"))
    camera = page.evaluate(CAMERA)
    page.keyboard.down("ArrowRight")  # held for a while: viser's camera turns while an arrow is down
    page.evaluate(FRAMES, 20)
    page.keyboard.up("ArrowRight")
    step = JOINT_SLIDERS["q"][4]
    page.wait_for_function(
        "(s) => parseFloat(s.getAttribute('aria-valuenow')) !== " + str(before), arg=slider.element_handle()
    )
    assert float(slider.get_attribute("aria-valuenow")) == before + step
    assert until(lambda: view(served).controls.sliders["q", 0].value == before + step, 10)
    page.evaluate(FRAMES, 5)
    assert page.evaluate(CAMERA) == camera, "the arrow key turned the camera too"


def test_a_number_box_a_checkbox_buttons_and_a_dropdown(page, served):
    v = view(served)
    open_with_keyboard(page, 1, 2)  # Parameters: a number box
    box = page.get_by_label("m2 [kg]", exact=True)
    box.focus()
    page.keyboard.press("ControlOrMeta+a")
    page.keyboard.type("2.5")
    page.keyboard.press("Enter")
    assert until(lambda: v.session.state.params.m2 == 2.5, 10), v.session.state.params.m2

    open_with_keyboard(page, 1, 0)  # Arm: a checkbox (Space), a button (Enter)
    frames = page.get_by_label("Show frames R0, R1, R2", exact=True)
    was = v.gui_frames.value
    frames.focus()
    page.keyboard.press("Space")
    assert until(lambda: v.gui_frames.value is (not was), 10)
    page.get_by_role("button", name="Reset to defaults").focus()
    page.keyboard.press("Enter")
    assert until(lambda: v.session.state.params.m2 != 2.5, 10)

    open_with_keyboard(page, 1, 1)  # Motion: a dropdown (arrows, Enter), a button (Space)
    dropdown = page.get_by_label("Motion", exact=True)
    first = v.motion.gui_kind.value
    dropdown.focus()
    page.keyboard.press("ArrowDown")  # opens the list
    page.wait_for_function("(d) => d.getAttribute('aria-expanded') === 'true'", arg=dropdown.element_handle())
    # The open list highlights an option once it has rendered: the current one, or under load already the
    # next (the opening arrow moved it). A person looks, then presses the arrow until another is lit.
    handle = dropdown.element_handle()
    page.wait_for_function(f"(d) => ({HIGHLIGHT})(d) !== null", arg=handle, timeout=20_000)
    for _ in range(3):
        if page.evaluate(HIGHLIGHT, handle) != dropdown.input_value():
            break
        page.keyboard.press("ArrowDown")
        until(lambda: page.evaluate(HIGHLIGHT, handle) != dropdown.input_value(), 5)
    assert page.evaluate(HIGHLIGHT, handle) != dropdown.input_value(), "the arrows never lit another option"
    page.keyboard.press("Enter")
    assert until(lambda: v.motion.gui_kind.value != first, 10), v.motion.gui_kind.value
    page.get_by_role("button", name="Play from the current state").focus()
    page.keyboard.press("Space")
    assert until(lambda: v.motion.player.playing, 10)
    page.get_by_role("button", name="Pause").focus()
    page.keyboard.press("Space")
    assert until(lambda: not v.motion.player.playing, 10)
