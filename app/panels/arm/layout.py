"""The docked panels' widths without dragging (WCAG 2.5.7): "narrower" and "wider" for each of them.

The left panel (the torques, equations, lessons…) and the right one (viser's main panel, these controls)
are resized in viser's page by dragging their edge only. Each press here sets the width of one panel of
the page it was pressed on, by ``STEP`` px within ``WIDTHS`` (viser's own floor for a panel's body is 220
px; the upper bound leaves the 3D view room on a 1920 px screen with both panels at their widest), and
says so when a bound is reached. The server remembers each page's widths (viser never reads a page's
layout back: a drag on the edge is not known here, and the next press starts from the width last set).

Per page, whatever the mode: the right panel through the clicking page's own GUI
(``event.client.gui.main_panel``); the left one through its handle when it is on that page's own GUI (one
arm per tab, an explorer's view), else (``--shared``, the lecture's hall view, whose panel is on the
shared GUI and whose ``set_width`` would resize every page) by the same message sent to that page only
(``app.serving.viser_private.panel_width_to``). A button group carries no value of its own: nothing a
student presses shows on another page, and the gate lets only the shown options through.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import viser

from lessons.i18n import ENGLISH, Translator

from ...serving import viser_private as vp

LEFT, RIGHT = 0, 1
WIDTHS = (240.0, 840.0)  # px: narrowest and widest a press makes a panel
STEP = 60.0  # px a press
START = (540.0, 384.0)  # px: the server's readouts.set_width(540); viser's "large" main panel (24 em)


def px(width: float) -> str:
    """A width as the page writes it: whole pixels."""
    return str(round(width))


def stepped(width: float, wider: bool) -> float:
    """The width one press makes of ``width``, within WIDTHS."""
    return float(min(max(width + (STEP if wider else -STEP), WIDTHS[0]), WIDTHS[1]))


class PanelWidths:
    """Narrower and wider for the left panel (``left``) and the right one (viser's main panel)."""

    def __init__(
        self, gui: viser.GuiApi, left: viser.PanelHandle, *, start: tuple[float, float] = START,
        tr: Translator = ENGLISH,
    ) -> None:  # fmt: skip
        self.tr = tr
        self._left = left
        self._start = start
        self._lock = threading.Lock()
        self.widths: dict[int, list[float]] = {}  # px of (left, right), by page (client id)
        self._moves = {tr.p_("a panel's width", "narrower"): False, tr.p_("a panel's width", "wider"): True}
        with gui.add_folder(tr._("Panels"), expand_by_default=False):
            hint = tr._(
                "the width of this page's panel, {step} px a press, from {low} to {high} px: as dragging "
                "its edge does",
                step=px(STEP), low=px(WIDTHS[0]), high=px(WIDTHS[1]),
            )  # fmt: skip
            self.gui_left = gui.add_button_group(tr._("Left panel"), tuple(self._moves), hint=hint)
            self.gui_right = gui.add_button_group(tr._("Right panel"), tuple(self._moves), hint=hint)
        self.gui_left.on_click(self._pressed(LEFT))
        self.gui_right.on_click(self._pressed(RIGHT))

    def _pressed(self, side: int) -> Callable[[viser.GuiEvent], None]:
        def clicked(event: viser.GuiEvent) -> None:
            wider = self._moves.get(str(event.target.value))  # the gate lets only the shown options through
            if event.client is None or wider is None:
                return
            self.press(event.client, side, wider)

        return clicked

    def press(self, client: viser.ClientHandle, side: int, wider: bool) -> float:
        """One press on ``client``'s page: its panel ``side`` a step narrower or wider; the new width.

        Sent under the lock: viser runs callbacks in a pool, and two quick presses computed in one order
        and sent in the other would leave the page at the older width."""
        with self._lock:
            widths = self.widths.setdefault(client.client_id, list(self._start))
            width = stepped(widths[side], wider)
            if width == widths[side]:
                self._at_bound(client, side, wider, width)
                return width
            widths[side] = width
            self._send(client, side, width)
            return width

    def _send(self, client: viser.ClientHandle, side: int, width: float) -> None:
        """Panel ``side`` of ``client``'s page to ``width`` px, on that page only."""
        if side == RIGHT:
            client.gui.main_panel.set_width(width)
        elif vp.handle_state(self._left).gui_api is client.gui:  # the panel is this page's own
            self._left.set_width(width)
        else:  # on a GUI every page shares: to this page only
            vp.panel_width_to(client, self._left, width)

    def _at_bound(self, client: viser.ClientHandle, side: int, wider: bool, width: float) -> None:
        """Nothing changed: say why, on that page only."""
        tr, shown = self.tr, px(width)
        if side == LEFT:
            text = (
                tr._("The left panel is at its widest: {width} px.", width=shown)
                if wider
                else tr._("The left panel is at its narrowest: {width} px.", width=shown)
            )
        else:
            text = (
                tr._("The right panel is at its widest: {width} px.", width=shown)
                if wider
                else tr._("The right panel is at its narrowest: {width} px.", width=shown)
            )
        client.add_notification(tr._("Panels"), text, auto_close_seconds=4.0)

    def restore(self, client: viser.ClientHandle, widths: list[float]) -> None:
        """Set ``client``'s panels to ``widths`` (px: left, right), kept within WIDTHS: its page was built
        again (a language switch) and keeps the widths its student chose."""
        with self._lock:
            kept = [float(min(max(w, WIDTHS[0]), WIDTHS[1])) for w in widths[:2]]
            self.widths[client.client_id] = kept
            for side, width in enumerate(kept):
                self._send(client, side, width)

    def forget(self, client_id: int) -> None:
        """The page left: its widths are forgotten."""
        with self._lock:
            self.widths.pop(client_id, None)
