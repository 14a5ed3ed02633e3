"""Joint state sliders (θ in degrees on screen, radians inside) and the plane and friction switches.

Callbacks only record the slider's current value into the session (see ``app.session``); they never
compute. Moving the sliders from code (presets, playback, lessons) goes through ``show``, which does not
write back into the session: a slider clips (θ̈ beyond ±50 rad/s² during a fast motion) and its echo
must not replace the true state.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import viser

from lessons.i18n import ENGLISH, N_, Translator

from ...session import Session
from ...state import ArmState

# name -> (label, unit on screen, min, max, step); to_si and to_screen convert
JOINT_SLIDERS: dict[str, tuple[str, str, float, float, float]] = {
    "q": ("θ{j}", "deg", -180.0, 180.0, 1.0),
    "qd": ("θ̇{j}", "rad/s", -10.0, 10.0, 0.05),
    "qdd": ("θ̈{j}", "rad/s²", -50.0, 50.0, 0.5),
}
HINTS = {  # translated where shown (tr._(HINTS[name], j=...))
    "q": N_("joint angle θ{j}; radians inside, degrees here"),
    "qd": N_("joint speed θ̇{j}"),
    "qdd": N_("joint acceleration θ̈{j}"),
}

# s between updates of the joint sliders while a player drives the arm (the motion, the control lab's
# replay): each slider update costs a browser without a GPU ~1 ms of its main thread, and a number that
# changes 40 times a second cannot be read anyway; the arm, the torques and the time slider follow
# every frame, and the sliders catch up when the player stops.
FOLLOW_EVERY = 0.5


def to_si(name: str, value: float) -> float:
    return float(np.deg2rad(value)) if name == "q" else float(value)


def to_screen(name: str, value: float) -> float:
    return float(np.rad2deg(value)) if name == "q" else float(value)


class JointControls:
    """Six sliders and the two switches of one session (the reset to the defaults is the view's)."""

    def __init__(
        self,
        gui: viser.GuiApi,
        session: Session,
        on_user_input: Callable[[], None] = lambda: None,
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.tr = tr
        self.session = session
        self.sliders: dict[tuple[str, int], viser.GuiSliderHandle] = {}
        self._on_user_input = on_user_input
        self._shown: dict[tuple[str, int], float] = {}  # values put there by ``show``: their echo is ignored
        with gui.add_folder(tr._("Joint state")):
            for name, (label, unit, lo, hi, step) in JOINT_SLIDERS.items():
                for j in (0, 1):
                    handle = gui.add_slider(
                        f"{label.format(j=j + 1)} [{unit}]", min=lo, max=hi, step=step, initial_value=0.0,
                        hint=tr._(HINTS[name], j=j + 1),
                    )  # fmt: skip
                    handle.on_update(self._joint_callback(name, j, handle))
                    self.sliders[name, j] = handle
            self.gui_vertical = gui.add_checkbox(
                tr._("Vertical plane (gravity)"), initial_value=True,
                hint=tr._(
                    "on: the arm moves in a vertical plane; off: in a horizontal plane (g gives no torque)"
                ),
            )  # fmt: skip
            self.gui_friction = gui.add_checkbox(
                tr._("Friction"), initial_value=True, hint=tr._("eq. (24); off: eq. (23)")
            )
            self.gui_vertical.on_update(self._switch_callback("gravity", self.gui_vertical))
            self.gui_friction.on_update(self._switch_callback("friction", self.gui_friction))

    def _joint_callback(self, name: str, joint: int, handle: viser.GuiSliderHandle):
        def _(event: viser.GuiEvent) -> None:
            if event.client is None and self._shown.get((name, joint)) == handle.value:
                return  # the echo of ``show``
            if event.client is not None:
                self._shown.pop((name, joint), None)
                self._on_user_input()
            value = to_si(name, handle.value)  # the handle's value now, not the event's: always the latest
            self.session.update(lambda s: s.with_joint(name, joint, value))

        return _

    def _switch_callback(self, field: str, handle: viser.GuiCheckboxHandle):
        def _(_: viser.GuiEvent) -> None:
            self.session.update(lambda s: replace(s, **{field: bool(handle.value)}))

        return _

    def show(self, state: ArmState) -> None:
        """Move the controls to show ``state`` (the caller has put ``state`` in the session)."""
        for (name, j), handle in self.sliders.items():
            value = float(np.clip(to_screen(name, getattr(state, name)[j]), handle.min, handle.max))
            self._shown[name, j] = value
            handle.value = value
        self.gui_vertical.value = state.gravity
        self.gui_friction.value = state.friction
