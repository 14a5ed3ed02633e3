"""The IDM of the 2R arm by Lagrange's method, derived with sympy step by step as in §2 of the course note.

Each step is kept by name (``derive()["H"]``, ``derive()["dL_dq2"]``...) so that the lessons and the app
display the very expressions the numbers come from. Nothing here is typed in from the note: the energies
are built from the geometry and the kinetic-energy formula (8), everything after is differentiation.

Conventions (the note's): z is up, the arm moves in the vertical plane (x0, z), θ1 is measured from the
horizontal, θ2 from link 1; U = 0 with the arm extended horizontally. Time derivatives use the chain rule,
d/dt f(q, q̇) = Σ ∂f/∂θi θ̇i + ∂f/∂θ̇i θ̈i, which is exact for the functions met here.

Reference: W. Khalil, *Advanced Modeling of Robots*, ECN 2012, ch. 9 (eq. (8) is its §9.3.3).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import sympy as sp
from sympy import Matrix, Rational, cos, sign, sin

from . import symbols as s
from .cache import stored
from .glossary import PARTS
from .symbols import Sym

half = Rational(1, 2)


@dataclass(frozen=True)
class Step:
    """One named result of the derivation, with the note's equation number and what it is."""

    key: str
    expr: Sym
    eq: str
    title: str


class Derivation(Mapping[str, Sym]):
    """The ordered steps of the derivation; ``d["U"]`` is the expression, ``d.step("U")`` its record."""

    def __init__(self, steps: list[Step]) -> None:
        self._steps = {st.key: st for st in steps}

    def __getitem__(self, key: str) -> Sym:
        return self._steps[key].expr

    def __iter__(self) -> Iterator[str]:
        return iter(self._steps)

    def __len__(self) -> int:
        return len(self._steps)

    def step(self, key: str) -> Step:
        return self._steps[key]

    def steps(self) -> tuple[Step, ...]:
        return tuple(self._steps.values())


def ddt(expr: Sym) -> Sym:
    """Total time derivative of a function of (q, q̇) along the motion (chain rule)."""
    return sum(
        (
            sp.diff(expr, qi) * qdi + sp.diff(expr, qdi) * qddi
            for qi, qdi, qddi in zip(s.q, s.qd, s.qdd, strict=True)
        ),
        sp.Integer(0),
    )


def rot_z(angle: Sym) -> Sym:
    """Rotation matrix of ``angle`` about z: maps coordinates in the rotated frame to the fixed one."""
    return Matrix([[cos(angle), -sin(angle), 0], [sin(angle), cos(angle), 0], [0, 0, 1]])


def kinetic_energy_eq8(omega: Sym, J: Sym, m: Sym, v_O: Sym, ms: Sym) -> Sym:
    """Eq. (8): E_j = ½ ωᵀ J ω + ½ m v_Oᵀ v_O + msᵀ (v_O × ω), all in frame R_j (origin O_j, not G_j)."""
    rotation = half * (omega.T * J * omega)[0]
    translation = half * m * sp.trigsimp((v_O.T * v_O)[0])
    coupling = sp.trigsimp((ms.T * v_O.cross(omega))[0])
    return sp.expand(rotation + translation + coupling)


@stored("dynamics.model.derivation")
def derive() -> Derivation:
    """Run the whole derivation of §2 (a few tenths of a second; cached)."""
    q1, q2, qd1, qd2 = s.q1, s.q2, s.qd1, s.qd2
    steps: list[Step] = []

    def keep(key: str, expr: Sym, eq: str, title: str) -> Sym:
        steps.append(Step(key, expr, eq, title))
        return expr

    # §2.2 Potential energy: heights of the centres of mass (Fig. 2), then U.
    zG1 = keep("zG1", s.c1 * sin(q1), "§2.2", "height of G1")
    zG2 = keep("zG2", s.l1 * sin(q1) + s.c2 * sin(q1 + q2), "§2.2", "height of G2")
    U_c = keep("U_c", s.m1 * s.g * zG1 + s.m2 * s.g * zG2, "(5)", "potential energy with c1, c2")
    U = keep(
        "U",
        sp.expand(U_c.subs({s.c1: s.mx1 / s.m1, s.c2: s.mx2 / s.m2})),
        "(6)",
        "potential energy with mx1 = m1 c1, mx2 = m2 c2",
    )

    # §2.3.1 Link 1, eq. (8) in R1: ω1 = θ̇1 z1, O1 fixed.
    omega1 = keep("omega1", Matrix([0, 0, qd1]), "§2.3.1", "rotation vector of link 1 in R1")
    J1 = keep("J1", Matrix([[0, 0, 0], [0, 0, 0], [0, 0, s.zz1]]), "(10)", "inertia matrix of link 1 in R1")
    zero = Matrix([0, 0, 0])
    E1_link = keep(
        "E1_link",
        kinetic_energy_eq8(omega1, J1, s.m1, zero, Matrix([s.mx1, 0, 0])),
        "(11)",
        "kinetic energy of link 1",
    )
    # Rotor 1 turns at n1 θ̇1 about the fixed axis z1.
    E1 = keep("E1", E1_link + half * s.n1**2 * s.Ia1 * qd1**2, "(12)", "link 1 with the rotor of motor 1")

    # §2.3.2 Link 2, eq. (8) in R2: ω2 = (θ̇1 + θ̇2) z2; v_O2 is simple in R1, then rotated into R2.
    omega2 = keep("omega2", Matrix([0, 0, qd1 + qd2]), "§2.3.2", "rotation vector of link 2 in R2")
    J2 = keep("J2", Matrix([[0, 0, 0], [0, 0, 0], [0, 0, s.zz2]]), "(10)", "inertia matrix of link 2 in R2")
    vO2_R1 = keep("vO2_R1", Matrix([0, s.l1 * qd1, 0]), "§2.3.2", "velocity of O2 in R1")
    R21 = keep("R21", rot_z(-q2), "§2.3.2", "rotation from R1 to R2 (angle -θ2 about z)")
    vO2 = keep("vO2", R21 * vO2_R1, "§2.3.2", "velocity of O2 in R2")
    keep("vO2_x_omega2", vO2.cross(omega2), "§2.3.2", "v_O2 × ω2 in R2")
    ms2 = Matrix([s.mx2, 0, 0])  # my2 = 0: link 2 is symmetric about x2 ([2] in the note).
    E2_link = keep(
        "E2_link", kinetic_energy_eq8(omega2, J2, s.m2, vO2, ms2), "(13)", "kinetic energy of link 2"
    )
    # Rotor 2 turns at n2 θ̇2 (the note's approximation; the appendix refines it, see ``appendix``).
    E2 = keep("E2", E2_link + half * s.n2**2 * s.Ia2 * qd2**2, "(14)", "link 2 with the rotor of motor 2")

    # §2.3.3 Total kinetic energy and the inertia matrix: E = ½ q̇ᵀ H q̇, so H is the Hessian of E in q̇.
    E = keep("E", sp.expand(E1 + E2), "(15)", "total kinetic energy")
    H = keep("H", sp.hessian(E, s.qd).applyfunc(sp.expand), "(17)", "inertia matrix H(θ2)")
    qd_vec = Matrix(s.qd)
    assert sp.expand((half * qd_vec.T * H * qd_vec)[0] - E) == 0, "E is not the quadratic form of eq. (16)"

    # §2.4 The Lagrangian.
    L = keep("L", E - U, "(18)", "Lagrangian L = E - U")

    # §2.5 Its derivatives.
    dL_dq = [sp.expand(sp.diff(L, qi)) for qi in s.q]
    dL_dqd = [sp.expand(sp.diff(L, qdi)) for qdi in s.qd]
    keep("dL_dq1", dL_dq[0], "(19)", "∂L/∂θ1")
    keep("dL_dq2", dL_dq[1], "(20)", "∂L/∂θ2")
    keep("dL_dqd1", dL_dqd[0], "§2.5", "∂L/∂θ̇1")
    keep("dL_dqd2", dL_dqd[1], "§2.5", "∂L/∂θ̇2")
    ddt_dL_dqd = [sp.expand(ddt(e)) for e in dL_dqd]
    keep("ddt_dL_dqd1", ddt_dL_dqd[0], "(21)", "d/dt ∂L/∂θ̇1")
    keep("ddt_dL_dqd2", ddt_dL_dqd[1], "(22)", "d/dt ∂L/∂θ̇2")

    # §2.6 Lagrange's equation (4): Γ = d/dt ∂L/∂q̇ - ∂L/∂q.
    Gamma_rigid = keep(
        "Gamma_rigid",
        Matrix([sp.expand(a - b) for a, b in zip(ddt_dL_dqd, dL_dq, strict=True)]),
        "(23)",
        "IDM without friction",
    )
    # §2.7 Friction: Coulomb with offset and viscous, eq. (24).
    F = keep(
        "friction",
        Matrix([s.Fs1 * sign(qd1) + s.o1 + s.Fv1 * qd1, s.Fs2 * sign(qd2) + s.o2 + s.Fv2 * qd2]),
        "(24)",
        "friction torques",
    )
    keep("Gamma", Gamma_rigid + F, "(24)", "IDM with friction")

    # The torque broken into its physical parts (the note's §2.6 terms, named).
    qdd_vec = Matrix(s.qdd)
    inertial = keep("inertial", (H * qdd_vec).applyfunc(sp.expand), "(23)", "inertial part H(q) q̈")
    gravity = keep("gravity", Matrix([sp.expand(sp.diff(U, qi)) for qi in s.q]), "(32)", "gravity part ∂U/∂q")
    C = keep("C", christoffel_matrix(H), "§2.6", "Coriolis/centrifugal matrix C(q, q̇) (Christoffel)")
    coriolis = keep("coriolis", (C * qd_vec).applyfunc(sp.expand), "(23)", "Coriolis/centrifugal part C q̇")
    assert set(PARTS) <= {st.key for st in steps}, "every part of Γ is a step of its own"
    residual = (Gamma_rigid - inertial - coriolis - gravity).applyfunc(sp.expand)
    assert residual == sp.zeros(2, 1), f"the parts do not add up to Γ: {residual}"
    return Derivation(steps)


def christoffel_matrix(H: Sym) -> Sym:
    """C with C_ij = Σ_k ½ (∂H_ij/∂θk + ∂H_ik/∂θj - ∂H_jk/∂θi) θ̇k: then Ḣ - 2C is skew-symmetric."""
    n = H.shape[0]
    C = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            C[i, j] = sp.expand(
                sum(
                    half
                    * (sp.diff(H[i, j], s.q[k]) + sp.diff(H[i, k], s.q[j]) - sp.diff(H[j, k], s.q[i]))
                    * s.qd[k]
                    for k in range(n)
                )
            )
    return C


@stored("dynamics.appendix")
def appendix() -> Derivation:
    """§4: the rotors as solids of their own, the IDM of those four solids, and the reinterpreted
    parameters that give the note's IDM (24) exactly that torque.

    Rotor 2 sits on link 1 at distance r1 from O1 (r1 = l1 on this arm), with mass mr2; it turns at
    n2 θ̇2 relative to link 1, so θ̇1 + n2 θ̇2 absolutely. Link 1's zz1, mx1 (and m1) no longer hold it, and
    the links' H no longer holds Ia1, Ia2, eq. (40). Its mass enters the kinetic energy (½ mr2 r1² θ̇1²,
    eq. (42)) and, in the vertical plane, the potential energy: its centre is at height r1 sin θ1. The
    note's appendix rewrites the kinetic energy only; with the weight, the note's IDM needs a fourth
    reinterpreted parameter, mx1' = mx1 + mr2 r1.

    The reinterpreted parameters are not typed in: they are solved for, as the values of (zz1', mx1',
    zz2', Ia2') that make the note's Γ, eq. (24), equal to the four solids' Γ for every motion, and that
    equality is then checked symbolically in both planes (g as a symbol, and g = 0).
    """
    mr2, r1 = s.mr2, s.r1
    q1, qd1, qd2 = s.q1, s.qd1, s.qd2
    steps: list[Step] = []

    def keep(key: str, expr: Sym, eq: str, title: str) -> Sym:
        steps.append(Step(key, expr, eq, title))
        return expr

    d = derive()
    E_links = sp.expand(d["E"] - half * s.n1**2 * s.Ia1 * qd1**2 - half * s.n2**2 * s.Ia2 * qd2**2)
    keep("H_links", sp.hessian(E_links, s.qd).applyfunc(sp.expand), "(40)", "H of the links alone")
    Er1 = keep("Er1", half * s.n1**2 * s.Ia1 * qd1**2, "(41)", "rotor 1")
    Er2 = keep(
        "Er2",
        half * mr2 * r1**2 * qd1**2 + half * s.Ia2 * (qd1 + s.n2 * qd2) ** 2,
        "(42)",
        "rotor 2 (eq. (7) at its centre)",
    )
    E = keep("E_prime", sp.expand(E_links + Er1 + Er2), "(39)-(42)", "kinetic energy of the four solids")
    H = keep("H_prime", sp.hessian(E, s.qd).applyfunc(sp.expand), "(43)", "H with the rotors as solids")
    Ur2 = keep("Ur2", mr2 * s.g * r1 * sin(q1), "§4", "potential energy of rotor 2 (its centre at r1 sin θ1)")
    U = keep("U_prime", sp.expand(d["U"] + Ur2), "§4", "potential energy of the four solids")

    # Lagrange's equation (4) for the four solids, then the same friction as eq. (24).
    L = E - U
    rigid = sp.Matrix(
        [sp.expand(ddt(sp.diff(L, qdi)) - sp.diff(L, qi)) for qi, qdi in zip(s.q, s.qd, strict=True)]
    )
    keep("Gamma_prime_rigid", rigid, "§4", "IDM of the four solids without friction")
    Gamma = keep("Gamma_prime", rigid + d["friction"], "§4", "IDM of the four solids with friction")

    # The note's Γ with zz1', mx1', zz2', Ia2' in place of zz1, mx1, zz2, Ia2, minus the four solids' Γ,
    # must vanish for every state: each coefficient of a function of the state is an equation.
    to_primed = {u: p for p, u in s.unprimed.items()}
    note = d["Gamma"].subs(to_primed)
    equations = [c for row in (note - Gamma) for c in _state_coefficients(row)]
    (solution,) = sp.solve(equations, s.primed, dict=True)
    regroup = {p: sp.expand(solution[p]) for p in s.primed}
    keep("regroup", sp.Tuple(*(sp.Eq(k, v) for k, v in regroup.items())), "(45)", "reinterpreted parameters")
    H_note_form = d["H"].subs(to_primed)
    keep("H_regrouped", H_note_form, "(44)", "H in the form of eq. (17) with the primed parameters")
    keep("Gamma_regrouped", note, "(24)", "the note's IDM with the primed parameters")
    # The proof, in the vertical plane and in the horizontal one (g = 0).
    for plane in ({}, {s.g: 0}):
        residual = (note.subs(regroup) - Gamma).subs(plane).applyfunc(sp.expand)
        assert residual == sp.zeros(2, 1), f"the note's IDM with the primed parameters differs: {residual.T}"
    assert (H_note_form.subs(regroup) - H).applyfunc(sp.expand) == sp.zeros(2, 2)
    return Derivation(steps)


def _state_coefficients(expr: Sym) -> list[Sym]:
    """The coefficients of ``expr`` as a polynomial in the functions of the state: ``expr`` is zero for
    every state iff they all are (see ``state_terms``)."""
    return [coeff for _, coeff in state_terms(expr)]


def state_terms(expr: Sym) -> list[tuple[tuple[int, ...], Sym]]:
    """``expr`` as Σ coefficient × monomial of the functions of the state: (exponents, coefficient)
    pairs, the exponents those of (sin θ1, sin θ2, cos θ1, cos θ2, sgn θ̇1, sgn θ̇2, θ̇1, θ̇2, θ̈1, θ̈2),
    the coefficients free of the state.

    sin and cos of θ1 + θ2 are expanded into those of θ1 and θ2 first; products met here hold at most one
    of sin θ, cos θ per angle, so no sin² + cos² = 1 relation makes two monomials one function (checked).
    """
    trig = {sin(qi): sp.Dummy(f"s{i}") for i, qi in enumerate(s.q)} | {
        cos(qi): sp.Dummy(f"c{i}") for i, qi in enumerate(s.q)
    }
    signs = {sign(qdi): sp.Dummy(f"sgn{i}") for i, qdi in enumerate(s.qd)}
    plain = sp.expand(sp.expand_trig(expr)).xreplace(trig | signs)
    stray = plain.atoms(sp.sin, sp.cos, sp.sign)
    if stray:
        raise ValueError(f"unexpected functions of the state: {stray}")
    gens = (*trig.values(), *signs.values(), *s.qd, *s.qdd)
    poly = sp.Poly(plain, *gens)
    for monomial in poly.monoms():
        for k in range(len(s.q)):
            if monomial[k] + monomial[k + len(s.q)] > 1:
                raise ValueError("a product of sin and cos of one angle: sin² + cos² = 1 could hide a zero")
    return [(tuple(int(e) for e in monomial), coeff) for monomial, coeff in poly.terms()]
