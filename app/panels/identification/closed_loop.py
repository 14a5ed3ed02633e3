"""The lab's closed-loop section: LS, IV and DIDIM side by side, and the Durbin-Wu-Hausman test.

The numbers are ``dynamics.identification.closed_loop_methods``'s. The estimators simulate the lab's
PD tracking loop several times (seconds each), so the comparison runs in the lab's worker with a
progress bar; it needs closed-loop data (folder 2: torques from a PD tracking loop).
"""

from __future__ import annotations

from collections.abc import Callable

import viser

from dynamics.identification.closed_loop_methods import Comparison
from lessons.i18n import ENGLISH, Translator

from ...safe_text import text_html
from ...theme import WARNING_COLOR


def comparison_html(c: Comparison, tr: Translator = ENGLISH) -> str:
    """Error % against the hidden truth and σ% of each estimator; errors beyond 3σ in red."""
    e = c.estimates()
    errors = [tr._("{estimator} err %", estimator=k.upper()) for k in e]
    head = "".join(f"<th>{text_html(error)}</th><th>σ %</th>" for error in errors)
    rows = []
    for i, name in enumerate(c.names):
        cells = []
        for key, est in e.items():
            err, beyond = c.error_pct(est)[i], abs(est.K[i] - c.true_K[i]) > 3 * est.sigma[i]
            style = f' style="color:{WARNING_COLOR}"' if beyond else ""
            cells.append(
                f'<td{style} data-error="{key}-{name}">{err:+.3f}</td><td>{est.sigma_pct[i]:.3f}</td>'
            )
        rows.append(f"<tr><td>{text_html(name)}</td>{''.join(cells)}</tr>")
    verdict = "biased" if c.dwh.biased else "fine"
    fields = {"iv": c.iv.iterations, "didim": c.didim.iterations}
    runs = (
        tr._("IV: {iv} simulations, DIDIM: {didim}; LS, IV and DIDIM agree within 3σ.", **fields)
        if c.agree()
        else tr._("IV: {iv} simulations, DIDIM: {didim}; LS, IV and DIDIM disagree.", **fields)
    )
    return (
        '<table style="font-size:0.85em;border-collapse:collapse;width:100%">'
        f"<tr><th align=left>K</th>{head}</tr>{''.join(rows)}</table>"
        f'<div style="font-size:0.85em" data-dwh="{verdict}">{text_html(runs)}<br>'
        f"{text_html(tr.text(c.dwh.summary()))}</div>"
    )


class ClosedLoopSection:
    """The compare button, its progress bar and the table; ``start`` is the lab's job starter."""

    def __init__(self, gui: viser.GuiApi, start: Callable[[], None], *, tr: Translator = ENGLISH) -> None:
        self.tr = tr
        gui.add_markdown(
            tr._(
                "On closed-loop data (folder 2: a PD tracking loop), compare least squares with the "
                "school's closed-loop estimators: IV (instruments from the simulated loop) and DIDIM (the "
                "simulated loop's torques fitted to the measured ones). Try a cutoff of 200 Hz."
            )
        )
        self.gui_run = gui.add_button(tr._("Compare LS, IV and DIDIM"), icon=viser.Icon.SCALE)
        self.gui_progress = gui.add_progress_bar(0.0, animated=False)
        self.gui_table = gui.add_html("")
        self.gui_run.on_click(lambda _: start())

    def show(self, c: Comparison) -> None:
        self.gui_table.content = comparison_html(c, self.tr)
