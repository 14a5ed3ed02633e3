"""The page's language: a selector at the top of the right panel, and the marker the page reads.

Switching rebuilds this page's view in the chosen language (``app.server``), with the arm's state and
the open lesson kept; the lessons' progress is the browser's (localStorage) and is read again. The
marker (a hidden element) tells the page's own script which language the page is in now
(``document.documentElement.lang``, for screen readers and the browser's spelling and hyphenation).
"""

from __future__ import annotations

from collections.abc import Callable

import viser

from lessons.i18n import ENGLISH, LANGUAGES, NAMES, Translator

from ..serving.client_patch import page_marker


class LanguagePicker:
    """One dropdown: English, Français, Deutsch (each in its own language, so anyone finds theirs)."""

    def __init__(self, gui: viser.GuiApi, pick: Callable[[str], None], *, tr: Translator = ENGLISH) -> None:
        self.tr = tr
        names = tuple(NAMES[code] for code in LANGUAGES)
        current = NAMES.get(tr.language, NAMES["en"])
        self.gui_marker = gui.add_html(page_marker(tr))  # the page's script reads it (client_patch)
        self.gui_language = gui.add_dropdown(
            tr._("Language"), names, initial_value=current,
            hint=tr._("the page's language; the arm, the open lesson and your progress are kept"),
        )  # fmt: skip

        def picked(_: viser.GuiEvent) -> None:
            chosen = LANGUAGES[names.index(self.gui_language.value)]  # the gate lets only these through
            if chosen != tr.language:
                pick(chosen)

        self.gui_language.on_update(picked)
