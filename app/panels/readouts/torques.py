"""The live torque breakdown: for each joint the four parts and the total, as numbers and as bars, and
on request the same in words for a screen reader (``app.panels.readouts.live``).

The colours are the scene's and the equations' (``app.theme``). Cells carry ``data-quantity`` so that
tests (and curious students with the browser's inspector) can find each number. The labels are the
page's language's, looked up at each render (a dictionary look-up each: the table is re-sent at every
frame of a motion).
"""

from __future__ import annotations

import viser

from lessons.i18n import ENGLISH, Translator
from lessons.speech import number_label

from ...readout import PARTS, Readout
from ...safe_text import Notice
from ...state import ArmState
from ...theme import PART_COLORS, TOTAL_COLOR, torque
from .live import LiveRegion, words
from .parts import TABLE_LABELS

BAR_PX = 70  # half-width of a bar for |Γ| = scale


def bar_span(value: float, scale: float) -> tuple[float, float]:
    """(left, right) px of a bar's coloured part: from the centre, to the right for positive values."""
    w = min(abs(value) / scale, 1.0) * BAR_PX
    return (BAR_PX, BAR_PX + w) if value >= 0 else (BAR_PX - w, BAR_PX)


def _bar(value: float, scale: float, color: str) -> str:
    """A horizontal bar centred at zero: one element drawn by two gradients (the zero line over the bar).

    One element rather than three: the table is re-sent at every frame of the motion player, and a
    browser without a GPU parses and lays out each element anew (1.5 ms of its 6 ms per update here).
    """
    a, b = bar_span(value, scale)
    zero = f"linear-gradient(90deg,transparent {BAR_PX}px,#999 {BAR_PX}px,#999 {BAR_PX + 1}px,transparent 0)"
    fill = f"linear-gradient(90deg,#f1f1f1 {a:.1f}px,{color} {a:.1f}px,{color} {b:.1f}px,#f1f1f1 {b:.1f}px)"
    return f'<div class="idm-bar" style="width:{2 * BAR_PX}px;height:10px;background:{zero},{fill}"></div>'


def _said(shown: str, language: str) -> str:
    """The ``aria-label`` of a torque cell: its number and unit in ``language`` (``lessons.speech``)."""
    return number_label(shown, "N·m", language)


def table_html(r: Readout, tr: Translator = ENGLISH) -> str:
    """The breakdown table for one readout (pure function: the browser test compares its numbers), in
    ``tr``'s language; each number said with its unit."""
    language = tr.language
    scale = max(0.5, max(abs(float(v)) for values in (*r.parts.values(), r.total) for v in values))
    rows = []
    for name in PARTS:
        values = [float(v) for v in r.parts[name]]
        shown = [torque(v) for v in values]
        cells = "".join(
            f'<td data-quantity="{name}{j + 1}" style="text-align:right" '
            f'aria-label="{_said(shown[j], language)}">{shown[j]}</td>'
            f"<td>{_bar(values[j], scale, PART_COLORS[name])}</td>"
            for j in range(2)
        )
        shown = tr._(TABLE_LABELS[name])
        label = f'<td style="color:{PART_COLORS[name]};white-space:nowrap">■ {shown}</td>'
        rows.append(f"<tr>{label}{cells}</tr>")
    totals = [torque(float(r.total[j])) for j in range(2)]
    total = "".join(
        f'<td data-quantity="Gamma{j + 1}" style="text-align:right" '
        f'aria-label="{_said(totals[j], language)}"><b>{totals[j]}</b></td>'
        f"<td>{_bar(float(r.total[j]), scale, TOTAL_COLOR)}</td>"
        for j in range(2)
    )
    rows.append("<tr><td><b>" + tr._("Γ total") + f"</b></td>{total}</tr>")
    joint1, joint2 = tr._("joint {j}", j=1), tr._("joint {j}", j=2)
    return (
        '<table style="border-collapse:collapse;font-size:0.85em;width:100%">'
        '<tr><th style="text-align:left">N·m</th>'
        f'<th colspan="2">{joint1}</th><th colspan="2">{joint2}</th></tr>'
        + "".join(rows)
        + '</table><div style="font-size:0.75em;color:#666">'
        + tr._("bars: full width = {scale:.2f} N·m", scale=scale)
        + "</div>"
    )


class TorquePanel:
    """Owns the breakdown's HTML element of one session, the line that says when a state was refused, and
    the torques in words (a checkbox turns them on)."""

    def __init__(self, gui: viser.GuiApi, *, tr: Translator = ENGLISH) -> None:
        self.tr = tr
        with gui.add_folder(tr._("Torque breakdown")):
            self.notice = Notice(gui, style="font-size:0.85em;color:#c92a2a")
            self.gui_table = gui.add_html("")
            self.gui_speak = gui.add_checkbox(
                tr._("Describe the torques in words (screen reader)"), initial_value=False,
                hint=tr._("a polite live region says which part dominates at each joint, at most every 2 s"),
            )  # fmt: skip
            self.gui_live = gui.add_html("")
        self.live = LiveRegion(self._show_live)
        self._last: Readout | None = None
        self._warned: ArmState | None = None
        self.gui_speak.on_update(lambda _: self._speak_changed())

    def _show_live(self, content: str) -> None:
        self.gui_live.content = content

    def _speak_changed(self) -> None:
        if self.gui_speak.value and self._last is not None:
            self.live.say(words(self.tr, self._last))
        elif not self.gui_speak.value:
            self.live.clear()

    def close(self) -> None:
        """Stop the live region's pending update (the view is closing)."""
        self.live.close()

    def warn(self, why: str, kept: ArmState) -> None:
        """Say why the last change was not shown; the message stays while ``kept`` is on screen."""
        self._warned = kept
        self.notice.text = "⚠️ " + self.tr._("{why}: the previous values are kept.", why=self.tr.text(why))

    def render(self, r: Readout) -> None:
        if self._warned is not None and r.state != self._warned:
            self._warned, self.notice.text = None, ""
        self.gui_table.content = table_html(r, self.tr)
        self._last = r
        if self.gui_speak.value:
            self.live.say(words(self.tr, r))
