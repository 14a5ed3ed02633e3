"""sympy expressions built node by node from a parsed formula, and the way back to typed text.

``to_sympy`` constructs each node with sympy's classes (``Add``, ``Mul``, ``Pow``, ``sin``...): no string
ever reaches ``sympify`` or a parser. ``plain`` prints an expression in the syntax students type, so a
solution can be copied into the box (and the tests check that it is accepted).
"""

from __future__ import annotations

from fractions import Fraction

import sympy as sp
from sympy.printing.str import StrPrinter

from dynamics.model import symbols as s
from dynamics.model.printing import note_terms
from dynamics.model.symbols import Sym

from .names import SYMBOL_NAMES, typed_of, unicode_of
from .parse import Node

_FUNCS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "sqrt": sp.sqrt, "abs": sp.Abs, "sign": sp.sign}


def symbol(name: str) -> Sym:
    """The sympy symbol of a canonical name (the derivation's own)."""
    found = s.by_name.get(name)
    if found is None:
        raise KeyError(f"no symbol for {name!r}")
    return found


def symbol_table() -> dict[str, Sym]:
    """Every canonical name with its symbol."""
    return {name: symbol(name) for name in SYMBOL_NAMES}


def _rational(value: Fraction) -> Sym:
    return sp.Rational(value.numerator, value.denominator)


def to_sympy(node: Node, symbols: dict[str, Sym] | None = None) -> Sym:
    """The sympy expression of a parsed formula; ``symbols`` maps canonical names to what they stand for."""
    table = symbols if symbols is not None else symbol_table()

    def build(n: Node) -> Sym:
        op, args = n.op, n.args
        if op == "num":
            return _rational(args[0])
        if op == "sym":
            return table[args[0]]
        if op == "const":
            return sp.pi
        if op == "neg":
            return sp.Mul(sp.Integer(-1), build(args[0]))
        if op == "add":
            return sp.Add(build(args[0]), build(args[1]))
        if op == "sub":
            return sp.Add(build(args[0]), sp.Mul(sp.Integer(-1), build(args[1])))
        if op == "mul":
            return sp.Mul(build(args[0]), build(args[1]))
        if op == "div":
            return sp.Mul(build(args[0]), sp.Pow(build(args[1]), sp.Integer(-1)))
        if op == "pow":
            return sp.Pow(build(args[0]), _rational(args[1]))
        if op == "call":
            return _FUNCS[args[0]](build(args[1]))
        raise ValueError(f"unknown node {op!r}")  # cannot happen: the parser makes only the ops above

    return build(node)


_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


class _PlainPrinter(StrPrinter):
    """sympy's str printer with the names students type (theta1, thd1), ``^`` and ``sgn``."""

    unicode = False

    def _print_Symbol(self, expr: Sym) -> str:
        return unicode_of(expr.name) if self.unicode else typed_of(expr.name)

    def _print_Pow(self, expr: sp.Pow, rational: bool = False) -> str:
        base, exp = expr.args
        if self.unicode and exp.is_Integer and exp > 0 and (base.is_Symbol or base.is_Function):
            return self._print(base) + str(exp).translate(_SUPERSCRIPT)
        return super()._print_Pow(expr, rational).replace("**", "^")


class _PrettyPrinter(_PlainPrinter):
    unicode = True

    def _print_sign(self, expr: Sym) -> str:
        return f"sgn({self._print(expr.args[0])})"


def pretty(expr: Sym) -> str:
    """As :func:`plain`, in the note's symbols, for messages: ``l1 mx2 sin(θ2) θ̇2²``.

    >>> from dynamics.model.derivation import derive
    >>> pretty(derive()["coriolis"][1])
    'l1 mx2 sin(θ2) θ̇1²'
    """
    return plain(expr, _PrettyPrinter({"order": "none"}), " ")


def plain(expr: Sym, printer: StrPrinter | None = None, times: str = "*") -> str:
    """An expression in the syntax of the answer box, expanded and in the note's order of terms.

    >>> from dynamics.model.derivation import derive
    >>> plain(derive()["zG2"])
    'l1*sin(theta1) + c2*sin(theta1 + theta2)'
    >>> plain(derive()["H"][0, 1])
    'zz2 + l1*mx2*cos(theta2)'
    """
    printer = printer or _PlainPrinter({"order": "none"})
    out = ""
    for i, (negative, coeff, factors) in enumerate(note_terms(expr)):
        text = _term_text(coeff, factors, printer, times)
        if i == 0:
            out = f"-{text}" if negative else text
        else:
            out += f" - {text}" if negative else f" + {text}"
    return out or "0"


def _term_text(coeff: Sym, factors: list[Sym], printer: StrPrinter, times: str) -> str:
    """One term, numerator then ``/`` denominator (``mx1/m1``, ``Ia1*n1^2*thd1^2/2``)."""
    over = [f for f in factors if f.is_Pow and f.exp.is_negative]
    top = [printer.doprint(f) for f in factors if f not in over]
    bottom = [printer.doprint(1 / f) for f in over]
    if isinstance(coeff, sp.Rational):
        top = ([str(coeff.p)] if coeff.p != 1 else []) + top
        bottom = ([str(coeff.q)] if coeff.q != 1 else []) + bottom
    elif coeff != 1:
        top = [printer.doprint(coeff), *top]
    text = times.join(top) or "1"
    if bottom:
        text += "/" + (bottom[0] if len(bottom) == 1 else "(" + times.join(bottom) + ")")
    return text


def readable(expr: Sym) -> str:
    """A student's formula as it was read, in the note's symbols, not expanded (``θ̇1² zz1/2``)."""
    return _PrettyPrinter({"order": "none"}).doprint(expr)
