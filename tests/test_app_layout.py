"""The docked panels' widths without dragging (2.5.7) and the 3D view in words (1.1.1), server side.

The words' numbers against ``dynamics.tip_position`` (itself checked against the derivation in
tests/test_kinematics.py) and the sliders' degrees, in English and French; over real websockets: the
description follows the arm at most every 0.5 s and ends on its last state; a press on "wider" resizes the
pressing tab's panel only (one arm per tab, and ``--shared``, whose left panel is on the shared GUI); a
value the page does not show is refused by the gate, and a press past a bound changes nothing and says so.
"""

from __future__ import annotations

import asyncio
import re
import time
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from app.i18n import translator
from app.panels.arm.description import EVERY, words
from app.panels.arm.layout import START, STEP, WIDTHS
from app.serving import viser_private as vp
from app.state import ArmState
from dynamics import Params, tip_position
from tests.benchmarks.load import THETA1, ready_client
from tests.support.aio import run_async
from tests.support.hall import base, lecture
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually, until

NUMBERS = re.compile(r"θ1 = (−?\d+)°, θ2 = (−?\d+)°.*x0 = (−?[\d.]+) m, y0 = (−?[\d.]+) m")
PLANE = {  # the sentence of each plane, per language: (vertical, horizontal)
    "en": ("vertical plane: gravity acts in its plane", "horizontal plane: gravity is normal to it"),
    "fr": ("plan vertical : la gravité agit dans son plan", "plan horizontal : la gravité lui est normale"),
}
FRAMES = {"en": "The frames R0, R1 and R2 are shown.", "fr": "Les repères R0, R1 et R2 sont affichés."}


def said(text: str) -> tuple[float, float, float, float]:
    """θ1, θ2 (°) and the tip's x0, y0 (m) as the words say them."""
    found = NUMBERS.search(text)
    assert found, text
    return tuple(float(v.replace("−", "-")) for v in found.groups())  # type: ignore[return-value]


@pytest.mark.parametrize("language", ["en", "fr"])
def test_the_words_give_the_sliders_degrees_and_the_tips_position_from_the_kinematics(language, rng):
    tr = translator(language)
    for _ in range(6):
        p = Params(l1=float(rng.uniform(0.1, 0.5)), l2=float(rng.uniform(0.1, 0.5)))
        q = (float(rng.uniform(-np.pi, np.pi)), float(rng.uniform(-np.pi, np.pi)))
        gravity, frames = bool(rng.integers(2)), bool(rng.integers(2))
        text = words(tr, ArmState(q=q, params=p, gravity=gravity), frames=frames)
        q1, q2, x, y = said(text)
        assert (q1, q2) == (round(np.rad2deg(q[0])), round(np.rad2deg(q[1]))), text  # the slider's 1° step
        np.testing.assert_allclose((x, y), tip_position(q, p), atol=5e-4, err_msg=text)  # to the mm
        assert PLANE[language][0 if gravity else 1] in text
        assert PLANE[language][1 if gravity else 0] not in text
        assert (FRAMES[language] in text) is frames
    # the reference pose: stretched out along x0, and folded straight up in the vertical plane
    assert said(words(tr, ArmState()))[2:] == (0.45, 0.0)
    assert said(words(tr, ArmState(q=(np.pi / 2, -np.pi / 2))))[:] == (90.0, -90.0, 0.2, 0.25)


def test_negative_numbers_get_a_true_minus_and_no_minus_zero():
    text = words(translator("en"), ArmState(q=(np.deg2rad(-120.0), np.deg2rad(-0.2))))
    assert "θ1 = −120°" in text and "θ2 = 0°" in text and "-" not in text.replace("3D", "")


def test_the_description_follows_the_arm_at_most_every_half_second_and_ends_on_its_last_state(app, view):
    """The shared view (--shared): a burst of 30 states in 0.6 s gives a few descriptions, the last one
    the burst's last state's words."""

    async def burst() -> tuple[int, float, str]:
        page = ViserClient(f"ws://127.0.0.1:{app.server.get_port()}")
        await page.connect()
        try:
            await page.wait_for(lambda: _description(page) is not None, 30)
            uuid = _description(page)
            assert uuid is not None
            before = page.elements[uuid].content_updates
            start = time.monotonic()
            for k in range(30):
                view.session.update(lambda s, k=k: replace(s, q=(np.deg2rad(k), 0.0)))
                await asyncio.sleep(0.02)  # pause: the input's pace (a slider dragged at 50 moves a second)
            last = words(view.tr, replace(view.session.state, q=(np.deg2rad(29), 0.0)))
            await page.wait_for(lambda: last in page.elements[uuid].text, 10)
            return (
                page.elements[uuid].content_updates - before,
                time.monotonic() - start,
                page.elements[uuid].text,
            )
        finally:
            await page.close()

    updates, elapsed, text = run_async(burst())
    assert 1 <= updates <= 2 + elapsed / EVERY, (updates, elapsed)
    assert "data-scene-description" in text and "θ1 = 29°" in text


def _description(page: ViserClient) -> str | None:
    return next((u for u, e in page.elements.items() if "data-scene-description" in e.text), None)


class Page(ViserClient):
    """A tab that keeps every panel width and notification the server sends it."""

    def __init__(self, url: str) -> None:
        super().__init__(url)
        self.widths: list[tuple[str, float]] = []
        self.notes: list[str] = []

    async def _handle(self, message: dict[str, Any], now: float) -> None:
        if message.get("type") == "GuiSetPanelWidthMessage":
            self.widths.append((message["uuid"], message["width"]))
        if message.get("type") in ("NotificationShowMessage", "NotificationUpdateMessage"):
            self.notes.append(str(message["props"].get("body", "")))
        await super()._handle(message, now)


def press_widths(url: str, built: Any) -> dict[str, Any]:
    """Two tabs; the first presses its panels' buttons, also what the page does not show."""

    async def scenario() -> dict[str, Any]:
        a, b = Page(url), Page(url)
        await a.connect()
        await b.connect()
        try:
            for page in (a, b):
                await page.wait_for(lambda page=page: _group(page, "Left panel") is not None, 60)
            await eventually(built, timeout=60)
            n_a, n_b = len(a.widths), len(b.widths)  # what the server sent as it built the pages
            left, right = _group(a, "Left panel"), _group(a, "Right panel")
            assert left and right and list(a.elements[left].props["options"]) == ["narrower", "wider"]
            await a.send(left, "wider")
            await a.wait_for(lambda: len(a.widths) > n_a, 10)
            await a.send(right, "narrower")
            await a.wait_for(lambda: len(a.widths) > n_a + 1, 10)
            await a.send(left, 1200.0)  # a width the page does not offer: the gate drops it
            await a.send(left, "widest")
            # "wider" until the bound, and once more: a person waits for each press's effect (the
            # callback pool merges a press with one of the same button still waiting, app.serving)
            for _ in range(2):
                for _ in range(20):
                    k_w, k_n = len(a.widths), len(a.notes)
                    await a.send(left, "wider")
                    await a.wait_for(lambda k_w=k_w, k_n=k_n: len(a.widths) > k_w or len(a.notes) > k_n, 30)
                    if len(a.notes) > k_n:
                        break
            # b presses once: its own message has come, a's would have come before
            await b.send(_group(b, "Left panel") or "", "narrower")
            await b.wait_for(lambda: len(b.widths) > n_b, 30)
            return {"a": a.widths[n_a:], "b": b.widths[n_b:], "notes": a.notes}
        finally:
            await a.close()
            await b.close()

    return run_async(scenario())


def _group(page: ViserClient, label: str) -> str | None:
    try:
        return page.find("GuiButtonGroupMessage", label=label)
    except KeyError:
        return None


def check_presses(seen: dict[str, Any]) -> None:
    a, b = seen["a"], seen["b"]
    left_a, right_uuid = a[0][0], a[1][0]
    assert a[0][1] == START[0] + STEP and a[1] == (right_uuid, START[1] - STEP)
    assert right_uuid == "viser-control-panel" != left_a  # viser's main panel: the right one
    lefts = [w for uuid, w in a if uuid == left_a]
    # one step a press, in order
    assert lefts == [START[0] + STEP * k for k in range(1, len(lefts) + 1)]
    assert lefts[-1] == WIDTHS[1]  # and none past the bound
    assert seen["notes"][-2:] == ["The left panel is at its widest: 840 px."] * 2
    assert len(b) == 1 and b[0][1] == START[0] - STEP  # b's own press; nothing of a's


def test_a_press_resizes_the_pressing_tabs_panel_only_one_arm_per_tab(served):
    url = f"ws://127.0.0.1:{served.server.get_port()}"
    seen = press_widths(url, lambda: len(served.views) == 2)
    check_presses(seen)
    assert seen["a"][0][0] != seen["b"][0][0]  # each tab's left panel is its own


def test_a_press_resizes_the_pressing_tabs_panel_only_shared(app, view):
    url = f"ws://127.0.0.1:{app.server.get_port()}"
    seen = press_widths(url, lambda: len(app.server.get_clients()) >= 2)
    check_presses(seen)
    assert seen["a"][0][0] == seen["b"][0][0] == vp.handle_state(view.readouts).uuid  # one panel, per tab
    assert until(lambda: len(view.panels.widths) == 0, 10)  # the tabs left: their widths forgotten


def test_a_language_switch_keeps_the_widths_the_student_chose(served):
    async def scenario() -> list[tuple[str, float]]:
        page = Page(f"ws://127.0.0.1:{served.server.get_port()}")
        await page.connect()
        try:
            await page.wait_for(lambda: _group(page, "Left panel") is not None, 60)
            await eventually(lambda: len(served.views) == 1, timeout=60)
            for label in ("Left panel", "Right panel"):
                n = len(page.widths)
                await page.send(_group(page, label) or "", "wider")
                await page.wait_for(lambda n=n: len(page.widths) > n, 30)
            n = len(page.widths)
            await page.send(page.find("GuiDropdownMessage", label="Language"), "Français")
            await page.wait_for(lambda: _group(page, "Panneau de gauche") is not None, 60)
            await page.wait_for(lambda: (START[1] + STEP) in [w for _, w in page.widths[n:]], 30)
            return page.widths[n:]
        finally:
            await page.close()

    after = run_async(scenario())
    assert after[-2][1] == START[0] + STEP and after[-1] == ("viser-control-panel", START[1] + STEP), after


TOKEN = "layout-test-token-Qw83zPx"


@pytest.fixture(scope="module")
def lectured():
    yield from lecture(TOKEN)


def test_in_a_lecture_the_teachers_press_resizes_the_teachers_page_only(lectured):
    """The hall's view is on the shared GUI: the teacher's press goes to the teacher's page alone; a
    follower's buttons are disabled, as every lecture control is, and the gate refuses a crafted press."""

    async def scenario() -> dict[str, list[tuple[str, float]]]:
        follower = await ready_client(base(lectured))
        lead = await ready_client(f"{base(lectured)}/teach/{TOKEN}")
        seen: dict[str, list[tuple[str, float]]] = {"lead": [], "follower": []}
        for name, page in (("lead", lead), ("follower", follower)):
            page.on_message = lambda m, name=name: (
                seen[name].append((m["uuid"], m["width"]))
                if m.get("type") == "GuiSetPanelWidthMessage"
                else None
            )
        try:
            left = lead.find("GuiButtonGroupMessage", label="Left panel")
            await follower.wait_for(lambda: follower.elements[left].props.get("disabled") is True, 10)
            refusals = lambda: sum(1 for _, _, why in lectured.gate.recent if "teacher" in why)  # noqa: E731
            before = refusals()
            await follower.send(left, "wider")  # a crafted message: the page would not send it
            await eventually(lambda: refusals() == before + 1, timeout=10)
            await lead.send(left, "wider")
            await lead.wait_for(lambda: bool(seen["lead"]), 10)
            # what reached the follower before the teacher's next move has reached it
            slider = lead.find("GuiSliderMessage", THETA1)
            await lead.send(slider, 12.0)
            await follower.wait_for(lambda: follower.elements[slider].value == 12.0, 10)
            return seen
        finally:
            await lead.close()
            await follower.close()

    seen = run_async(scenario())
    assert seen["lead"] == [(vp.handle_state(lectured.lecture.view.readouts).uuid, START[0] + STEP)]
    assert seen["follower"] == []


def test_the_words_say_the_frames_and_the_control_labs_ghost_as_the_view_shows_them(view):
    ghost = "A translucent ghost shows the reference motion of the control lab."
    assert FRAMES["en"] in view.description.text and ghost not in view.description.text
    view.gui_frames.value = False  # the checkbox, as a click sets it (its callbacks run)
    assert until(lambda: FRAMES["en"] not in view.description.text)
    view.control.ghost.show((0.3, 0.2))
    try:
        view.session.update(lambda s: replace(s, q=(0.31, 0.2)))
        assert until(lambda: ghost in view.description.text, 5)
    finally:
        view.control.ghost.hide()
        view.gui_frames.value = True
    assert until(lambda: FRAMES["en"] in view.description.text)
    assert "translucent ghost" in words(translator("en"), ArmState(), ghost=True)
    assert "fantôme" in words(translator("fr"), ArmState(), ghost=True)
