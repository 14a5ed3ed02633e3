"""Motion: play a sinusoid per joint, or release the arm (Γ = 0), and watch the torques over time.

The motion is computed whole by ``dynamics`` when Play is pressed (``sinusoid`` or ``release``), the
torques along it by one vectorised ``breakdown``; a player thread then shows it at up to FPS frames a
second, putting each instant's state in the session (so the scene, the numbers and the equations
follow). Its clock is the wall clock: a frame that comes late shows the instant it is late for, so the
motion keeps real time and drops frames rather than slowing down. The time slider, the joint sliders
and the charts' cursor, dearer for the browser than the numbers, follow at a few updates a second.
Pause, scrub (the time slider), loop.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import replace

import numpy as np
import viser
import viser.uplot

from dynamics import breakdown
from dynamics.control.release import release
from dynamics.simulation import Motion, sinusoid
from lessons.i18n import ENGLISH, N_, Translator

from ...player import Player
from ...readout import PARTS
from ...safe_text import Notice
from ...session import Session
from ...state import ArmState
from ...theme import PART_COLORS, TOTAL_COLOR
from ..charts import Chart, TimeWindow
from ..readouts.parts import series_labels
from .joints import FOLLOW_EVERY
from .words import failure_words

DURATION = 10.0  # s, the length of every motion
PLOT_SAMPLES = 250
FPS = 40.0  # frames a second a tab's player shows at most (a broadcast view: BROADCAST_FPS)
# A shared or lecture view sends every frame to every page: at 100 pages, 40 frames a second would take
# the server's core.
BROADCAST_FPS = 20.0
CLOCK_EVERY = 0.1  # s between updates of the time slider while playing (the joint sliders: FOLLOW_EVERY)
CHART_EVERY = 0.25  # s between updates of the charts' cursor (each one resends the charts)
SINUSOID, RELEASE = N_("sinusoid per joint"), N_("release (Γ = 0)")  # the dropdown's, translated
CURSOR_AWAY = -1e3  # the cursor series' value off the cursor: far below its [0, 1] scale


class MotionPanel:
    """Motion controls, the player and the charts of one session."""

    def __init__(
        self,
        gui: viser.GuiApi,
        session: Session,
        on_frame: Callable[[ArmState], None] = lambda _: None,
        fps: float = FPS,
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        """``on_frame(state)`` is told each state the player puts in the session (the view shows it on
        the joint sliders): this panel owns the motion, not the other panels' controls."""
        self.tr = tr
        self.session, self._on_frame = session, on_frame
        self._lock = threading.Lock()
        self._motion: Motion | None = None
        self._plots: dict[str, tuple[np.ndarray, ...]] = {}
        self._sinusoid = tr._(SINUSOID)  # the dropdown's options as this page shows them
        self.gui_kind = gui.add_dropdown(
            tr._("Motion"), (self._sinusoid, tr._(RELEASE)), initial_value=self._sinusoid
        )
        self.gui_amplitude = [
            gui.add_slider(
                tr._("amplitude θ{j} [deg]", j=j + 1), min=0.0, max=120.0, step=1.0, initial_value=a
            )
            for j, a in enumerate((40.0, 60.0))
        ]
        self.gui_frequency = [
            gui.add_slider(tr._("frequency θ{j} [Hz]", j=j + 1), min=0.0, max=2.0, step=0.05, initial_value=f)
            for j, f in enumerate((0.3, 0.5))
        ]
        with gui.add_folder(tr._("Player")):
            self.gui_play = gui.add_button(tr._("Play from the current state"), icon=viser.Icon.PLAYER_PLAY)
            self.gui_pause = gui.add_button(tr._("Pause"), icon=viser.Icon.PLAYER_PAUSE, color="gray")
            self.gui_loop = gui.add_checkbox(tr._("Loop"), initial_value=True)
            self.gui_time = gui.add_slider(
                tr._("time [s]"), min=0.0, max=DURATION, step=0.01, initial_value=0.0
            )
            self.notice = Notice(
                gui,
                tr._(
                    "Press {play}: the sliders of the {tab} tab give the centre of the motion.",
                    play=tr._("Play from the current state"),
                    tab=tr._("Arm"),
                ),
            )
        self.window = TimeWindow(gui, tr=tr)  # the charts' zoom without a drag
        self.gui_plot = [
            self._chart(gui, tr._("Γ{j} and its parts [N·m]", j=j + 1), tr, self.window) for j in (0, 1)
        ]
        self.gui_energy = Chart(
            gui, (np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2)),
            (
                viser.uplot.Series(label="t [s]"),
                viser.uplot.Series(label="E", stroke="#1f77b4", width=1.5),
                viser.uplot.Series(label="U", stroke="#2ca02c", width=1.5),
                viser.uplot.Series(label="E+U", stroke=TOTAL_COLOR, width=2),
            ),
            title=tr._("energy [J] (release)"), scales={"x": viser.uplot.Scale(time=False, auto=True)},
            aspect=2.0, visible=False, tr=tr, window=self.window,
        )  # fmt: skip
        self.gui_kind.on_update(lambda _: self._show_knobs())
        self.gui_play.on_click(lambda _: self.play())
        self.gui_pause.on_click(lambda _: self.stop())
        self.gui_time.on_update(self._scrub)
        self.player = Player(
            self._show, lambda: DURATION, fps, "motion-player",
            every={"clock": CLOCK_EVERY, "joints": FOLLOW_EVERY, "charts": CHART_EVERY},
            loop=lambda: bool(self.gui_loop.value),
        )  # fmt: skip

    @staticmethod
    def _chart(gui: viser.GuiApi, title: str, tr: Translator, window: TimeWindow) -> Chart:
        series = [viser.uplot.Series(label="t [s]")]
        series += [
            viser.uplot.Series(label=label, stroke=PART_COLORS[p], width=1.5)
            for p, label in zip(PARTS, series_labels(tr), strict=True)
        ]
        series += [
            viser.uplot.Series(label="Γ", stroke=TOTAL_COLOR, width=2.5),
            viser.uplot.Series(label=tr._("now"), stroke="#666666", width=1.5, scale="cursor"),
        ]
        empty = tuple(np.zeros(2) for _ in series)
        scales = {
            "x": viser.uplot.Scale(time=False, auto=True),
            "cursor": viser.uplot.Scale(auto=False, range=(0.0, 1.0)),
        }
        return Chart(gui, empty, tuple(series), title=title, scales=scales, aspect=2.0, tr=tr, window=window)

    def _show_knobs(self) -> None:
        sinus = self.gui_kind.value == self._sinusoid
        for handle in (*self.gui_amplitude, *self.gui_frequency):
            handle.visible = sinus
        self.gui_energy.visible = not sinus

    def compute(self) -> None:
        """Compute the motion from the current state and the knobs (raises SimulationError)."""
        st = self.session.state
        sinus = self.gui_kind.value == self._sinusoid
        t = np.linspace(0.0, DURATION, 1001 if sinus else 10_001)
        if sinus:
            amplitude = np.deg2rad([h.value for h in self.gui_amplitude])
            motion = sinusoid(t, st.q, amplitude, [h.value for h in self.gui_frequency])
            energy = None
        else:
            sim = release(
                st.q, st.qd, st.params, DURATION, dt=t[1] - t[0], gravity=st.gravity, friction=st.friction
            )
            motion, energy = sim.motion, (sim.E, sim.U)
        idx = np.linspace(0, len(t) - 1, PLOT_SAMPLES).astype(int)
        parts = breakdown(motion.q[idx], motion.qd[idx], motion.qdd[idx], st.params, st.gravity, st.friction)
        total = sum(parts.values(), start=np.zeros_like(parts[PARTS[0]]))
        plots = {}
        for j in (0, 1):
            plots[f"torque{j}"] = (t[idx], *(parts[p][:, j] for p in PARTS), total[:, j])
        if energy is not None:
            E, U = energy[0][idx], energy[1][idx]
            self.gui_energy.data = (t[idx], E, U, E + U)
        with self._lock:
            self._motion, self._plots = motion, plots

    def play(self) -> None:
        try:
            self.compute()
        except Exception as exc:  # said in words (a library's own text to the log), the player stays usable
            self.notice.text = "⚠️ " + self.tr._(
                "the motion could not be computed: {why}", why=failure_words(self.tr, exc)
            )
            return
        if self.gui_kind.value == self._sinusoid:
            playing = self.tr._(
                "Playing the sinusoid; drag the time slider to scrub, move a joint slider to stop. The "
                "equations' values follow more slowly than the torque table, and catch up on Pause."
            )
        else:
            playing = self.tr._(
                "Playing the released arm (Γ = 0); drag the time slider to scrub, move a joint slider to "
                "stop. The equations' values follow more slowly than the torque table, and catch up on Pause."
            )
        self.notice.text = playing
        self.player.play(0.0)

    def pause(self) -> None:
        """Stop playing; returns once no frame is being shown, so nothing overwrites the caller's state."""
        self.player.pause()

    def stop(self) -> None:
        """The Pause button: pause, and let the sliders catch up with the instant shown."""
        self.pause()
        self._on_frame(self.session.state)
        self.gui_time.value = round(self.player.clock, 2)

    def close(self) -> None:
        self.player.close()

    def _scrub(self, event: viser.GuiEvent) -> None:
        if event.client is None:  # moved by the player itself
            return
        self.pause()
        self.player.clock = float(self.gui_time.value)
        self._show(self.player.clock, frozenset(self.player.every))

    def _show(self, clock: float, due: frozenset[str]) -> None:
        """The motion at ``clock``: the arm and the numbers, and the throttled parts that are ``due``."""
        with self._lock:
            motion, plots = self._motion, self._plots
        if motion is None:
            return
        q, qd, qdd = motion.at(clock)
        self.session.update(lambda s: replace(s, q=tuple(q), qd=tuple(qd), qdd=tuple(qdd)))
        if "joints" in due:
            self._on_frame(self.session.state)
        if "clock" in due:
            self.gui_time.value = round(clock, 2)
        if "charts" in due:
            for j, handle in enumerate(self.gui_plot):
                handle.data = with_cursor(plots[f"torque{j}"], clock)


def with_cursor(data: tuple[np.ndarray, ...], clock: float) -> tuple[np.ndarray, ...]:
    """The chart's series with a vertical line at ``clock``.

    uPlot's aligned data cannot hold a vertical segment, and NaN (a gap elsewhere) breaks its autoscale.
    So: two extra samples at ``clock`` (the other series interpolated there), and a cursor series on a
    scale of its own, fixed to [0, 1], that goes 0 -> 1 at ``clock`` and sits far below the plot
    elsewhere: what shows is a vertical line.
    """
    t, *ys = data
    i = int(np.searchsorted(t, clock))
    t2 = np.insert(t, i, [clock, clock])
    out = [t2]
    for y in ys:
        out.append(np.insert(y, i, [np.interp(clock, t, y)] * 2))
    cursor = np.full(len(t2), CURSOR_AWAY)
    cursor[i], cursor[i + 1] = 0.0, 1.0
    out.append(cursor)
    return tuple(out)
