"""Γ = W(q, q̇, q̈) K, derived: the regressors of eqs. (26), (30), (35) and (37) from the derivation of §2.

Γ is linear in the standard parameters, so W is the Jacobian of Γ with respect to K. For the regrouped
models the standard parameters that cannot be told apart are first replaced by the regrouped ones
(zz1 = Ja - n1² Ia1 - l1² m2, mx1 = MXa - l1 m2): every standard parameter that Ja or MXa absorbs then
drops out, which is the proof, parameter by parameter, that the regrouping is exact.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from . import symbols as s
from .derivation import derive
from .linear_models import model_spec
from .symbols import Sym

# What the regrouped parameters stand for, eqs. (28) and (34).
REGROUPED: dict[sp.Symbol, Sym] = {
    s.Ja: s.zz1 + s.n1**2 * s.Ia1 + s.l1**2 * s.m2,
    s.MXa: s.mx1 + s.l1 * s.m2,
}


def _absorbed(K: sp.Symbol) -> tuple[sp.Symbol, Sym]:
    """The substitution that puts regrouped parameter K in: the note keeps the first standard parameter
    of the combination (in the note's order) and writes it with K, zz1 = Ja - n1² Ia1 - l1² m2."""
    kept = next(p for p in s.standard if p in REGROUPED[K].free_symbols)
    return kept, sp.solve(sp.Eq(K, REGROUPED[K]), kept)[0]


_ABSORBED = {K: _absorbed(K) for K in REGROUPED}


def torque(gravity: bool = True, friction: bool = True) -> Sym:
    """Γ of eq. (24), or of eq. (23) without friction, or of eq. (25) in the horizontal plane."""
    d = derive()
    Gamma = d["Gamma"] if friction else d["Gamma_rigid"]
    if not gravity:
        Gamma = Gamma.subs(s.g, 0)
    return Gamma.applyfunc(sp.expand)


@cache
def K_symbols(model: str) -> tuple[sp.Symbol, ...]:
    """The parameter vector K of ``model`` as sympy symbols, in the note's order."""
    return tuple(s.by_name[name] for name in model_spec(model).names)


@cache
def K_in_standard(model: str) -> tuple[Sym, ...]:
    """Each entry of K written with the standard parameters (Ja -> zz1 + n1² Ia1 + l1² m2 ...)."""
    return tuple(REGROUPED.get(k, k) for k in K_symbols(model))


def with_model_parameters(expr: Sym, model: str) -> Sym:
    """``expr`` written with ``model``'s K: each regrouped parameter in place of the one it absorbs."""
    for k in K_symbols(model):
        if k in _ABSORBED:
            old, new = _ABSORBED[k]
            expr = expr.subs(old, new)
            expr = expr.applyfunc(sp.expand) if isinstance(expr, sp.MatrixBase) else sp.expand(expr)
    return expr


@cache
def regressor(model: str) -> Sym:
    """W of ``model``, a 2 x n sympy matrix with Γ = W K exactly (checked on construction)."""
    spec = model_spec(model)
    K = K_symbols(model)
    Gamma = with_model_parameters(torque(spec.gravity, spec.friction), model)
    W = Gamma.jacobian(K)
    residual = (Gamma - W * sp.Matrix(K)).applyfunc(sp.expand)
    if residual != sp.zeros(2, 1):
        raise AssertionError(f"Γ is not W K for {model}: left over {residual.T}")
    leftover = W.free_symbols & {*s.standard, s.Ja, s.MXa}
    if leftover:
        raise AssertionError(f"W of {model} still holds parameters {leftover}")
    return W
