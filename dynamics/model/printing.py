"""LaTeX and MathML of the derivation's expressions, in the course note's symbols and term order.

The note writes each term as <factor><inertial parameter><function of q, q̇, q̈> (``2 l1 mx2 cos θ2 θ̇1``)
and orders terms as the parameters appear in χ = (zz1, mx1, m1, Ia1, zz2, mx2, m2, Ia2), friction last.
``note_latex`` prints any expression of the derivation that way, so a student can compare it with the
note line by line; the symbols' display forms come from the glossary.

MathML (for the browser, which renders it natively) is converted from that LaTeX by latex2mathml, so
both views come from one printer.
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.latex import LatexPrinter

from . import symbols as s
from .glossary import GLOSSARY
from .symbols import Sym

# Parameter order of the note: χ of eq. (3), the regrouped ones where the note puts them, friction last.
NOTE_ORDER: tuple[sp.Symbol, ...] = (
    s.zz1, s.mx1, s.m1, s.Ia1, s.Ja, s.zz2, s.mx2, s.MXa, s.m2, s.Ia2, *s.friction,
)  # fmt: skip
_CONSTANTS = {s.l1, s.g, s.n1, s.n2}
_PARAMS = set(NOTE_ORDER)
_STATE = {*s.q, *s.qd, *s.qdd}


class NotePrinter(LatexPrinter):
    """sympy's LaTeX printer with the glossary's symbols (θ1, zz1, F_{s1}...) and sgn for sign."""

    def _print_Symbol(self, expr: sp.Symbol, style: str = "plain") -> str:
        entry = GLOSSARY.get(expr.name)
        return entry.latex if entry else super()._print_Symbol(expr, style)

    def _print_Pow(self, expr: sp.Pow) -> str:
        # θ̇1² as {θ̇1}^2: the square sits after the dotted, subscripted symbol, not above it.
        base = expr.base
        if isinstance(base, sp.Symbol) and base.name in GLOSSARY and expr.exp.is_Integer and expr.exp > 0:
            return f"{{{self._print(expr.base)}}}^{{{expr.exp}}}"
        return super()._print_Pow(expr)

    def _print_sign(self, expr: Sym, exp: str | None = None) -> str:
        text = rf"\operatorname{{sgn}}({self._print(expr.args[0])})"
        return f"{text}^{{{exp}}}" if exp else text


def latex(expr: Sym) -> str:
    """LaTeX of any sympy object (expression, matrix) with the note's symbols."""
    return NotePrinter({"mul_symbol": None}).doprint(expr)


def factor_rank(f: Sym) -> tuple[int, str]:
    """Order of factors inside a term: constants, the parameter, trigonometric, θ̇, θ̈, sgn.

    Any other symbol that is not a joint variable (c1, c2, H11, the appendix's mr2, r1) stands where
    a parameter does: ``c2 sin(θ1+θ2)``, ``H11 θ̈1``.
    """
    base = f.as_base_exp()[0]
    if base in _CONSTANTS:
        return (0, base.name)
    if base in _PARAMS:
        return (1, f"{NOTE_ORDER.index(base):02d}")
    if base.is_Symbol and base not in _STATE:
        return (1, base.name)
    if isinstance(base, sp.sin | sp.cos):
        return (2, sp.srepr(base))
    if base in s.qd:
        return (3, base.name)
    if base in s.qdd:
        return (4, base.name)
    if isinstance(base, sp.sign):
        return (5, sp.srepr(base))
    return (6, sp.srepr(base))


def term_rank(term: Sym) -> tuple:
    """Order of terms: by the first parameter of χ they hold (c1, c2 where mx1, mx2 are); terms of
    lengths and angles alone first (``l1 sin θ1 + c2 sin(θ1+θ2)``)."""
    where = {s.c1: NOTE_ORDER.index(s.mx1), s.c2: NOTE_ORDER.index(s.mx2)}
    params = [NOTE_ORDER.index(f) if f in _PARAMS else where.get(f, -1) for f in term.free_symbols]
    return (min((i for i in params if i >= 0), default=-1), sp.default_sort_key(term))


def note_terms(expr: Sym) -> list[tuple[bool, Sym, list[Sym]]]:
    """The expanded terms of ``expr`` in the note's order, each as (negative, |coefficient|, factors
    in the note's order): what every printer of the note's form (LaTeX here, the answer syntax of the
    lessons) lays out."""
    out = []
    for term in sorted(sp.Add.make_args(sp.expand(expr)), key=term_rank):
        coeff, factors = term.as_coeff_mul()
        negative = bool(coeff.is_real and coeff < 0)
        out.append((negative, abs(coeff) if coeff.is_real else coeff, sorted(factors, key=factor_rank)))
    return out


def note_latex(expr: Sym) -> str:
    """LaTeX of an expression, expanded, terms ordered and written as the course note does.

    >>> from dynamics.model.derivation import derive
    >>> print(note_latex(derive()["H"][0, 1]))  # eq. (17): H12 = zz2 + l1 mx2 cos(θ2)
    \\mathit{zz}_{2} + l_{1} \\mathit{mx}_{2} \\cos{\\left(\\theta_{2} \\right)}
    """
    pr = NotePrinter({"mul_symbol": None})
    out = ""
    for i, (negative, coeff, factors) in enumerate(note_terms(expr)):
        pieces = [] if coeff == 1 and factors else [pr.doprint(coeff)]
        text = " ".join(pieces + [pr.doprint(f) for f in factors])
        if i == 0:
            out = f"-{text}" if negative else text
        else:
            out += f" - {text}" if negative else f" + {text}"
    return out or "0"


def mathml(tex: str, display: bool = True) -> str:
    """MathML of a LaTeX string (rendered natively by browsers; give them a math font)."""
    import latex2mathml.converter  # here: only the GUI needs MathML

    return latex2mathml.converter.convert(tex, display="block" if display else "inline")
