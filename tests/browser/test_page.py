"""The real page in headless Chromium: it loads, a slider really moves, and the torque shown is the IDM's.

Each test opens its own browser context (a separate user). Inputs go one at a time, each waited for:
viser's client throttles input messages, so back-to-back keys on different inputs could drop one.
"""

from __future__ import annotations

import time

import numpy as np

from app.panels.arm.scene import DIAL_SWEEP, FULL_SCALE, marker_node
from app.panels.readouts.equations import part_mathml
from app.readout import PARTS
from app.theme import torque
from dynamics import Params, idm
from lessons import speech
from lessons.content import exercises
from tests.support.waiting import until

from .conftest import ARTIFACTS, free_port

GAMMA1 = '[data-quantity="Gamma1"]'
GAMMA2 = '[data-quantity="Gamma2"]'


def move_slider(page, index: int, presses: int, key: str = "ArrowRight") -> None:
    """Press ``key`` on slider ``index`` (θ1, θ2, θ̇1, θ̇2, θ̈1, θ̈2 in order) and wait for its value."""
    slider = page.get_by_role("slider").nth(index)
    start = float(slider.get_attribute("aria-valuenow"))
    slider.focus()
    for _ in range(presses):
        page.keyboard.press(key)
    step = {0: 1.0, 1: 1.0, 2: 0.05, 3: 0.05, 4: 0.5, 5: 0.5}[index]
    target = start + (presses if key == "ArrowRight" else -presses) * step
    page.wait_for_function(
        "([i, v]) => Math.abs(parseFloat(document.querySelectorAll('[role=slider]')[i]"
        ".getAttribute('aria-valuenow')) - v) < 1e-9",
        arg=[index, target],
        polling=20,
    )


def input_labelled(page, label: str):
    """The text box beside a viser label (viser's labels point at no input id, so get_by_label fails)."""
    return (
        page.locator("label", has_text=label)
        .locator("xpath=ancestor::div[.//input][1]")
        .locator("input")
        .first
    )


def wait_for_text(page, selector: str, text: str, timeout: float = 10_000) -> None:
    page.wait_for_function(
        "([s, t]) => document.querySelector(s) && document.querySelector(s).innerText.trim() === t",
        arg=[selector, text],
        timeout=timeout,
    )


def test_moving_a_slider_updates_the_torques_to_the_idm(open_page):
    page = open_page()
    p = Params()
    wait_for_text(page, GAMMA1, torque(idm([0, 0], [0, 0], [0, 0], p)[0]))
    move_slider(page, 0, 15)  # θ1 = 15°
    move_slider(page, 3, 20)  # θ̇2 = 1.0 rad/s
    expected = idm(np.deg2rad([15.0, 0.0]), [0.0, 1.0], [0.0, 0.0], p)
    wait_for_text(page, GAMMA1, torque(expected[0]))
    wait_for_text(page, GAMMA2, torque(expected[1]))
    # The arm turned too: link 1's node holds the rotation θ1 about z (the scene's messages may be applied
    # a frame after the text's, so wait for it rather than read it once).
    expected_z = float(np.sin(np.deg2rad(15.0) / 2))
    page.wait_for_function(
        "(z) => Math.abs(window.__viserMutable.nodeRefFromName['/arm/link1'].quaternion.z - z) < 1e-6",
        arg=expected_z,
        timeout=10_000,
    )
    # ...and the total's marker on joint 1's dial turned by its share of full scale (the last marker).
    angle = np.clip(expected[0] / FULL_SCALE, -1.0, 1.0) * DIAL_SWEEP
    page.wait_for_function(
        "([node, z]) => Math.abs(window.__viserMutable.nodeRefFromName[node].quaternion.z - z) < 1e-6",
        arg=[marker_node(0, len(PARTS)), float(np.sin(angle / 2))],
        timeout=10_000,
    )
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "app.png"))


def _new_view(served, known: set[int]) -> int:
    """The client id of the view that a page just opened created (waiting for it to appear)."""
    if not until(lambda: set(served.views) - known, timeout=10):
        raise AssertionError("opening a page made no view")
    return (set(served.views) - known).pop()


def test_each_tab_has_its_own_arm_and_leaving_frees_it(open_page, served):
    known = set(served.views)
    a = open_page()
    id_a = _new_view(served, known)
    known = set(served.views)
    b = open_page()
    id_b = _new_view(served, known)
    assert id_a != id_b and served.views[id_a].session is not served.views[id_b].session
    rest = torque(idm([0, 0], [0, 0], [0, 0], Params())[0])
    move_slider(a, 0, 30)
    wait_for_text(a, GAMMA1, torque(idm(np.deg2rad([30.0, 0.0]), [0, 0], [0, 0], Params())[0]))
    time.sleep(0.3)  # pause: give a wrongly shared update time to arrive
    assert b.locator(GAMMA1).inner_text().strip() == rest
    assert float(b.get_by_role("slider").nth(0).get_attribute("aria-valuenow")) == 0.0
    a.context.close()
    until(lambda: id_a not in served.views, timeout=10)
    assert id_a not in served.views and id_b in served.views  # the leaver's session is freed, not the other


def test_shared_mode_mirrors_one_arm_to_every_tab(browser):
    from app.server import start

    from .conftest import HIDE_NOTIFICATIONS

    app = start(port=free_port(), shared=True)
    try:
        pages = []
        for _ in range(2):
            page = browser.new_context().new_page()
            page.goto(f"http://127.0.0.1:{app.server.get_port()}")
            page.wait_for_selector(GAMMA1, timeout=30_000)
            page.add_style_tag(content=HIDE_NOTIFICATIONS)
            pages.append(page)
        move_slider(pages[0], 0, 20)
        expected = torque(idm(np.deg2rad([20.0, 0.0]), [0, 0], [0, 0], Params())[0])
        wait_for_text(pages[0], GAMMA1, expected)
        wait_for_text(pages[1], GAMMA1, expected)
        assert float(pages[1].get_by_role("slider").nth(0).get_attribute("aria-valuenow")) == 20.0
        for page in pages:
            page.context.close()
    finally:
        app.stop()


def test_a_bad_number_box_shows_a_message_and_keeps_the_arm(open_page):
    page = open_page()
    page.get_by_role("tab", name="Parameters").click()
    box = input_labelled(page, "m2 [kg]")
    box.fill("heavy")
    page.wait_for_selector("text=m2: 'heavy' is not a number")
    wait_for_text(page, GAMMA1, torque(idm([0, 0], [0, 0], [0, 0], Params())[0]))
    box.fill("0.5")
    wait_for_text(page, GAMMA1, torque(idm([0, 0], [0, 0], [0, 0], Params(m2=0.5))[0]))


def test_a_student_answers_an_exercise_through_the_page(open_page):
    page = open_page()
    page.get_by_role("tab", name="Lessons").click()
    page.get_by_role("combobox", name="Lesson").click()
    page.get_by_role("option", name="2. Heights of G1 and G2, and the potential energy U").click()
    page.wait_for_selector("text=Height of G2, the centre of mass of link 2")
    box = input_labelled(page, "z_G2 =")
    box.fill("c2*sin(th1+th2)")  # measured from O1: the typical mistake
    row = page.locator("label", has_text="z_G2").nth(1).locator("xpath=ancestor::div[.//button][1]")
    row.get_by_role("button", name="Check").click()
    page.wait_for_selector("[data-result=mistake]")
    assert "c2 is measured from O2" in page.locator("[data-result=mistake]").inner_text()
    box.fill("l1*sin(theta1) + c2*sin(theta1+theta2)")
    row.get_by_role("button", name="Check").click()
    page.wait_for_selector("[data-result=correct]")
    page.wait_for_selector("text=Solved 1 of 3")
    page.get_by_role("button", name="Set the scene").click()
    wait_for_text(
        page, GAMMA1, torque(idm(np.deg2rad([30.0, 45.0]), [0, 0], [0, 0], Params(), friction=False)[0])
    )
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "lesson.png"))
    page.reload()  # the same browser comes back: its progress was kept in its localStorage
    page.wait_for_selector(GAMMA1, timeout=30_000)
    page.get_by_role("tab", name="Lessons").click()
    total = len(exercises())  # the course's exercises, however many the lessons hold
    page.wait_for_selector(f"text=1 of {total}", timeout=15_000)


def test_each_value_sits_on_the_row_of_its_formula(open_page):
    """The values are a table of their own laid over the formulas' last column: each number must land on
    its formula's row, in both equations, after the switches changed the rows too."""
    page = open_page()
    move_slider(page, 2, 20)  # θ̇1 = 1 rad/s: every part non-zero somewhere

    def misplaced() -> list[str]:
        return page.evaluate(
            """() => {
          const bad = [];
          const formulas = [...document.querySelectorAll('table.idm-rows:not(.idm-overlay)')];
          const values = [...document.querySelectorAll('table.idm-overlay')];
          formulas.forEach((table, j) => {
            const rows = [...table.rows], cells = [...values[j].rows];
            if (rows.length !== cells.length) bad.push(`joint ${j + 1}: ${rows.length} / ${cells.length}`);
            rows.forEach((row, i) => {
              const r = row.getBoundingClientRect(), c = cells[i].getBoundingClientRect();
              const mid = (c.top + c.bottom) / 2;
              const off = !(mid > r.top && mid < r.bottom) || c.right < r.right - 2;
              if (off) bad.push(`joint ${j + 1} row ${i}`);
            });
          });
          return bad;
        }"""
        )

    assert misplaced() == []
    input_labelled(page, "Friction").click()
    page.wait_for_function("() => !document.querySelector('[data-quantity=\"eq-friction1\"]')")
    assert misplaced() == []
    # Issue 26: the browser names each formula by its speech (here the page's English), each value by its
    # number and unit.
    said = speech.spoken(part_mathml("gravity", 0)[1], "en")
    assert page.get_by_role("math", name=said, exact=True).count() == 1
    gravity1 = page.locator('[data-quantity="eq-gravity1"]')
    assert gravity1.get_attribute("aria-label") == speech.spoken_number(gravity1.inner_text(), "N·m", "en")
