"""The followers' banner: whether this page follows or explores, and the two buttons that switch."""

from __future__ import annotations

import threading
from collections.abc import Callable

import viser

from lessons.i18n import ENGLISH, N_, Translator

from ..panels.presentation import Presentation
from ..safe_text import text_html
from ..serving import viser_private as vp

FOLLOWING = N_("Following the lecture")
EXPLORING = N_("Exploring on my own (the lecture goes on)")
_STYLE = {
    "following": "background:#e7f5ff;border-left:4px solid #1c7ed6",
    "exploring": "background:#fff9db;border-left:4px solid #f08c00",
}


def banner_html(following: bool, tr: Translator = ENGLISH) -> str:
    """What the banner says, in the page's language (``data-lecture`` stays English: the tests' hook)."""
    state = "following" if following else "exploring"
    said = text_html(tr._(FOLLOWING if following else EXPLORING))
    return (
        f'<div data-lecture="{state}" lang="{text_html(tr.language)}" '
        f'style="{_STYLE[state]};padding:6px 8px;font-weight:600">{said}</div>'
    )


class Banner:
    """One follower's banner, on its own GUI (``client.gui``), at the top of the right panel, in that
    follower's page's language (``tr``)."""

    def __init__(
        self,
        gui: viser.GuiApi,
        explore: Callable[[], object],
        back: Callable[[], object],
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.tr = tr
        self.gui_banner = gui.add_html(banner_html(True, tr), order=-1e8)
        self.gui_explore = gui.add_button(tr._("Explore on my own"), icon=viser.Icon.COMPASS, order=-1e8 + 1)
        self.gui_back = gui.add_button(
            tr._("Back to the lecture"), icon=viser.Icon.ARROW_BACK_UP, order=-1e8 + 2, visible=False
        )
        # this page's own, following or exploring
        self.presentation = Presentation(gui, order=-1e8 + 3, tr=tr)

        @self.gui_explore.on_click
        def _(_: viser.GuiEvent) -> None:
            explore()

        @self.gui_back.on_click
        def _(_: viser.GuiEvent) -> None:
            back()

    def show(self, following: bool) -> None:
        """Say what the page shows now, and offer the other one."""
        self.gui_banner.content = banner_html(following, self.tr)
        self.gui_explore.visible = following
        self.gui_back.visible = not following

    def hold(self) -> None:
        """While a view is built or closed, the page shows neither button (the gate refuses both)."""
        self.gui_explore.visible = False
        self.gui_back.visible = False

    def calm(self, seconds: float, here: Callable[[], bool]) -> None:
        """ "Explore on my own" disabled for ``seconds`` (then enabled again if ``here()``): the whole hall
        waits while the server builds a view, and a script could ask for one after the other for ever
        (the gate refuses a disabled button's click)."""
        button = self.gui_explore
        button.disabled = True

        def enable() -> None:
            if here() and not vp.handle_state(button).removed:
                button.disabled = False

        timer = threading.Timer(seconds, enable)
        timer.daemon = True
        timer.start()
