"""The lab's "is σ honest?" section: a Monte-Carlo run of the current lab, as a table and a histogram.

The numbers are ``dynamics.identification.monte_carlo``'s; this section reads the repetitions box, runs
the lab's own config and trajectory N times in the lab's worker (one heavy job per session, with the
lab's progress bar) and shows the figures: per parameter the bias, spread / mean σ, the share within
3σ, against the window N runs can tell from 1; the residuals' lag-1 autocorrelation and what it does
to σ (the σ formula assumes white residuals); and the normalised errors (K̂ - K)/σ̂ of every run
against N(0, 1), which an honest σ matches.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import viser
import viser.uplot

from dynamics.identification.monte_carlo import MAX_REPETITIONS, MonteCarlo
from lessons.i18n import ENGLISH, N_, Translator

from ...inputs import parse_number
from ...safe_text import text_html
from ...theme import ESTIMATE_COLOR, TRUE_COLOR, WARNING_COLOR
from ..charts import Chart

_X = {"x": viser.uplot.Scale(time=False, auto=True)}
HEADS = (N_("bias %"), N_("spread / σ"), N_("≤ 3σ %"), N_("AR(1) ×σ"), N_("honest"))


def monte_carlo_html(mc: MonteCarlo, tr: Translator = ENGLISH) -> str:
    """The per-parameter table; a row whose σ is not honest is red."""
    yes, no = text_html(tr._("yes")), text_html(tr._("no"))
    rows = []
    for i, name in enumerate(mc.names):
        style = "" if mc.honest[i] else f' style="color:{WARNING_COLOR}"'
        rows.append(
            f"<tr{style}><td>{text_html(name)}</td><td>{mc.bias_pct[i]:+.3f}</td>"
            f'<td data-ratio="{text_html(name)}">{mc.ratio[i]:.2f}</td>'
            f"<td>{100 * mc.within_3sigma[i]:.0f}</td><td>{mc.ar1_factor[i]:.2f}</td>"
            f"<td>{yes if mc.honest[i] else no}</td></tr>"
        )
    lo, hi = mc.ratio_interval
    head = "".join(f"<th>{text_html(tr._(h))}</th>" for h in HEADS)
    legend = tr._(
        "spread / σ: the scatter of the estimates over the σ the runs reported (1 when σ is honest; {runs} "
        "runs "
        "cannot tell it from 1 within {low:.2f}-{high:.2f}, 3 standard errors of 1/√(2(N − 1)) each); ≤ 3σ: "
        "share of runs whose error is within their own 3σ (99.7 % for a Gaussian); AR(1) ×σ: how much larger "
        "σ would be if each joint's residual were an AR(1) process with the lag-1 autocorrelation measured.",
        runs=mc.repetitions, low=lo, high=hi,
    )  # fmt: skip
    return (
        f'<div style="font-size:0.85em" data-monte-carlo="{mc.repetitions}">'
        f"{text_html(tr.text(mc.summary()))} ({mc.seconds:.2f} s)</div>"
        f'<div style="font-size:0.85em" data-correlation>{text_html(tr.text(mc.correlation_summary()))}</div>'
        '<table style="font-size:0.85em;border-collapse:collapse;width:100%">'
        f"<tr><th align=left>K</th>{head}</tr>" + "".join(rows) + "</table>"
        f'<div style="font-size:0.8em">{text_html(legend)}</div>'
    )


class MonteCarloSection:
    """Repetitions box, run button, table and histogram; ``start`` is the lab's job starter (the lab's
    worker reads ``repetitions()``, runs, and calls ``show``)."""

    def __init__(self, gui: viser.GuiApi, start: Callable[[], None], *, tr: Translator = ENGLISH) -> None:
        self.tr = tr
        _ = tr._
        self._start = start
        gui.add_markdown(
            _(
                "Repeat the lab with new noise (same robot, same trajectory) and see whether the σ% it "
                "reports is the real scatter. Try it with decimation off, or a cutoff of 200 Hz."
            )
        )
        self.gui_repetitions = gui.add_text(
            _("repetitions"), initial_value="100", hint=_("2 to {most} runs", most=MAX_REPETITIONS)
        )
        self.gui_run = gui.add_button(_("Run the Monte Carlo"), icon=viser.Icon.CHART_DOTS)
        self.gui_progress = gui.add_progress_bar(0.0, animated=False)
        self.gui_table = gui.add_html("")
        series = (
            viser.uplot.Series(label="(K̂ − K)/σ̂"),
            viser.uplot.Series(label=_("runs"), stroke=ESTIMATE_COLOR, width=1.5),
            viser.uplot.Series(label="N(0, 1)", stroke=TRUE_COLOR, width=1.0, dash=(5.0, 3.0)),
        )
        self.gui_histogram = Chart(  # a histogram: nothing to zoom into, no drag (WCAG 2.5.7)
            gui, (np.zeros(2),) * 3, series, title=_("normalised errors: density"), scales=_X, aspect=2.2,
            tr=tr, zoom=False,
        )  # fmt: skip
        self.gui_run.on_click(lambda _: self._start())

    def repetitions(self) -> int:
        """The repetitions box, checked (ValueError in words)."""
        _ = self.tr._
        value = parse_number(_("repetitions"), self.gui_repetitions.value, _("runs"), 2, MAX_REPETITIONS)
        if value != int(value):
            raise ValueError(_("repetitions must be a whole number, got {value:g}", value=value))
        return int(value)

    def show(self, mc: MonteCarlo) -> None:
        self.gui_table.content = monte_carlo_html(mc, self.tr)
        self.gui_histogram.data = tuple(np.ascontiguousarray(a, dtype=np.float64) for a in mc.histogram())
