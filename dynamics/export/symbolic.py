"""The expressions every code format prints, taken from the derivation and written with the base
parameters (``linear_form.with_model_parameters``): H, the Coriolis/centrifugal vector C q̇, G,
friction, Γ and the base regressor W, each a sympy matrix of the state, the constants and K.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from ..model import symbols as s
from ..model.derivation import derive
from ..model.linear_form import regressor, with_model_parameters
from ..model.symbols import Sym
from .model import MODEL


@dataclass(frozen=True)
class Function:
    """One exported function: its name, the state it takes, what it returns (a 2-vector or a matrix,
    row-major) and a line that says what it is."""

    name: str
    inputs: tuple[str, ...]
    output: str
    expr: Sym
    doc: str

    @property
    def shape(self) -> tuple[int, int]:
        return tuple(self.expr.shape)  # type: ignore[return-value]

    @property
    def entries(self) -> list[Sym]:
        """Row-major entries (a column vector: its components)."""
        rows, cols = self.shape
        return [self.expr[i, j] for i in range(rows) for j in range(cols)]


@cache
def functions() -> tuple[Function, ...]:
    """idm, H, Coriolis, G, friction and W, in the base parameters; checked free of the absorbed ones."""
    d = derive()
    base = lambda e: with_model_parameters(e, MODEL)  # noqa: E731
    qs, qds, qdds = ("q",), ("q", "qd"), ("q", "qd", "qdd")
    out = (
        Function("idm", qdds, "tau", base(d["Gamma"]), "joint torques Γ of eq. (24), N·m"),
        Function("H", ("q",), "H", base(d["H"]), "inertia matrix H(q) of eq. (17), kg·m²"),
        Function("coriolis", qds, "c", base(d["coriolis"]), "Coriolis/centrifugal torques C(q, q̇) q̇, N·m"),
        Function("G", qs, "G", base(d["gravity"]), "gravity torques ∂U/∂q, N·m"),
        Function("friction", ("qd",), "F", d["friction"], "friction torques of eq. (24), N·m"),
        Function("W", qdds, "W", regressor(MODEL), "base regressor W with Γ = W K"),
    )
    absorbed = {s.zz1, s.mx1, s.m1, s.Ia1, s.m2}
    for f in out:
        left = f.expr.free_symbols & absorbed
        if left:
            raise AssertionError(f"{f.name} still holds {left}")
    return out


def constants_of(f: Function) -> list[str]:
    """The names of the constants and parameters ``f`` reads, in the order of the values' table."""
    state = {*s.q, *s.qd, *s.qdd}
    names = {x.name for x in f.expr.free_symbols - state}
    from ..model.params import CONSTANT_NAMES
    from .model import BASE_NAMES

    return [n for n in (*CONSTANT_NAMES, *BASE_NAMES) if n in names]


def common(f: Function) -> tuple[list[tuple[Sym, Sym]], list[Sym]]:
    """Shared subexpressions of ``f``'s entries (computed once in the printed code) and what is left."""
    shared, reduced = sp.cse(f.entries, symbols=sp.numbered_symbols("x"), order="none")  # type: ignore[misc]
    return list(shared), list(reduced)
