"""What the three code formats share: a header that says where the numbers came from, the values'
table, and each function's body as (name, code) assignments printed by a sympy code printer."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ..model.glossary import GLOSSARY
from ..model.symbols import Sym
from .model import BASE_NAMES, Exportable
from .symbolic import Function, common, constants_of


def number(value: float) -> str:
    """The shortest text that reads back as the same double (repr), so no digit is lost."""
    return repr(float(value))


def header_lines(model: Exportable) -> list[str]:
    """Plain lines (no comment marks) for the top of every exported file."""
    return [
        "The inverse dynamic model of the planar 2R arm of the course note (G. Garcia, M. Stein, ECN/RWU",
        "2022), written by `python -m dynamics.export` from the tool's sympy derivation, with the numbers of",
        f"{model.source}. SI units. Angles: θ1 from the horizontal, θ2 from link 1 (rad).",
        "Base parameters K = (" + ", ".join(BASE_NAMES) + "), eq. (35); Γ = W K.",
    ]


def value_comment(name: str, value: float) -> str:
    entry = GLOSSARY.get(name)
    unit = f" {entry.unit}" if entry is not None and entry.unit else ""
    meaning = f": {entry.meaning}" if entry is not None else ""
    return f"{name} = {number(value)}{unit}{meaning}"


def body(f: Function, print_expr: Callable[[Sym], Any]) -> tuple[list[tuple[str, str]], list[str]]:
    """``f``'s shared subexpressions as (name, code) and its row-major entries as code."""
    shared, entries = common(f)
    return [(str(t), str(print_expr(e))) for t, e in shared], [str(print_expr(e)) for e in entries]


def used(f: Function) -> list[str]:
    return constants_of(f)


def state_used(f: Function) -> list[str]:
    """The joint variables ``f`` reads (q2 but not q1 for H), in the order q1, q2, qd1, ..., qdd2."""
    names = {x.name for x in f.expr.free_symbols}
    return [f"{v}{j}" for v in ("q", "qd", "qdd") for j in (1, 2) if f"{v}{j}" in names]
