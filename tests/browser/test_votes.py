"""Peer instruction in real tabs: the teacher and three followers, every step a click. A round (vote,
the histogram shown, discussion, revote, the switch matrix, the arm's answer), then the inventory's
pre-test and post-test (two of its items) and the class's result on the teacher's panel. Slow:
about a minute and a half (four pages loading the app on two shared cores)."""

from __future__ import annotations

import pytest

from app.votes.inventory_run import PHASE_NAMES, InventoryRun
from app.votes.rounds import LETTERS
from lessons import inventory

from .conftest import HIDE_NOTIFICATIONS, free_port
from .test_lecture import choose

pytestmark = pytest.mark.slow  # about a minute and a half on this machine: four pages
TOKEN = "browser-votes-token-k2Lw9"
WAIT = 20_000  # ms


@pytest.fixture(scope="module")
def hall():
    from app.server import start

    app = start(port=free_port(), lecture=True, token=TOKEN)
    app.votes.inventory = InventoryRun(inventory.items()[:2])  # two items: the clicks, not the content
    yield app
    app.stop()


def open_tab(browser, url: str):
    page = browser.new_context(viewport={"width": 1280, "height": 720}).new_page()
    page.goto(url)
    page.wait_for_selector('[data-quantity="Gamma1"]', timeout=90_000)  # four pages on two busy cores
    page.add_style_tag(content=HIDE_NOTIFICATIONS)
    return page


def click(page, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).locator("visible=true").first.click()


def wait(page, selector: str) -> None:
    page.locator(selector).first.wait_for(state="visible", timeout=WAIT)


def test_a_round_and_the_inventory_with_a_teacher_and_three_followers(browser, hall):
    port = hall.server.get_port()
    teacher = open_tab(browser, f"http://127.0.0.1:{port}/teach/{TOKEN}")
    students = [open_tab(browser, f"http://127.0.0.1:{port}/") for _ in range(3)]
    click(teacher, "Open the vote")
    for s in students:
        wait(s, "[data-vote-question]")
    posed = hall.votes.rounds.current.posed
    right, wrong = LETTERS[posed.answer], LETTERS[(posed.answer + 1) % len(posed.choices)]
    for s, letter in zip(students, (right, wrong, wrong), strict=True):
        click(s, letter)
        wait(s, f"[data-my-vote='{letter}']")
    wait(teacher, "[data-vote-count='3']")
    assert students[0].locator("[data-histogram]").count() == 0  # the hall has not been shown the counts
    click(teacher, "Close the vote")
    click(teacher, "Show the hall the histogram")
    for s in students:
        wait(s, f'[data-histogram] [data-choice="{wrong}"][data-count="2"]')
    click(teacher, "Discuss with your neighbour, then revote")
    for s, letter in zip(students, (right, right, wrong), strict=True):
        wait(s, "[data-my-vote='']")
        click(s, letter)
        wait(s, f"[data-my-vote='{letter}']")
    wait(teacher, "[data-vote-phase='revoting'][data-vote-count='3']")
    click(teacher, "Close the vote")
    wait(teacher, '[data-switches][data-rr="1"][data-wr="1"][data-rw="0"][data-ww="1"]')
    click(teacher, "Show the arm's answer")
    for s in students:
        wait(s, "[data-vote-answer]")
    click(teacher, "End the round")
    for s in students:
        s.locator("[data-vote-question]").first.wait_for(state="hidden", timeout=WAIT)

    # The inventory: the pre-test (one student right on every item), then the post-test (all right).
    items = hall.votes.inventory.items
    teacher.get_by_text("Concept inventory (v0, not yet validated)").first.click()
    for phase, rights in (("pre", (True, False, False)), ("post", (True, True, True))):
        if phase == "post":
            choose(teacher, "Test", PHASE_NAMES["post"])  # the phase's name, as the dropdown shows it
        click(teacher, "Open the test")
        for s, ok in zip(students, rights, strict=True):
            for item in items:
                wait(s, f"[data-inventory-item='{item.id}'][data-phase='{phase}']")
                click(s, LETTERS[item.answer if ok else (item.answer + 1) % len(item.choices)])
            wait(s, f"[data-inventory-done='{phase}']")
        click(teacher, "Close the test")
    wait(teacher, "[data-inventory-result][data-pre-mean='33 %'][data-post-mean='100 %'][data-gain='1.00']")
    for page in (teacher, *students):
        page.context.close()
