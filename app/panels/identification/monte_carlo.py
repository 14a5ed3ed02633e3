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

from ...inputs import parse_number
from ...safe_text import text_html
from ...theme import ESTIMATE_COLOR, TRUE_COLOR, WARNING_COLOR

_X = {"x": viser.uplot.Scale(time=False, auto=True)}


def monte_carlo_html(mc: MonteCarlo) -> str:
    """The per-parameter table; a row whose σ is not honest is red."""
    rows = []
    for i, name in enumerate(mc.names):
        style = "" if mc.honest[i] else f' style="color:{WARNING_COLOR}"'
        rows.append(
            f"<tr{style}><td>{text_html(name)}</td><td>{mc.bias_pct[i]:+.3f}</td>"
            f'<td data-ratio="{text_html(name)}">{mc.ratio[i]:.2f}</td>'
            f"<td>{100 * mc.within_3sigma[i]:.0f}</td><td>{mc.ar1_factor[i]:.2f}</td>"
            f"<td>{'yes' if mc.honest[i] else 'no'}</td></tr>"
        )
    lo, hi = mc.ratio_interval
    return (
        f'<div style="font-size:0.85em" data-monte-carlo="{mc.repetitions}">{text_html(mc.summary())} '
        f"({mc.seconds:.2f} s)</div>"
        f'<div style="font-size:0.85em" data-correlation>{text_html(mc.correlation_summary())}</div>'
        '<table style="font-size:0.85em;border-collapse:collapse;width:100%">'
        "<tr><th align=left>K</th><th>bias %</th><th>spread / σ</th><th>≤ 3σ %</th><th>AR(1) ×σ</th>"
        "<th>honest</th></tr>" + "".join(rows) + "</table>"
        '<div style="font-size:0.8em">spread / σ: the scatter of the estimates over the σ the runs '
        f"reported (1 when σ is honest; {mc.repetitions} runs cannot tell it from 1 within "
        f"{lo:.2f}-{hi:.2f}, 3 standard errors of 1/√(2(N − 1)) each); ≤ 3σ: share of runs whose error "
        "is within their own 3σ (99.7 % for a Gaussian); AR(1) ×σ: how much larger σ would be if each "
        "joint's residual were an AR(1) process with the lag-1 autocorrelation measured.</div>"
    )


class MonteCarloSection:
    """Repetitions box, run button, table and histogram; ``start`` is the lab's job starter (the lab's
    worker reads ``repetitions()``, runs, and calls ``show``)."""

    def __init__(self, gui: viser.GuiApi, start: Callable[[], None]) -> None:
        self._start = start
        gui.add_markdown(
            "Repeat the lab with new noise (same robot, same trajectory) and see whether the σ% it "
            "reports is the real scatter. Try it with decimation off, or a cutoff of 200 Hz."
        )
        self.gui_repetitions = gui.add_text(
            "repetitions", initial_value="100", hint=f"2 to {MAX_REPETITIONS} runs"
        )
        self.gui_run = gui.add_button("Run the Monte Carlo", icon=viser.Icon.CHART_DOTS)
        self.gui_progress = gui.add_progress_bar(0.0, animated=False)
        self.gui_table = gui.add_html("")
        series = (
            viser.uplot.Series(label="(K̂ − K)/σ̂"),
            viser.uplot.Series(label="runs", stroke=ESTIMATE_COLOR, width=1.5),
            viser.uplot.Series(label="N(0, 1)", stroke=TRUE_COLOR, width=1.0, dash=(5.0, 3.0)),
        )
        self.gui_histogram = gui.add_uplot(
            (np.zeros(2),) * 3, series, title="normalised errors: density", scales=_X, aspect=2.2
        )
        self.gui_run.on_click(lambda _: self._start())

    def repetitions(self) -> int:
        """The repetitions box, checked (ValueError in words)."""
        value = parse_number("repetitions", self.gui_repetitions.value, "runs", 2, MAX_REPETITIONS)
        if value != int(value):
            raise ValueError(f"repetitions must be a whole number, got {value:g}")
        return int(value)

    def show(self, mc: MonteCarlo) -> None:
        self.gui_table.content = monte_carlo_html(mc)
        self.gui_histogram.data = tuple(np.ascontiguousarray(a, dtype=np.float64) for a in mc.histogram())
