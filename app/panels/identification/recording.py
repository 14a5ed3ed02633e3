"""The lab's "your own data" section: a recording uploaded or the real-robot example, identified.

The numbers are ``dynamics.identification.recording``'s; this section takes the file (upload, with a
size limit the server enforces while it arrives) or one of the shipped recordings of a real arm, the
known constants typed here, the model, estimator and filter knobs of the lab, and shows the estimates
with their σ, the held-out validation and what looks wrong. Parsing and identifying are a job of the
lab (``lab_work.recording_job``, in a worker process); a bad file is explained and nothing else changes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
import viser
import viser.uplot

from dynamics import Params
from dynamics.identification import FilterConfig
from dynamics.identification.double_pendulum import CONSTANTS
from dynamics.identification.messages import message_of
from dynamics.identification.recording import COLUMNS, Recording, RecordingConfig, RecordingResult
from dynamics.identification.validation import Validation
from lessons.i18n import ENGLISH, N_, Translator

from ...inputs import parse_number
from ...safe_text import Notice, text_html
from ...serving.uploads import limit_upload
from ...theme import MEASURED_COLOR, PREDICTED_COLOR, WARNING_COLOR
from ..charts import Chart, TimeWindow
from .lab_work import RecordingOutcome, RecordingSource, recording_job
from .options import Options

UPLOAD_BYTES = 5_000_000  # what one upload may be: minutes of data at 1 kHz
EXAMPLES = {
    "trajectory_00": N_("real arm, recording 00 (both joints driven)"),
    "trajectory_03": N_("real arm, recording 03 (joint 1 left passive)"),
}
_X = {"x": viser.uplot.Scale(time=False, auto=True)}


@dataclass(frozen=True)
class Settings:
    """What the lab's knobs say for a recording: model, estimator, filters."""

    model: str
    estimator: Literal["ols", "wls"]
    filters: FilterConfig


def recording_html(
    r: RecordingResult, cross: tuple[str, Validation] | None = None, tr: Translator = ENGLISH
) -> str:
    """Estimates with σ, the held-out validation against the estimated noise, what looks wrong."""
    _ = tr._
    e, v = r.estimate, r.validation
    rows = "".join(
        f'<tr><td>{text_html(n)}</td><td data-recording-estimate="{text_html(n)}">{k:.5g}</td>'
        f"<td>{s:.3g}</td><td>{sp:.3g}</td></tr>"
        for n, k, s, sp in zip(r.names, e.K, e.sigma, e.sigma_pct, strict=True)
    )
    problems = "".join(f"<li>{text_html(tr.text(p))}</li>" for p in r.problems)
    nothing = _("nothing")
    problems = problems or f"<li>{text_html(nothing)}</li>"
    notes = "".join(f"<br><i>{text_html(tr.text(n))}</i>" for n in r.recording.notes)
    other = ""
    if cross is not None:
        name, c = cross
        other = "<br>" + text_html(
            _(
                "predicting {name} (all of it): RMS {rms1:.4f}, {rms2:.4f} N·m against its estimated noise "
                "{floor1:.4f}, {floor2:.4f} N·m",
                name=name, rms1=c.rms[0], rms2=c.rms[1], floor1=c.noise_floor[0], floor2=c.noise_floor[1],
            )
        )  # fmt: skip
    rec = r.recording
    name = text_html(rec.name or _("data"))
    samples = _("{n} samples at {fs:.4g} Hz ({seconds:.3g} s)", n=len(rec.t), fs=rec.fs, seconds=rec.duration)
    filtering = _(
        "positions' bandwidth {bandwidth:.3g} Hz, cutoff {cutoff:.3g} Hz, decimation {decimation}; "
        "identified "
        "on 0-{split:.3g} s, validated after",
        bandwidth=r.bandwidth, cutoff=r.cutoff, decimation=r.system.decimation, split=r.split,
    )  # fmt: skip
    fit = _(
        "{method}: rank {rank}, normalised cond {cond:.3g}; held-out validation RMS {rms1:.4f}, {rms2:.4f} "
        "N·m "
        "against the estimated torque noise {noise1:.4f}, {noise2:.4f} N·m",
        method=e.method.upper(), rank=e.rank, cond=e.cond, rms1=v.rms[0], rms2=v.rms[1],
        noise1=r.torque_noise[0], noise2=r.torque_noise[1],
    )  # fmt: skip
    estimate, wrong = _("estimate"), _("What looks wrong:")
    return (
        f'<div style="font-size:0.85em" data-recording="{len(rec.t)}"><b>{name}</b>: '
        f"{text_html(samples)}{notes}<br>{text_html(filtering)}</div>"
        '<table style="font-size:0.85em;border-collapse:collapse;width:100%">'
        f"<tr><th align=left>K</th><th>{text_html(estimate)}</th><th>σ</th><th>σ %</th></tr>"
        + rows + "</table>"
        f'<div style="font-size:0.85em">{text_html(fit)}{other}<br>'
        f'<span style="color:{WARNING_COLOR}">{text_html(wrong)}</span>'
        f"<ul>{problems}</ul></div>"
    )  # fmt: skip


class RecordingSection:
    """Upload button, real-robot example, known constants, results and validation plots."""

    def __init__(
        self,
        gui: viser.GuiApi,
        submit: Callable[..., None],
        settings: Callable[[], Settings],
        message: Callable[[str], None],
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        """``submit(fn, *args, on_done=...)`` runs a job as the lab's (one at a time per client);
        ``message(text)`` is the lab's status line (plain text)."""
        self.tr = tr
        _ = tr._
        self._submit_job, self._settings, self._lab_message = submit, settings, message
        self.recording: Recording | None = None
        self.result: RecordingResult | None = None
        gui.add_markdown(
            _(
                "Identify a recorded motion: a CSV file with the columns {columns} (time in seconds; the "
                "joint "
                "angles in radians, θ1 from the horizontal, θ2 from link 1; the torques in N·m: what the "
                "data "
                "download gives), or a real arm's recording. The last {holdout} % is held out for "
                "validation.",
                columns=", ".join(f"`{c}`" for c in COLUMNS), holdout=round(100 * RecordingConfig().holdout),
            )
        )  # fmt: skip
        self.examples = Options(tr, EXAMPLES)
        self.gui_example = gui.add_dropdown(
            _("example"), self.examples.options, initial_value=self.examples.options[0]
        )
        self.gui_load = gui.add_button(_("Load the real-robot example"), icon=viser.Icon.ROBOT)
        self.gui_upload = gui.add_upload_button(
            _("Upload a recording (CSV)"), icon=viser.Icon.UPLOAD, mime_type=".csv,text/csv,text/plain",
            hint=_("at most {most:g} MB", most=UPLOAD_BYTES / 1e6),
        )  # fmt: skip
        self.upload_notice = Notice(gui)  # what became of the last upload, beside its button
        d = Params()
        self.gui_l1 = gui.add_text("l1 [m]", initial_value=f"{d.l1:g}")
        self.gui_g = gui.add_text("g [m/s²]", initial_value=f"{d.g:g}")
        self.gui_n1 = gui.add_text(_("n1 (gear ratio)"), initial_value=f"{d.n1:g}")
        self.gui_n2 = gui.add_text(_("n2 (gear ratio)"), initial_value=f"{d.n2:g}")
        self.gui_identify = gui.add_button(_("Identify the recording"), icon=viser.Icon.PLAYER_PLAY)
        self.notice = Notice(gui)  # may quote a file's name: plain text
        self.gui_results = gui.add_html("")
        self.window = TimeWindow(gui, tr=tr)  # the held-out charts' zoom without a drag
        self.gui_plots = [
            Chart(
                gui,
                (np.zeros(2),) * 3,
                (
                    viser.uplot.Series(label="t [s]"),
                    viser.uplot.Series(label=_("measured"), stroke=MEASURED_COLOR, width=1.5),
                    viser.uplot.Series(label=_("predicted with K̂"), stroke=PREDICTED_COLOR, width=1.5),
                ),
                title=_("held-out Γ{j} [N·m]", j=j + 1),
                scales=_X,
                aspect=2.2,
                tr=tr,
                window=self.window,
            )
            for j in (0, 1)
        ]
        self.release_upload = limit_upload(gui, self.gui_upload, UPLOAD_BYTES, self._upload_failed)
        self.gui_load.on_click(lambda _: self.load_example())
        self.gui_upload.on_upload(lambda _: self.uploaded())
        self.gui_identify.on_click(lambda _: self.identify())

    # -- inputs ----------------------------------------------------------------------------------------

    def config(self) -> RecordingConfig:
        """The constants and the lab's knobs as a RecordingConfig (ValueError in words)."""
        s = self._settings()
        return RecordingConfig(
            l1=parse_number("l1", self.gui_l1.value, "m", 1e-3, 10),
            g=parse_number("g", self.gui_g.value, "m/s²", 0, 100),
            n1=parse_number("n1", self.gui_n1.value, "", 1e-3, 1e5),
            n2=parse_number("n2", self.gui_n2.value, "", 1e-3, 1e5),
            model=s.model,
            filters=s.filters,
            estimator=s.estimator,
        )

    def _message(self, text: str) -> None:
        """Status here and under the lab's run button (plain text, shown as is)."""
        self.notice.text = text
        self._lab_message(text)

    def _upload_failed(self, words: str) -> None:
        """An upload refused (on arrival or when read): said beside the button, the last result cleared
        (it was another file's, and "Recording identified" under it would say this one was)."""
        self.upload_notice.text = words
        self.recording = self.result = None
        self.gui_results.content = ""
        for handle in self.gui_plots:
            handle.data = (np.zeros(2),) * 3
        self._lab_message(words)

    # -- jobs (each the lab's, in a worker process) -----------------------------------------------------

    def load_example(self) -> None:
        key = self.examples.value(self.tr._("example"), self.gui_example.value)
        for handle, name in (
            (self.gui_l1, "l1"),
            (self.gui_g, "g"),
            (self.gui_n1, "n1"),
            (self.gui_n2, "n2"),
        ):
            handle.value = f"{CONSTANTS[name]:g}"
        self._submit(("example", key))

    def uploaded(self) -> None:
        file = self.gui_upload.value
        name, content = file.name[:80], file.content
        if len(content) > UPLOAD_BYTES:  # the guard drops larger transfers; this is the last check
            size, most = len(content) / 1e6, UPLOAD_BYTES / 1e6
            self._upload_failed(
                "⚠️ " + self.tr._(
                    "{name} is {size:.1f} MB; this button takes at most {most:g} MB. Nothing was loaded.",
                    name=name, size=size, most=most,
                )
            )  # fmt: skip
            return
        self.upload_notice.text = self.tr._(
            "{name} received ({size:.0f} kB): reading it…", name=name, size=len(content) / 1e3
        )
        self._submit(("upload", (content, name)))

    def identify(self) -> None:
        if self.recording is None:
            self._message("⚠️ " + self.tr._("Load the example or upload a recording first."))
            return
        self._submit(("loaded", self.recording))

    def _submit(self, source: RecordingSource) -> None:
        upload = source[0] == "upload"
        name = source[1][1] if source[0] == "upload" else ""
        try:
            config = self.config()
        except ValueError as exc:
            words = self.tr.text(message_of(exc))
            if upload:
                self._upload_failed(
                    "⚠️ " + self.tr._("{name} was not read: {reason}", name=name, reason=words)
                )
            else:
                self._message(f"⚠️ {words}")
            return
        if not upload:
            self.upload_notice.text = ""

        def failed(words: str) -> None:
            if upload:
                self._upload_failed(
                    "⚠️ " + self.tr._("{name} was not used: {reason}", name=name, reason=words)
                )

        done = lambda outcome: self._done(outcome, upload)  # noqa: E731
        self._submit_job(recording_job, source, config, on_done=done, on_error=failed)

    def _done(self, outcome: RecordingOutcome, upload: bool = False) -> None:
        self.recording, self.result = outcome.recording, outcome.result
        self.show(outcome.result, outcome.cross)
        n = len(outcome.result.problems)
        rec = outcome.recording
        if upload:
            self.upload_notice.text = "✓ " + self.tr._(
                "{name}: {n} samples at {fs:.4g} Hz read and identified; the results are below.",
                name=rec.name,
                n=len(rec.t),
                fs=rec.fs,
            )
        self._message(
            self.tr.n_(
                "Recording identified: {n} thing looks wrong, see below.",
                "Recording identified: {n} things look wrong, see below.",
                n,
            )
        )

    def show(self, r: RecordingResult, cross: tuple[str, Validation] | None = None) -> None:
        self.gui_results.content = recording_html(r, cross, self.tr)
        v = r.validation
        step = max(1, len(v.t) // 400)
        for j, handle in enumerate(self.gui_plots):
            handle.data = tuple(
                np.ascontiguousarray(a[::step], dtype=np.float64)
                for a in (v.t, v.measured[:, j], v.predicted[:, j])
            )
