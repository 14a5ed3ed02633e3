"""The identification lab: design a trajectory, generate data on a hidden robot, estimate, judge.

Every step is ``dynamics.identification``'s; this panel gathers the knobs into a ``LabConfig`` and
hands the work (seconds of CPU: the optimiser, the pipeline, a Monte Carlo) to the server's job runner
(``app.serving.jobs``), which runs it in a worker process (``lab_work``), queues it behind other students' and
reports progress. The panel shows the place in line, the progress bar and the results: the trajectory and
its condition number, true vs estimated q̇/q̈, the table of estimates, the base parameters, the
validation and the downloads. A bad knob is explained and nothing runs; a failed job says why and leaves
the panel usable.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable
from typing import Any, Literal

import numpy as np
import viser
import viser.uplot

from dynamics import MODELS, STANDARD_NAMES
from dynamics.identification import (
    FilterConfig,
    JointLimits,
    LabConfig,
    LabResult,
    MeasurementConfig,
    OptimiserConfig,
    Parallel,
    as_json,
    csv_text,
    data_from,
)
from dynamics.identification.energy import INTERVAL
from dynamics.identification.essential import Essential, essential_of
from dynamics.identification.measurement import Source
from dynamics.identification.messages import message_of
from dynamics.identification.optimisation import Criterion
from dynamics.identification.pipeline import Estimator
from dynamics.identification.truth import TrueModel
from dynamics.identification.validation import Validation
from dynamics.model.choices import one_of
from lessons.i18n import ENGLISH, N_, Translator

from ...inputs import parse_number
from ...safe_text import Notice, text_html
from ...serving.jobs import Job, JobRefused, Owner
from ...theme import (
    ESTIMATE_COLOR,
    JOINT_COLORS,
    MEASURED_COLOR,
    PREDICTED_COLOR,
    TRUE_COLOR,
    WARNING_COLOR,
)
from ..charts import Chart, TimeWindow
from ..failures import failure_message
from .closed_loop import ClosedLoopSection
from .lab_work import FourierTrajectory, LabJob, LabOutcome, TrajectoryView, design_key, lab_job, thin
from .monte_carlo import MonteCarloSection
from .options import Options
from .recording import RecordingSection, Settings

log = logging.getLogger(__name__)
TrueRobot = Literal["perturbed", "defaults"]

# Each dropdown's values and the English words shown for them (translated on each page: .options).
TRAJECTORY_LABELS = {
    "optimised": N_("optimised Fourier series"),
    "random": N_("random Fourier series"),
    "single_sine": N_("poor: a single sine"),
    "one_joint_still": N_("poor: one joint still"),
    "one_sign_speeds": N_("poor: speeds of one sign"),
}
# The physics of the data: the note's model, or the four solids of the appendix (its lesson is the last).
TRUE_MODEL_LABELS: dict[TrueModel, str] = {
    "note": N_("the note's model"),
    "appendix": N_("the four solids (appendix)"),
}
PARALLEL_LABELS: dict[Parallel, str] = {
    "both": N_("Γ and W alike"),
    "torque": N_("Γ only (wrong)"),
    "none": N_("none"),
}
TRUTH_LABELS: dict[TrueRobot, str] = {
    "perturbed": N_("hidden ±20 % perturbation"),
    "defaults": N_("the defaults"),
}
SOURCE_LABELS: dict[Source, str] = {"idm": N_("the IDM (open loop)"), "closed_loop": N_("a PD tracking loop")}
# The models by the note's words for them (dynamics.model.linear_models' titles; a test holds them equal).
MODEL_LABELS = {
    "horizontal": N_("horizontal plane, no friction"),
    "horizontal_friction": N_("horizontal plane with friction"),
    "vertical_friction": N_("vertical plane with friction"),
    "standard": N_("vertical plane with friction, standard parameters (no regrouping)"),
}
# The estimators and criteria go by their usual short names; the words among them are translated.
ESTIMATOR_LABELS: dict[Estimator, str] = {
    "wls": "wls",
    "ols": "ols",
    "energy": N_("energy"),
    "iv": "iv",
    "didim": "didim",
}
CRITERION_LABELS: dict[Criterion, str] = {"precision": N_("precision"), "cond": "cond", "logdet": "logdet"}
SAMPLING_RATES = ("250", "500", "1000", "2000")  # Hz
_X = {"x": viser.uplot.Scale(time=False, auto=True)}


def _series(*labels_colors: tuple[str, str]) -> tuple[viser.uplot.Series, ...]:
    return (
        viser.uplot.Series(label="t [s]"),
        *(viser.uplot.Series(label=label, stroke=color, width=1.5) for label, color in labels_colors),
    )


def results_html(r: LabResult, tr: Translator = ENGLISH) -> str:
    """The table of estimates: true, estimate, error, σ%; an error beyond 3σ is shown in red."""
    e = r.estimate
    energy = e.method == "energy"  # then the IDM route on the same data is shown beside it
    idm_err = 100 * (r.ols.K - r.true_K) / abs(r.true_K)
    rows = []
    for i, (name, true, est, err, spct, beyond) in enumerate(
        zip(r.names, r.true_K, e.K, r.error_pct, e.sigma_pct, r.beyond_3sigma, strict=True)
    ):
        style = f' style="color:{WARNING_COLOR}"' if beyond else ""
        extra = f'<td data-idm-error="{name}">{idm_err[i]:+.3f}</td>' if energy else ""
        rows.append(
            f'<tr{style}><td>{name}</td><td>{true:.5g}</td><td data-estimate="{name}">{est:.5g}</td>'
            f"<td>{err:+.3f}</td><td>{spct:.3f}</td>{extra}</tr>"
        )
    idm_head = tr._("IDM (OLS) error %")
    extra_head = f"<th>{text_html(idm_head)}</th>" if energy else ""
    v = r.validation
    ratio = ", ".join("–" if x is None else f"{x:.3f}" for x in v.ratio)
    problems = "".join(f"<li>{text_html(tr.text(p))}</li>" for p in r.consistency.problems)
    if r.consistency.physical:
        verdict = text_html(tr._("estimate physically consistent."))
    else:
        verdict = (
            tr._("estimate <b style='color:{color}'>not physically possible</b>:", color=WARNING_COLOR)
            + f"<ul>{problems}</ul>"
        )
    constrained = ""
    if r.constrained_validation is not None:
        cv = r.constrained_validation
        ok = r.constrained_consistency is not None and r.constrained_consistency.physical
        rms = {"rms1": cv.rms[0], "rms2": cv.rms[1]}
        fit = (
            tr._("constrained fit: validation RMS {rms1:.4f}, {rms2:.4f} N·m (physically consistent)", **rms)
            if ok
            else tr._(
                "constrained fit: validation RMS {rms1:.4f}, {rms2:.4f} N·m (still inconsistent)", **rms
            )
        )
        constrained = "<br>" + text_html(fit)
    head = "".join(
        f"<th>{text_html(tr._(h))}</th>" for h in (N_("true"), N_("estimate"), N_("error %"), N_("σ %"))
    )
    fit = tr._(
        "{method}: rank {rank}, normalised cond {cond:.3g}, residual RMS {rms1:.4f}, {rms2:.4f} N·m",
        method=e.method.upper(), rank=e.rank, cond=e.cond, rms1=e.residual_rms[0], rms2=e.residual_rms[1],
    )  # fmt: skip
    validation = tr._(
        "validation RMS {rms1:.4f}, {rms2:.4f} N·m; noise floor {floor1:.4f}, {floor2:.4f} N·m (ratio "
        "{ratio})",
        rms1=v.rms[0], rms2=v.rms[1], floor1=v.noise_floor[0], floor2=v.noise_floor[1], ratio=ratio,
    )  # fmt: skip
    source = tr._("data from {source}.", source=tr.text(data_from(r.config)))
    red = tr._("Red rows: error beyond 3σ (σ% does not tell the truth there).")
    return (
        f'<div style="font-size:0.85em" data-true-model="{r.config.true_model}">'
        f"{text_html(source)}</div>"
        '<table style="font-size:0.85em;border-collapse:collapse;width:100%">'
        f"<tr><th align=left>K</th>{head}{extra_head}</tr>" + "".join(rows) + "</table>"
        f'<div style="font-size:0.85em">{text_html(fit)}<br>{text_html(validation)}{constrained}<br>'
        f"{verdict} {text_html(red)}</div>"
    )


def essential_html(e: Essential, reduced: Validation, full: Validation, tr: Translator = ENGLISH) -> str:
    """The essential parameters and the reduced model's validation beside the full one's."""
    rms = tr._(
        "validation RMS, full model {full1:.4f}, {full2:.4f} N·m; reduced ({n} parameters) {reduced1:.4f}, "
        "{reduced2:.4f} N·m",
        full1=full.rms[0], full2=full.rms[1], n=len(e.kept), reduced1=reduced.rms[0], reduced2=reduced.rms[1],
    )  # fmt: skip
    # The summary is escaped before it fills the translated sentence (whose markup is the catalogue's).
    said = tr._(
        "<b>Essential parameters</b> (Pham &amp; Gautier): {summary}.",
        summary=text_html(tr.text(e.summary())),
    )
    return f'<div style="font-size:0.85em" data-essential="{len(e.kept)}">{said}<br>{text_html(rms)}</div>'


def trajectory_markdown(view: TrajectoryView, tr: Translator = ENGLISH) -> str:
    """The trajectory's excitation, the limits it reaches and those it breaks, in the page's language."""
    head, *reasons = view.excitation
    lines = [tr.text(head), *(f"- {tr.text(reason)}" for reason in reasons)]
    if view.binding:
        reached = tr._("Limits reached: {limits}.", limits="; ".join(tr.text(b) for b in view.binding))
    else:
        reached = tr._("Limits reached: none.")
    lines += ["", reached]
    lines += [f"- ⚠️ {tr.text(v)}" for v in view.broken]
    return "\n".join(lines)


class IdentificationPanel:
    """The lab's knobs, runner and results for one session (a tab, or everyone with --shared)."""

    def __init__(
        self,
        gui: viser.GuiApi,
        jobs: Owner,
        use_estimate: Callable[[LabResult], str] | None = None,
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.tr = tr
        _ = tr._
        self.gui, self.jobs = gui, jobs
        self._job: Job | None = None
        self._use_estimate = use_estimate  # hands the estimate to the control lab; returns a message
        self._designed: tuple[LabConfig, FourierTrajectory] | None = None
        self.trajectory: FourierTrajectory | None = None  # the last one shown (and measured)
        self.result: LabResult | None = None
        # This page's options of each dropdown (the code keeps the values: see options.py).
        self.kinds = Options(tr, TRAJECTORY_LABELS)
        self.criteria = Options(tr, CRITERION_LABELS)
        self.truths = Options(tr, TRUTH_LABELS)
        self.true_models = Options(tr, TRUE_MODEL_LABELS)
        self.sources = Options(tr, SOURCE_LABELS)
        self.parallels = Options(tr, PARALLEL_LABELS)
        self.models = Options(tr, {m: MODEL_LABELS[m] for m in MODELS})
        self.estimators = Options(tr, ESTIMATOR_LABELS)
        gui.add_markdown(
            _(
                "Identify the base parameters of a hidden robot from data you generate. The defaults are the "
                "textbook choices; each knob has a way to make it fail — try them."
            )
        )
        with gui.add_folder(_("1. Exciting trajectory")):
            self.gui_kind = gui.add_dropdown(
                _("trajectory"), self.kinds.options, initial_value=self.kinds.label("optimised")
            )
            o = OptimiserConfig()  # the lab's defaults, so that the tab and the command line agree
            self.gui_harmonics = gui.add_slider(
                _("harmonics"), min=1, max=12, step=1, initial_value=o.harmonics
            )
            self.gui_base = gui.add_slider(
                _("base frequency [Hz]"), min=0.1, max=1.0, step=0.05, initial_value=o.base_frequency
            )
            self.gui_criterion = gui.add_dropdown(
                _("optimise"), self.criteria.options, initial_value=self.criteria.label(o.criterion),
                hint=_("precision: the predicted σ% against the accuracy bounds; cond: the normalised "
                "condition number; logdet: -log det(WᵀW), D-optimality"),
            )  # fmt: skip
            self.gui_amplitude = gui.add_slider(
                _("amplitude [% of design]"), min=5, max=100, step=5, initial_value=100
            )
            self.gui_torque1 = gui.add_text(
                _("torque limit Γ1 [N·m]"),
                initial_value=tr.p_("torque limit", "none"),
                hint=_("none, or the most the drive gives"),
            )
            self.gui_torque2 = gui.add_text(
                _("torque limit Γ2 [N·m]"),
                initial_value=tr.p_("torque limit", "none"),
                hint=_("checked on the nominal robot"),
            )
            self.gui_design = gui.add_button(_("Design the trajectory"), icon=viser.Icon.WAVE_SINE)
            self.gui_excitation = gui.add_markdown("")
            angles = _series(("θ1 [deg]", JOINT_COLORS[0]), ("θ2 [deg]", JOINT_COLORS[1]))
            self.design_window = TimeWindow(gui, tr=tr)  # the trajectory's charts' zoom without a drag
            self.gui_traj_plot = Chart(
                gui, (np.zeros(2),) * 3, angles, title=_("reference trajectory"), scales=_X, aspect=2.2,
                tr=tr, window=self.design_window,
            )  # fmt: skip
            torques = _series(
                ("Γ1 [N·m]", JOINT_COLORS[0]), ("Γ2 [N·m]", JOINT_COLORS[1]),
                (_("+limit Γ1"), JOINT_COLORS[0]), (_("−limit Γ1"), JOINT_COLORS[0]),
                (_("+limit Γ2"), JOINT_COLORS[1]), (_("−limit Γ2"), JOINT_COLORS[1]),
            )  # fmt: skip
            for limit_series in torques[3:]:
                limit_series["dash"] = (6.0, 4.0)
            self.gui_torque_plot = Chart(
                gui, (np.zeros(2),) * 7, torques, title=_("nominal robot's torque along it [N·m]"), scales=_X,
                aspect=2.2, tr=tr, window=self.design_window,
            )  # fmt: skip
        with gui.add_folder(_("2. True robot and measurements"), expand_by_default=False):
            self.gui_truth = gui.add_dropdown(_("true robot"), self.truths.options)
            self.gui_true_model = gui.add_dropdown(
                _("data from"), self.true_models.options, initial_value=self.true_models.label("note"),
                hint=_("the four solids: rotor 2 a solid of its own (the appendix lesson); identified with "
                "the note's model, the estimates are then the primed parameters"),
            )  # fmt: skip
            self.gui_robot_seed = gui.add_text(
                _("robot seed"), initial_value="0", hint=_("a class shares a robot")
            )
            self.gui_seed = gui.add_text(_("noise seed"), initial_value="0")
            self.gui_duration = gui.add_slider(
                _("duration [s]"), min=2.0, max=30.0, step=1.0, initial_value=10.0
            )
            self.gui_fs = gui.add_dropdown(_("sampling rate [Hz]"), SAMPLING_RATES, initial_value="1000")
            self.gui_counts = gui.add_text(
                _("encoder [counts/motor rev]"), initial_value="4096", hint=_("0: no quantisation")
            )
            self.gui_q_noise = gui.add_text(_("position noise [deg]"), initial_value="1e-3")
            self.gui_noise1 = gui.add_text(_("torque noise σ1 [N·m]"), initial_value="0.05")
            self.gui_noise2 = gui.add_text(_("torque noise σ2 [N·m]"), initial_value="0.02")
            self.gui_source = gui.add_dropdown(_("torques from"), self.sources.options)
        with gui.add_folder(_("3. From measurements to W"), expand_by_default=False):
            self.gui_filter = gui.add_checkbox(_("low-pass the positions"), initial_value=True)
            self.gui_cutoff = gui.add_text(
                _("cutoff [Hz]"), initial_value=_("auto"), hint=_("auto: 5 × the bandwidth")
            )
            self.gui_parallel = gui.add_dropdown(
                _("parallel filter"), self.parallels.options, initial_value=self.parallels.label("both")
            )
            self.gui_decimate = gui.add_checkbox(_("decimate"), initial_value=True)
            self.gui_exact = gui.add_checkbox(_("exact q̇, q̈ (no measurement)"), initial_value=False)
        with gui.add_folder(_("4. Estimate")):
            self.gui_model = gui.add_dropdown(
                _("model"), self.models.options, initial_value=self.models.label("vertical_friction")
            )
            self.gui_estimator = gui.add_dropdown(
                _("estimator"), self.estimators.options, initial_value=self.estimators.label("wls"),
                hint=_("wls, ols: least squares on the IDM Γ = W K; energy: the energy model, the power "
                "integrated over intervals, no q̈; iv, didim: closed-loop data only (folder 2), seconds a "
                "run"),
            )  # fmt: skip
            self.gui_interval = gui.add_text(
                _("energy interval [s]"),
                initial_value=f"{INTERVAL:g}",
                hint=_("the energy model's integration interval"),
            )
            self.gui_constrained = gui.add_checkbox(
                _("also a physically constrained fit"), initial_value=False
            )
            self.gui_run = gui.add_button(_("Run the identification"), icon=viser.Icon.PLAYER_PLAY)
            self.gui_progress = gui.add_progress_bar(0.0, animated=False)
            self.notice = Notice(gui)  # may quote what was typed: plain text
            # Shown while this client's job waits for a worker (its place is said above).
            self.gui_leave = gui.add_button(_("Leave the queue"), icon=viser.Icon.X, visible=False)
        with gui.add_folder(_("Results")):
            self.gui_results = gui.add_html("")
            self.gui_essential = gui.add_html("")
            self.gui_base_params = gui.add_markdown("")
            self.gui_joint = gui.add_dropdown(_("derivatives of joint"), ("1", "2"), initial_value="1")
            self.results_window = TimeWindow(gui, tr=tr)  # the results' charts' zoom without a drag
            self.gui_qd_plot = Chart(
                gui, (np.zeros(2),) * 3,
                _series((_("true θ̇"), TRUE_COLOR), (_("estimated θ̇"), ESTIMATE_COLOR)),
                title=_("θ̇ [rad/s]: true vs estimated"), scales=_X, aspect=2.2, tr=tr,
                window=self.results_window,
            )  # fmt: skip
            self.gui_qdd_plot = Chart(
                gui, (np.zeros(2),) * 3,
                _series((_("true θ̈"), TRUE_COLOR), (_("estimated θ̈"), ESTIMATE_COLOR)),
                title=_("θ̈ [rad/s²]: true vs estimated"), scales=_X, aspect=2.2, tr=tr,
                window=self.results_window,
            )  # fmt: skip
            self.gui_val_plot = [
                Chart(
                    gui,
                    (np.zeros(2),) * 3,
                    _series((_("measured"), MEASURED_COLOR), (_("predicted with K̂"), PREDICTED_COLOR)),
                    title=_("validation Γ{j} [N·m]", j=j + 1),
                    scales=_X,
                    aspect=2.2,
                    tr=tr,
                    window=self.results_window,
                )
                for j in (0, 1)
            ]
            self.gui_csv = gui.add_button(
                _("Download the data set (CSV)"), icon=viser.Icon.DOWNLOAD, disabled=True
            )
            self.gui_json = gui.add_button(
                _("Download the results (JSON)"), icon=viser.Icon.DOWNLOAD, disabled=True
            )
            self.gui_to_control = gui.add_button(
                _("Use this estimate in the control lab"), icon=viser.Icon.STEERING_WHEEL, disabled=True,
                visible=use_estimate is not None,
            )  # fmt: skip
        with gui.add_folder(_("5. Is σ honest? Monte Carlo"), expand_by_default=False):
            self.monte_carlo = MonteCarloSection(gui, lambda: self._start(job="monte_carlo"), tr=tr)
        with gui.add_folder(_("6. Your own data, and a real robot"), expand_by_default=False):
            self.recording = RecordingSection(gui, self.submit, self.recording_settings, self.say, tr=tr)
        with gui.add_folder(
            _("7. Closed-loop estimators and the Durbin-Wu-Hausman test"), expand_by_default=False
        ):
            self.closed_loop = ClosedLoopSection(gui, lambda: self._start(job="compare"), tr=tr)
        self.gui_design.on_click(lambda _: self._start(design_only=True))
        self.gui_run.on_click(lambda _: self._start(design_only=False))
        self.gui_leave.on_click(lambda _: self._leave_queue())
        self.gui_joint.on_update(lambda _: self._plot_derivatives())
        self.gui_csv.on_click(self._download_csv)
        self.gui_json.on_click(self._download_json)
        self.gui_to_control.on_click(lambda _: self._hand_over())

    # -- knobs -> config -------------------------------------------------------------------------------

    def config(self) -> LabConfig:
        """The LabConfig the knobs describe (ValueError, in words, for a bad one)."""
        _ = self.tr._
        kind = self.kinds.value(_("trajectory"), self.gui_kind.value)
        seed = int(parse_number(_("noise seed"), self.gui_seed.value, "", 0, 2**31 - 1))
        robot_seed = int(parse_number(_("robot seed"), self.gui_robot_seed.value, "", 0, 2**31 - 1))
        counts = int(parse_number(_("encoder"), self.gui_counts.value, _("counts"), 0, 1e7))
        q_noise = parse_number(_("position noise"), self.gui_q_noise.value, "deg", 0, 10)
        measurement = MeasurementConfig(
            fs=float(one_of(_("sampling rate [Hz]"), self.gui_fs.value, SAMPLING_RATES)),
            duration=float(self.gui_duration.value),
            counts=counts or None,
            q_noise=float(np.deg2rad(q_noise)),
            torque_noise=(
                parse_number(_("torque noise σ1"), self.gui_noise1.value, "N·m", 0, 100),
                parse_number(_("torque noise σ2"), self.gui_noise2.value, "N·m", 0, 100),
            ),
            source=self.sources.value(_("torques from"), self.gui_source.value),
        )
        filters = self.filters()
        T1, T2 = (self._torque_limit(j) for j in (1, 2))
        if (T1 is None) != (T2 is None):
            raise ValueError(_("torque limits: give both Γ1 and Γ2 (N·m), or 'none' in both"))
        Gamma_max = None if T1 is None or T2 is None else (T1, T2)
        optimiser = OptimiserConfig(
            harmonics=int(self.gui_harmonics.value),
            base_frequency=float(self.gui_base.value),
            criterion=self.criteria.value(_("optimise"), self.gui_criterion.value),
        )
        return LabConfig(
            model=self.models.value(_("model"), self.gui_model.value),
            limits=JointLimits(Gamma_max=Gamma_max),
            seed=seed,
            robot_seed=robot_seed,
            true_robot=self.truths.value(_("true robot"), self.gui_truth.value),
            true_model=self.true_models.value(_("data from"), self.gui_true_model.value),
            trajectory=kind,
            optimiser=optimiser,
            measurement=measurement,
            filters=filters,
            derivatives="exact" if self.gui_exact.value else "estimated",
            estimator=self.estimators.value(_("estimator"), self.gui_estimator.value),
            energy_interval=parse_number(_("energy interval"), self.gui_interval.value, "s", 0.002, 1.0),
            constrained=self.gui_constrained.value,
        )

    @staticmethod
    def _typed(text: str, word: str, shown: str) -> bool:
        """Whether a box holds ``word`` ('none', 'auto'), in English or as this page shows it."""
        return text.strip().lower() in ("", word, shown.lower())

    def filters(self) -> FilterConfig:
        """The pre-processing knobs (folder 3), for generated data and recordings alike."""
        cutoff_text = self.gui_cutoff.value
        cutoff = (
            None if self._typed(cutoff_text, "auto", self.tr._("auto"))
            else parse_number(self.tr._("cutoff"), cutoff_text, "Hz", 0.01, 1e5)
        )  # fmt: skip
        return FilterConfig(
            cutoff=cutoff,
            filter_positions=self.gui_filter.value,
            parallel=self.parallels.value(self.tr._("parallel filter"), self.gui_parallel.value),
            decimate=self.gui_decimate.value,
        )

    def recording_settings(self) -> Settings:
        """Model, estimator and filters for a recording (the closed-loop estimators need the lab's loop)."""
        _ = self.tr._
        estimator = self.estimators.value(_("estimator"), self.gui_estimator.value)
        if estimator != "ols" and estimator != "wls":
            raise ValueError(
                _(
                    "estimator {estimator} needs the lab's own controller and reference: choose ols or wls "
                    "for a recording",
                    estimator=self.gui_estimator.value,
                )
            )
        return Settings(self.models.value(_("model"), self.gui_model.value), estimator, self.filters())

    def _torque_limit(self, joint: int) -> float | None:
        text = (self.gui_torque1 if joint == 1 else self.gui_torque2).value
        if self._typed(text, "none", self.tr.p_("torque limit", "none")):
            return None
        return parse_number(self.tr._("torque limit Γ{j}", j=joint), text, "N·m", 0.01, 1000)

    # -- running ---------------------------------------------------------------------------------------

    @property
    def busy(self) -> bool:
        """A job of this panel is queued or running."""
        return self._job is not None and self._job.state in ("queued", "running")

    def _start(self, design_only: bool = False, job: LabJob | None = None) -> None:
        """Check the knobs and submit a job: 'design', 'run', 'monte_carlo' or 'compare' (LS, IV, DIDIM
        and the DWH test)."""
        job = job or ("design" if design_only else "run")
        try:
            config = self.config()
            repetitions = self.monte_carlo.repetitions() if job == "monte_carlo" else 0
            if job == "compare" and config.measurement.source != "closed_loop":
                raise ValueError(
                    self.tr._(
                        "IV and DIDIM need closed-loop data: choose '{source}' under '{knob}' in folder 2",
                        source=self.sources.label("closed_loop"),
                        knob=self.tr._("torques from"),
                    )
                )
        except Exception as exc:  # a bad knob (ValueError) or a crafted one: said, nothing runs
            self.say(f"⚠️ {self.failure(exc)}")
            return
        designed = None
        if self._designed is not None and self._designed[0] == design_key(config):
            designed = self._designed[1]
        amplitude = float(self.gui_amplitude.value) / 100
        sections = {"monte_carlo": self.monte_carlo, "compare": self.closed_loop}
        bar = sections[job].gui_progress if job in sections else None
        self.submit(
            lab_job, config, amplitude, designed, job, repetitions,
            on_done=lambda outcome: self._done(config, outcome, job), bar=bar,
        )  # fmt: skip

    def submit(
        self,
        fn: Callable[..., Any],
        *args: Any,
        on_done: Callable[[Any], None],
        bar: Any = None,
        on_error: Callable[[str], None] | None = None,
    ) -> None:
        """Run ``fn(*args, progress=...)`` as this client's job (one at a time; the buttons are disabled
        meanwhile); ``on_done(result)`` shows it. A failure, of the job or of showing it, is said here
        and told to ``on_error(words)`` (a section that says it beside its own button)."""
        bars = (self.gui_progress,) if bar is None else (self.gui_progress, bar)

        def progress(step: str, fraction: float) -> None:
            for b in bars:
                b.value = round(100 * fraction, 1)
            self.say(f"{self.tr._(step)}…")  # dynamics' steps are marked N_ where they are reported

        def done(result: Any) -> None:
            try:
                on_done(result)
                for b in bars:
                    b.value = 100.0
            except Exception as exc:  # showing failed: say so, keep the panel usable
                log.exception("showing a lab result failed")
                failed(exc)
            finally:
                self._set_busy(False)

        def failed(exc: BaseException) -> None:
            words = self.failure(exc)
            self.say(f"⚠️ {words}")
            if on_error is not None:
                on_error(words)
            self._set_busy(False)

        self._set_busy(True)  # before: the job may end at once
        for b in bars:
            b.value = 0.0
        try:
            self._job = self.jobs.submit(
                fn, *args, on_queued=self._queued, on_start=self._started,
                on_progress=progress, on_done=done, on_error=failed,
            )  # fmt: skip
        except JobRefused as exc:
            failed(exc)

    def say(self, text: str) -> None:
        """The status line under the run button: plain text, shown as is (it may quote what was typed)."""
        self.notice.text = text

    def failure(self, exc: BaseException) -> str:
        """What went wrong, in the page's language: the project's own message (a dynamics ``Text``, or
        words this page wrote), else ``failure_message``'s words for the kind of failure."""
        words = failure_message(exc)
        message = message_of(exc)
        if words == str(message):  # the exception's own message is shown (failures.ours)
            return self.tr.text(message)
        return self.tr._(words)

    def _queued(self, place: int) -> None:
        self.say(self.tr._("Queued: number {place} in line for the server's lab workers…", place=place))
        self.gui_leave.visible = True  # hidden again when it starts, ends or leaves

    def _started(self) -> None:
        self.gui_leave.visible = False
        self.say(self.tr._("Starting…"))

    def _leave_queue(self) -> None:
        """The student gives up their place: the job is taken out of the queue before it starts."""
        job = self._job
        self.gui_leave.visible = False
        if job is not None and self.jobs.withdraw(job):
            self.say(self.tr._("You left the queue: nothing was computed."))
            self._set_busy(False)

    def _set_busy(self, busy: bool) -> None:
        if not busy:
            self.gui_leave.visible = False
        buttons = (self.gui_design, self.monte_carlo.gui_run, self.closed_loop.gui_run)
        for button in (*buttons, self.recording.gui_identify, self.recording.gui_load, self.gui_run):
            button.disabled = busy  # the run button last: once it is enabled, all of them are

    def _done(self, config: LabConfig, outcome: LabOutcome, job: LabJob) -> None:
        self._designed = (design_key(config), outcome.designed)
        self.trajectory = outcome.trajectory
        self._show_trajectory(outcome)
        if outcome.result is not None:
            self.result = outcome.result
            self._show_result(outcome.result)
        if outcome.monte_carlo is not None:
            self.monte_carlo.show(outcome.monte_carlo)
            summary = self.tr.text(outcome.monte_carlo.summary())
            self.say(self.tr._("Monte Carlo done: {summary}.", summary=summary))
        elif outcome.comparison is not None:
            self.closed_loop.show(outcome.comparison)
            self.say(self.tr._("Compared: {summary}", summary=self.tr.text(outcome.comparison.dwh.summary())))
        elif job == "design":
            self.say(self.tr._("Trajectory ready: run the identification."))
        else:
            self.say(self.tr._("Done. Change a knob and run again to compare."))

    # -- showing ---------------------------------------------------------------------------------------

    def _show_trajectory(self, outcome: LabOutcome) -> None:
        view = outcome.view
        self.gui_excitation.content = trajectory_markdown(view, self.tr)
        self.gui_traj_plot.data = view.angles
        series = list(self.gui_torque_plot.series)
        for i in range(3, 7):  # the ±limit lines: hidden (and out of the scale) without a limit
            series[i] = {**series[i], "show": view.limited}
        self.gui_torque_plot.series = tuple(series)
        self.gui_torque_plot.data = view.torques

    def _show_result(self, r: LabResult) -> None:
        _ = self.tr._
        self.gui_results.content = results_html(r, self.tr)
        try:
            e, reduced = essential_of(r)
            self.gui_essential.content = essential_html(e, reduced, r.validation, self.tr)
        except ValueError as exc:  # a lost rank: no essential set to look for
            words = text_html(self.tr.text(message_of(exc)))
            self.gui_essential.content = f'<div style="font-size:0.85em">{words}</div>'
        rank = _("rank {rank} of {n}", rank=r.base.rank, n=len(STANDARD_NAMES))
        text = [_("**Base parameters of the standard model on this motion** ({rank}).", rank=rank), ""]
        text += [_("QR with column pivoting (the largest column first):")]
        text += [f"- `{line}`" for line in r.base.describe(r.truth)]
        if r.base_note is not None:
            text += ["", _("Columns kept in the note's order:")]
            text += [f"- `{line}`" for line in r.base_note.describe(r.truth) if " = " in line]
        self.gui_base_params.content = "\n".join(text)
        v = r.validation
        for j, handle in enumerate(self.gui_val_plot):
            handle.data = thin(v.t, v.measured[:, j], v.predicted[:, j])
        self._plot_derivatives()
        self.gui_csv.disabled = self.gui_json.disabled = self.gui_to_control.disabled = False

    def _hand_over(self) -> None:
        if self.result is not None and self._use_estimate is not None:
            self.say(self.tr.text(self._use_estimate(self.result)))

    def _plot_derivatives(self) -> None:
        r = self.result
        if r is None:
            return
        j = int(self.gui_joint.value) - 1
        d = r.data
        _, qd_hat, qdd_hat = r.states
        self.gui_qd_plot.data = thin(d.t, d.qd_true[:, j], qd_hat[:, j])
        self.gui_qdd_plot.data = thin(d.t, d.qdd_true[:, j], qdd_hat[:, j])

    def _download_csv(self, event: viser.GuiEvent) -> None:
        if self.result is not None and event.client is not None:
            event.client.send_file_download("identification-data.csv", csv_text(self.result.data).encode())

    def _download_json(self, event: viser.GuiEvent) -> None:
        if self.result is not None and event.client is not None:
            text = json.dumps(as_json(self.result), indent=2)
            event.client.send_file_download("identification-results.json", text.encode())
