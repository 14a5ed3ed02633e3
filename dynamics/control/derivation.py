"""Computed torque, derived with sympy: why the exact model leaves each joint's error obeying
ë + Kv ė + Kp e = 0, and the gains Kp = ω², Kv = 2ζω.

Each step is kept by name (``closed_loop()["error"]``), as ``dynamics.model.derivation`` keeps its own, so the
lessons show the very expressions the control lab computes with:

1. ``v``: the acceleration the controller asks for, v = q̈_r + Kv ė + Kp e (e = q_r - q);
2. ``computed_torque``: Γ = W(q, q̇, v) K̂, the regressor of eq. (35) with v in place of q̈, times the
   base parameters -- the controller needs nothing else;
3. ``residual``: the arm obeys Γ = W(q, q̇, q̈) K, so with K̂ = K the two torques differ by
   W(q, q̇, q̈) K - W(q, q̇, v) K = H(q)(q̈ - v), checked here to be exactly that;
4. H(q) is positive definite, so q̈ = v; with q̈ = q̈_r - ë, ``error`` is ë = -Kv ė - Kp e per joint:
   two decoupled linear systems, whatever the arm's posture and speed;
5. ``characteristic``: s² + Kv s + Kp; matched with s² + 2ζω s + ω², ``Kp`` and ``Kv``;
6. ``pd_share``: what a PD with exact gravity compensation is left to supply along a motion,
   Γ - G(q) = H(q) q̈ + C(q, q̇) q̇ + F(q̇).

Reference: Khalil & Dombre, *Modeling, Identification and Control of Robots*, §14.4 (computed torque).
"""

from __future__ import annotations

from functools import cache

import sympy as sp

from ..model import symbols as s
from ..model.derivation import Derivation, Step, derive
from ..model.linear_form import REGROUPED, K_symbols, regressor

MODEL = "vertical_friction"  # the lab's arm: vertical plane, friction
laplace = sp.Symbol("s")


@cache
def closed_loop() -> Derivation:
    """The steps of the computed-torque closed loop, by name (see the module's docstring)."""
    K = sp.Matrix(K_symbols(MODEL))
    W = regressor(MODEL)
    e, ed, edd = sp.Matrix([s.e1, s.e2]), sp.Matrix([s.ed1, s.ed2]), sp.Matrix([s.edd1, s.edd2])
    Kp, Kv = sp.diag(s.Kp1, s.Kp2), sp.diag(s.Kv1, s.Kv2)
    qdd_r = sp.Matrix([s.qddr1, s.qddr2])
    v = qdd_r + Kv * ed + Kp * e
    to_v = {s.qdd1: s.v1, s.qdd2: s.v2}
    computed = (W.subs(to_v) * K).applyfunc(sp.expand)  # Γ = W(q, q̇, v) K̂ with K̂ = K
    arm = (W * K).applyfunc(sp.expand)  # what the arm needs: Γ = W(q, q̇, q̈) K
    residual = (arm - computed).applyfunc(sp.expand)
    H = _regrouped(derive()["H"])
    expected = (H * sp.Matrix([s.qdd1 - s.v1, s.qdd2 - s.v2])).applyfunc(sp.expand)
    if (residual - expected).applyfunc(sp.expand) != sp.zeros(2, 1):
        raise AssertionError(f"W(q̈) K - W(v) K is not H(q)(q̈ - v): {residual - expected}")
    # H ⪰ 0 invertible: q̈ = v. With e = q_r - q, q̈ = q̈_r - ë; solve each row for ë.
    closed = (qdd_r - edd) - v  # q̈ - v, with q̈ written through the error
    error: s.Sym = sp.Matrix([sp.solve(sp.Eq(closed[j], 0), edd[j])[0] for j in range(2)])
    # e = exp(s t) in ë + Kv ė + Kp e = 0 (the joint-1 row; joint 2's is the same with its gains).
    edd1: s.Sym = edd[0]
    first: s.Sym = edd1 - error[0]
    characteristic = sp.expand(first.subs({s.edd1: laplace**2, s.ed1: laplace, s.e1: 1}))
    target = sp.Poly(laplace**2 + 2 * s.zeta * s.omega * laplace + s.omega**2, laplace)
    mine = sp.Poly(characteristic, laplace)
    gains = sp.solve(
        [a - b for a, b in zip(mine.all_coeffs(), target.all_coeffs(), strict=True)],
        [s.Kp1, s.Kv1],
        dict=True,
    )
    Kp_of, Kv_of = gains[0][s.Kp1], gains[0][s.Kv1]
    d = derive()
    pd_share = sp.Matrix([sp.expand(d["Gamma"][j] - d["gravity"][j]) for j in range(2)])
    steps = [
        Step("v", v, "", "the acceleration computed torque asks for"),
        Step("computed_torque", computed, "", "computed torque, Γ = W(q, q̇, v) K̂ with the base parameters"),
        Step("residual", residual, "", "what the arm needs minus what it gets: H(q)(q̈ - v)"),
        Step("error", error, "", "the closed-loop error equation, ë = -Kv ė - Kp e"),
        Step("characteristic", characteristic, "", "characteristic polynomial of joint 1's error"),
        Step("Kp", Kp_of, "", "Kp from the natural frequency and the damping"),
        Step("Kv", Kv_of, "", "Kv from the natural frequency and the damping"),
        Step("pd_share", pd_share, "", "what a gravity-compensated PD is left to supply, Γ - G"),
    ]
    return Derivation(steps)


def _regrouped(expr: sp.Matrix) -> sp.Matrix:
    """``expr`` with Ja and MXa in place of zz1 and mx1 (the note's regrouping, eqs. (28), (34))."""
    for k, old in ((s.Ja, s.zz1), (s.MXa, s.mx1)):
        expr = expr.subs(old, k - (REGROUPED[k] - old))  # Ja = zz1 + rest: zz1 = Ja - rest
    return expr.applyfunc(sp.expand)
