"""The server: one ``ArmView`` (the panels of one arm) per browser tab, or one for all with ``--shared``.

Per tab (the default), each client gets its own GUI and scene (``client.gui``, ``client.scene``) bound to
its own ``Session``: a student's sliders move only their arm; leaving frees both. Shared, the panels are
built once on ``server.gui`` / ``server.scene``, which viser mirrors to every client: the lecture screen
and every student's device show and control the same arm.

Every message of every client is checked before viser acts on it (``app.serving.ingress``); heavy work
runs in the job runner's worker processes, queued and limited per client (``app.serving.jobs``). viser
runs the connect
and disconnect callbacks of a client in its thread pool, so a tab that closes while its view is being
built sees its disconnect handled first: ``Views`` keeps the order straight, and that view is closed
as soon as it is built.
"""

from __future__ import annotations

import logging
import secrets
import socket
import threading
from collections.abc import Callable, Iterable, Iterator
from contextlib import AbstractContextManager, nullcontext
from dataclasses import dataclass, field

import viser

import lessons
from lessons.i18n import DEFAULT, ENGLISH, LANGUAGES, PSEUDO, Translator

from . import mathfont, theme
from .i18n import translator
from .lecture import Lecture, token_refusal
from .panels.arm.camera import CameraButtons, prefers_reduced_motion
from .panels.arm.description import EVERY as DESCRIPTION_EVERY
from .panels.arm.description import SceneDescription
from .panels.arm.export import ExportFolder
from .panels.arm.joints import JointControls
from .panels.arm.layout import PanelWidths
from .panels.arm.motion import BROADCAST_FPS, FPS, MotionPanel
from .panels.arm.parameters import ParameterControls
from .panels.arm.scene import ArmScene
from .panels.control.lab import ControlPanel
from .panels.control.lab import warm as warm_control
from .panels.course.homework import HomeworkPanel
from .panels.course.inventory import InventoryPanel
from .panels.course.lessons import LessonPanel
from .panels.course.presets import PresetPanel
from .panels.identification.lab import IdentificationPanel
from .panels.language import LanguagePicker
from .panels.presentation import Presentation
from .panels.readouts.equations import EquationPanel, inertia_mathml, note_comparison_html, part_mathml
from .panels.readouts.newton_euler import NewtonEulerPanel, step_mathml
from .panels.readouts.properties import PropertiesPanel, balance_mathml, coriolis_power_mathml, formula_mathml
from .panels.readouts.torques import TorquePanel
from .readout import PARTS, Readout, read
from .serving import callback_pool, http_headers, ingress, memory, viser_speedups
from .serving.busy import Busy
from .serving.first_paint import send_then_hold_the_rest
from .serving.jobs import JobRunner, Owner
from .serving.presence import Builds, ClientGone, connected
from .session import Session
from .state import ArmState
from .votes import Votes
from .votes.hall import hall_state
from .warming import Warming

log = logging.getLogger(__name__)
SHARED = "shared"  # the job owner of the one view of --shared and --lecture

# The Newton–Euler and Properties tabs follow a burst of changes at this period (s) at most, and its last
# state always: the server cannot tell whether a page shows them, and they cost twice the rest.
SIDE_TAB_EVERY = 0.25
# ... and once a second while a player (the motion, the control lab's replay) drives the arm: their pass
# costs the server 2.5-4.5 ms, so a tab playing at 4 passes a second would take ~15 ms of a core each
# second for tabs that are most often hidden (the page's own cost of them was not measurable).
SIDE_TAB_PLAYING_EVERY = 1.0
# ... and as slowly while the server is busy (``app.serving.busy``: above 60% of a core), whoever plays.
SIDE_TAB_BUSY_EVERY = 1.0
# The equations' values follow a player at 10 frames a second (the torque table and the arm at the
# player's rate): nobody reads numbers that change 40 times a second, and their three HTML cells cost a
# browser without a GPU a fifth of its playback rate (26 -> 32 frames a second in one A/B run).
EQUATIONS_PLAYING_EVERY = 0.1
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
        send_first: Callable[[], None] = lambda: None,
        storage: viser.LocalStorageHandle | None = None,
        atomic: Callable[[], AbstractContextManager[None]] = nullcontext,
        *,
        jobs: Owner,
        on_checked: Callable[[lessons.Result], None] | None = None,
        motion_fps: float = FPS,
        still: Callable[[], bool] = lambda: True,
        download: Callable[[str, bytes], None] | None = None,
        link: str | None = None,
        presentation: bool = True,
        tr: Translator = ENGLISH,
        pick_language: Callable[[str], None] | None = None,
    ) -> None:
        """``still()``: whether the client is still there; asked between the heavy stages of the build,
        which stops (what was built closed, ClientGone raised) once it is not. ``download`` sends one
        client a file: a view that has it (one student's own) gets the Homework tab, opened at
        ``link`` (its websocket's path) when that is a homework link. ``presentation``: whether the view
        has its own presentation-mode checkbox (a lecture's views have none: each page's is the
        lecture's, ``app.lecture``)."""
        self.tr = tr  # this page's language (lessons.i18n): every panel shows its texts through it
        self.session = session
        self.jobs = jobs  # heavy work of this view's panels goes through here
        self._cameras = cameras
        self._vertical = True
        gui.add_html(mathfont.css())
        # Left: what the torques are and where they come from. Right: what the student changes.
        readouts = gui.add_panel()
        with readouts.add_tab(tr._("Torques and equations"), viser.Icon.MATH_FUNCTION):
            self.torques = TorquePanel(gui, tr=tr)
            self.equations = EquationPanel(gui, tr=tr)
        readouts.dock_left()
        readouts.set_width(540)
        gui.main_panel.dock_right()  # the scene gets the middle of the page, nothing floats over the arm
        self.readouts = readouts
        # One student's own page chooses its language; a shared GUI shows the server's (app.i18n).
        self.language = LanguagePicker(gui, pick_language, tr=tr) if pick_language is not None else None
        # The 3D view in words, for a screen reader (the client patch names the canvas from it).
        self.description = SceneDescription(gui, session.state, ghost=self._ghost_shown, tr=tr)
        self.tabs = tabs = gui.add_tab_group()
        with tabs.add_tab(tr._("Arm"), viser.Icon.ROBOT):
            self.controls = JointControls(gui, session, on_user_input=self._user_input, tr=tr)
            self.gui_frames = gui.add_checkbox(tr._("Show frames R0, R1, R2"), initial_value=True)
            self.gui_reset = gui.add_button(tr._("Reset to defaults"), icon=viser.Icon.REFRESH)
            self.camera = CameraButtons(gui, lambda camera: frame_camera(camera, self._vertical), tr=tr)
            self.panels = PanelWidths(gui, readouts, tr=tr)  # each page's own panels, without dragging
            with gui.add_folder(tr._("Lecture presets")):
                # In lecture mode each page has its own (app.lecture): the hall's view has none.
                self.presentation = Presentation(gui, tr=tr) if presentation else None
                self.presets = PresetPanel(gui, self.apply, tr=tr)
        with tabs.add_tab(tr._("Motion"), viser.Icon.PLAYER_PLAY):
            self.motion = MotionPanel(gui, session, on_frame=self.controls.show, fps=motion_fps, tr=tr)
        with tabs.add_tab(tr._("Parameters"), viser.Icon.ADJUSTMENTS):
            self.parameters = ParameterControls(gui, session, tr=tr)
            self.export = ExportFolder(
                gui, session, self.parameters.show, lambda: self.identification.result, tr=tr
            )
        # The controls and the numbers go out first (``send_first``: e.g. held apart until the page has
        # painted them, app.serving.first_paint): a browser without a GPU takes most of a second to mount the
        # 3D scene and the labs, and the page is usable meanwhile.
        self._stage(still)
        first = read(session.state)
        self.torques.render(first)
        self.equations.render(first)
        send_first()
        self._stage(still)
        self.scene = ArmScene(scene, tr=tr)
        with readouts.add_tab(tr._("Newton–Euler"), viser.Icon.ROUTE):  # beside "Torques and equations"
            self.newton_euler = NewtonEulerPanel(gui, atomic, tr=tr)
        with readouts.add_tab(tr._("Properties"), viser.Icon.SCALE):
            self.properties = PropertiesPanel(gui, atomic, tr=tr)
        self._stage(still)
        with readouts.add_tab(tr._("Lessons"), viser.Icon.SCHOOL):
            self.lessons = LessonPanel(
                gui, self.apply, storage, lambda setup: self.control.apply_setup(setup), on_checked, tr=tr
            )
            self.inventory = InventoryPanel(gui, storage, tr=tr)  # the concept inventory, for self-study
        self.homework: HomeworkPanel | None = None
        if download is not None:  # one student's own view: a shared one would show everyone's answers
            with readouts.add_tab(tr._("Homework"), viser.Icon.CERTIFICATE):
                self.homework = HomeworkPanel(gui, storage, download, link, tr=tr)
        self._stage(still)
        with readouts.add_tab(tr._("Identification lab"), viser.Icon.FLASK):
            self.identification = IdentificationPanel(
                gui, self.jobs, lambda result: self.control.use_estimate(result), tr=tr
            )
        self._stage(still)
        with readouts.add_tab(tr._("Control"), viser.Icon.STEERING_WHEEL):
            self.control = ControlPanel(
                gui, scene, session, self.motion.pause, self.controls.show,
                reduced_motion=lambda: prefers_reduced_motion(storage), tr=tr,
            )  # fmt: skip
        self.motion.gui_play.on_click(lambda _: self.control.stop())  # one player at a time
        self.gui_frames.on_update(lambda _: self.scene.show_frames(self.gui_frames.value))
        self.gui_frames.on_update(lambda _: self.description.show_frames(self.gui_frames.value))
        self.gui_reset.on_click(lambda _: self.apply(ArmState()))
        for panel in (self.scene, self.torques, self.equations, self.lessons):
            session.subscribe(panel.render)
        session.subscribe(self.description.render, every=DESCRIPTION_EVERY)  # no work a frame of its own
        self._side = (self.newton_euler.render, self.properties.render)  # tabs beside the torques'
        for render in self._side:  # 2/3 of the work
            session.subscribe(render, every=SIDE_TAB_EVERY, sheds=True)
        for player in (self.motion.player, self.control.player):
            player.on_playing = self._pace
        session.subscribe(self._follow_plane)
        session.on_refused(self._refused)

    def _ghost_shown(self) -> bool:
        """Whether the control lab's ghost is in the scene now (the scene's description says so)."""
        return hasattr(self, "control") and bool(self.control.ghost.root.visible)

    def _pace(self, _: bool) -> None:
        """A player started or stopped: the side tabs and the equations follow it more slowly."""
        playing = self.motion.player.playing or self.control.player.playing
        for render in self._side:
            self.session.pace(render, SIDE_TAB_PLAYING_EVERY if playing else SIDE_TAB_EVERY)
        self.session.pace(self.equations.render, EQUATIONS_PLAYING_EVERY if playing else 0.0)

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

    def _refused(self, tried: ArmState, kept: ArmState, why: str) -> None:
        """A state could not be shown (e.g. huge parameters overflow): put the controls back and say so."""
        self.motion.pause()
        self.controls.show(kept)
        if tried.params != kept.params:
            self.parameters.show(kept.params)
            self.parameters.refuse(tried.params, kept.params, why)
        self.torques.warn(why, kept)

    def _follow_plane(self, r: Readout) -> None:
        """Turn the camera to face the plane the arm moves in, when that plane changes."""
        if r.state.gravity != self._vertical:
            self._vertical = r.state.gravity
            for camera in self._cameras():
                frame_camera(camera, self._vertical)

    def _stage(self, still: Callable[[], bool]) -> None:
        """Between two heavy stages of the build: stop if the client has left."""
        if not still():
            self.close()
            raise ClientGone

    def close(self) -> None:
        """Stop what the view runs (also a view whose build stopped halfway: what it has)."""
        self.jobs.cancel()
        self.torques.close()
        if hasattr(self, "identification"):
            self.identification.recording.release_upload()
        if hasattr(self, "export"):
            self.export.release_upload()
        self.motion.close()
        if hasattr(self, "control"):
            self.control.close()
        self.session.close()


class Views:
    """The views of the connected clients, whatever order viser's pool runs connect and disconnect in.

    ``begin`` (connect starts) says whether to build at all; ``finish`` (built, or None if building
    failed) returns a view to close when its client already left; ``leave`` (disconnect) returns the
    view to close, if built. A client's id is remembered only between the two of its callbacks.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._views: dict[int, ArmView] = {}
        self._building: set[int] = set()
        self._failed: set[int] = set()
        self._gone: set[int] = set()  # left before their connect callback finished
        self.gone_while_built = 0  # builds stopped halfway because their client had left

    def begin(self, client_id: int) -> bool:
        with self._lock:
            if client_id in self._gone:
                self._gone.discard(client_id)
                return False
            self._building.add(client_id)
            return True

    def finish(self, client_id: int, view: ArmView | None) -> ArmView | None:
        with self._lock:
            self._building.discard(client_id)
            if client_id in self._gone:
                self._gone.discard(client_id)
                return view
            if view is None:
                self._failed.add(client_id)
            else:
                self._views[client_id] = view
            return None

    def leave(self, client_id: int) -> ArmView | None:
        with self._lock:
            if client_id in self._views:
                return self._views.pop(client_id)
            if client_id in self._failed:
                self._failed.discard(client_id)
            else:  # connect has not started or not finished: it will close what it builds
                self._gone.add(client_id)
            return None

    def add(self, client_id: int, view: ArmView) -> None:
        with self._lock:
            self._views[client_id] = view

    def all(self) -> dict[int, ArmView]:
        with self._lock:
            return dict(self._views)

    def pending(self) -> int:
        """Ids remembered for a callback still to come (0 once every client's callbacks have run)."""
        with self._lock:
            return len(self._building) + len(self._failed) + len(self._gone)

    def clear(self) -> list[ArmView]:
        with self._lock:
            views = list(self._views.values())
            self._views.clear()
            return views

    def __len__(self) -> int:
        with self._lock:
            return len(self._views)

    def __iter__(self) -> Iterator[int]:
        return iter(self.all())

    def __contains__(self, client_id: object) -> bool:
        with self._lock:
            return client_id in self._views

    def __getitem__(self, client_id: int) -> ArmView:
        with self._lock:
            return self._views[client_id]


@dataclass
class App:
    """The running server, its gate and job runner, and the views it holds (one per client, or one)."""

    server: viser.ViserServer
    shared: bool
    jobs: JobRunner
    gate: ingress.Gate
    callbacks: callback_pool.IdleExitPool
    warming: Warming  # what warms after the first page (a benchmark in this process joins it)
    views: Views = field(default_factory=Views)
    lecture: Lecture[ArmView] | None = None
    votes: Votes | None = None  # the lecture's peer instruction (app.votes)
    trim: memory.Trim = field(default_factory=memory.Trim)
    builds: Builds = field(default_factory=Builds)  # views built at once per address
    busy: Busy = field(default_factory=Busy)
    language: str = DEFAULT  # of the shared GUI, and of a page whose browser asks for none of ours

    def language_of(self, client_id: int) -> str:
        """The language of that client's own page (app.i18n)."""
        return self.gate.languages.get(client_id, self.language)

    def slowest(self) -> float:
        """The interval the side tabs of every view follow at least now (s)."""
        return SIDE_TAB_BUSY_EVERY if self.busy() else 0.0

    def stop(self) -> None:
        self.busy.close()
        self.trim.close()
        if self.lecture is not None:
            self.lecture.close()
        for view in self.views.clear():
            view.close()
        self.jobs.close()
        self.server.stop()


def lecture_first(lecture_view: ArmView) -> bool:
    """Between the stages of an explorer's build: let a change of the lecture render first (its hall
    waits for it; the explorer's page can wait a moment). Always True: the build goes on."""
    lecture_view.session.wait_rendered(timeout=1.0)
    return True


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
    """Load what the first page shows and depends only on the code (the equations' MathML, the rendered
    course): read from ``dynamics.model.cache`` in milliseconds, derived with sympy (seconds) only when
    the code changed. The rest warms after the first page (``app.warming``)."""
    for part in PARTS:
        for joint in (0, 1):
            part_mathml(part, joint)
    inertia_mathml()
    note_comparison_html()
    step_mathml()
    formula_mathml()
    coriolis_power_mathml()
    balance_mathml()
    lessons.catalog()
    mathfont.css()


def warm_languages() -> None:
    """The other languages' catalogues and rendered lessons, after the first page: a French or German
    page built later finds them ready (a few hundred ms each when read; seconds when rendered)."""
    for language in LANGUAGES:
        translator(language)
        lessons.catalog(language)


def start(
    host: str = "127.0.0.1",
    port: int = 8080,
    shared: bool = False,
    verbose: bool = False,
    workers: int | None = None,
    limits: ingress.Limits | None = None,
    job_processes: bool = True,
    lecture: bool = False,
    token: str | None = None,
    language: str = DEFAULT,
) -> App:
    """Start serving (returns at once; the server runs in background threads).

    ``workers``: how many heavy jobs run at once (default: one core left for serving), in worker
    processes unless ``job_processes`` is False (threads of this process, sharing its GIL). The
    workers are spawned: a script that calls ``start`` needs ``if __name__ == "__main__":``.

    ``lecture``: one arm for every tab, led by the tab whose address carries ``token`` (made here when
    None; ``app.lecture.token``); the others follow and may explore on their own (``app.lecture``)."""
    if language not in (*LANGUAGES, PSEUDO):  # PSEUDO: the tests' (lessons.i18n)
        raise ValueError(f"the language is one of {', '.join(LANGUAGES)} (got {language!r})")
    if token is not None and (why := token_refusal(token)) is not None:
        raise ValueError(f"the lecture token needs {why}")
    check_port_free(host, port)
    viser_speedups.install()
    http_headers.install()  # every response's policy, and the teacher's /teach/<token> page
    warm_up()
    # The lecture's jobs go first, on a worker kept for them: the teacher's run never waits for the hall.
    jobs = JobRunner(workers=workers, processes=job_processes, lead=(SHARED,) if lecture else ())
    # Seconds of work off the first page's path: the workers' processes start (each imports numpy and
    # scipy) on the core the server does not use, then the checker's preparation and the control lab's.
    warming = Warming((jobs.warm_up, lessons.warm, warm_control, warm_languages))
    server = viser.ViserServer(host=host, port=port, label="2R dynamics", verbose=verbose)
    callbacks = callback_pool.install(server)  # its threads leave when idle (viser's own keeps them)
    gate = ingress.install(server, limits or ingress.Limits())
    if server.get_port() != port:
        server.stop()
        jobs.close()
        raise OSError(f"port {port} was taken while starting; choose another with --port")
    server.gui.configure_theme(
        show_share_button=False, control_width="large", show_logo=False, brand_color=theme.BRAND_COLOR
    )
    app = App(server, shared, jobs, gate, callbacks, warming, language=language)
    app.busy.start()
    warming.start()
    server.on_client_disconnect(lambda _: app.trim.left())  # a hall that leaves gives its memory back

    if shared or lecture:
        cameras = lambda: [c.camera for c in server.get_clients().values()]  # noqa: E731
        session = Session(flush=server.flush, atomic=server.atomic, slowest=app.slowest)
        view = ArmView(
            server.gui, server.scene, session, cameras, atomic=server.atomic, jobs=jobs.owner(SHARED),
            motion_fps=BROADCAST_FPS, presentation=not lecture, tr=translator(language),
        )  # fmt: skip
        app.views.add(-1, view)

        def mirrored(client: viser.ClientHandle) -> None:
            frame_camera(client.camera, view.session.state.gravity)
            warming.served()  # built before listening: served once viser has sent it to a first tab

        server.on_client_connect(mirrored)
        server.on_client_disconnect(lambda client: view.panels.forget(client.client_id))
        if lecture:

            def explorer(client: viser.ClientHandle, lecture_view: ArmView) -> ArmView:
                assert app.lecture is not None
                state = lecture_view.session.state
                frame_camera(client.camera, state.gravity)
                own = ArmView(
                    client.gui,
                    client.scene,
                    Session(state, flush=client.flush, atomic=client.atomic, slowest=app.slowest),
                    lambda: [client.camera],
                    client.flush,  # built on a click: the page has long painted
                    client.local_storage,
                    client.atomic,
                    jobs=jobs.owner(client.client_id),
                    on_checked=app.lecture.record,
                    still=lambda: lecture_first(lecture_view) and connected(server, client),
                    download=lambda name, data: client.send_file_download(name, data, save_immediately=True),
                    presentation=False,  # the page's own stays in the banner
                    tr=translator(app.language_of(client.client_id)),
                )
                own.apply(state)  # its controls show the copy too
                return own

            app.lecture = Lecture(app, view, token or secrets.token_urlsafe(24), explorer)
            app.votes = Votes(
                server, app.lecture.leads, lambda: hall_state(view.session.state),
                lambda: str(view.lessons.gui_pick.value), language_of=app.language_of,
            )  # fmt: skip
        return app

    def connect(client: viser.ClientHandle) -> None:
        app.builds.run(gate.addresses.get(client.client_id, "?"), lambda: build(client))

    def build(
        client: viser.ClientHandle,
        state: ArmState | None = None,
        lesson: int = 0,
        widths: list[float] | None = None,
    ) -> None:
        if not app.views.begin(client.client_id):
            return  # the tab closed before we started
        view = None
        still = lambda: connected(server, client)  # noqa: E731
        try:
            if not still():
                return  # closed before its turn (its disconnect callback is queued behind)
            if state is None:
                frame_camera(client.camera)
            view = ArmView(
                client.gui,
                client.scene,
                Session(state, flush=client.flush, atomic=client.atomic, slowest=app.slowest),
                lambda: [client.camera],
                lambda: send_then_hold_the_rest(client),  # the numbers and sliders paint first
                client.local_storage,  # each student's lesson progress stays in their own browser
                client.atomic,
                jobs=jobs.owner(client.client_id),
                still=still,
                download=lambda name, data: client.send_file_download(name, data, save_immediately=True),
                link=gate.paths.get(client.client_id) if state is None else None,
                tr=translator(app.language_of(client.client_id)),
                pick_language=lambda chosen: relanguage(client, chosen),
            )
            if state is not None:
                view.apply(state)
                view.lessons.open(lesson)
            if widths is not None:
                view.panels.restore(client, widths)  # the panels as wide as the student made them
        except ClientGone:
            app.views.gone_while_built += 1
        finally:
            stale = app.views.finish(client.client_id, view)
            if stale is not None:  # the tab closed while its view was being built
                stale.close()
            warming.served()  # the first page is out (or its tab gone): the warm-up may begin

    def relanguage(client: viser.ClientHandle, chosen: str) -> None:
        """The page in another language: its view built again with the same arm and the same lesson."""
        view = app.views.leave(client.client_id)
        if view is None or chosen not in LANGUAGES:
            return
        state, lesson = view.session.state, view.lessons.current
        widths = view.panels.widths.get(client.client_id)
        view.close()
        view.session.join()  # no render may touch the elements removed below
        gate.languages[client.client_id] = chosen
        client.gui.reset()
        client.scene.reset()
        app.builds.run(
            gate.addresses.get(client.client_id, "?"), lambda: build(client, state, lesson, widths)
        )

    def disconnect(client: viser.ClientHandle) -> None:
        view = app.views.leave(client.client_id)
        if view is not None:
            view.close()

    server.on_client_connect(connect)
    server.on_client_disconnect(disconnect)
    return app
