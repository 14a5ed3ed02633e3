"""The equations beside the numbers: Γ1 and Γ2 as in eq. (24), each part in its bar's colour, and H(q).

Every formula is printed from ``dynamics.model.derivation`` by ``dynamics.model.printing`` (never a retyped
string)
and rendered as MathML, which browsers draw natively. The formulas and their values are separate page
elements: the formulas are sent once (again only when a switch changes which parts are shown), and a
render sends only a small table of numbers, laid over the formulas' last column (rows of one fixed
height in both), so that the browser never lays out the MathML again while the sliders move.
"""

from __future__ import annotations

import html
from functools import cache

import sympy as sp
import viser

from dynamics.model import symbols as s
from dynamics.model.arrays import Array
from dynamics.model.cache import stored
from dynamics.model.derivation import derive
from dynamics.model.note_forms import PRINTED, TEXT_SLIPS
from dynamics.model.printing import mathml, note_latex
from lessons.i18n import DEFAULT, ENGLISH, N_, Translator
from lessons.speech import number_label, speak, speak_all, value_label
from lessons.wrap import lines, wrapped

from ...readout import PARTS, Readout
from ...theme import PART_COLORS, torque

APP = ("app", "lessons", "dynamics")  # the code its MathML is computed from (dynamics.model.cache)

_H = sp.Matrix([[sp.Symbol("H11"), sp.Symbol("H12")], [sp.Symbol("H12"), sp.Symbol("H22")]])
EQ_NUMBER = {
    (True, True): "(24)",
    (True, False): "(23)",
    (False, True): N_("(30), no gravity"),  # translated where shown, as the others
    (False, False): "(25)",
}


def part_latex(part: str, joint: int) -> str:
    """LaTeX of one part of Γ_joint, as the derivation gives it (inertial written with H's entries)."""
    d = derive()
    expr = (_H * sp.Matrix(s.qdd))[joint] if part == "inertial" else d[part][joint]
    return note_latex(expr)


@stored("app.part_mathml", APP)
def part_mathml(part: str, joint: int) -> tuple[str, str, int]:
    """(sign, MathML, lines) of one part of Γ_joint, leading minus pulled out so rows read '+ …' or
    '− …'. A part wider than the formulas' column holds with presentation mode's larger text (Γ1's
    gravity) is broken between its terms into lines of one row each, continued lines starting with
    their sign: a browser does not break MathML."""
    tex = part_latex(part, joint)
    sign, tex = ("−", tex[1:]) if tex.startswith("-") else ("+", tex)
    rows = lines(tex)
    if len(rows) > 1:
        tex = r"\begin{array}{l} " + r" \\ ".join(rows) + r" \end{array}"
    return sign, mathml(tex, display=False), len(rows)


def row_height(n_lines: int) -> str:
    """The style of a row of ``n_lines`` lines, the same in the formulas' table and the values' one."""
    return "" if n_lines == 1 else f"height:calc({n_lines}*var(--idm-row))"


@cache
def gamma_mathml(joint: int) -> str:
    return mathml(rf"\Gamma_{{{joint + 1}}} =", display=False)


def shown_parts(gravity: bool, friction: bool) -> tuple[str, ...]:
    """The parts of eq. (24) that the switches keep (eq. (23) without friction, (25) in the plane)."""
    return tuple(p for p in PARTS if (gravity or p != "gravity") and (friction or p != "friction"))


def formulas_html(joint: int, gravity: bool, friction: bool, language: str = DEFAULT) -> str:
    """Γ_joint, one row a part in its colour, and an empty last column where the values go; each
    formula spoken in ``language`` (``lessons.speech``)."""
    rows = []
    for k, part in enumerate(shown_parts(gravity, friction)):
        sign, formula, n_lines = part_mathml(part, joint)
        lead = speak(gamma_mathml(joint), language) if k == 0 else ""
        op = "" if k == 0 and sign == "+" else sign
        rows.append(
            f'<tr style="color:{PART_COLORS[part]};{row_height(n_lines)}"><td style="color:#222">{lead}</td>'
            f"<td>{op}</td>"
            f'<td class="idm-eq">{speak(formula, language)}</td><td class="idm-slot"></td></tr>'
        )
    rows.append(
        f'<tr><td></td><td>=</td><td style="font-size:0.85em">Γ{joint + 1}, N·m</td>'
        '<td class="idm-slot"></td></tr>'
    )
    return f'<table class="idm-rows">{"".join(rows)}</table>'


def values_html(r: Readout, joint: int, language: str = DEFAULT) -> str:
    """The values of ``formulas_html``'s rows, in a table laid over its last column; each said with its
    unit in ``language`` (``aria-label``)."""
    parts = shown_parts(r.state.gravity, r.state.friction)
    heights = [part_mathml(part, joint)[2] for part in parts]
    rows = ["<tr>" if n == 1 else f'<tr style="{row_height(n)}">' for n in heights]
    shown = [torque(float(r.parts[part][joint])) for part in parts]
    cells = [
        f'{row}<td class="idm-values" data-quantity="eq-{part}{joint + 1}" style="color:{PART_COLORS[part]}" '
        f'aria-label="{number_label(value, "N·m", language)}">{value}</td></tr>'
        for part, row, value in zip(parts, rows, shown, strict=True)
    ]
    total = torque(float(r.total[joint]))
    said = number_label(total, "N·m", language)
    cells.append(f'<tr><td class="idm-values" aria-label="{said}"><b>{total}</b></td></tr>')
    n = sum(heights) + 1  # the rows' height in lines: the overlay is pulled up by all of it
    return f'<table class="idm-rows idm-overlay" style="--idm-n:{n}">{"".join(cells)}</table>'


@stored("app.inertia_mathml", APP)
def inertia_mathml() -> dict[str, str]:
    """MathML of H11, H12, H22, eq. (17), in the note's term order."""
    H = derive()["H"]
    out = {}
    for i, j in ((0, 0), (0, 1), (1, 1)):
        lhs, rhs = f"H_{{{i + 1}{j + 1}}}", note_latex(H[i, j])
        out[f"H{i + 1}{j + 1}"] = mathml(wrapped(lhs, [rhs]) or f"{lhs} = {rhs}")  # H11: broken in two
    return out


@stored("app.note_slip_mathml", APP)
def note_slip_mathml() -> tuple[str, ...]:
    """MathML of each quantity the printed note got wrong (``dynamics.model.note_forms.PRINTED``'s slips)."""
    return tuple(mathml(e.quantity, display=False) for e in PRINTED if e.verdict == "slip")


def note_comparison_html(tr: Translator = ENGLISH) -> str:
    """Where the course note as printed differs from the derivation (``dynamics.model.note_forms``), in
    the page's language (the remarks are the checker's catalogue's)."""
    slips = [e for e in PRINTED if e.verdict == "slip"]
    items = []
    for e, formula in zip(slips, note_slip_mathml(), strict=True):
        where, remark = html.escape(tr._("eq. {number}", number=e.eq)), html.escape(tr._(e.remark))
        items.append(f"<li><b>{where}</b>, {formula}: {remark}</li>")
    for where, text in TEXT_SLIPS:
        items.append(f"<li><b>{html.escape(tr._(where))}</b>: {html.escape(tr._(text))}</li>")
    n_extraction = sum(e.verdict == "extraction" for e in PRINTED)
    intro = tr._(
        "Every equation was derived again with sympy. Where the printed note differs from the derivation:"
    )
    rest = tr.n_(
        "{n} more equation differs in our copy only where its text extraction lost a superscript or a dot.",
        "{n} more equations differ in our copy only where its text extraction lost a superscript or a dot.",
        n_extraction,
    )
    return f'<div style="font-size:0.85em"><p>{intro}</p><ul>{"".join(items)}</ul><p>{rest}</p></div>'


def inertia_values_html(H: Array, language: str = DEFAULT) -> str:
    """H11, H12, H22 now, said with their unit in ``language`` (one ``role="math"`` element)."""
    shown = [(f"H{i + 1}{j + 1}", f"{H[i, j]:.5f}") for i, j in ((0, 0), (0, 1), (1, 1))]
    said = ", ".join(value_label(name, value, "kg·m²", language) for name, value in shown)
    text = ", ".join(f"{name} = {value}" for name, value in shown)
    return f'<div class="idm-values" data-quantity="H" role="math" aria-label="{said}">{text}</div>'


class EquationPanel:
    """The equations of one session and the values under them."""

    def __init__(self, gui: viser.GuiApi, *, tr: Translator = ENGLISH) -> None:
        self.tr = tr
        self._switches: tuple[bool, bool] | None = None
        with gui.add_folder(tr._("Equations")):
            self.gui_title = gui.add_markdown("")
            self.gui_formulas, self.gui_values = [], []
            for _ in (0, 1):
                self.gui_formulas.append(gui.add_html(""))
                self.gui_values.append(gui.add_html(""))
            gui.add_markdown(tr._("**Inertia matrix H(θ2)**, eq. (17), kg·m²:"))
            self.gui_H = {
                name: gui.add_html(f'<div class="idm-eq">{speak(m, tr.language)}</div>')
                for name, m in inertia_mathml().items()
            }
            self.gui_H_values = gui.add_html("")
            with gui.add_folder(tr._("The course note vs the derivation"), expand_by_default=False):
                gui.add_html(speak_all(note_comparison_html(tr), tr.language))

    def render(self, r: Readout) -> None:
        st = r.state
        switches = (st.gravity, st.friction)
        if switches != self._switches:
            self.gui_title.content = self.tr._(
                "**Joint torques**, eq. {number}, with their values now (N·m):",
                number=self.tr._(EQ_NUMBER[switches]),
            )
            for j in (0, 1):
                self.gui_formulas[j].content = formulas_html(j, *switches, self.tr.language)
            self._switches = switches
        for j in (0, 1):
            self.gui_values[j].content = values_html(r, j, self.tr.language)
        self.gui_H_values.content = inertia_values_html(r.H, self.tr.language)
