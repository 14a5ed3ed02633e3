"""sympy expressions built node by node from a parsed formula, and the way back to typed text.

``to_sympy`` constructs each node with sympy's classes (``Add``, ``Mul``, ``Pow``, ``sin``...): no string
ever reaches ``sympify`` or a parser. ``plain`` prints an expression in the syntax students type, so a
solution can be copied into the box (and the tests check that it is accepted).
"""

from __future__ import annotations

from fractions import Fraction

import sympy as sp
from sympy.printing.str import StrPrinter

from .names import PARAM_NAMES, STATE_NAMES, typed_of, unicode_of
from .parse import Node

_FUNCS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "sqrt": sp.sqrt, "abs": sp.Abs, "sign": sp.sign}


def _appendix_symbols() -> dict[str, sp.Symbol]:
    # As in dynamics.derivation.appendix: same names and assumptions, so sympy takes them as equal.
    mr2, r1 = sp.symbols("mr2 r1", positive=True)
    return {"mr2": mr2, "r1": r1}


def symbol(name: str) -> sp.Symbol:
    """The sympy symbol of a canonical name (the derivation's own)."""
    from dynamics import symbols as s

    found = s.by_name.get(name) or _appendix_symbols().get(name)
    if found is None:
        raise KeyError(f"no symbol for {name!r}")
    return found


def symbol_table() -> dict[str, sp.Symbol]:
    """Every canonical name with its symbol."""
    return {name: symbol(name) for name in (*STATE_NAMES, *PARAM_NAMES)}


def _rational(value: Fraction) -> sp.Rational:
    return sp.Rational(value.numerator, value.denominator)


def to_sympy(node: Node, symbols: dict[str, sp.Basic] | None = None) -> sp.Expr:
    """The sympy expression of a parsed formula; ``symbols`` maps canonical names to what they stand for."""
    table = symbols if symbols is not None else symbol_table()

    def build(n: Node) -> sp.Expr:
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

    def _print_Symbol(self, expr: sp.Symbol) -> str:
        return unicode_of(expr.name) if self.unicode else typed_of(expr.name)

    def _print_Pow(self, expr: sp.Pow, rational: bool = False) -> str:
        base, exp = expr.args
        if self.unicode and exp.is_Integer and exp > 0 and (base.is_Symbol or base.is_Function):
            return self._print(base) + str(exp).translate(_SUPERSCRIPT)
        return super()._print_Pow(expr, rational).replace("**", "^")


class _PrettyPrinter(_PlainPrinter):
    unicode = True

    def _print_sign(self, expr: sp.Expr) -> str:
        return f"sgn({self._print(expr.args[0])})"


def _factor_rank(f: sp.Expr) -> tuple[int, str]:
    """Factors in the note's order: number, constants, the parameter, trigonometric, θ̇, θ̈, sgn."""
    from dynamics import symbols as s
    from dynamics.printing import NOTE_ORDER

    base = f.as_base_exp()[0]
    if base in (s.l1, s.g, s.n1, s.n2):
        return (0, base.name)
    if base in NOTE_ORDER:
        return (1, f"{NOTE_ORDER.index(base):02d}")
    if base.is_Symbol and base not in (*s.q, *s.qd, *s.qdd):  # c1, c2, mr2, r1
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


def _term_rank(term: sp.Expr) -> tuple:
    from dynamics import symbols as s
    from dynamics.printing import NOTE_ORDER

    # c1, c2 sit where mx1, mx2 do; terms of lengths and angles alone come first (l1 sin θ1 + ...).
    where = {s.c1: NOTE_ORDER.index(s.mx1), s.c2: NOTE_ORDER.index(s.mx2)}
    params = [NOTE_ORDER.index(f) if f in NOTE_ORDER else where.get(f, -1) for f in term.free_symbols]
    params = [i for i in params if i >= 0]
    return (min(params) if params else -1, sp.default_sort_key(term))


def pretty(expr: sp.Basic) -> str:
    """As :func:`plain`, in the note's symbols, for messages: ``l1 mx2 sin(θ2) θ̇2²``.

    >>> from dynamics.derivation import derive
    >>> pretty(derive()["coriolis"][1])
    'l1 mx2 sin(θ2) θ̇1²'
    """
    return plain(expr, _PrettyPrinter({"order": "none"}), " ")


def plain(expr: sp.Basic, printer: StrPrinter | None = None, times: str = "*") -> str:
    """An expression in the syntax of the answer box, expanded and in the note's order of terms.

    >>> from dynamics.derivation import derive
    >>> plain(derive()["zG2"])
    'l1*sin(theta1) + c2*sin(theta1 + theta2)'
    >>> plain(derive()["H"][0, 1])
    'zz2 + l1*mx2*cos(theta2)'
    """
    printer = printer or _PlainPrinter({"order": "none"})
    terms = sorted(sp.Add.make_args(sp.expand(expr)), key=_term_rank)
    out = ""
    for i, term in enumerate(terms):
        coeff, factors = term.as_coeff_mul()
        negative = bool(coeff < 0) if coeff.is_real else False
        coeff = abs(coeff) if coeff.is_real else coeff
        pieces = [printer.doprint(f) for f in sorted(factors, key=_factor_rank)]
        if coeff != 1 or not pieces:
            if isinstance(coeff, sp.Rational) and coeff.q != 1:
                pieces = ([str(coeff.p)] if coeff.p != 1 else []) + pieces
                text = times.join(pieces) if pieces else "1"
                text = f"{text}/{coeff.q}"
            else:
                text = times.join([printer.doprint(coeff), *pieces])
        else:
            text = times.join(pieces)
        if i == 0:
            out = f"-{text}" if negative else text
        else:
            out += f" - {text}" if negative else f" + {text}"
    return out or "0"


def readable(expr: sp.Basic) -> str:
    """A student's formula as it was read, in the note's symbols, not expanded (``θ̇1² zz1/2``)."""
    return _PrettyPrinter({"order": "none"}).doprint(expr)


def note_order_latex(expr: sp.Basic) -> str:
    """LaTeX in the note's order of terms and factors, with c1 and c2 placed as parameters.

    ``dynamics.printing.note_latex`` ranks c1, c2 after the trigonometric factors (``\\sin θ1 c1``);
    this keeps its symbols and printer and only orders the factors as :func:`plain` does.

    >>> from dynamics.derivation import derive
    >>> print(note_order_latex(derive()["zG2"]))
    l_{1} \\sin{\\left(\\theta_{1} \\right)} + c_{2} \\sin{\\left(\\theta_{1} + \\theta_{2} \\right)}
    """
    from dynamics.printing import NotePrinter

    printer = NotePrinter({"mul_symbol": None})
    terms = sorted(sp.Add.make_args(sp.expand(expr)), key=_term_rank)
    out = ""
    for i, term in enumerate(terms):
        coeff, factors = term.as_coeff_mul()
        negative = bool(coeff < 0)
        coeff = abs(coeff)
        pieces = [] if coeff == 1 and factors else [printer.doprint(coeff)]
        pieces += [printer.doprint(f) for f in sorted(factors, key=_factor_rank)]
        text = " ".join(pieces)
        if i == 0:
            out = f"-{text}" if negative else text
        else:
            out += f" - {text}" if negative else f" + {text}"
    return out or "0"
