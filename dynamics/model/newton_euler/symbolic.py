"""The recursive Newton–Euler algorithm of the 2R arm in sympy, step by step.

The same recursion as ``dynamics.model.newton_euler.recursion`` (whose docstring states it), each quantity
kept
by name with its formula (``derive()["moment2"]``), so that the app and the lessons show the expressions
the numbers come from. Each vector's components are simplified as they are computed (sin θ1 cos θ2 +
cos θ1 sin θ2 -> sin(θ1 + θ2)): what a student writing the recursion by hand would keep.

``derive()["Gamma"]`` equals the Lagrange route's ``dynamics.model.derivation.derive()["Gamma"]`` term by term
(tests/test_newton_euler.py).
"""

from __future__ import annotations

import sympy as sp
from sympy import Matrix, sign

from .. import symbols as s
from ..cache import stored
from ..derivation import Derivation, Step, rot_z
from ..symbols import Sym
from .steps import BY_KEY

Z = Matrix([0, 0, 1])
ZERO = Matrix([0, 0, 0])


def _fold(e: Sym) -> Sym:
    """Expanded, with products of θ1's and θ2's sines and cosines folded (sin θ1 cos θ2 + ... ->
    sin(θ1+θ2)): trigsimp runs only where both angles meet, the only place it has work to do."""
    e = sp.expand(e)
    trig = e.atoms(sp.sin, sp.cos)
    if any(t.args[0] == s.q1 for t in trig) and any(t.args[0] == s.q2 for t in trig):
        e = sp.expand(sp.trigsimp(e))
    return e


def tidy(v: Sym) -> Sym:
    """Each component expanded and its trigonometric products folded."""
    return v.applyfunc(_fold)


def cross(a: Sym, b: Sym) -> Sym:
    return a.cross(b)


@stored("dynamics.model.newton_euler")
def derive() -> Derivation:
    """Run the recursion symbolically (about a second; cached). Steps are named as in ``STEPS``,
    plus the rotations ``R10``, ``R21`` (ʲA_{j-1}), ``P2``, ``MS1``, ``MS2`` and ``Gamma_n``: Γ written
    with the z components n_{1z}, n_{2z} of the joint moments."""
    steps: list[Step] = []

    def keep(key: str, expr: Sym, eq: str = "", title: str = "") -> Sym:
        info = BY_KEY.get(key)
        steps.append(Step(key, expr, eq, title or (info.title if info else key)))
        return expr

    # The arm's geometry and parameters about O_j, in R_j.
    A = [
        keep("R10", rot_z(-s.q1), "NE", "rotation from R0 to R1"),
        keep("R21", rot_z(-s.q2), "NE", "rotation from R1 to R2"),
    ]
    P2 = keep("P2", Matrix([s.l1, 0, 0]), "NE", "O2 in R1")
    MS = [
        keep("MS1", Matrix([s.mx1, 0, 0]), "(3)", "first moments of link 1 about O1"),
        keep("MS2", Matrix([s.mx2, 0, 0]), "(3)", "first moments of link 2 about O2 (my2 = 0)"),
    ]
    J = [sp.diag(0, 0, s.zz1), sp.diag(0, 0, s.zz2)]
    m = [s.m1, s.m2]
    c = [s.c1, s.c2]
    P = [ZERO, P2]  # O_j in R_{j-1}
    g0 = Matrix([0, -s.g, 0])

    # Forward recursion.
    omega, omegad, vdO, g_frame = ZERO, ZERO, ZERO, g0
    F, N, gj = [], [], []
    for j in (1, 2):
        Aj, qd_j, qdd_j = A[j - 1], s.qd[j - 1], s.qdd[j - 1]
        vd_prev = tidy(vdO + cross(omegad, P[j - 1]) + cross(omega, cross(omega, P[j - 1])))
        if j > 1:
            keep(f"vdO{j}_R{j - 1}", vd_prev, "NE, forward")
        w_prev = Aj * omega
        omega = keep(f"omega{j}", tidy(w_prev + qd_j * Z), "NE, forward")
        omegad = keep(f"omegad{j}", tidy(Aj * omegad + qdd_j * Z + cross(w_prev, qd_j * Z)), "NE, forward")
        vdO = keep(f"vdO{j}", tidy(Aj * vd_prev), "NE, forward")
        S = Matrix([c[j - 1], 0, 0])  # O_jG_j = MS_j / m_j
        keep(f"vdG{j}", tidy(vdO + cross(omegad, S) + cross(omega, cross(omega, S))), "NE, forward")
        g_frame = keep(f"g{j}", tidy(Aj * g_frame), "NE, forward")
        gj.append(g_frame)
        MSj, Jj = MS[j - 1], J[j - 1]
        F.append(
            keep(
                f"F{j}",
                tidy(m[j - 1] * vdO + cross(omegad, MSj) + cross(omega, cross(omega, MSj))),
                "NE, Newton",
            )
        )
        N.append(keep(f"N{j}", tidy(Jj * omegad + cross(omega, Jj * omega) + cross(MSj, vdO)), "NE, Euler"))

    # Backward recursion.
    f_next, n_next, P_next = ZERO, ZERO, [P2, ZERO]
    nz = [s.n1z, s.n2z]
    Gamma, Gamma_n = [None, None], [None, None]
    for j in (2, 1):
        A_next = A[j].T if j < 2 else sp.eye(3)  # ʲA_{j+1} = (ʲ⁺¹A_j)ᵀ
        f_in, n_in = A_next * f_next, A_next * n_next
        f = keep(f"force{j}", tidy(F[j - 1] - m[j - 1] * gj[j - 1] + f_in), "NE, backward")
        n = keep(
            f"moment{j}",
            tidy(N[j - 1] - cross(MS[j - 1], gj[j - 1]) + n_in + cross(P_next[j - 1], f_in)),
            "NE, backward",
        )
        gear, Ia = (s.n1, s.Ia1) if j == 1 else (s.n2, s.Ia2)
        Fs, o, Fv = (s.Fs1, s.o1, s.Fv1) if j == 1 else (s.Fs2, s.o2, s.Fv2)
        rest = gear**2 * Ia * s.qdd[j - 1] + Fs * sign(s.qd[j - 1]) + o + Fv * s.qd[j - 1]
        Gamma[j - 1] = sp.expand((n.T * Z)[0] + rest)
        Gamma_n[j - 1] = nz[j - 1] + rest
        f_next, n_next = f, n
    keep("Gamma_n", Matrix(Gamma_n), "NE", "Γ_j = n_jz + n_j² Ia_j θ̈_j + friction")
    keep("Gamma", Matrix(Gamma), "(24)", BY_KEY["Gamma"].title)
    return Derivation(steps)
