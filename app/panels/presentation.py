"""Presentation mode (larger text): one checkbox and the style it puts on its page.

It is each page's own choice: in lecture mode it sits on each client's own GUI (the lecture's banner
or the teacher's panel), never on the GUI the hall shares, so a follower keeps their own size."""

from __future__ import annotations

import viser

from lessons.i18n import ENGLISH, N_, Translator

from ..theme import PRESENTATION_CSS

LABEL = N_("Presentation mode (larger text)")


class Presentation:
    """The checkbox and the page's style element (empty while it is off)."""

    def __init__(self, gui: viser.GuiApi, order: float | None = None, *, tr: Translator = ENGLISH) -> None:
        self.tr = tr
        self.gui_presentation = gui.add_checkbox(tr._(LABEL), initial_value=False, order=order)
        self.gui_style = gui.add_html("")

        @self.gui_presentation.on_update
        def _(_: viser.GuiEvent) -> None:
            self.gui_style.content = PRESENTATION_CSS if self.gui_presentation.value else ""
