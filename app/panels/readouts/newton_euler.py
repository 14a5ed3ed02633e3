"""The Newton–Euler view: the recursion as a table, each quantity with its formula and its value now,
and Γ by both routes side by side with their difference.

The formulas are ``dynamics.model.newton_euler.derive()``'s, printed by ``dynamics.model.printing`` and
converted to
MathML once (cached, shared by every tab); a render sends only the small value cells. The numbers are
``dynamics.model.newton_euler.recursion`` at the sliders' state, and the Lagrange torques ``dynamics.idm``.
"""

from __future__ import annotations

import html
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext

import numpy as np
import viser

from dynamics import idm
from dynamics.model.cache import stored
from dynamics.model.newton_euler import STEPS, derive, recursion
from dynamics.model.printing import mathml, note_latex
from dynamics.model.symbols import Sym
from lessons.i18n import ENGLISH, N_, Translator
from lessons.speech import speak
from lessons.wrap import wrapped

from ...readout import Readout
from ...theme import torque

APP = ("app", "lessons", "dynamics")  # the code its MathML is computed from (dynamics.model.cache)

PHASES = {  # the folders' titles, translated where shown
    "forward": N_("Forward, base to tip: how each link moves"),
    "link": N_("Each link: Newton's and Euler's equations about O_j"),
    "backward": N_("Backward, tip to base: what each joint transmits"),
    "torque": N_("The torques"),
}


def vector_latex(v: Sym) -> str:
    """A column of expressions, each in the note's form."""
    return r"\begin{bmatrix} " + r" \\ ".join(note_latex(e) for e in v) + r" \end{bmatrix}"


def step_latex(lhs: str, v: Sym) -> str:
    """'lhs = column', or one named row per component (long ones broken between their terms) when the
    column is wider than the side panel holds with presentation mode's larger text (¹n₁ and Γ were two
    and three panels wide)."""
    return wrapped(lhs, [note_latex(e) for e in v]) or f"{lhs} = {vector_latex(v)}"


@stored("app.step_mathml", APP)
def step_mathml() -> dict[str, str]:
    """MathML of every step (``step_latex``), from the derivation (built once per process)."""
    d = derive()
    return {st.key: mathml(step_latex(st.latex, d[st.key])) for st in STEPS}


def number(value: float) -> str:
    """A component as the table shows it: 4 decimals, a plain 0 for zero, never "-0.0000"."""
    return "0" if value == 0 else torque(value)


def value_html(key: str, value: np.ndarray, unit: str) -> str:
    cells = ", ".join(number(float(v)) for v in value)
    return f'<div class="idm-values" data-quantity="ne-{key}">= [{cells}] {unit}</div>'


def comparison_html(lagrange: np.ndarray, newton: np.ndarray, tr: Translator = ENGLISH) -> str:
    """Γ by both routes and their difference, joint by joint."""
    rows = []
    for j in (0, 1):
        diff = float(newton[j] - lagrange[j])
        rows.append(
            f"<tr><td>Γ{j + 1}</td>"
            f'<td data-quantity="lagrange-Gamma{j + 1}" style="text-align:right">{torque(lagrange[j])}</td>'
            f'<td data-quantity="ne-Gamma{j + 1}" style="text-align:right">{torque(newton[j])}</td>'
            f'<td data-quantity="diff-Gamma{j + 1}" style="text-align:right">{diff:+.1e}</td></tr>'
        )
    return (
        '<table class="idm-values" style="border-collapse:collapse;width:100%">'
        '<tr><th style="text-align:left">N·m</th><th>Lagrange</th><th>Newton–Euler</th>'
        "<th>" + tr._("difference") + "</th></tr>" + "".join(rows) + "</table>"
    )


class NewtonEulerPanel:
    """The recursion of one session: static formulas, live values."""

    def __init__(
        self,
        gui: viser.GuiApi,
        atomic: Callable[[], AbstractContextManager[None]] = nullcontext,
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.tr = tr
        self._atomic = atomic  # one wake-up of the websocket for all of a render's updates
        gui.add_markdown(
            tr._(
                "The same torques by a second route: the **recursive Newton–Euler algorithm**, with the "
                "note's frames and parameters. Vectors are in their link's frame (a leading superscript); "
                "values at the sliders' state, with the plane and friction switches."
            )
        )
        self.gui_compare = gui.add_html("")
        formulas = step_mathml()
        self.gui_values: dict[str, viser.GuiHtmlHandle] = {}
        self._shown: dict[str, str] = {}
        for phase, title in PHASES.items():
            with gui.add_folder(tr._(title)):
                for st in (s for s in STEPS if s.phase == phase):
                    said = html.escape(
                        tr._(st.title), quote=True
                    )  # the step's words: the checker's catalogue
                    formula = speak(formulas[st.key], tr.language)
                    gui.add_html(f'<div class="idm-eq" title="{said}">{formula}</div>')
                    self.gui_values[st.key] = gui.add_html("")

    def render(self, r: Readout) -> None:
        with self._atomic():
            self._render(r)

    def _render(self, r: Readout) -> None:
        st = r.state
        q, qd, qdd = st.arrays()
        values = recursion(q, qd, qdd, st.params, st.gravity, st.friction)
        lagrange = idm(q, qd, qdd, st.params, st.gravity, st.friction)
        self.gui_compare.content = comparison_html(lagrange, values["Gamma"], self.tr)
        for info in STEPS:
            html = value_html(info.key, values[info.key], info.unit)
            if self._shown.get(info.key) != html:  # send only the cells that changed
                self.gui_values[info.key].content = html
                self._shown[info.key] = html
