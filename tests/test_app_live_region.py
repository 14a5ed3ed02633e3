"""The torques in words for a screen reader: the words are the table's own numbers in the page's
language, sent at most once every 2 s and only when they change, the last words of a burst once the
interval is over; the element is the one the client patch mirrors (``<div data-live-source>``)."""

from __future__ import annotations

import html
import re

import numpy as np
import pytest
import viser

from app.i18n import translator
from app.panels.readouts.live import INTERVAL, LiveRegion, source_html, words
from app.panels.readouts.torques import TorquePanel
from app.readout import read
from app.state import ArmState
from dynamics import PARTS, Params, breakdown
from tests.support.chromium import free_port


class Clock:
    """A clock the test moves, and the timers armed on it (run when the test says)."""

    def __init__(self) -> None:
        self.now = 100.0
        self.timers: list[tuple[float, object]] = []

    def __call__(self) -> float:
        return self.now

    def later(self, delay: float, action):
        entry = (self.now + delay, action)
        self.timers.append(entry)
        return lambda: self.timers.remove(entry) if entry in self.timers else None

    def advance(self, seconds: float) -> None:
        self.now += seconds
        for due, action in sorted(self.timers, key=lambda e: e[0]):
            if due <= self.now:
                self.timers.remove((due, action))
                action()  # type: ignore[operator]


def region() -> tuple[LiveRegion, list[str], Clock]:
    shown: list[str] = []
    clock = Clock()
    return LiveRegion(shown.append, clock=clock, later=clock.later), shown, clock


STATE = ArmState(q=(0.3, 0.9), qd=(2.0, -1.5), qdd=(4.0, 30.0))  # joint 2: inertial dominates


def dominant(state: ArmState) -> list[tuple[str, float]]:
    """Each joint's part of largest magnitude, from dynamics.breakdown itself (not the panel's Readout)."""
    q, qd, qdd = (np.array(v) for v in (state.q, state.qd, state.qdd))
    parts = breakdown(q, qd, qdd, Params(), gravity=True, friction=True)
    out = []
    for j in (0, 1):
        part = max(PARTS, key=lambda p: abs(parts[p][j]))
        out.append((part, float(parts[part][j])))
    return out


# Each part's name as the sentence says it, in each language (the catalogues' translations).
NAMES = {
    "en": {
        "inertial": "inertial",
        "coriolis": "Coriolis and centrifugal",
        "gravity": "gravity",
        "friction": "friction",
    },
    "fr": {
        "inertial": "le couple d'inertie",
        "coriolis": "le couple de Coriolis et centrifuge",
        "gravity": "le couple de gravité",
        "friction": "le frottement",
    },
    "de": {
        "inertial": "das Trägheitsmoment",
        "coriolis": "das Coriolis- und Zentrifugalmoment",
        "gravity": "das Gravitationsmoment",
        "friction": "die Reibung",
    },
}
JOINT = {"en": "joint {j}: ", "fr": "articulation {j} : ", "de": "Gelenk {j}: "}


@pytest.mark.parametrize("language", ["en", "fr", "de"])
def test_the_words_name_each_joints_dominant_part_and_its_torque_in_the_pages_language(language):
    said = words(translator(language), read(STATE))
    expected = dominant(STATE)
    assert expected[1][0] == "inertial" and expected[0][0] != "inertial"  # two different parts said
    clauses = said.split("; ")
    assert len(clauses) == 2, said
    for j, (clause, (part, value)) in enumerate(zip(clauses, expected, strict=True), start=1):
        assert clause.startswith(JOINT[language].format(j=j)), said
        assert NAMES[language][part] in clause, said
        number = f"{value:.1f}".replace("-", "−")
        assert number in clause and "N·m" in clause, said
        assert "." in number and "," not in number  # the decimal point the page writes numbers with


@pytest.mark.parametrize(
    ("language", "none"), [("en", "no torque"), ("fr", "aucun couple"), ("de", "kein Moment")]
)
def test_a_joint_without_torque_is_said_so(language, none):
    still = ArmState(gravity=False, friction=False)  # at rest in the horizontal plane: every part is 0
    r = read(still)
    assert max(abs(float(v)) for p in PARTS for v in r.parts[p]) == 0.0
    said = words(translator(language), r)
    assert said.count(none) == 2, said


def test_new_words_are_sent_at_once_then_at_most_every_two_seconds_and_only_when_they_change():
    live, shown, clock = region()
    live.say("a")
    assert shown == [source_html("a")]
    live.say("a")  # the same words: nothing sent, nothing armed
    assert shown == [source_html("a")] and not clock.timers
    clock.advance(0.5)
    live.say("b")
    live.say("c")  # a burst within the interval: only its last words are to be sent
    assert len(shown) == 1 and len(clock.timers) == 1
    clock.advance(INTERVAL - 0.5 - 0.01)
    assert len(shown) == 1  # not before two seconds
    clock.advance(0.02)
    assert shown[-1] == source_html("c") and len(shown) == 2
    clock.advance(INTERVAL)
    live.say("c")  # unchanged: nothing more
    assert len(shown) == 2


def test_words_that_come_back_to_those_shown_cancel_the_pending_update():
    live, shown, clock = region()
    live.say("a")
    clock.advance(0.1)
    live.say("b")
    live.say("a")
    clock.advance(INTERVAL)
    assert shown == [source_html("a")]


def test_the_source_element_is_the_contract_with_the_client_patch_and_escapes_its_text():
    assert source_html("joint 1: <b>") == "<div data-live-source>joint 1: &lt;b&gt;</div>"
    assert source_html("") == ""
    live, shown, clock = region()
    live.say("a")
    live.clear()
    assert shown[-1] == ""
    live.say("a")  # on again: said at once
    assert shown[-1] == source_html("a")
    live.close()
    live.say("b")
    clock.advance(10)
    assert shown[-1] == source_html("a")


@pytest.fixture(scope="module")
def server():
    s = viser.ViserServer(port=free_port(), verbose=False)
    yield s
    s.stop()


def live_text(panel: TorquePanel) -> str:
    content = panel.gui_live.content
    m = re.fullmatch(r"<div data-live-source>(.*)</div>", content)
    return html.unescape(m.group(1)) if m else content


def test_the_panels_checkbox_turns_the_words_on_from_the_table_readout_and_off(server):
    panel = TorquePanel(server.gui, tr=translator("fr"))
    clock = Clock()
    panel.live = LiveRegion(panel._show_live, clock=clock, later=clock.later)
    r = read(STATE)
    panel.render(r)
    assert panel.gui_live.content == ""  # off by default: nothing said
    panel.gui_speak.value = True
    assert live_text(panel) == words(translator("fr"), r)
    assert "articulation 2 : le couple d'inertie" in live_text(panel)
    moved = read(ArmState(q=(1.2, -0.4)))
    panel.render(moved)  # within two seconds: kept for later
    assert live_text(panel) == words(translator("fr"), r)
    clock.advance(INTERVAL)
    assert live_text(panel) == words(translator("fr"), moved)
    panel.gui_speak.value = False
    assert panel.gui_live.content == ""
    panel.render(r)
    assert panel.gui_live.content == ""
