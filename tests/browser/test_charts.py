"""In Chromium: a chart is an image named by its title and described by its data in words (the client
patch's fix 12 points the plot at the server's description), and the shown-time sliders zoom it
without a drag: a key press and a click on a track change uPlot's own x scale in the page."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import expect

from tests.support.waiting import page_built, until

pytestmark = pytest.mark.browser

# uPlot's x scale of the chart ``uuid`` as the page draws it (viser's own testpoint of its charts).
X_SCALE = """(uuid) => { const c = window.__viserTestpoints?.uplots?.[uuid]?.chart;
    return c ? [c.scales.x.min, c.scales.x.max] : null; }"""


def shows(page, uuid: str, t0: float, t1: float) -> None:
    page.wait_for_function(
        f"(uuid) => {{ const s = ({X_SCALE})(uuid); return s && Math.abs(s[0] - {t0}) < 1e-6 "
        f"&& Math.abs(s[1] - {t1}) < 1e-6; }}",
        arg=uuid,
        timeout=30_000,
    )


@pytest.mark.slow  # a page, a motion played and two zooms redrawn: 8-15 s on 2 busy cores
def test_a_chart_is_described_by_its_data_and_zoomed_by_a_click_or_a_key(open_page, served):
    page = open_page()
    view = page_built(page, served)
    motion = view.motion
    page.get_by_role("tab", name="Motion").click()
    page.get_by_role("button", name="Play from the current state").click()
    assert until(lambda: "t from 0 s to 10 s." in motion.gui_plot[0].description, 30), "the motion's chart"
    page.get_by_role("button", name="Pause").click()
    assert until(lambda: not motion.player.playing, 10)

    chart = page.get_by_role("img", name="Γ1 and its parts [N·m]")
    expect(chart).to_have_count(1, timeout=30_000)
    words = motion.gui_plot[0].description  # the server's words for the data it sent
    expect(chart).to_have_accessible_description(words, timeout=30_000)
    assert re.search(r"Γ: smallest \S+ N·m at t = \S+ s, largest", words), words

    uuid = motion.gui_plot[0].handle._impl.uuid
    to = page.get_by_role("slider", name="shown to [s]")
    to.focus()
    for _ in range(3):
        to.press("ArrowLeft")  # 10 s -> 9.7 s, a step of 0.1 s each
    assert until(lambda: motion.window.value == (0.0, 9.7), 30), motion.window.value
    shows(page, uuid, 0.0, 9.7)  # the page draws the window
    track = page.locator(".mantine-Slider-root", has=page.get_by_role("slider", name="shown from [s]"))
    box = track.bounding_box()
    assert box is not None
    page.mouse.click(box["x"] + 0.5 * box["width"], box["y"] + 0.5 * box["height"])  # one click: no drag
    assert until(lambda: 3.0 < motion.window.value[0] < 7.0, 30), motion.window.value
    t0, t1 = motion.window.value
    shows(page, uuid, t0, t1)
    expect(chart).to_have_accessible_description(re.compile(rf"^t from {t0:g} s to 9.7 s\. "), timeout=30_000)
