"""The charts' words and their zoom without a drag (app/panels/charts.py): the description against the
data's own extremes found here with numpy, in English and in French; a chart on a real viser server
that keeps its words up to date; the shown-time control over a real websocket, a value outside the
bounds the page shows refused; in a lecture, only the teacher's reaches the hall's charts."""

from __future__ import annotations

import asyncio
import re
import threading

import numpy as np
import pytest
import viser
import viser.uplot

from app.i18n import PSEUDO, translator
from app.panels.charts import Chart, TimeWindow, describe
from tests.benchmarks.load import ready_client
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.hall import base, lecture
from tests.support.shown_text import untranslated
from tests.support.waiting import eventually, until

LABELS = ("t [s]", "Γ1 [N·m]", "E")  # a unit in a label; the other's comes from the chart (J)
# One sentence per series, as each language words it: name, smallest, where, largest, where.
SERIES = {
    "en": r"(\S+): smallest (\S+) (\S+) at t = (\S+) s, largest (\S+) \S+ at t = (\S+) s\.",
    "fr": r"(\S+) : minimum (\S+) (\S+) en t = (\S+) s, maximum (\S+) \S+ en t = (\S+) s\.",
}
SPAN = {"en": r"t from (\S+) s to (\S+) s\.", "fr": r"t de (\S+) s à (\S+) s\."}


def value(text: str) -> float:
    return float(text.replace("−", "-"))


def close(a: float, b: float) -> bool:
    """Equal to 3 significant digits."""
    return abs(a - b) <= 5e-3 * abs(b) + 1e-12


@pytest.mark.parametrize("lang", ["en", "fr"])
def test_the_words_give_each_series_extremes_and_where_as_numpy_finds_them(lang, rng):
    t = np.sort(rng.uniform(-2.0, 12.0, 200))
    data = (t, rng.normal(0.0, 3.0, 200), 1e3 * rng.normal(size=200) - 500.0)
    text = describe(data, LABELS, translator(lang), unit="J")
    start, end = re.search(SPAN[lang], text).groups()
    assert close(value(start), t.min()) and close(value(end), t.max())
    found = re.findall(SERIES[lang], text)
    assert [f[0] for f in found] == ["Γ1", "E"]
    for (name, low, unit, low_at, high, high_at), y in zip(found, data[1:], strict=True):
        assert unit == {"Γ1": "N·m", "E": "J"}[name]
        assert close(value(low), y.min()) and close(value(low_at), t[np.argmin(y)])
        assert close(value(high), y.max()) and close(value(high_at), t[np.argmax(y)])
    assert not re.search(r"\d,\d", text), "a decimal comma: the page's numbers keep the point"


def test_a_window_describes_only_what_is_shown_and_no_data_is_said(rng):
    t = np.linspace(0.0, 10.0, 1001)
    y = np.sin(t)  # largest at t = π/2 over the whole run; within [3, 6] at 3 (sin falls to 3π/2 = 4.71)
    text = describe((t, y), ("t [s]", "y"), window=(3.0, 6.0))
    assert text.startswith("t from 3 s to 6 s. ")
    unitless = r"y: smallest (\S+) at t = (\S+) s, largest (\S+) at t = (\S+) s\."
    low, low_at, high, high_at = re.search(unitless, text).groups()
    assert close(value(high_at), 3.0) and close(value(high), np.sin(3.0))
    assert close(value(low_at), 1.5 * np.pi) and close(value(low), -1.0)
    assert describe((np.zeros(2), np.zeros(2)), ("t [s]", "y")) == "No data yet."
    assert "y: no values." in describe((t, np.full_like(t, np.nan)), ("t [s]", "y"))


@pytest.fixture(scope="module")
def server():
    s = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    yield s
    s.stop()


def chart(gui: viser.GuiApi, tr=None, window: TimeWindow | None = None, every: float = 0.0) -> Chart:
    tr = tr or translator("en")
    series = (
        viser.uplot.Series(label="t [s]"),
        viser.uplot.Series(label="E", stroke="#1f77b4"),
        viser.uplot.Series(label="now", scale="cursor"),  # a run's cursor: not described
    )
    return Chart(
        gui, (np.zeros(2),) * 3, series, title=tr._("energy [J] (release)"), tr=tr, window=window,
        every=every,
        scales={"cursor": viser.uplot.Scale(auto=False, range=(0.0, 1.0))},
    )  # fmt: skip


def test_a_chart_keeps_its_words_and_the_window_its_bounds_as_the_data_change(server):
    window = TimeWindow(server.gui)
    c = chart(server.gui, window=window)
    assert "No data yet." in c.gui_description.content
    t = np.linspace(0.0, 4.0, 81)
    c.data = (t, t**2, np.zeros_like(t))
    assert c.description == "t from 0 s to 4 s. E: smallest 0 J at t = 0 s, largest 16 J at t = 4 s."
    assert (
        c.description in c.gui_description.content
        and "data-chart-name>energy [J] (release)<" in c.gui_description.content
    )
    assert (window.gui_from.min, window.gui_to.max, window.value) == (0.0, 4.0, (0.0, 4.0))
    sent = c.gui_description.content
    c.data = (t, t**2, np.linspace(0.0, 1.0, 81))  # only the cursor moved: the same words, not sent anew
    assert c.gui_description.content is sent
    window.gui_from.value, window.gui_to.value = 1.0, 2.5  # as the page sends them
    window._shown()
    assert c.scales is not None and c.scales["x"] == {"time": False, "auto": False, "range": (1.0, 2.5)}
    assert c.scales["cursor"]["range"] == (0.0, 1.0)  # the other scales kept
    assert "t from 1 s to 2.5 s." in c.description and "largest 6.25 J at t = 2.5 s" in c.description
    window.gui_from.value = 3.0  # after the end: said, nothing changed
    window._shown()
    assert "must be before" in window.notice.text and c.scales["x"]["range"] == (1.0, 2.5)
    window.gui_from.value, window.gui_to.value = 0.0, 4.0  # the whole run: uPlot's autoscale again
    window._shown()
    assert c.scales["x"]["auto"] is True and "t from 0 s to 4 s." in c.description and not window.notice.text
    c.visible = False
    assert not c.gui_description.visible


def test_a_live_chart_is_described_at_most_every_so_often_and_its_last_data_always(server):
    c = chart(server.gui, every=0.3)
    t = np.linspace(0.0, 1.0, 11)
    c.data = (t, 1.0 * t, np.zeros_like(t))  # the first: at once
    assert "largest 1 J" in c.description
    for k in range(2, 6):  # four more within the period: one description, a moment later, of the last
        c.data = (t, k * t, np.zeros_like(t))
    assert "largest 1 J" in c.description  # not yet
    assert until(lambda: "largest 5 J" in c.description, 5), c.description
    assert "largest 5 J at t = 1 s" in c.gui_description.content


def test_a_description_on_its_way_when_the_page_is_rebuilt_is_dropped(server):
    """A language switch removes the page's elements while the latest data's words may still be due (the
    timer's thread): they are dropped, not written to a removed element (which raises in that thread)."""
    errors = []
    hook, threading.excepthook = threading.excepthook, errors.append
    try:
        c = chart(server.gui, every=0.3)
        t = np.linspace(0.0, 1.0, 11)
        c.data = (t, t, np.zeros_like(t))
        c.data = (t, 2 * t, np.zeros_like(t))  # due in 0.3 s
        due = c._due
        assert due is not None
        c.handle.remove()
        c.gui_description.remove()
        due.join(5)
        assert not due.is_alive() and not errors, errors
        assert "largest 1 J" in c.description  # the words of what was drawn last
    finally:
        threading.excepthook = hook


def test_the_words_go_through_the_translator(server):
    c = chart(server.gui, translator(PSEUDO))
    t = np.linspace(0.0, 2.0, 21)
    c.data = (t, np.cos(t), np.zeros_like(t))
    assert not untranslated([{"content": c.gui_description.content}])
    assert "⟦E: smallest −0.416 J at t = 2 s, largest 1 J at t = 0 s.⟧" in c.description


def test_the_shown_time_takes_only_values_within_the_bounds_the_page_shows(served):
    async def main():
        known = set(served.views)
        client = await ready_client(f"ws://127.0.0.1:{served.server.get_port()}")
        try:
            await eventually(lambda: set(served.views) - known, timeout=10)
            (view_id,) = set(served.views) - known
            motion = served.views[view_id].motion
            motion.compute()
            motion._show(2.0, frozenset({"charts"}))  # what the player shows: the charts of the motion
            start, end = (client.find("GuiSliderMessage", f"shown {w} [s]") for w in ("from", "to"))
            await eventually(lambda: client.elements[end].props.get("max") == 10.0, timeout=10)
            plot = motion.gui_plot[0]
            for uuid, crafted in ((start, -1.0), (end, 11.0), (end, (2.0, 5.0)), (start, "2")):
                await client.send(uuid, crafted)
            await client.send(start, 2.0)  # handled after the crafted ones, in order
            await client.send(end, 5.0)
            await eventually(lambda: plot.scales and plot.scales["x"].get("range") == (2.0, 5.0), timeout=10)
            assert motion.window.value == (2.0, 5.0)
            chart_uuid = plot.handle._impl.uuid  # the page is told: the chart's x scale on the wire
            await eventually(
                lambda: (
                    client.elements[chart_uuid].props["scales"]["x"].get("range") in ([2.0, 5.0], (2.0, 5.0))
                ),
                timeout=10,
            )
            refused = [why for _, kind, why in served.gate.recent if kind == "GuiUpdateMessage"]
            assert sum("outside [0.0, 10.0]" in why for why in refused) >= 2
            assert "t from 2 s to 5 s." in plot.description
        finally:
            await client.close()

    run_async(main())


@pytest.fixture(scope="module")
def hall():
    yield from lecture("charts-test-token-Yb42kQ")


def test_in_a_lecture_only_the_teacher_zooms_the_halls_charts(hall):
    async def main():
        follower = await ready_client(base(hall))
        lead = await ready_client(f"{base(hall)}/teach/charts-test-token-Yb42kQ")
        try:
            motion = hall.lecture.view.motion
            motion.compute()
            motion._show(2.0, frozenset({"charts"}))
            end = lead.find("GuiSliderMessage", "shown to [s]")
            await eventually(lambda: lead.elements[end].props.get("max") == 10.0, timeout=10)
            await follower.send(end, 4.0)  # a crafted message: the follower's page has it disabled
            refused = "only the teacher changes the lecture"
            await eventually(lambda: any(w == refused for _, _, w in hall.gate.recent), timeout=10)
            assert motion.window.value == (0.0, 10.0)
            await lead.send(end, 6.0)
            x = lambda: (motion.gui_plot[0].scales or {}).get("x", {})  # noqa: E731
            await eventually(lambda: x().get("range") == (0.0, 6.0), timeout=10)  # the teacher's, never 4 s
            assert motion.window.value == (0.0, 6.0)
        finally:
            await asyncio.gather(follower.close(), lead.close())

    run_async(main())
