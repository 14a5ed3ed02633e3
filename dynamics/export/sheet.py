"""The one-page sheet: ``idm2r-sheet.typ`` and ``idm2r-sheet.pdf`` (A4), compiled by the ``typst``
package (no TeX). It holds the model's equations with the numbers in (each entry of H, C q̇, G and F as
a sum of number × function of the state, from the same expressions as the code), the base parameters
with what they stand for, and the parameter table with units."""

from __future__ import annotations

import sympy as sp

from ..model import symbols as s
from ..model._kernels import REGROUPED_TEXT
from ..model.glossary import GLOSSARY
from ..model.params import STANDARD_NAMES
from ..model.symbols import Sym
from .model import BASE_NAMES, Exportable
from .symbolic import functions

_STATE = {
    s.q1: "theta_1", s.q2: "theta_2", s.qd1: "dot(theta)_1", s.qd2: "dot(theta)_2",
    s.qdd1: "dot.double(theta)_1", s.qdd2: "dot.double(theta)_2",
}  # fmt: skip
SIGNIFICANT = 6  # digits of every number on the sheet


def figure(value: float) -> str:
    """A number in typst math at SIGNIFICANT digits: 0.0425, 2.5 dot 10^(-3)."""
    text = f"{value:.{SIGNIFICANT}g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        return f"{mantissa} dot 10^({int(exponent)})"
    return text


def _factor(e: Sym) -> str:
    if e in _STATE:
        return _STATE[e]
    if isinstance(e, sp.Pow) and e.exp.is_Integer:
        return f"{_factor(e.base)}^{int(e.exp)}"
    if isinstance(e, sp.cos | sp.sin):
        angle: Sym = e.args[0]
        inner = " + ".join(_STATE[a] for a in sp.Add.make_args(angle))
        return f"{type(e).__name__}({inner})"
    if isinstance(e, sp.sign):
        return f'op("sgn")({_STATE[e.args[0]]})'
    raise ValueError(f"no sheet form for {e}")


def terms(expr: Sym, values: dict[str, float]) -> list[tuple[float, str]]:
    """``expr`` with the numbers in, as (coefficient, function of the state) terms; a constant's
    function is ''."""
    numeric = sp.expand(expr.subs({s.by_name[n]: sp.Float(v, 17) for n, v in values.items()}))
    out: dict[str, float] = {}
    for term in sp.Add.make_args(numeric):
        coeff, rest = term.as_coeff_Mul()
        key = " ".join(_factor(f) for f in sp.Mul.make_args(rest)) if rest != 1 else ""
        out[key] = out.get(key, 0.0) + float(coeff)
    return [(c, f) for f, c in out.items() if c != 0.0]


def equation(lhs: str, expr: Sym, values: dict[str, float]) -> str:
    parts = []
    for i, (c, f) in enumerate(terms(expr, values)):
        sign = ("-" if c < 0 else "") if i == 0 else (" - " if c < 0 else " + ")
        parts.append(f"{sign}{figure(abs(c))}" + (f" {f}" if f else ""))
    return f"$ {lhs} = {''.join(parts) or '0'} $"


def _cell(text: str) -> str:
    return "[" + text.replace("\\", "\\\\").replace("[", "\\[").replace("]", "\\]").replace("#", "\\#") + "]"


def source(model: Exportable) -> str:
    f = {fn.name: fn for fn in functions()}
    v = model.values()
    H, c, G, F = f["H"].expr, f["coriolis"].expr, f["G"].expr, f["friction"].expr
    lines = [
        '#set page(paper: "a4", margin: 1.4cm)',
        "#set text(size: 9pt)",
        "#set par(spacing: 0.6em)",
        "= The inverse dynamic model of the 2R arm",
        f"Written by `python -m dynamics.export` from {_cell(model.source)}. SI units; "
        "θ1 from the horizontal, θ2 from link 1 (rad), torques in N·m.",
        "$ Gamma = H(theta) dot.double(theta) + C(theta, dot(theta)) dot(theta) + G(theta) + F(dot(theta)) "
        "= W(theta, dot(theta), dot.double(theta)) K $",
        "== The inertia matrix H (kg·m²)",
        equation("H_11", H[0, 0], v),
        equation("H_12 = H_21", H[0, 1], v),
        equation("H_22", H[1, 1], v),
        "== Coriolis and centrifugal torques C(θ, θ̇) θ̇",
        equation("(C dot(theta))_1", c[0], v),
        equation("(C dot(theta))_2", c[1], v),
        "== Gravity G and friction F",
        equation("G_1", G[0], v),
        equation("G_2", G[1], v),
        equation("F_1", F[0], v),
        equation("F_2", F[1], v),
        "== The base parameters K (eq. (35))",
        "#table(columns: 4, stroke: 0.4pt, inset: 3pt,",
        "  [*K*], [*value*], [*unit*], [*stands for*],",
    ]
    for n in BASE_NAMES:
        unit = GLOSSARY[n].unit if n in GLOSSARY else ""
        what = REGROUPED_TEXT.get(n, GLOSSARY[n].meaning if n in GLOSSARY else n)
        lines.append(f"  [{n}], [${figure(model.base[n])}$], {_cell(unit)}, {_cell(what)},")
    lines += [")", "== The parameters"]
    names = list(model.constants) + (list(STANDARD_NAMES) if model.params is not None else [])
    values = model.params.as_dict() if model.params is not None else model.constants
    lines += ["#table(columns: 8, stroke: 0.4pt, inset: 3pt,"]
    lines += ["  [*name*], [*value*], [*unit*], [*meaning*], [*name*], [*value*], [*unit*], [*meaning*],"]
    for n in names:
        e = GLOSSARY[n]
        lines.append(f"  [{n}], [${figure(values[n])}$], {_cell(e.unit)}, {_cell(e.meaning)},")
    if len(names) % 2:
        lines.append("  [], [], [], [],")
    lines.append(")")
    return "\n".join(lines) + "\n"


def pdf(typ: str) -> bytes:
    import typst  # here: only the sheet needs it

    return typst.compile(typ.encode("utf-8"), format="pdf")


def files(model: Exportable) -> dict[str, str | bytes]:
    typ = source(model)
    return {"idm2r-sheet.typ": typ, "idm2r-sheet.pdf": pdf(typ)}
