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
from dynamics.identification.recording import Recording, RecordingConfig, RecordingResult
from dynamics.identification.validation import Validation
from dynamics.model.choices import one_of

from ...inputs import parse_number
from ...safe_text import Notice, text_html
from ...serving.uploads import limit_upload
from ...theme import MEASURED_COLOR, PREDICTED_COLOR, WARNING_COLOR
from .lab_work import RecordingOutcome, RecordingSource, recording_job

UPLOAD_BYTES = 5_000_000  # what one upload may be: minutes of data at 1 kHz
EXAMPLES = {
    "real arm, recording 00 (both joints driven)": "trajectory_00",
    "real arm, recording 03 (joint 1 left passive)": "trajectory_03",
}
_X = {"x": viser.uplot.Scale(time=False, auto=True)}


@dataclass(frozen=True)
class Settings:
    """What the lab's knobs say for a recording: model, estimator, filters."""

    model: str
    estimator: Literal["ols", "wls"]
    filters: FilterConfig


def recording_html(r: RecordingResult, cross: tuple[str, Validation] | None = None) -> str:
    """Estimates with σ, the held-out validation against the estimated noise, what looks wrong."""
    e, v = r.estimate, r.validation
    rows = "".join(
        f'<tr><td>{text_html(n)}</td><td data-recording-estimate="{text_html(n)}">{k:.5g}</td>'
        f"<td>{s:.3g}</td><td>{sp:.3g}</td></tr>"
        for n, k, s, sp in zip(r.names, e.K, e.sigma, e.sigma_pct, strict=True)
    )
    problems = "".join(f"<li>{text_html(p)}</li>" for p in r.problems) or "<li>nothing</li>"
    notes = "".join(f"<br><i>{text_html(n)}</i>" for n in r.recording.notes)
    other = ""
    if cross is not None:
        name, c = cross
        other = (
            f"<br>predicting {text_html(name)} (all of it): RMS {c.rms[0]:.4f}, {c.rms[1]:.4f} N·m "
            f"against its estimated noise {c.noise_floor[0]:.4f}, {c.noise_floor[1]:.4f} N·m"
        )
    rec = r.recording
    name = text_html(rec.name or "data")
    return (
        f'<div style="font-size:0.85em" data-recording="{len(rec.t)}"><b>{name}</b>: '
        f"{len(rec.t)} samples at {rec.fs:.4g} Hz ({rec.duration:.3g} s){notes}<br>"
        f"positions' bandwidth {r.bandwidth:.3g} Hz, cutoff {r.cutoff:.3g} Hz, decimation "
        f"{r.system.decimation}; identified on 0-{r.split:.3g} s, validated after</div>"
        '<table style="font-size:0.85em;border-collapse:collapse;width:100%">'
        "<tr><th align=left>K</th><th>estimate</th><th>σ</th><th>σ %</th></tr>" + rows + "</table>"
        f'<div style="font-size:0.85em">{e.method.upper()}: rank {e.rank}, normalised cond {e.cond:.3g}; '
        f"held-out validation RMS {v.rms[0]:.4f}, {v.rms[1]:.4f} N·m against the estimated torque noise "
        f"{r.torque_noise[0]:.4f}, {r.torque_noise[1]:.4f} N·m{other}<br>"
        f'<span style="color:{WARNING_COLOR}">What looks wrong:</span><ul>{problems}</ul></div>'
    )


class RecordingSection:
    """Upload button, real-robot example, known constants, results and validation plots."""

    def __init__(
        self,
        gui: viser.GuiApi,
        submit: Callable[..., None],
        settings: Callable[[], Settings],
        message: Callable[[str], None],
    ) -> None:
        """``submit(fn, *args, on_done=...)`` runs a job as the lab's (one at a time per client);
        ``message(text)`` is the lab's status line (plain text)."""
        self._submit_job, self._settings, self._lab_message = submit, settings, message
        self.recording: Recording | None = None
        self.result: RecordingResult | None = None
        gui.add_markdown(
            "Identify a recorded motion: a CSV file with the columns `t_s, q1_rad, q2_rad, Gamma1_Nm, "
            "Gamma2_Nm` (what the data download gives; θ1 from the horizontal), or a real arm's recording. "
            "The last 30 % is held out for validation."
        )
        self.gui_example = gui.add_dropdown("example", tuple(EXAMPLES), initial_value=next(iter(EXAMPLES)))
        self.gui_load = gui.add_button("Load the real-robot example", icon=viser.Icon.ROBOT)
        self.gui_upload = gui.add_upload_button(
            "Upload a recording (CSV)", icon=viser.Icon.UPLOAD, mime_type=".csv,text/csv,text/plain",
            hint=f"at most {UPLOAD_BYTES / 1e6:g} MB",
        )  # fmt: skip
        self.upload_notice = Notice(gui)  # what became of the last upload, beside its button
        d = Params()
        self.gui_l1 = gui.add_text("l1 [m]", initial_value=f"{d.l1:g}")
        self.gui_g = gui.add_text("g [m/s²]", initial_value=f"{d.g:g}")
        self.gui_n1 = gui.add_text("n1 (gear ratio)", initial_value=f"{d.n1:g}")
        self.gui_n2 = gui.add_text("n2 (gear ratio)", initial_value=f"{d.n2:g}")
        self.gui_identify = gui.add_button("Identify the recording", icon=viser.Icon.PLAYER_PLAY)
        self.notice = Notice(gui)  # may quote a file's name: plain text
        self.gui_results = gui.add_html("")
        self.gui_plots = [
            gui.add_uplot(
                (np.zeros(2),) * 3,
                (
                    viser.uplot.Series(label="t [s]"),
                    viser.uplot.Series(label="measured", stroke=MEASURED_COLOR, width=1.5),
                    viser.uplot.Series(label="predicted with K̂", stroke=PREDICTED_COLOR, width=1.5),
                ),
                title=f"held-out Γ{j + 1} [N·m]",
                scales=_X,
                aspect=2.2,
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
        key = EXAMPLES[one_of("example", self.gui_example.value, tuple(EXAMPLES))]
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
                f"⚠️ {name} is {size:.1f} MB; this button takes at most {most:g} MB. Nothing was loaded."
            )
            return
        self.upload_notice.text = f"{name} received ({len(content) / 1e3:.0f} kB): reading it…"
        self._submit(("upload", (content, name)))

    def identify(self) -> None:
        if self.recording is None:
            self._message("⚠️ Load the example or upload a recording first.")
            return
        self._submit(("loaded", self.recording))

    def _submit(self, source: RecordingSource) -> None:
        upload = source[0] == "upload"
        name = source[1][1] if source[0] == "upload" else ""
        try:
            config = self.config()
        except ValueError as exc:
            if upload:
                self._upload_failed(f"⚠️ {name} was not read: {exc}")
            else:
                self._message(f"⚠️ {exc}")
            return
        if not upload:
            self.upload_notice.text = ""

        def failed(words: str) -> None:
            if upload:
                self._upload_failed(f"⚠️ {name} was not used: {words}")

        done = lambda outcome: self._done(outcome, upload)  # noqa: E731
        self._submit_job(recording_job, source, config, on_done=done, on_error=failed)

    def _done(self, outcome: RecordingOutcome, upload: bool = False) -> None:
        self.recording, self.result = outcome.recording, outcome.result
        self.show(outcome.result, outcome.cross)
        n = len(outcome.result.problems)
        rec = outcome.recording
        if upload:
            self.upload_notice.text = (
                f"✓ {rec.name}: {len(rec.t)} samples at {rec.fs:.4g} Hz read and identified; the results "
                "are below."
            )
        self._message(f"Recording identified: {n} thing(s) look wrong, see below.")

    def show(self, r: RecordingResult, cross: tuple[str, Validation] | None = None) -> None:
        self.gui_results.content = recording_html(r, cross)
        v = r.validation
        step = max(1, len(v.t) // 400)
        for j, handle in enumerate(self.gui_plots):
            handle.data = tuple(
                np.ascontiguousarray(a[::step], dtype=np.float64)
                for a in (v.t, v.measured[:, j], v.predicted[:, j])
            )
