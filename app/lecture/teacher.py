"""The teacher's panel: who follows and who explores, the hall brought back, the tab the hall is shown,
and the counts per exercise. Others add their folders below it (``panel.gui`` in ``panel.folder``)."""

from __future__ import annotations

from collections.abc import Callable

import viser

from ..panels.presentation import Presentation


def counts_html(followers: int, explorers: int) -> str:
    return (
        f'<div data-lecture-counts style="font-size:0.9em"><b>{followers}</b> following, '
        f"<b>{explorers}</b> exploring on their own</div>"
    )


class TeacherPanel:
    """The panel on one teacher's own GUI (``client.gui``), at the top of the right panel."""

    def __init__(
        self,
        gui: viser.GuiApi,
        tabs: tuple[str, ...],
        bring: Callable[[], object],
        show_tab: Callable[[str], object],
    ) -> None:
        self.gui = gui
        self.folder = gui.add_folder("Lecture: the hall", order=-1e8)
        with self.folder:
            self.presentation = Presentation(gui)  # the teacher's page's own (the hall chooses its own)
            self.gui_counts = gui.add_html("")
            self.gui_bring = gui.add_button("Bring everyone back", icon=viser.Icon.USERS_GROUP)
            self.gui_exercises = gui.add_html("")
            self.gui_tab = gui.add_dropdown("Show the hall this tab", tabs, initial_value=tabs[0])

        @self.gui_bring.on_click
        def _(_: viser.GuiEvent) -> None:
            bring()

        @self.gui_tab.on_update
        def _(_: viser.GuiEvent) -> None:
            show_tab(self.gui_tab.value)

    def show(self, counts: str, exercises: str) -> None:
        self.gui_counts.content = counts
        self.gui_exercises.content = exercises
