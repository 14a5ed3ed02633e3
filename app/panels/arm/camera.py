"""The camera without dragging (WCAG 2.5.7): buttons that turn, tilt and zoom the page's own camera, and
the front view; and the page's preference for reduced motion.

Each button moves the camera of the page it was pressed on (``event.client.camera``: with ``--shared``
every tab keeps its own view) in one step about the point it looks at: ``TURN`` about the vertical,
``TILT`` up or down (kept within ``MAX_ELEVATION`` of the horizontal), ``ZOOM`` nearer or farther (within
``DISTANCE``). viser 1.1.1's client applies a camera the server sets without a transition
(``cameraControls.setPosition(x, y, z)``, ``setTarget(…, false)``), so no button, no lesson or preset
that turns the camera towards the arm's plane, and no player (which never moves the camera) animates it.

What viser's page animates by itself is the student's own interaction: its "Reset view" button (an
animated ``setLookAt``), the orbit pivot (a 0.5 s glide of the target) and the keyboard's and the
drag's smoothing (``smoothTime`` 0.05 s). Those are the client patch's (``app/serving/client_patch.js``,
engineer "a11y"): the contract is that when the page matches ``(prefers-reduced-motion: reduce)`` the
patch turns them off and stores ``"1"`` under the localStorage key :data:`REDUCED_MOTION_KEY` (``"0"``
or nothing otherwise), which the server reads with :func:`prefers_reduced_motion`; a page that prefers
reduced motion then gets no motion it did not ask for (the control lab does not start its replay by
itself, ``app.panels.control.lab``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import viser

from lessons.i18n import ENGLISH, Translator

REDUCED_MOTION_KEY = "idm2r-reduced-motion"
TURN = np.deg2rad(15.0)  # rad a press, about the vertical
TILT = np.deg2rad(10.0)  # rad a press, up or down
MAX_ELEVATION = np.deg2rad(80.0)  # rad above or below the horizontal: never over the top
ZOOM = 0.8  # the distance to the point looked at is multiplied by this (zoom in) or divided (out)
DISTANCE = (0.15, 6.0)  # m: nearest and farthest
Move = Callable[[np.ndarray, np.ndarray], np.ndarray]  # (position, look_at) -> the new position


def turned(position: np.ndarray, look_at: np.ndarray, angle: float) -> np.ndarray:
    """The camera's position turned by ``angle`` (rad) about the vertical through ``look_at`` (positive:
    counter-clockwise seen from above)."""
    d = np.asarray(position, dtype=float) - look_at
    c, s = np.cos(angle), np.sin(angle)
    return look_at + np.array([c * d[0] - s * d[1], s * d[0] + c * d[1], d[2]])


def elevation(position: np.ndarray, look_at: np.ndarray) -> float:
    """The angle (rad) of the line from ``look_at`` to the camera above the horizontal."""
    d = np.asarray(position, dtype=float) - look_at
    return float(np.arctan2(d[2], np.hypot(d[0], d[1])))


def tilted(position: np.ndarray, look_at: np.ndarray, angle: float) -> np.ndarray:
    """The camera raised by ``angle`` (rad; negative: lowered) on its sphere about ``look_at``, its
    elevation kept within ±MAX_ELEVATION and its heading kept."""
    d = np.asarray(position, dtype=float) - look_at
    r, heading = float(np.linalg.norm(d)), float(np.arctan2(d[1], d[0]))
    e = float(np.clip(elevation(position, look_at) + angle, -MAX_ELEVATION, MAX_ELEVATION))
    return look_at + r * np.array([np.cos(e) * np.cos(heading), np.cos(e) * np.sin(heading), np.sin(e)])


def zoomed(position: np.ndarray, look_at: np.ndarray, factor: float) -> np.ndarray:
    """The camera moved along its line of sight to ``factor`` times its distance, within DISTANCE."""
    d = np.asarray(position, dtype=float) - look_at
    r = float(np.linalg.norm(d))
    return look_at + d * (float(np.clip(r * factor, *DISTANCE)) / r)


def place(camera: viser.CameraHandle, position: np.ndarray) -> None:
    """Put ``camera`` at ``position``, still looking at the same point (viser's position setter moves
    the point looked at with the camera: set it back)."""
    look_at = np.array(camera.look_at, dtype=float)
    with camera.client.atomic():  # one window: the page never draws the shifted point looked at
        camera.position = np.asarray(position, dtype=float)
        camera.look_at = look_at


def prefers_reduced_motion(storage: viser.LocalStorageHandle | None, timeout: float = 1.0) -> bool:
    """Whether the page said it prefers reduced motion (the client patch's localStorage entry); a page
    that cannot say (no storage, no answer within ``timeout`` s) is taken at its default: no."""
    if storage is None:
        return False
    try:
        return storage.get_item(REDUCED_MOTION_KEY, timeout=timeout) == "1"
    except (RuntimeError, TimeoutError):
        return False


class CameraButtons:
    """Turn, tilt, zoom and the front view, for a page whose student cannot or would rather not drag."""

    def __init__(
        self, gui: viser.GuiApi, front: Callable[[viser.CameraHandle], None], *, tr: Translator = ENGLISH
    ) -> None:
        """``front(camera)`` puts a camera back to the view of the arm's plane (the server's)."""
        self.tr = tr
        self._front = front
        turn: dict[str, Move] = {
            tr.p_("turn the camera", "left"): lambda p, t: turned(p, t, -TURN),
            tr.p_("turn the camera", "right"): lambda p, t: turned(p, t, TURN),
        }
        tilt: dict[str, Move] = {
            tr.p_("tilt the camera", "up"): lambda p, t: tilted(p, t, TILT),
            tr.p_("tilt the camera", "down"): lambda p, t: tilted(p, t, -TILT),
        }
        zoom: dict[str, Move] = {
            tr.p_("zoom the camera", "in"): lambda p, t: zoomed(p, t, ZOOM),
            tr.p_("zoom the camera", "out"): lambda p, t: zoomed(p, t, 1 / ZOOM),
        }
        with gui.add_folder(tr._("Camera"), expand_by_default=False):
            hint = tr._("moves this page's view of the arm, as dragging in the scene does")
            self.gui_turn = gui.add_button_group(tr._("Turn"), tuple(turn), hint=hint)
            self.gui_tilt = gui.add_button_group(tr._("Tilt"), tuple(tilt), hint=hint)
            self.gui_zoom = gui.add_button_group(tr._("Zoom"), tuple(zoom), hint=hint)
            self.gui_front = gui.add_button(tr._("Back to the front view"), icon=viser.Icon.HOME)
        for group, moves in ((self.gui_turn, turn), (self.gui_tilt, tilt), (self.gui_zoom, zoom)):
            group.on_click(self._mover(moves))
        self.gui_front.on_click(self._home)

    @staticmethod
    def _mover(moves: dict[str, Move]) -> Callable[[viser.GuiEvent], None]:
        def clicked(event: viser.GuiEvent) -> None:
            move = moves.get(str(event.target.value))  # the gate lets only the shown options through
            if event.client is None or move is None:
                return
            camera = event.client.camera
            look_at = np.array(camera.look_at, dtype=float)
            place(camera, move(np.array(camera.position, dtype=float), look_at))

        return clicked

    def _home(self, event: viser.GuiEvent) -> None:
        if event.client is not None:
            self._front(event.client.camera)
