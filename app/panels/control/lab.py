"""The Control tab: the arm follows a reference under a controller that uses (or not) the IDM.

The knobs make a ``dynamics.lab.control.LabSettings``, every value checked here on the server against
the options and bounds the page shows. Run simulates in a thread of this session (the loop is compiled:
milliseconds); the run is then played in the 3D scene -- the arm follows the simulated motion, a
translucent ghost shows the reference -- and charted (tracking error, the torque's four parts per
joint), and its figures join a table that keeps the last runs side by side. A bad knob, or an estimate
no arm could have, is explained and the previous result kept. The identification lab hands its estimate
over with ``use_estimate``; a lesson sets the knobs up with ``apply_setup``.
"""

from __future__ import annotations

import logging
import re
import threading
from collections.abc import Callable
from dataclasses import replace

import numpy as np
import viser
import viser.uplot

import lessons
from dynamics import Params
from dynamics.control import CONTROLLERS, Controller, Gains, Hardware, LinearArm, Run, Sinusoid
from dynamics.identification import LabResult
from dynamics.lab.control import (
    BASE_NAMES,
    LabSettings,
    arm_of,
    check_physical,
    estimate_model,
    lab_arm,
    lab_reference,
    run_lab,
)
from dynamics.model.four_solids import FourSolidArm
from dynamics.model.text import Text
from dynamics.simulation import SimulationError
from lessons.i18n import ENGLISH, N_, Translator

from ...inputs import parse_number
from ...player import Player
from ...readout import PARTS
from ...safe_text import Notice, text_html
from ...session import Session
from ...state import ArmState
from ...theme import PART_COLORS, TOTAL_COLOR
from ..arm.joints import FOLLOW_EVERY
from ..arm.motion import with_cursor
from ..arm.words import failure_words
from ..charts import Chart, TimeWindow
from ..readouts.parts import series_labels
from .ghost import Ghost

log = logging.getLogger(__name__)

# The dropdowns' options by key, in English (each page shows them in its language: ``ControlPanel._options``).
REFERENCE_LABELS = {
    "fourier": N_("the lab's optimised Fourier trajectory"),
    "sinusoid": N_("a sinusoid per joint"),
}
MODEL_LABELS = {
    "true": N_("the true model"),
    "perturbed": N_("a perturbed model"),
    "identified": N_("the identified model (from the identification lab)"),
}
PERTURB_LABELS = {"all": N_("every base parameter (±, signs from the seed)"), **{n: n for n in BASE_NAMES}}
RATES = ("250", "500", "1000", "2000", "5000")
HISTORY = 8  # runs kept in the comparison table
# Names of buttons and tabs the messages quote, looked up in the catalogues of the panels that show them
# (the identification lab's button; the server's tab), so a message names them as the page does.
USE_ESTIMATE = "Use this estimate in the control lab"
TAB = "Control"
PLOT_POINTS = 500
FPS = 30.0
CHART_EVERY = 0.1  # s between updates of the charts' cursor while a run plays (each one resends them)
SINE_CENTRE_DEG = (0.0, 30.0)
_X = {"x": viser.uplot.Scale(time=False, auto=True)}


def _choice(label: str, value: object, options: dict[str, str]) -> str:
    """The key of the option shown as ``value``; a value the page does not offer is refused."""
    for key, shown in options.items():
        if value == shown:
            return key
    raise ValueError(Text("{label}: {value!r} is not one of the options", label=label, value=str(value)[:40]))


def _within(label: str, value: object, low: float, high: float, unit: str) -> float:
    """A slider's value, checked against the bounds the slider shows."""
    if not isinstance(value, int | float) or isinstance(value, bool) or not low <= value <= high:
        raise ValueError(
            Text(
                "{label} must be between {low:g} and {high:g} {unit}",
                label=label,
                low=low,
                high=high,
                unit=unit,
            )
        )
    return float(value)


def _pair(label: str, text: str, unit: str) -> tuple[float, float]:
    """Two numbers typed in one box ("3, 1" or "3 1")."""
    parts = [p for p in re.split(r"[,;\s]+", text.strip()) if p]
    if len(parts) != 2:
        raise ValueError(
            Text(
                "{label}: type two numbers, joint 1 then joint 2 (e.g. 3, 1), or 'none' ({unit})",
                label=label,
                unit=unit,
            )
        )
    return parse_number(label, parts[0], unit), parse_number(label, parts[1], unit)


def _thin(*arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    step = max(1, len(arrays[0]) // PLOT_POINTS)
    return tuple(np.ascontiguousarray(a[::step], dtype=np.float64) for a in arrays)


def _series(*labels_colors: tuple[str, str]) -> tuple[viser.uplot.Series, ...]:
    return (
        viser.uplot.Series(label="t [s]"),
        *(viser.uplot.Series(label=label, stroke=color, width=1.5) for label, color in labels_colors),
    )


def _fmt(x: np.ndarray, spec: str = ".3g") -> str:
    return ", ".join(f"{v:{spec}}" for v in x)


def history_html(rows: list[dict], tr: Translator = ENGLISH) -> str:
    """The comparison table of the last runs (newest first); every cell is escaped."""
    head = tr._(
        "<tr><th>#</th><th align=left>controller</th><th align=left>model</th><th>RMS e [rad]</th>"
        "<th>max |e| [rad]</th><th>RMS Γ [N·m]</th><th>saturated [s]</th></tr>"
    )
    body = []
    for r in rows:
        cells = [
            f'<td data-run="{r["number"]}">{r["number"]}</td>',
            f"<td>{text_html(tr.text(r['controller']))}</td>",
            f'<td data-model="{text_html(r["model"])}">{text_html(tr.text(r["model"]))}</td>',
            *(
                f'<td data-{key.replace("_", "-")}="{_fmt(r[key], ".6g")}">{_fmt(r[key], fmt)}</td>'
                for key, fmt in (("rms_error", ".2e"), ("max_error", ".2e"), ("rms_torque", ".3f"))
            ),  # numbers only: nothing to escape
            f"<td>{_fmt(r['saturated_s'], '.2f')}</td>",
        ]
        body.append("<tr>" + "".join(cells) + "</tr>")
    return (
        '<table data-control-history style="font-size:0.8em;border-collapse:collapse;width:100%">'
        + head
        + "".join(body)
        + "</table><div style='font-size:0.8em;color:#666'>"
        + tr._("joint 1, joint 2 in each cell")
        + "</div>"
    )


def warm() -> None:
    """Design the lab's reference and load the compiled loop (seconds, once per server), off the serving
    path: the first student's Run then takes milliseconds."""
    from dynamics.control import simulate

    try:
        lab_reference()
        simulate(Sinusoid(), Params(), duration=0.01)
    except Exception:  # a warm-up must never stop the server; the first run will say what is wrong
        log.exception("control lab warm-up failed")


class ControlPanel:
    """The control lab's knobs, runner, player and results for one session."""

    def __init__(
        self,
        gui: viser.GuiApi,
        scene: viser.SceneApi,
        session: Session,
        on_play: Callable[[], None] = lambda: None,
        show_state: Callable[[ArmState], None] = lambda _: None,
        *,
        reduced_motion: Callable[[], bool] = lambda: False,
        tr: Translator = ENGLISH,
    ) -> None:
        """``reduced_motion()``: whether the page prefers reduced motion (``app.panels.arm.camera``): a
        run is then shown still, at its start, and played only when asked ("Play the run again")."""
        self.tr = tr
        self._reduced_motion = reduced_motion
        self.gui, self.session, self._on_play = gui, session, on_play
        self._show_state = show_state  # the joint sliders follow the played motion
        self._lock = threading.Lock()  # one run at a time per session
        self._estimate: tuple[LinearArm, Params | FourSolidArm, str] | None = None
        self.result: Run | None = None
        self.history: list[dict] = []
        self._count = 0
        # Each dropdown's options as this page shows them, by key (the knobs are read back by key).
        self._references = {k: tr._(v) for k, v in REFERENCE_LABELS.items()}
        self._controllers = {k: tr._(v) for k, v in CONTROLLERS.items()}
        self._models = {k: tr._(v) for k, v in MODEL_LABELS.items()}
        self._perturbs = {k: tr._(v) for k, v in PERTURB_LABELS.items()}
        gui.add_markdown(
            tr._(
                "Close the loop: the arm follows a reference under a controller that uses the model, or not. "
                "Run, then compare the rows of the table below."
            )
        )
        with gui.add_folder(tr._("Reference")):
            self.gui_reference = gui.add_dropdown(
                tr._("reference"), tuple(self._references.values()), initial_value=self._references["fourier"]
            )
            self.gui_amplitude = [
                gui.add_slider(
                    tr._("sine θ{j} amplitude [deg]", j=j + 1),
                    min=0.0,
                    max=90.0,
                    step=5.0,
                    initial_value=45.0,
                )
                for j in (0, 1)
            ]
            self.gui_frequency = [
                gui.add_slider(
                    tr._("sine θ{j} frequency [Hz]", j=j + 1), min=0.05, max=2.0, step=0.05, initial_value=f
                )
                for j, f in enumerate((0.5, 0.7))
            ]
            self.gui_duration = gui.add_slider(
                tr._("duration [s]"), min=1.0, max=30.0, step=1.0, initial_value=10.0
            )
        with gui.add_folder(tr._("Controller")):
            self.gui_controller = gui.add_dropdown(
                tr._("controller"), tuple(self._controllers.values()),
                initial_value=self._controllers["computed_torque"],
            )  # fmt: skip
            self.gui_omega = gui.add_text(
                "ω [rad/s]", initial_value="100", hint=tr._("natural frequency of the error")
            )
            self.gui_zeta = gui.add_text(
                "ζ", initial_value="1", hint=tr._("damping ratio; 1: critical damping")
            )
            self.gui_own_gains = gui.add_checkbox(tr._("set Kp, Kv myself"), initial_value=False)
            self.gui_kp = gui.add_text(
                "Kp1, Kp2", initial_value="10000, 10000", visible=False,
                hint=tr._("1/s² for computed torque (they set v); N·m/rad for the PD laws"),
            )  # fmt: skip
            self.gui_kv = gui.add_text(
                "Kv1, Kv2", initial_value="200, 200", visible=False,
                hint=tr._("1/s for computed torque; N·m·s/rad for the PD laws"),
            )  # fmt: skip
            self.gui_friction = gui.add_checkbox(tr._("friction compensation"), initial_value=True)
            self.gui_zoh = gui.add_checkbox(
                tr._("ask for the mean θ̈r over each period"), initial_value=True,
                hint=tr._("off: θ̈r at the update instant, which lags the held torque by half a period"),
            )  # fmt: skip
        with gui.add_folder(tr._("The model the controller believes")):
            self.gui_model = gui.add_dropdown(
                tr._("model"), tuple(self._models.values()), initial_value=self._models["true"]
            )
            self.gui_percent = gui.add_text(tr._("perturbation [%]"), initial_value="20")
            self.gui_parameter = gui.add_dropdown(
                tr._("perturb"), tuple(self._perturbs.values()), initial_value=self._perturbs["all"]
            )
            self.gui_perturb_seed = gui.add_text(tr._("perturbation seed"), initial_value="0")
            self.gui_robot = gui.add_text(
                tr._("arm: the lab's robot seed"), initial_value="0",
                hint=tr._("the identification lab's hidden robot for this seed, or 'defaults'"),
            )  # fmt: skip
            self.estimate_notice = Notice(
                gui,
                tr._(
                    "No estimate yet: run the identification lab, then press '{button}'.",
                    button=tr._(USE_ESTIMATE),
                ),
            )  # names what the lab's knobs held: plain text
        with gui.add_folder(tr._("Hardware"), expand_by_default=False):
            self.gui_rate = gui.add_dropdown(tr._("control rate [Hz]"), RATES, initial_value="1000")
            self.gui_delay = gui.add_checkbox(tr._("torque applied one period late"), initial_value=False)
            self.gui_counts = gui.add_text(
                tr._("encoder [counts/motor rev]"),
                initial_value="0",
                hint=tr._("0: the exact angles and speeds"),
            )
            self.gui_saturation = gui.add_text(
                tr._("torque limits Γ1, Γ2 [N·m]"),
                initial_value="none",
                hint=tr._("e.g. 3, 1; none: no limit"),
            )
        self.gui_run = gui.add_button(tr._("Run"), icon=viser.Icon.PLAYER_PLAY)
        self.message = Notice(gui)  # may quote what was typed: plain text
        with gui.add_folder(tr._("Result")):
            self.gui_summary = gui.add_markdown("")
            self.gui_replay = gui.add_button(
                tr._("Play the run again"), icon=viser.Icon.REPEAT, disabled=True
            )
            self.window = TimeWindow(gui, tr=tr)  # the run's charts' zoom without a drag
            self.gui_error = Chart(
                gui, (np.zeros(2),) * 4,
                (*_series(("e1", "#1f77b4"), ("e2", "#ff7f0e")),
                 viser.uplot.Series(label=tr._("now"), stroke="#666666", width=1.5, scale="cursor")),
                title=tr._("tracking error e = θr − θ [mrad]"), aspect=2.2,
                scales={**_X, "cursor": viser.uplot.Scale(auto=False, range=(0.0, 1.0))}, tr=tr,
                window=self.window,
            )  # fmt: skip
            self.gui_torque = [self._torque_chart(gui, j, tr, self.window) for j in (0, 1)]
        with gui.add_folder(tr._("The last runs, side by side")):
            self.gui_history = gui.add_html(history_html([], tr))
            self.gui_clear = gui.add_button(tr._("Clear the table"), color="gray")
        self.ghost = Ghost(scene)
        self._plots: dict[str, tuple[np.ndarray, ...]] = {}
        self.gui_own_gains.on_update(lambda _: self._show_gain_boxes())
        self.gui_run.on_click(lambda _: self.start())
        self.gui_replay.on_click(lambda _: self.play())
        self.gui_clear.on_click(lambda _: self._clear())
        self.player = Player(
            self._show_frame, self._duration, FPS, "control-player",
            every={"charts": CHART_EVERY, "joints": FOLLOW_EVERY},
        )  # fmt: skip

    @staticmethod
    def _torque_chart(gui: viser.GuiApi, j: int, tr: Translator, window: TimeWindow) -> Chart:
        series = [viser.uplot.Series(label="t [s]")]
        series += [
            viser.uplot.Series(label=label, stroke=PART_COLORS[p], width=1.5)
            for p, label in zip(PARTS, series_labels(tr), strict=True)
        ]
        series += [
            viser.uplot.Series(label="Γ", stroke=TOTAL_COLOR, width=2.5),
            viser.uplot.Series(label=tr._("now"), stroke="#666666", width=1.5, scale="cursor"),
        ]
        scales = {**_X, "cursor": viser.uplot.Scale(auto=False, range=(0.0, 1.0))}
        return Chart(
            gui, tuple(np.zeros(2) for _ in series), tuple(series),
            title=tr._("Γ{j} applied and its parts [N·m]", j=j + 1), scales=scales, aspect=2.2, tr=tr,
            window=window,
        )  # fmt: skip

    def _show_gain_boxes(self) -> None:
        own = bool(self.gui_own_gains.value)
        self.gui_kp.visible = self.gui_kv.visible = own
        self.gui_omega.visible = self.gui_zeta.visible = not own

    # -- knobs -> settings -----------------------------------------------------------------------------

    def settings(self) -> tuple[LabSettings, Params | FourSolidArm, LinearArm | None]:
        """The run the knobs describe: settings, arm and estimate (ValueError, in words, for a bad knob)."""
        tr = self.tr
        reference = _choice(tr._("reference"), self.gui_reference.value, self._references)
        kind = _choice(tr._("controller"), self.gui_controller.value, self._controllers)
        model = _choice(tr._("model"), self.gui_model.value, self._models)
        parameter = _choice(tr._("perturb"), self.gui_parameter.value, self._perturbs)
        rate = float(_choice(tr._("control rate"), self.gui_rate.value, {r: r for r in RATES}))
        gains = None
        if self.gui_own_gains.value:
            gains = Gains(_pair("Kp1, Kp2", self.gui_kp.value, ""), _pair("Kv1, Kv2", self.gui_kv.value, ""))
        controller = Controller(
            kind,
            omega=parse_number("ω", self.gui_omega.value, "rad/s"),
            zeta=parse_number("ζ", self.gui_zeta.value, ""),
            gains=gains,
            friction_compensation=bool(self.gui_friction.value),
            zoh_feedforward=bool(self.gui_zoh.value),
        )
        counts = int(parse_number(tr._("encoder"), self.gui_counts.value, tr._("counts"), 0, 1e9))
        sat_text = self.gui_saturation.value.strip().lower()
        # "none" in any of the page's languages (the hint says the page's word)
        saturation = (
            None
            if sat_text in ("", "none", tr._("none").lower())
            else _pair(tr._("torque limits"), sat_text, "N·m")
        )
        hardware = Hardware(
            rate=rate, delay=bool(self.gui_delay.value), counts=counts or None, saturation=saturation
        )
        a1, a2 = (np.deg2rad(_within(h.label, h.value, 0.0, 90.0, "deg")) for h in self.gui_amplitude)
        f1, f2 = (_within(h.label, h.value, 0.05, 2.0, "Hz") for h in self.gui_frequency)
        c1, c2 = np.deg2rad(SINE_CENTRE_DEG)
        sinusoid = Sinusoid((float(c1), float(c2)), (float(a1), float(a2)), (f1, f2))
        settings = LabSettings(
            controller=controller,
            model=model,
            percent=parse_number(tr._("perturbation"), self.gui_percent.value, "%"),
            parameter=parameter,
            perturbation_seed=int(
                parse_number(tr._("perturbation seed"), self.gui_perturb_seed.value, "", 0, 2**31 - 1)
            ),
            reference=reference,
            sinusoid=sinusoid,
            duration=_within(tr._("duration"), self.gui_duration.value, 1.0, 30.0, "s"),
            hardware=hardware,
        )
        estimate = None
        if model == "identified":
            if self._estimate is None:
                raise ValueError(
                    Text(
                        "no estimate yet: run the identification lab, then press '{button}'",
                        button=Text(USE_ESTIMATE),
                    )
                )
            estimate, arm, _ = self._estimate
        else:
            robot = self.gui_robot.value.strip().lower()
            seed = (
                None
                if robot in ("defaults", tr._("defaults").lower())
                else int(parse_number(tr._("robot seed"), robot, "", 0, 2**31 - 1))
            )
            arm = Params() if seed is None else lab_arm(seed)
        return settings, arm, estimate

    # -- the estimate and the lessons ------------------------------------------------------------------

    def use_estimate(self, result: LabResult) -> str:
        """Take the identification lab's estimate (a ``LabResult``) as the identified model; the message
        to show where the button was pressed."""
        try:
            model = estimate_model(result)
            check_physical(model)
        except (TypeError, ValueError) as exc:
            words = failure_words(self.tr, exc)
            self.estimate_notice.text = f"⚠️ {words}"
            return "⚠️ " + self.tr._("Not carried over: {why}", why=words)
        config = result.config
        robot = (
            "defaults"
            if config.true_robot == "defaults"
            else str(config.seed if config.robot_seed is None else config.robot_seed)
        )
        arm = arm_of(result)
        self._estimate = (model, arm, robot)
        self.gui_robot.value = robot
        self.gui_model.value = self._models["identified"]
        rows = ", ".join(f"{n} = {v:.4g}" for n, v in zip(model.names, model.K, strict=True))
        tr = self.tr
        if isinstance(arm, FourSolidArm):
            carried = tr._(
                "Estimate carried over: {label}, {model} model, the arm of robot {robot} (its four solids, "
                "the appendix's model).",
                label=tr.text(model.label), model=config.model, robot=robot,
            )  # fmt: skip
        else:
            carried = tr._(
                "Estimate carried over: {label}, {model} model, the arm of robot {robot}.",
                label=tr.text(model.label), model=config.model, robot=robot,
            )  # fmt: skip
        self.estimate_notice.text = f"{carried}\n{rows}"
        return tr._("Carried over: open the {tab} tab and press {run}.", tab=tr._(TAB), run=tr._("Run"))

    def apply_setup(self, setup: lessons.ControlSetup) -> None:
        """Set the knobs as a lesson's ``lessons.ControlSetup`` says, and run."""
        s = setup  # checked by the lessons package as it read the lesson
        self.gui_controller.value = self._controllers[s.controller]
        self.gui_model.value = self._models[s.model]
        self.gui_reference.value = self._references[s.reference]
        self.gui_parameter.value = self._perturbs[s.parameter]
        self.gui_percent.value = f"{s.percent:g}"
        self.gui_own_gains.value = False
        self.gui_omega.value = f"{s.omega:g}"
        self.gui_zeta.value = f"{s.zeta:g}"
        self.gui_friction.value = s.friction_compensation
        self.gui_zoh.value = s.zoh_feedforward
        self.gui_delay.value = s.delay
        sat = s.saturation
        self.gui_saturation.value = self.tr._("none") if sat is None else f"{sat[0]:g}, {sat[1]:g}"
        self._show_gain_boxes()
        self.start()

    # -- running ---------------------------------------------------------------------------------------

    @property
    def busy(self) -> bool:
        """A run of this panel is under way."""
        return self._lock.locked()

    def start(self) -> None:
        """Run with the knobs' settings in a thread of this session (bad knobs: a message, nothing runs)."""
        try:
            job = self.settings()
        except ValueError as exc:
            self.message.text = f"⚠️ {failure_words(self.tr, exc)}"
            return
        if not self._lock.acquire(blocking=False):
            self.message.text = self.tr._("Already running: wait for it to finish.")
            return
        self.gui_run.disabled = True
        self.message.text = self.tr._("Running…")
        threading.Thread(target=self._work, args=job, daemon=True, name="control-lab").start()

    def _work(self, settings: LabSettings, arm: Params | FourSolidArm, estimate: LinearArm | None) -> None:
        try:
            if settings.reference == "fourier":
                self.message.text = self.tr._("Designing the reference (once, a few seconds)…")
            run = run_lab(settings, estimate, arm)
            played = self._show(run)
            done = self.tr._(
                "Done: {n} control periods simulated in {ms:.1f} ms. Change a knob and run again: the table "
                "keeps the last runs.",
                n=len(run.t), ms=run.seconds * 1e3,
            )  # fmt: skip
            if not played:
                done += "\n" + self.tr._(
                    "Your page prefers reduced motion: press '{button}' to watch the arm move.",
                    button=self.tr._("Play the run again"),
                )
            self.message.text = done
        except (SimulationError, ValueError) as exc:  # the previous result stays on the page
            self.message.text = f"⚠️ {failure_words(self.tr, exc)}"
        except Exception:
            log.exception("control lab run failed")
            self.message.text = "⚠️ " + self.tr._("The run failed unexpectedly; the previous result is kept.")
        finally:
            self.gui_run.disabled = False
            self._lock.release()

    # -- showing ---------------------------------------------------------------------------------------

    def _show(self, run: Run) -> bool:
        """Show ``run``'s figures and play it (False: shown still, the page prefers reduced motion)."""
        self.pause()
        c, g = run.controller, run.gains
        tr = self.tr
        self.gui_summary.content = tr._(
            "**{law}**, believing **{model}**: RMS error {rms} rad, max {most} rad; RMS Γ {torque} N·m; at "
            "the limits {saturated} s. Gains Kp = {Kp}, Kv = {Kv}; simulated in {ms:.1f} ms.",
            law=text_html(tr.text(c.describe())), model=text_html(tr.text(run.label)),
            rms=_fmt(run.rms_error),
            most=_fmt(run.max_error), torque=_fmt(run.rms_torque), saturated=_fmt(run.saturated_s, ".2f"),
            Kp=_fmt(np.array(g.Kp), ".4g"), Kv=_fmt(np.array(g.Kv), ".4g"), ms=run.seconds * 1e3,
        )  # fmt: skip
        parts = run.parts
        plots = {"error": _thin(run.t, 1e3 * run.error[:, 0], 1e3 * run.error[:, 1])}
        for j in (0, 1):
            plots[f"torque{j}"] = _thin(run.t, *(parts[p][:, j] for p in PARTS), run.Gamma[:, j])
        self._count += 1
        summary = run.summary()
        row = {"number": self._count, "controller": Text(c.title), "model": run.label}
        row |= {k: np.array(summary[k]) for k in ("rms_error", "max_error", "rms_torque", "saturated_s")}
        self.history = [row, *self.history][:HISTORY]
        self.gui_history.content = history_html(self.history, self.tr)
        with self.player.lock:
            self.result, self._plots = run, plots
        self.gui_replay.disabled = False
        self._draw_charts(0.0)
        if self._reduced_motion():  # no motion the student did not ask for: the run's first instant, still
            self._on_play()
            self._show_frame(0.0, frozenset(self.player.every))
            return False
        self.play()
        return True

    def _draw_charts(self, clock: float) -> None:
        plots = self._plots
        if not plots:
            return
        self.gui_error.data = with_cursor(plots["error"], clock)
        for j, handle in enumerate(self.gui_torque):
            handle.data = with_cursor(plots[f"torque{j}"], clock)

    def _clear(self) -> None:
        self.history = []
        self.gui_history.content = history_html([], self.tr)

    # -- the player ------------------------------------------------------------------------------------

    def play(self) -> None:
        """Play the last run in the 3D scene from its start (the motion player pauses)."""
        if self.result is None:
            return
        self._on_play()
        self.player.play(0.0)

    def pause(self) -> None:
        """Stop playing; returns once no frame is being shown."""
        self.player.pause()

    def stop(self) -> None:
        """Stop playing and hide the ghost: someone else takes the arm (a slider, a preset, a lesson)."""
        self.pause()
        self.ghost.hide()

    def close(self) -> None:
        self.player.close()

    def _duration(self) -> float:
        run = self.result
        return float(run.t[-1]) if run is not None else 0.0

    def _show_frame(self, clock: float, due: frozenset[str]) -> None:
        run = self.result
        if run is None:
            return
        i = min(round(clock * run.hardware.rate), len(run.t) - 1)
        q, qd, qdd = (tuple(float(v) for v in a[i]) for a in (run.q, run.qd, run.qdd))
        self.session.update(lambda s: replace(s, q=q, qd=qd, qdd=qdd, gravity=True, friction=True))
        if "joints" in due:
            self._show_state(self.session.state)
        self.ghost.show((float(run.q_ref[i, 0]), float(run.q_ref[i, 1])))
        if "charts" in due:
            self._draw_charts(float(run.t[i]))
