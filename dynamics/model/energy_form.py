"""The energy (power) model, derived: E + U = h(q, q̇) K, and the power balance Γᵀq̇ = d(E + U)/dt + q̇ᵀF.

Why E + U is linear in the parameters: E is ½ q̇ᵀ H(q) q̇ and every entry of H is a sum of terms
<parameter> × <function of q> (eq. (17)); U is g × <first moments and masses> × <sines> (eq. (6)). So
E + U = h(q, q̇) K, with h the gradient of E + U with respect to K -- the same K as the IDM's Γ = W K,
written with the regrouped Ja and MXa as the model asks. Friction stores no energy: its columns of h are
zero, and it enters the balance through its power q̇ᵀF = π(q̇) K instead.

Along a motion, Γᵀq̇ = d(E + U)/dt + q̇ᵀF: the torques' power goes into the energies or is lost to
friction. Integrated from tₐ to t_b, ∫Γᵀq̇ dt = [h(t_b) - h(tₐ)] K + (∫π dt) K: one equation linear in
K per interval that needs q and q̇ only -- no q̈ (Gautier, "Dynamic identification of robots with power
model", ICRA 1997; Gautier and Khalil, "On the identification of the inertial parameters of robots",
CDC 1988). Each regressor is checked on construction: h K = E + U and ḣ + π = q̇ᵀ W, exactly.
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from . import symbols as s
from .derivation import ddt, derive
from .linear_form import K_symbols, regressor, with_model_parameters
from .linear_models import model_spec
from .symbols import Sym


def energy(gravity: bool = True) -> Sym:
    """E + U of eqs. (6) and (15) (U = 0 in the horizontal plane)."""
    d = derive()
    return sp.expand(d["E"] + (d["U"] if gravity else 0))


@cache
def energy_regressor(model: str) -> Sym:
    """h of ``model``, a 1 x n row with E + U = h K exactly; zero in the friction columns."""
    spec = model_spec(model)
    K = K_symbols(model)
    EU = with_model_parameters(energy(spec.gravity), model)
    h = sp.Matrix([EU]).jacobian(K).applyfunc(sp.expand)
    if sp.expand(EU - (h * sp.Matrix(K))[0]) != 0:
        raise AssertionError(f"E + U is not h K for {model}")
    if any(h[0, j] != 0 for j, k in enumerate(K) if k in s.friction):
        raise AssertionError(f"friction stores energy in {model}'s h: {h}")
    return h


@cache
def friction_power_regressor(model: str) -> Sym:
    """π of ``model``, a 1 x n row with q̇ᵀF = π K (F: eq. (24)'s friction); zero without friction."""
    K = K_symbols(model)
    power = sp.expand((sp.Matrix(s.qd).T * derive()["friction"])[0]) if model_spec(model).friction else 0
    return sp.Matrix([power]).jacobian(K).applyfunc(sp.expand)


@cache
def power_regressor(model: str) -> Sym:
    """ḣ + π, the row of the power model q̇ᵀΓ = (ḣ + π) K; checked equal to q̇ᵀ W."""
    h = energy_regressor(model)
    row = (h.applyfunc(ddt) + friction_power_regressor(model)).applyfunc(sp.expand)
    qdW = (sp.Matrix(s.qd).T * regressor(model)).applyfunc(sp.expand)
    if (row - qdW).applyfunc(sp.expand) != sp.zeros(1, len(K_symbols(model))):
        raise AssertionError(f"the power balance fails for {model}: {(row - qdW).T}")
    return row
