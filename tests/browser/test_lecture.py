"""Lecture mode in two real tabs: the teacher's (the token's address) leads, the follower mirrors it and
cannot change it (keyboard or crafted message), explores on its own and comes back. Slow: ~a minute."""

from __future__ import annotations

import time

import numpy as np
import pytest

from app.theme import torque
from dynamics import Params, idm
from tests.support.waiting import until

from .conftest import ARTIFACTS, HIDE_NOTIFICATIONS, free_port

GAMMA1 = '[data-quantity="Gamma1"]'
TOKEN = "browser-lecture-token-x7Qp"
SLIDER_STEP_DEG = 1.0


@pytest.fixture(scope="module")
def lecture():
    from app.server import start

    app = start(port=free_port(), lecture=True, token=TOKEN)
    yield app
    app.stop()


def open_tab(browser, url: str):
    page = browser.new_context(viewport={"width": 1400, "height": 900}).new_page()
    page.goto(url)
    page.wait_for_selector(GAMMA1, timeout=30_000)
    page.add_style_tag(content=HIDE_NOTIFICATIONS)
    return page


def shown_gamma1(page) -> str:
    return page.locator(GAMMA1).locator("visible=true").first.inner_text().strip()


def wait_gamma1(page, text: str, timeout: float = 15.0) -> None:
    if not until(lambda: shown_gamma1(page) == text, timeout):
        raise AssertionError(f"Γ1 shows {shown_gamma1(page)!r}, expected {text!r}")


def theta1_slider(page):
    return page.get_by_role("slider").locator("visible=true").first


def press(page, slider, presses: int) -> None:
    slider.focus()
    for _ in range(presses):
        page.keyboard.press("ArrowRight")


def choose(page, label: str, option: str) -> None:
    """Pick ``option`` in the dropdown labelled ``label`` (viser's labels point at no input id)."""
    box = page.locator("label", has_text=label).locator("xpath=ancestor::div[.//input][1]").locator("input")
    box.first.click()
    page.get_by_role("option", name=option, exact=True).click()


def expected_gamma1(theta1_deg: float) -> str:
    return torque(idm(np.deg2rad([theta1_deg, 0.0]), [0, 0], [0, 0], Params())[0])


def test_the_teacher_leads_the_follower_mirrors_explores_and_comes_back(browser, lecture):
    port = lecture.server.get_port()
    teacher = open_tab(browser, f"http://127.0.0.1:{port}/teach/{TOKEN}")  # what python -m app prints
    follower = open_tab(browser, f"http://127.0.0.1:{port}/")
    guesser = open_tab(browser, f"http://127.0.0.1:{port}/teach/{TOKEN}0")
    follower.get_by_text("Following the lecture").wait_for(timeout=10_000)
    guesser.get_by_text("Following the lecture").wait_for(timeout=10_000)  # a wrong token follows
    assert teacher.get_by_text("Following the lecture").count() == 0
    teacher.get_by_text("Bring everyone back").wait_for(timeout=10_000)
    assert guesser.get_by_text("Bring everyone back").count() == 0

    # The teacher moves θ1 with the keyboard: the follower shows the IDM's torque.
    press(teacher, theta1_slider(teacher), 20)
    wait_gamma1(teacher, expected_gamma1(20.0))
    wait_gamma1(follower, expected_gamma1(20.0))
    ARTIFACTS.mkdir(exist_ok=True)
    teacher.screenshot(path=str(ARTIFACTS / "lecture-teacher.png"))
    follower.screenshot(path=str(ARTIFACTS / "lecture-follower.png"))

    # The teacher shows the hall the Parameters tab: the follower's page opens it, and keeps it open
    # once the tab group is whole again; then the left panel's Lessons, and back to the Arm tab.
    for tab in ("Parameters", "Lessons", "Arm"):
        choose(teacher, "Show the hall this tab", tab)
        follower.wait_for_function(
            "(t) => [...document.querySelectorAll('[role=tab]')].some("
            "e => e.innerText.trim() === t && e.getAttribute('aria-selected') === 'true')",
            arg=tab,
            timeout=10_000,
        )
        time.sleep(1.0)  # pause: a wrongly followed tab change of the teacher would come back meanwhile
        selected = follower.locator("[role=tab][aria-selected=true]").all_inner_texts()
        assert tab in [t.strip() for t in selected]
        assert follower.get_by_role("tab").count() >= 9  # every tab is back

    # The follower's slider is disabled: keys do nothing; a crafted message is refused by the server.
    follower.wait_for_function(
        "() => [...document.querySelectorAll('[role=slider]')].some(s => s.closest('[data-disabled]'))",
        timeout=10_000,
    )
    follower.locator("[role=slider]").first.evaluate("e => e.focus()")
    for _ in range(10):
        follower.keyboard.press("ArrowRight")
    uuid = lecture.lecture.view.controls.sliders["q", 0]._impl.uuid
    follower.evaluate(
        "(u) => window.__viserMutable.sendMessage({type: 'GuiUpdateMessage', uuid: u, updates: {value: 90}})",
        uuid,
    )
    time.sleep(1.0)  # pause: give a wrongly accepted change time to come back
    assert np.isclose(lecture.lecture.view.session.state.q[0], np.deg2rad(20.0))
    assert shown_gamma1(teacher) == expected_gamma1(20.0)

    # Explore: the follower's own arm moves, the teacher's does not.
    follower.get_by_role("button", name="Explore on my own").click()
    follower.get_by_text("Exploring on my own").wait_for(timeout=20_000)
    follower.get_by_role("button", name="Back to the lecture").wait_for(timeout=20_000)
    wait_gamma1(follower, expected_gamma1(20.0))  # a copy of the lecture's state
    own = theta1_slider(follower)
    assert float(own.get_attribute("aria-valuenow")) == 20.0
    press(follower, own, 15)
    wait_gamma1(follower, expected_gamma1(35.0))
    time.sleep(0.5)  # pause: time for the explorer's move to leak to the teacher, wrongly
    assert shown_gamma1(teacher) == expected_gamma1(20.0)
    follower.screenshot(path=str(ARTIFACTS / "lecture-explorer.png"))

    # Meanwhile the teacher moves on; back to the lecture, the follower shows the teacher's state.
    press(teacher, theta1_slider(teacher), 10)
    wait_gamma1(teacher, expected_gamma1(30.0))
    follower.get_by_role("button", name="Back to the lecture").click()
    follower.get_by_text("Following the lecture").wait_for(timeout=20_000)
    wait_gamma1(follower, expected_gamma1(30.0))
    assert float(follower.locator("[role=slider]").first.get_attribute("aria-valuenow")) == 30.0
    assert lecture.lecture.explorers() == []
    for page in (teacher, follower, guesser):
        page.context.close()
