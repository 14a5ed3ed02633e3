"""The teacher's panel: who follows and who explores, the hall brought back, the tab the hall is shown,
and the counts per exercise. Others add their folders below it (``panel.gui`` in ``panel.folder``)."""

from __future__ import annotations

from collections.abc import Callable

import viser

from lessons.i18n import ENGLISH, Translator

from ..panels.presentation import Presentation


def counts_html(followers: int, explorers: int, tr: Translator = ENGLISH) -> str:
    said = tr._(
        "<b>{followers}</b> following, <b>{explorers}</b> exploring on their own",
        followers=followers,
        explorers=explorers,
    )
    return f'<div data-lecture-counts style="font-size:0.9em">{said}</div>'


class TeacherPanel:
    """The panel on one teacher's own GUI (``client.gui``), at the top of the right panel, in the
    teacher's page's language (``tr``); ``tabs``: the hall's tabs, as the hall's view labels them."""

    def __init__(
        self,
        gui: viser.GuiApi,
        tabs: tuple[str, ...],
        bring: Callable[[], object],
        show_tab: Callable[[str], object],
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.gui, self.tr = gui, tr
        self.folder = gui.add_folder(tr._("Lecture: the hall"), order=-1e8)
        with self.folder:
            # the teacher's page's own (the hall chooses its own)
            self.presentation = Presentation(gui, tr=tr)
            self.gui_counts = gui.add_html("")
            self.gui_bring = gui.add_button(tr._("Bring everyone back"), icon=viser.Icon.USERS_GROUP)
            self.gui_exercises = gui.add_html("")
            self.gui_tab = gui.add_dropdown(tr._("Show the hall this tab"), tabs, initial_value=tabs[0])

        @self.gui_bring.on_click
        def _(_: viser.GuiEvent) -> None:
            bring()

        @self.gui_tab.on_update
        def _(_: viser.GuiEvent) -> None:
            show_tab(self.gui_tab.value)

    def show(self, counts: str, exercises: str) -> None:
        self.gui_counts.content = counts
        self.gui_exercises.content = exercises
