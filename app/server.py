"""The server: one ``ArmView`` (the panels of one arm) per browser tab, or one for all with ``--shared``.

Per tab (the default), each client gets its own GUI and scene (``client.gui``, ``client.scene``) bound to
its own ``Session``: a student's sliders move only their arm; leaving frees both. Shared, the panels are
built once on ``server.gui`` / ``server.scene``, which viser mirrors to every client: the lecture screen
and every student's device show and control the same arm.
"""

from __future__ import annotations

import logging
import socket
import threading
from dataclasses import dataclass, field

import viser

from . import mathfont
from .panels.controls import JointControls
from .panels.equations import EquationPanel, inertia_mathml, note_comparison_html, part_mathml
from .panels.parameters import ParameterControls
from .panels.scene import ArmScene
from .panels.torques import TorquePanel
from .readout import PARTS
from .session import Session
from .state import ArmState

log = logging.getLogger(__name__)

CAMERA_POSITION = (0.2, -0.78, 0.22)
CAMERA_LOOK_AT = (0.2, 0.0, 0.02)


class ArmView:
    """The panels of one arm, composed on one GUI and one scene, all fed by one session."""

    def __init__(self, gui: viser.GuiApi, scene: viser.SceneApi, session: Session) -> None:
        self.session = session
        gui.add_html(mathfont.css())
        # Left: what the torques are and where they come from. Right: what the student changes.
        readouts = gui.add_panel()
        with readouts.add_tab("Torques and equations", viser.Icon.MATH_FUNCTION):
            self.torques = TorquePanel(gui)
            self.equations = EquationPanel(gui)
        readouts.dock_left()
        readouts.set_width(540)
        gui.main_panel.dock_right()  # the scene gets the middle of the page, nothing floats over the arm
        tabs = gui.add_tab_group()
        with tabs.add_tab("Arm", viser.Icon.ROBOT):
            self.controls = JointControls(gui, session)
            self.gui_frames = gui.add_checkbox("Show frames R0, R1, R2", initial_value=True)
            self.gui_reset = gui.add_button("Reset to defaults", icon=viser.Icon.REFRESH)
        with tabs.add_tab("Parameters", viser.Icon.ADJUSTMENTS):
            self.parameters = ParameterControls(gui, session)
        self.scene = ArmScene(scene)
        self.gui_frames.on_update(lambda _: self.scene.show_frames(self.gui_frames.value))
        self.gui_reset.on_click(lambda _: self.apply(ArmState()))
        for panel in (self.scene, self.torques, self.equations):
            session.subscribe(panel.render)

    def apply(self, state: ArmState) -> None:
        """Show ``state`` on every control (reset, presets, lessons); the session follows the controls."""
        self.parameters.show(state.params)
        self.session.set(params=state.params)
        self.controls.show(state)

    def close(self) -> None:
        self.session.close()


@dataclass
class App:
    """The running server and the views it holds (one per client, or one shared)."""

    server: viser.ViserServer
    shared: bool
    views: dict[int, ArmView] = field(default_factory=dict)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def stop(self) -> None:
        with self.lock:
            for view in self.views.values():
                view.close()
            self.views.clear()
        self.server.stop()


def check_port_free(host: str, port: int) -> None:
    """Raise OSError with a clear message if ``host:port`` cannot be bound (viser would silently move)."""
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as servers do: TIME_WAIT is not "busy"
        try:
            sock.bind((host, port))
        except OSError as exc:
            raise OSError(
                f"cannot listen on {host}:{port}: {exc.strerror}. Is the app already running? "
                f"Stop it, or choose another port: python -m app --port {port + 1}"
            ) from None


def _frame_camera(client: viser.ClientHandle) -> None:
    client.camera.up_direction = (0.0, 0.0, 1.0)
    client.camera.position = CAMERA_POSITION
    client.camera.look_at = CAMERA_LOOK_AT


def warm_up() -> None:
    """Derive and print the equations before the first client arrives (sympy takes ~1 s, once)."""
    for part in PARTS:
        for joint in (0, 1):
            part_mathml(part, joint)
    inertia_mathml()
    note_comparison_html()
    mathfont.css()


def start(host: str = "127.0.0.1", port: int = 8080, shared: bool = False, verbose: bool = False) -> App:
    """Start serving (returns at once; the server runs in background threads)."""
    check_port_free(host, port)
    warm_up()
    server = viser.ViserServer(host=host, port=port, label="2R dynamics", verbose=verbose)
    if server.get_port() != port:
        server.stop()
        raise OSError(f"port {port} was taken while starting; choose another with --port")
    server.gui.configure_theme(show_share_button=False, control_width="large", show_logo=False)
    app = App(server, shared)

    if shared:
        view = ArmView(server.gui, server.scene, Session(flush=server.flush))
        app.views[-1] = view
        server.on_client_connect(_frame_camera)
        return app

    def connect(client: viser.ClientHandle) -> None:
        _frame_camera(client)
        view = ArmView(client.gui, client.scene, Session(flush=client.flush))
        with app.lock:
            app.views[client.client_id] = view

    def disconnect(client: viser.ClientHandle) -> None:
        with app.lock:
            view = app.views.pop(client.client_id, None)
        if view is not None:
            view.close()

    server.on_client_connect(connect)
    server.on_client_disconnect(disconnect)
    return app
