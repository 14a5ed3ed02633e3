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
from collections.abc import Callable, Iterable
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass, field

import viser

import lessons

from . import mathfont
from .panels.control import ControlPanel
from .panels.control import warm as warm_control
from .panels.controls import JointControls
from .panels.equations import EquationPanel, inertia_mathml, note_comparison_html, part_mathml
from .panels.identification import IdentificationPanel
from .panels.lessons import LessonPanel
from .panels.motion import MotionPanel
from .panels.newton_euler import NewtonEulerPanel, step_mathml
from .panels.parameters import ParameterControls
from .panels.presets import PresetPanel
from .panels.properties import PropertiesPanel, balance_mathml, formula_mathml
from .panels.scene import ArmScene
from .panels.torques import TorquePanel
from .readout import PARTS, Readout, read
from .session import Session
from .state import ArmState
from .theme import PRESENTATION_CSS

log = logging.getLogger(__name__)

# Where the camera looks from: in front of the vertical plane, or above the horizontal one.
CAMERA = {True: ((0.2, -0.78, 0.22), (0.2, 0.0, 0.02)), False: ((0.2, -0.5, 0.62), (0.2, 0.0, 0.0))}


class ArmView:
    """The panels of one arm, composed on one GUI and one scene, all fed by one session."""

    def __init__(
        self,
        gui: viser.GuiApi,
        scene: viser.SceneApi,
        session: Session,
        cameras: Callable[[], Iterable[viser.CameraHandle]] = tuple,
        flush: Callable[[], None] = lambda: None,
        storage: viser.LocalStorageHandle | None = None,
        atomic: Callable[[], AbstractContextManager[None]] = nullcontext,
    ) -> None:
        self.session = session
        self._cameras = cameras
        self._vertical = True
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
            self.controls = JointControls(gui, session, on_user_input=self._user_input)
            self.gui_frames = gui.add_checkbox("Show frames R0, R1, R2", initial_value=True)
            self.gui_reset = gui.add_button("Reset to defaults", icon=viser.Icon.REFRESH)
            with gui.add_folder("Lecture presets"):
                self.gui_presentation = gui.add_checkbox(
                    "Presentation mode (larger text)", initial_value=False
                )
                self.presets = PresetPanel(gui, self.apply)
        with tabs.add_tab("Motion", viser.Icon.PLAYER_PLAY):
            self.motion = MotionPanel(gui, session, on_frame=self.controls.show)
        with tabs.add_tab("Parameters", viser.Icon.ADJUSTMENTS):
            self.parameters = ParameterControls(gui, session)
        # The controls and the numbers go out first, in a message batch of their own: a browser without
        # a GPU takes most of a second to set up the 3D scene, and the page is usable meanwhile.
        first = read(session.state)
        self.torques.render(first)
        self.equations.render(first)
        flush()
        self.scene = ArmScene(scene)
        with readouts.add_tab("Newton–Euler", viser.Icon.ROUTE):  # beside "Torques and equations"
            self.newton_euler = NewtonEulerPanel(gui, atomic)
        with readouts.add_tab("Properties", viser.Icon.SCALE):
            self.properties = PropertiesPanel(gui, atomic)
        with readouts.add_tab("Lessons", viser.Icon.SCHOOL):
            self.lessons = LessonPanel(
                gui, self.apply, storage, lambda setup: self.control.apply_setup(setup)
            )
        with readouts.add_tab("Identification lab", viser.Icon.FLASK):
            self.identification = IdentificationPanel(gui, lambda result: self.control.use_estimate(result))
        with readouts.add_tab("Control", viser.Icon.STEERING_WHEEL):
            self.control = ControlPanel(gui, scene, session, self.motion.pause, self.controls.show)
        self.motion.gui_play.on_click(lambda _: self.control.stop())  # one player at a time
        self.gui_style = gui.add_html("")  # presentation mode's CSS, when on
        self.gui_presentation.on_update(
            lambda _: setattr(
                self.gui_style, "content", PRESENTATION_CSS if self.gui_presentation.value else ""
            )
        )
        self.gui_frames.on_update(lambda _: self.scene.show_frames(self.gui_frames.value))
        self.gui_reset.on_click(lambda _: self.apply(ArmState()))
        for panel in (
            self.scene,
            self.torques,
            self.equations,
            self.newton_euler,
            self.properties,
            self.lessons,
        ):
            session.subscribe(panel.render)
        session.subscribe(self._follow_plane)

    def _user_input(self) -> None:
        """A student moved a joint slider: the players let go of the arm."""
        self.motion.pause()
        if hasattr(self, "control"):
            self.control.stop()

    def apply(self, state: ArmState) -> None:
        """Make ``state`` the session's and show it on every control (reset, presets, lessons)."""
        self.motion.pause()  # a playing motion would take the arm straight back
        self.control.stop()
        self.session.update(lambda _: state)
        self.parameters.show(state.params)
        self.controls.show(state)

    def _follow_plane(self, r: Readout) -> None:
        """Turn the camera to face the plane the arm moves in, when that plane changes."""
        if r.state.gravity != self._vertical:
            self._vertical = r.state.gravity
            for camera in self._cameras():
                frame_camera(camera, self._vertical)

    def close(self) -> None:
        self.motion.close()
        self.control.close()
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


def frame_camera(camera: viser.CameraHandle, vertical: bool = True) -> None:
    position, look_at = CAMERA[vertical]
    camera.up_direction = (0.0, 0.0, 1.0)
    camera.position = position
    camera.look_at = look_at


def warm_up() -> None:
    """Derive and print the equations before the first client arrives (sympy takes a while, once)."""
    for part in PARTS:
        for joint in (0, 1):
            part_mathml(part, joint)
    inertia_mathml()
    note_comparison_html()
    step_mathml()
    formula_mathml()
    balance_mathml()
    lessons.warm()
    mathfont.css()


def start(host: str = "127.0.0.1", port: int = 8080, shared: bool = False, verbose: bool = False) -> App:
    """Start serving (returns at once; the server runs in background threads)."""
    check_port_free(host, port)
    warm_up()
    # The control lab's reference and compiled loop: seconds, off the serving path.
    threading.Thread(target=warm_control, name="control-warm-up", daemon=True).start()
    server = viser.ViserServer(host=host, port=port, label="2R dynamics", verbose=verbose)
    if server.get_port() != port:
        server.stop()
        raise OSError(f"port {port} was taken while starting; choose another with --port")
    server.gui.configure_theme(show_share_button=False, control_width="large", show_logo=False)
    app = App(server, shared)

    if shared:
        cameras = lambda: [c.camera for c in server.get_clients().values()]  # noqa: E731
        view = ArmView(server.gui, server.scene, Session(flush=server.flush), cameras, atomic=server.atomic)
        app.views[-1] = view
        server.on_client_connect(lambda client: frame_camera(client.camera, view.session.state.gravity))
        return app

    def connect(client: viser.ClientHandle) -> None:
        frame_camera(client.camera)
        view = ArmView(
            client.gui,
            client.scene,
            Session(flush=client.flush),
            lambda: [client.camera],
            client.flush,
            client.local_storage,  # each student's lesson progress stays in their own browser
            client.atomic,
        )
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
