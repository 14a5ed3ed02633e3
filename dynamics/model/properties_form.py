"""The properties a student checks on the model, derived: Ḣ - 2C skew-symmetric, a C without that
property, the power of C q̇, and the power balance.

- Ḣ = Σ_k ∂H/∂θk θ̇k. With the Christoffel C of the breakdown (``derivation.christoffel_matrix``),
  Ḣ - 2C is skew-symmetric: q̇ᵀ(Ḣ - 2C)q̇ = 0 for every q̇.
- So the power of the Coriolis and centrifugal torques is q̇ᵀC q̇ = ½ q̇ᵀḢ q̇, which is not zero: it is
  the part of dE/dt due to H(θ2) changing along the motion. What does no work is (C - ½Ḣ)q̇:
  q̇ᵀ(C - ½Ḣ)q̇ = 0 for every q̇.
- C is not unique: any C' with C' q̇ = C q̇ gives the same torques. Reading the Lagrange equation term
  by term gives one: d/dt(H q̇) - ½ ∂(q̇ᵀH q̇)/∂q = H q̈ + [Ḣ - ½ (∂(H q̇)/∂q)ᵀ] q̇, so
  C'_ij = Ḣ_ij - ½ Σ_k ∂H_kj/∂θi θ̇k. The same C' q̇; Ḣ - 2C' is not skew-symmetric.
- The power balance: q̇ᵀΓ = dE/dt + dU/dt + q̇ᵀF, with dE/dt and dU/dt the time derivatives of the
  energies themselves (eqs. (6), (15)) and F the friction of eq. (24).

Each is asserted when derived, so a change to the derivation that broke one would fail here.
"""

from __future__ import annotations

import sympy as sp

from . import symbols as s
from .cache import stored
from .derivation import Derivation, Step, ddt, derive
from .symbols import Sym

half = sp.Rational(1, 2)

# The left-hand side of each step, for display.
LATEX: dict[str, str] = {
    "Hdot": r"\dot{H}(q, \dot{q})",
    "C": r"C(q, \dot{q})",
    "N": r"\dot{H} - 2C",
    "C_alt": r"C'(q, \dot{q})",
    "N_alt": r"\dot{H} - 2C'",
    "P_C": r"\dot{q}^{T} C \dot{q}",
    "P_Hdot": r"\tfrac{1}{2} \dot{q}^{T} \dot{H} \dot{q}",
    "P_C_rest": r"\dot{q}^{T} (C - \tfrac{1}{2} \dot{H}) \dot{q}",
    "dE_dt": r"\frac{dE}{dt}",
    "dU_dt": r"\frac{dU}{dt}",
    "P_friction": r"\dot{q}^{T} F",
    "P_in": r"\dot{q}^{T} \Gamma",
}


def _skew_residual(M: Sym) -> Sym:
    return (M + M.T).applyfunc(sp.expand)


@stored("dynamics.model.properties")
def properties() -> Derivation:
    """The steps: ``Hdot``, ``C``, ``N`` (= Ḣ - 2C), ``C_alt``, ``N_alt``, ``P_C`` (q̇ᵀC q̇),
    ``P_Hdot`` (½ q̇ᵀḢ q̇), ``P_C_rest`` (q̇ᵀ(C - ½Ḣ)q̇, zero), ``dE_dt``, ``dU_dt``, ``P_friction``,
    ``P_in`` (q̇ᵀΓ)."""
    d = derive()
    H, C = d["H"], d["C"]
    n = H.shape[0]
    qd = sp.Matrix(s.qd)
    steps: list[Step] = []

    def keep(key: str, expr: Sym, eq: str, title: str) -> Sym:
        steps.append(Step(key, expr, eq, title))
        return expr

    Hdot = keep("Hdot", H.applyfunc(lambda e: sp.expand(ddt(e))), "(17)", "Ḣ, the time derivative of H")
    keep("C", C, "§2.6", "C of the breakdown (Christoffel symbols)")
    N = keep("N", (Hdot - 2 * C).applyfunc(sp.expand), "", "Ḣ - 2C with the Christoffel C")
    if _skew_residual(N) != sp.zeros(n, n):
        raise AssertionError(f"Ḣ - 2C is not skew-symmetric: {N}")
    C_alt = sp.Matrix(
        n,
        n,
        lambda i, j: sp.expand(Hdot[i, j] - half * sum(sp.diff(H[k, j], s.q[i]) * qd[k] for k in range(n))),
    )
    keep("C_alt", C_alt, "", "another C: Ḣ - ½ (∂(H q̇)/∂q)ᵀ, term by term from Lagrange")
    if ((C_alt - C) * qd).applyfunc(sp.expand) != sp.zeros(n, 1):
        raise AssertionError("the second C does not give the same C q̇")
    N_alt = keep("N_alt", (Hdot - 2 * C_alt).applyfunc(sp.expand), "", "Ḣ - 2C with the second C")
    if _skew_residual(N_alt) == sp.zeros(n, n):
        raise AssertionError("the second C is skew too: it is no counter-example")

    P_C = keep("P_C", sp.expand((qd.T * C * qd)[0]), "", "q̇ᵀC q̇, the power of the Coriolis torques")
    P_H = keep("P_Hdot", sp.expand(half * (qd.T * Hdot * qd)[0]), "", "½ q̇ᵀḢ q̇, from H changing")
    rest = keep("P_C_rest", sp.expand((qd.T * (C - half * Hdot) * qd)[0]), "", "q̇ᵀ(C - ½Ḣ)q̇")
    if sp.expand(P_C - P_H) != 0 or rest != 0:
        raise AssertionError("q̇ᵀC q̇ = ½ q̇ᵀḢ q̇ fails: Ḣ - 2C is not skew-symmetric")
    if P_C == 0:
        raise AssertionError("q̇ᵀC q̇ vanishes identically: the Coriolis torques would do no work")

    dE = keep("dE_dt", sp.expand(ddt(d["E"])), "(15)", "dE/dt, rate of the kinetic energy")
    dU = keep("dU_dt", sp.expand(ddt(d["U"])), "(6)", "dU/dt, rate of the potential energy")
    Pf = keep("P_friction", sp.expand((qd.T * d["friction"])[0]), "(24)", "q̇ᵀF, power lost to friction")
    P_in = keep("P_in", sp.expand((qd.T * d["Gamma"])[0]), "(24)", "q̇ᵀΓ, power of the motors")
    if sp.expand(P_in - dE - dU - Pf) != 0:
        raise AssertionError("the power balance q̇ᵀΓ = dE/dt + dU/dt + q̇ᵀF fails")
    return Derivation(steps)
