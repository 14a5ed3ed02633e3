"""Follow-through: the rules that make a later step's answer from a student's own earlier answers.

Each rule is a step of the derivation (``dynamics.model.derivation``) applied to what the student wrote in
place of the right earlier result: G1 = ∂U/∂θ1 of *their* U; H the Hessian in θ̇ of *their* E1 + E2;
∂L/∂θ̇2 = (H θ̇)2 with *their* H; d/dt of *their* ∂L/∂θ̇2 (``derivation.ddt``); Γ2 = *their* d/dt ∂L/∂θ̇2
− *their* ∂L/∂θ2; a column of W, ∂Γ/∂(parameter), of *their* Γ in the horizontal plane; Ja regrouped
with *their* columns of W; Kp, Kv matched to s² + 2ζω s + ω² from *their* error equation. A later
answer right under such a rule, given an earlier slip, is "follow-through" (``lessons.homework.marking``).

``RULES`` maps a rule's name to (the lesson exercises it reads, by id); ``apply`` loads sympy.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

RULES: dict[str, tuple[str, ...]] = {
    "U_of_zG2": ("potential.zG2",),
    "G1_of_U": ("potential.U",),
    "H11_of_E": ("kinetic-link1.E1", "kinetic-link2.E2"),
    "H12_of_E": ("kinetic-link1.E1", "kinetic-link2.E2"),
    "H22_of_E": ("kinetic-link1.E1", "kinetic-link2.E2"),
    "dL_dqd2_of_H": ("energy.H12", "energy.H22"),
    "ddt2_of_dL_dqd2": ("lagrangian.dL_dqd2",),
    "Gamma2_of_Lagrange": ("lagrangian.ddt2", "lagrangian.dL_dq2"),
    "w23_of_Gamma2": ("idm.Gamma2",),
    "Ia2_column_of_Gamma2": ("idm.Gamma2",),
    "ratio_of_columns": ("linear-vertical.Ia1-column",),
    "Ja_of_columns": ("linear-vertical.Ia1-column", "linear-vertical.m2-column"),
    "Kp_of_error": ("control.error",),
    "Kv_of_error": ("control.error",),
}


def apply(rule: str, earlier: Mapping[str, Any]) -> Any:
    """The later step's answer (sympy) under ``rule``, from the earlier answers by lesson exercise id."""
    return _functions()[rule](earlier)


def _functions() -> dict[str, Callable[[Mapping[str, Any]], Any]]:
    import sympy as sp

    from dynamics.model import symbols as s
    from dynamics.model.derivation import ddt, derive

    d = derive()
    to_mx = {s.c1: s.mx1 / s.m1, s.c2: s.mx2 / s.m2}

    def horizontal(e):  # the horizontal model of W: no gravity, no friction (eq. (26))
        return e.subs({s.g: 0, **{getattr(s, n): 0 for n in ("Fs1", "o1", "Fv1", "Fs2", "o2", "Fv2")}})

    def hessian(e, i: int, j: int):
        return sp.expand(sp.diff(e, s.qd[i], s.qd[j]))

    def E(x):
        return x["kinetic-link1.E1"] + x["kinetic-link2.E2"]

    def gain(x, which):
        """Kp1 or Kv1 from ë1 = f(e1, ė1), as dynamics.control.derivation matches them."""
        err = sp.expand(x["control.error"])
        a, b = -sp.diff(err, s.e1), -sp.diff(err, s.ed1)  # ë1 + b ė1 + a e1 = 0
        solved = sp.solve([a - s.omega**2, b - 2 * s.zeta * s.omega], [s.Kp1, s.Kv1], dict=True)
        if len(solved) != 1 or which not in solved[0]:
            return sp.nan  # not an equation the gains can be read from: no follow-through
        return solved[0][which]

    def column(x, name):
        return sp.diff(x, getattr(s, name))

    def ja(x):
        zz1 = d["Gamma"][0].diff(s.zz1)  # the column of zz1, right (it is not asked)
        ratio = lambda col: sp.simplify(horizontal(col) / zz1)  # noqa: E731  (Ja: the horizontal model)
        r_ia1, r_m2 = ratio(x["linear-vertical.Ia1-column"]), ratio(x["linear-vertical.m2-column"])
        if r_ia1.free_symbols & set(s.q + s.qd + s.qdd) or r_m2.free_symbols & set(s.q + s.qd + s.qdd):
            return sp.nan  # columns not proportional: nothing regroups
        return s.zz1 + r_ia1 * s.Ia1 + r_m2 * s.m2

    return {
        "U_of_zG2": lambda x: sp.expand(
            (s.m1 * s.g * d["zG1"] + s.m2 * s.g * x["potential.zG2"]).subs(to_mx)
        ),
        "G1_of_U": lambda x: sp.expand(sp.diff(x["potential.U"], s.q1)),
        "H11_of_E": lambda x: hessian(E(x), 0, 0),
        "H12_of_E": lambda x: hessian(E(x), 0, 1),
        "H22_of_E": lambda x: hessian(E(x), 1, 1),
        "dL_dqd2_of_H": lambda x: sp.expand(x["energy.H12"] * s.qd1 + x["energy.H22"] * s.qd2),
        "ddt2_of_dL_dqd2": lambda x: sp.expand(ddt(x["lagrangian.dL_dqd2"])),
        "Gamma2_of_Lagrange": lambda x: sp.expand(x["lagrangian.ddt2"] - x["lagrangian.dL_dq2"]),
        "w23_of_Gamma2": lambda x: sp.expand(column(horizontal(x["idm.Gamma2"]), "mx2")),
        "Ia2_column_of_Gamma2": lambda x: sp.expand(column(horizontal(x["idm.Gamma2"]), "Ia2")),
        "ratio_of_columns": lambda x: sp.simplify(
            x["linear-vertical.Ia1-column"] / d["Gamma"][0].diff(s.zz1)
        ),
        "Ja_of_columns": ja,
        "Kp_of_error": lambda x: gain(x, s.Kp1),
        "Kv_of_error": lambda x: gain(x, s.Kv1),
    }
