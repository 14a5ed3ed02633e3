"""The 3D view in words (WCAG 1.1.1): what the scene shows, for a screen reader, in the page's language.

The scene is a ``<canvas>``: a screen reader gets nothing of it. This panel keeps a short description of
what it shows — the arm's pose as the sliders show it (θ1, θ2 in whole degrees), where the tip is in the
base frame R0 (``dynamics.tip_position``, in m), whether gravity acts in the arm's plane (vertical) or
not (horizontal), and whether the frames R0-R2 or the control lab's ghost are shown — in a hidden element
that the client patch gives the canvas as its name and description.

The contract with ``app/serving/client_patch.js`` (fix 11): the server's element is
``<div data-scene-description>TEXT</div>`` (TEXT escaped), visually hidden by the patch's CSS (not
``display: none``); the patch sets the scene's canvas ``role="img"``, ``aria-label`` to TEXT and
``aria-describedby`` to the element. Not a live region: it would chatter while a slider moves (the
torques' words are one, ``app.panels.readouts.live``). The session calls :meth:`SceneDescription.render`
at most every ``EVERY`` s, with the last state of a burst (``Session.subscribe(every=...)``): no work a
frame beyond the arm's own drawing; and it sends only words that changed.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import numpy as np
import viser

from dynamics import tip_position
from lessons.i18n import ENGLISH, Translator

from ...readout import Readout
from ...safe_text import text_html
from ...state import ArmState

EVERY = 0.5  # s: the description follows a moving arm at most this often (and always its last state)


def signed(value: float, decimals: int) -> str:
    """A number as the page writes it, with a true minus sign (a screen reader says "minus")."""
    text = f"{value:.{decimals}f}"
    if float(text) == 0.0:
        text = text.lstrip("-")  # no "−0"
    return text.replace("-", "−")


def degrees(angle: float) -> str:
    """θ in degrees as the joint slider shows it (its step is 1°)."""
    return signed(float(np.rad2deg(angle)), 0)


def words(tr: Translator, state: ArmState, frames: bool = True, ghost: bool = False) -> str:
    """What the 3D view shows of ``state``, in sentences of the page's language."""
    x, y = (float(v) for v in tip_position(state.q, state.params))
    sentences = [
        tr._(
            "3D view of the arm: θ1 = {q1}°, θ2 = {q2}°; its tip at x0 = {x} m, y0 = {y} m in the base "
            "frame R0.",
            q1=degrees(state.q[0]),
            q2=degrees(state.q[1]),
            x=signed(x, 3),
            y=signed(y, 3),
        ),
        tr._("The arm moves in a vertical plane: gravity acts in its plane.")
        if state.gravity
        else tr._("The arm moves in a horizontal plane: gravity is normal to it and gives no torque."),
    ]
    if frames:
        sentences.append(tr._("The frames R0, R1 and R2 are shown."))
    if ghost:
        sentences.append(tr._("A translucent ghost shows the reference motion of the control lab."))
    return " ".join(sentences)


def description_html(text: str) -> str:
    """The element the client patch names the canvas from."""
    return f"<div data-scene-description>{text_html(text)}</div>"


class SceneDescription:
    """The hidden description of one scene, on its GUI (a tab's, or the shared one)."""

    def __init__(
        self, gui: viser.GuiApi, state: ArmState, *, ghost: Callable[[], bool] = lambda: False,
        tr: Translator = ENGLISH,
    ) -> None:  # fmt: skip
        """``ghost()``: whether the control lab's ghost is shown now (read at each render)."""
        self.tr = tr
        self._ghost = ghost
        self._lock = threading.Lock()
        self._state, self._frames = state, True
        self.text = words(tr, state)
        self.gui_description = gui.add_html(description_html(self.text))

    def render(self, r: Readout) -> None:
        """The session's new state (at most every EVERY s)."""
        with self._lock:
            self._state = r.state
            self._show()

    def show_frames(self, visible: bool) -> None:
        """The frames were shown or hidden (the Arm tab's checkbox)."""
        with self._lock:
            self._frames = bool(visible)
            self._show()

    def _show(self) -> None:
        text = words(self.tr, self._state, self._frames, self._ghost())
        if text != self.text:  # an unchanged content is not sent again
            self.text = text
            self.gui_description.content = description_html(text)
