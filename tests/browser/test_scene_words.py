"""In Chromium: the 3D view has a text alternative (1.1.1) and the docked panels a width without dragging
(2.5.7). The scene's canvas is an image named by the server's description (θ1's value as its slider shows
it), which follows a real key press on θ1's slider; a click on "wider" widens the left dock region."""

from __future__ import annotations

import numpy as np

from app.panels.arm.layout import START, STEP
from dynamics import Params, tip_position
from tests.support.waiting import page_built

CANVAS = "#root canvas[role=img]"
LABEL = f"() => (document.querySelector('{CANVAS}') || {{}}).ariaLabel || ''"


def test_the_canvas_is_an_image_named_by_the_arms_pose_and_follows_a_key_press(open_page, served):
    page = open_page()
    page_built(page, served)
    page.wait_for_function(f"() => ({LABEL})().includes('θ1 = 0°')", timeout=30_000)
    canvas = page.locator(CANVAS)
    assert canvas.count() == 1 and canvas.evaluate("c => c.closest('.uplot') === null")
    described = canvas.evaluate("c => document.getElementById(c.getAttribute('aria-describedby'))")
    assert described is not None
    source = page.locator("[data-scene-description]")
    assert source.text_content() == canvas.get_attribute("aria-label")
    x, y = tip_position((0.0, 0.0), Params())
    assert f"x0 = {x:.3f} m, y0 = {y:.3f} m" in (source.text_content() or "")
    # visually hidden, still in the accessibility tree (not display:none), and no live region
    box = source.evaluate("e => [getComputedStyle(e).display, e.getBoundingClientRect().width]")
    assert box[0] != "none" and box[1] <= 1
    assert source.evaluate("e => e.closest('[aria-live]') === null")

    slider = page.get_by_role("slider").first  # θ1, 1° a step
    slider.focus()
    page.keyboard.press("ArrowRight")
    page.wait_for_function(
        "() => document.querySelector('[role=slider]').getAttribute('aria-valuenow') === '1'", timeout=30_000
    )
    page.wait_for_function(
        f"() => ({LABEL})().includes('θ1 = 1°')", timeout=30_000
    )  # within the 0.5 s throttle
    x, y = tip_position((np.deg2rad(1.0), 0.0), Params())
    assert f"x0 = {x:.3f} m, y0 = {y:.3f} m" in page.evaluate(LABEL)


def test_a_click_on_wider_widens_the_left_panel_in_the_page(open_page, served):
    page = open_page()
    page_built(page, served)
    region = page.locator('[data-dock-region="left"]')
    width = lambda: region.evaluate("e => e.getBoundingClientRect().width")  # noqa: E731
    before = width()
    page.get_by_text("Panels", exact=True).click()  # the folder opens
    group = page.get_by_text("Left panel", exact=True).locator("xpath=ancestor::*[.//button][1]")
    group.get_by_role("button", name="wider", exact=True).click()
    page.wait_for_function(
        "w => document.querySelector('[data-dock-region=\"left\"]').getBoundingClientRect().width >= w",
        arg=before + STEP - 1,
        timeout=30_000,
    )
    assert abs(width() - before - STEP) <= 2, (before, width())  # one step; it started at the server's
    assert abs(before - START[0]) <= 40, before  # 540 px (and the region's own border)
