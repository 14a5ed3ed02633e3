"""The Properties view: Ḣ − 2C with the current numbers (skew-symmetric for the breakdown's C, not for a
second C with the same C q̇), the power of C q̇ (½ q̇ᵀḢ q̇, not zero) beside that of (C − ½Ḣ)q̇ (zero),
and the power balance q̇ᵀΓ = dE/dt + dU/dt + q̇ᵀF, live during a motion.

Formulas from ``dynamics.model.properties_form`` as MathML, built once; numbers from
``dynamics.model.properties``
at the session's state. The balance is also drawn over the last seconds of the session's renders, so a
motion played in the Motion tab shows both sides following each other (the chart is resent at most a few
times per second: each update carries the whole window).
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from functools import cache

import numpy as np
import viser
import viser.uplot

from dynamics import coriolis_matrix, skew_test
from dynamics.model.cache import stored
from dynamics.model.printing import mathml, note_latex
from dynamics.model.properties import coriolis_matrix_alt, coriolis_powers, power_balance
from dynamics.model.properties_form import LATEX, properties
from lessons.i18n import DEFAULT, ENGLISH, N_, Translator
from lessons.speech import speak
from lessons.wrap import matrix_rows, wrapped

from ...readout import Readout
from ...theme import TOTAL_COLOR, torque
from ..charts import Chart

APP = ("app", "lessons", "dynamics")  # the code its MathML is computed from (dynamics.model.cache)

HISTORY = 300  # renders kept for the chart
CHART_PERIOD = 0.25  # s between chart updates
CORIOLIS_POWERS = (  # (key of coriolis_powers, step of properties_form whose formula labels it)
    ("coriolis", "P_C"),
    ("half_Hdot", "P_Hdot"),
    ("rest", "P_C_rest"),
)
POWER_TERMS = (  # the labels translated where shown
    ("motors", N_("q̇ᵀΓ, the motors")),
    ("kinetic", "dE/dt"),
    ("potential", "dU/dt"),
    ("friction", N_("q̇ᵀF, friction")),
)


def matrix_latex(M) -> str:
    """A matrix with each entry in the note's form."""
    rows = (" & ".join(note_latex(M[i, j]) for j in range(M.shape[1])) for i in range(M.shape[0]))
    return r"\begin{bmatrix} " + r" \\ ".join(rows) + r" \end{bmatrix}"


def formula_latex(lhs: str, M) -> str:
    """'lhs = matrix', or entry by entry (lhs_ij = ..., long entries broken between their terms) when
    the matrix is wider than the side panel holds with presentation mode's larger text: a browser does
    not break MathML, and Ḣ − 2C's entry 12 ran past the panel's edge."""
    entries = [[note_latex(M[i, j]) for j in range(M.shape[1])] for i in range(M.shape[0])]
    return matrix_rows(lhs, entries) or f"{lhs} = {matrix_latex(M)}"


@stored("app.formula_mathml", APP)
def formula_mathml() -> dict[str, str]:
    """MathML of each property's formula (see ``formula_latex``)."""
    d = properties()
    return {key: mathml(formula_latex(LATEX[key], d[key])) for key in ("C", "Hdot", "N", "C_alt", "N_alt")}


@stored("app.coriolis_power_mathml", APP)
def coriolis_power_mathml() -> dict[str, str]:
    """MathML of each power's name and formula, 'lhs = expression' (the rest: '= 0', as derived), broken
    between its terms when wider than the panel holds beside its value."""
    d = properties()
    out = {}
    for key, step in CORIOLIS_POWERS:
        lhs, rhs = LATEX[step], note_latex(d[step])
        out[key] = mathml(wrapped(lhs, [rhs]) or f"{lhs} = {rhs}", display=False)
    return out


def coriolis_power_html(w: dict[str, np.ndarray], language: str = DEFAULT) -> str:
    """The three powers now, in W: the first two equal and not zero, the third zero to rounding (each
    formula spoken in ``language``)."""
    m = coriolis_power_mathml()
    rows = "".join(
        f'<tr><td class="idm-eq">{speak(m[key], language)}</td>'
        f'<td data-quantity="power-{key}" style="text-align:right;padding-left:8px">'
        f"{float(w[key]):+.3e}</td></tr>"
        for key, _ in CORIOLIS_POWERS
    )
    head = '<table class="idm-values" style="border-collapse:collapse"><tr><th></th><th>W</th></tr>'
    return head + rows + "</table>"


@cache
def balance_mathml() -> str:
    return mathml(r"\dot q^{T}\,\Gamma = \frac{dE}{dt} + \frac{dU}{dt} + \dot q^{T} F")


def matrix_html(M: np.ndarray, name: str) -> str:
    """A 2 x 2 matrix of numbers, each cell findable by ``data-quantity="{name}-ij"``."""
    rows = "".join(
        "<tr>"
        + "".join(
            f'<td data-quantity="{name}-{i + 1}{j + 1}" style="text-align:right;padding:0 8px">'
            f"{torque(float(M[i, j]))}</td>"
            for j in (0, 1)
        )
        + "</tr>"
        for i in (0, 1)
    )
    return f'<table class="idm-values" style="border-collapse:collapse">{rows}</table>'


def skew_html(N: np.ndarray, name: str, tr: Translator = ENGLISH) -> str:
    """What makes the matrix skew-symmetric, or not: its diagonal and N12 + N21."""
    sym = float(N[0, 1] + N[1, 0])
    skew = abs(sym) + abs(float(N[0, 0])) + abs(float(N[1, 1])) <= 1e-12 * (1 + np.abs(N).max())
    if np.abs(N).max() < 1e-12:  # sin θ2 = 0, or the arm still: every entry vanishes, nothing to see
        verdict = tr._("all zero at this state (θ2 at 0° or 180°, or no speed): move θ2 and a speed")
    else:
        verdict = tr._("skew-symmetric") if skew else tr._("<b>not</b> skew-symmetric")
    total = f"{sym:+.1e}"
    said = tr._(
        "diagonal {d11}, {d22}; entry 12 + entry 21 = {sum}: {verdict}",
        d11=torque(float(N[0, 0])), d22=torque(float(N[1, 1])), sum=total, verdict=verdict,
    )  # fmt: skip
    return f'<div class="idm-values" data-quantity="{name}-verdict">{said}</div>'


def balance_html(b: dict[str, np.ndarray], tr: Translator = ENGLISH) -> str:
    rows = [
        f'<tr><td>{tr._(label)}</td><td data-quantity="power-{key}" style="text-align:right">'
        f"{torque(float(b[key]))}</td></tr>"
        for key, label in POWER_TERMS
    ]
    right = float(b["kinetic"] + b["potential"] + b["friction"])
    rows.append(
        f'<tr><td>dE/dt + dU/dt + q̇ᵀF</td><td data-quantity="power-sum" style="text-align:right">'
        f"{torque(right)}</td></tr>"
    )
    rows.append(
        f'<tr><td>q̇ᵀΓ − (dE/dt + dU/dt + q̇ᵀF)</td><td data-quantity="power-residual" '
        f'style="text-align:right">{float(b["residual"]):+.1e}</td></tr>'
    )
    head = '<table class="idm-values" style="border-collapse:collapse;width:100%">'
    return head + f"<tr><th align=left>W</th><th></th></tr>{''.join(rows)}</table>"


class PropertiesPanel:
    """The properties of one session's model, at its state."""

    def __init__(
        self,
        gui: viser.GuiApi,
        atomic: Callable[[], AbstractContextManager[None]] = nullcontext,
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.tr = tr
        self._atomic = atomic  # one wake-up of the websocket for all of a render's updates
        m = {key: speak(formula, tr.language) for key, formula in formula_mathml().items()}
        now_units = tr._("Now (N·m·s/rad):")
        with gui.add_folder(tr._("Ḣ − 2C is skew-symmetric")):
            gui.add_markdown(tr._("With the C of the breakdown, from the Christoffel symbols of H:"))
            for key in ("C", "Hdot", "N"):
                gui.add_html(f'<div class="idm-eq">{m[key]}</div>')
            gui.add_markdown(now_units)
            self.gui_N = gui.add_html("")
        with gui.add_folder(tr._("C is not unique")):
            gui.add_markdown(
                tr._(
                    "Another C with the same C q̇ — the same torques — read off the Lagrange equation "
                    "term by term. Ḣ − 2C' is not skew-symmetric:"
                )
            )
            for key in ("C_alt", "N_alt"):
                gui.add_html(f'<div class="idm-eq">{m[key]}</div>')
            gui.add_markdown(now_units)
            self.gui_N_alt = gui.add_html("")
            self.gui_Cqd = gui.add_html("")
        with gui.add_folder(tr._("The power of C q̇ is not zero")):
            gui.add_markdown(
                tr._(
                    "The skew-symmetry gives q̇ᵀ(Ḣ − 2C)q̇ = 0, so the motors give the Coriolis and "
                    "centrifugal torques the power q̇ᵀC q̇ = ½ q̇ᵀḢ q̇: the kinetic energy ½ q̇ᵀH q̇ changes "
                    "as H(θ2) does. "
                    "What does no work is (C − ½Ḣ)q̇. Now (move θ̇2 to make Ḣ non-zero):"
                )
            )
            self.gui_coriolis_power = gui.add_html("")
        with gui.add_folder(tr._("Power balance")):
            gui.add_html(f'<div class="idm-eq">{speak(balance_mathml(), tr.language)}</div>')
            gui.add_markdown(
                tr._("At this state; play a motion in the {tab} tab and watch it hold:", tab=tr._("Motion"))
            )
            self.gui_balance = gui.add_html("")
            series = (
                viser.uplot.Series(label="t [s]"),
                viser.uplot.Series(label="q̇ᵀΓ", stroke=TOTAL_COLOR, width=2.5),
                viser.uplot.Series(label="dE/dt + dU/dt + q̇ᵀF", stroke="#e8590c", width=1.5, dash=(6, 4)),
                viser.uplot.Series(label="dE/dt", stroke="#1f77b4", width=1),
                viser.uplot.Series(label="dU/dt", stroke="#2ca02c", width=1),
                viser.uplot.Series(label="q̇ᵀF", stroke="#d62728", width=1),
            )
            # Live: its x slides with every render (the last HISTORY), so no zoom, and no drag (WCAG 2.5.7).
            self.gui_chart = Chart(
                gui, tuple(np.zeros(2) for _ in series), series, title=tr._("power [W], the last renders"),
                scales={"x": viser.uplot.Scale(time=False, auto=True)}, aspect=2.0, tr=tr, zoom=False,
            )  # fmt: skip
        self._start = time.monotonic()
        self._history: deque[tuple[float, ...]] = deque(maxlen=HISTORY)
        self._last_chart = 0.0

    def render(self, r: Readout) -> None:
        with self._atomic():
            self._render(r)

    def _render(self, r: Readout) -> None:
        st = r.state
        q, qd, qdd = st.arrays()
        p = st.params
        N = skew_test(q, qd, p)
        N_alt = skew_test(q, qd, p, "alternative")
        self.gui_N.content = matrix_html(N, "skew") + skew_html(N, "skew", self.tr)
        self.gui_N_alt.content = matrix_html(N_alt, "skew-alt") + skew_html(N_alt, "skew-alt", self.tr)
        Cqd = coriolis_matrix(q, qd, p) @ qd
        Cqd_alt = coriolis_matrix_alt(q, qd, p) @ qd
        self.gui_Cqd.content = (
            f'<div class="idm-values">C q̇ = [{torque(Cqd[0])}, {torque(Cqd[1])}], C\' q̇ = '
            f'[<span data-quantity="Cqd-alt">{torque(Cqd_alt[0])}, {torque(Cqd_alt[1])}</span>] N·m</div>'
        )
        self.gui_coriolis_power.content = coriolis_power_html(coriolis_powers(q, qd, p), self.tr.language)
        b = power_balance(q, qd, qdd, p, st.gravity, st.friction)
        self.gui_balance.content = balance_html(b, self.tr)
        now = time.monotonic()
        right = float(b["kinetic"] + b["potential"] + b["friction"])
        self._history.append(
            (
                now - self._start,
                float(b["motors"]),
                right,
                *(float(b[k]) for k in ("kinetic", "potential", "friction")),
            )
        )
        if now - self._last_chart >= CHART_PERIOD and len(self._history) >= 2:
            self._last_chart = now
            columns = np.array(self._history).T
            self.gui_chart.data = tuple(np.ascontiguousarray(c) for c in columns)
