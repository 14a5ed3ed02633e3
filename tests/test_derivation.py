"""The derivation of §2 against an independent one: sympy.physics.mechanics' LagrangesMethod on rigid bodies.

The independent model never sees zz, mx or the formula (8): links are rigid bodies with a mass at the
centre G_j (c_j = mx_j / m_j along x_j) and an inertia about G_j (zz_j - m_j c_j², parallel-axis
theorem); rotors are bodies of inertia Ia_j turning at n_j θ̇_j; gravity is a force -m g on each G_j.
"""

from __future__ import annotations

import pytest
import sympy as sp
from sympy.physics import mechanics as me

from dynamics.model import symbols as s
from dynamics.model.derivation import appendix, ddt, derive


def _plain(expr: sp.Expr, q: list, u: list) -> sp.Expr:
    """Replace mechanics' time functions by the derivation's plain symbols."""
    t = me.dynamicsymbols._t
    table = {}
    for qi, ui, sq, sqd, sqdd in zip(q, u, s.q, s.qd, s.qdd, strict=True):
        table[ui.diff(t)] = sqdd
        table[qi.diff(t, 2)] = sqdd
        table[ui] = sqd
        table[qi.diff(t)] = sqd
        table[qi] = sq
    return sp.expand(sp.trigsimp(sp.sympify(expr).subs(table)))


def _two_link_arm(rotor2_on_link1: bool = False):
    """The arm as rigid bodies in the vertical plane (N.x horizontal, N.y up, joints about N.z)."""
    q = me.dynamicsymbols("th1 th2")
    qd = [qi.diff(me.dynamicsymbols._t) for qi in q]
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", [q[0], N.z])
    B = A.orientnew("B", "Axis", [q[1], A.z])
    O1 = me.Point("O1")
    O1.set_vel(N, 0)
    O2 = O1.locatenew("O2", s.l1 * A.x)
    O2.v2pt_theory(O1, N, A)
    c1, c2 = s.mx1 / s.m1, s.mx2 / s.m2
    G1 = O1.locatenew("G1", c1 * A.x)
    G1.v2pt_theory(O1, N, A)
    G2 = O2.locatenew("G2", c2 * B.x)
    G2.v2pt_theory(O2, N, B)
    link1 = me.RigidBody("link1", G1, A, s.m1, (me.inertia(A, 0, 0, s.zz1 - s.m1 * c1**2), G1))
    link2 = me.RigidBody("link2", G2, B, s.m2, (me.inertia(B, 0, 0, s.zz2 - s.m2 * c2**2), G2))
    R1 = N.orientnew("R1", "Axis", [s.n1 * q[0], N.z])
    rotor1 = me.RigidBody("rotor1", O1, R1, 0, (me.inertia(R1, 0, 0, s.Ia1), O1))
    bodies = [link1, link2, rotor1]
    forces = [(G1, -s.m1 * s.g * N.y), (G2, -s.m2 * s.g * N.y)]
    if rotor2_on_link1:  # §4: rotor 2 on link 1 at r1, mass mr2, turning at n2 θ̇2 relative to link 1
        mr2, r1 = sp.symbols("mr2 r1", positive=True)  # its own symbols: nothing shared with dynamics
        P = O1.locatenew("P", r1 * A.x)
        P.v2pt_theory(O1, N, A)
        R2 = A.orientnew("R2", "Axis", [s.n2 * q[1], A.z])
        bodies.append(me.RigidBody("rotor2", P, R2, mr2, (me.inertia(R2, 0, 0, s.Ia2), P)))
        forces.append((P, -mr2 * s.g * N.y))  # the rotor's weight, at its centre
        extra = {mr2: s.mr2, r1: s.r1}
    else:  # §2.3.2: rotor 2 turns at n2 θ̇2, its mass counted in link 1
        R2 = N.orientnew("R2", "Axis", [s.n2 * q[1], N.z])
        bodies.append(me.RigidBody("rotor2", O2, R2, 0, (me.inertia(R2, 0, 0, s.Ia2), O2)))
        extra = {}
    L = me.Lagrangian(N, *bodies)
    lm = me.LagrangesMethod(L, q, forcelist=forces, frame=N)
    lm.form_lagranges_equations()
    return lm, q, qd, extra


def _torque(lm, q, qd, extra) -> sp.Matrix:
    """Γ = M(q) q̈ - forcing of LagrangesMethod, in the derivation's symbols."""
    qdd = sp.Matrix(me.dynamicsymbols("th1 th2", 2))
    Gamma = lm.mass_matrix * qdd - lm.forcing
    return Gamma.applyfunc(lambda e: _plain(e, q, qd).xreplace(extra))


@pytest.fixture(scope="module")
def lagrange():
    lm, q, qd, _ = _two_link_arm()
    return lm, q, qd


def test_double_pendulum_inertia_matrix_matches_lagranges_method(lagrange):
    lm, q, qd = lagrange
    H_independent = lm.mass_matrix.applyfunc(lambda e: _plain(e, q, qd))
    assert (H_independent - derive()["H"]).applyfunc(sp.simplify) == sp.zeros(2, 2)


def test_double_pendulum_gravity_matches_lagranges_method(lagrange):
    lm, q, qd = lagrange
    at_rest = {qdi: 0 for qdi in qd}
    G_independent = (-lm.forcing).subs(at_rest).applyfunc(lambda e: _plain(e, q, qd))
    assert (G_independent - derive()["gravity"]).applyfunc(sp.simplify) == sp.zeros(2, 1)


def test_double_pendulum_coriolis_matches_lagranges_method(lagrange):
    lm, q, qd = lagrange
    no_gravity = (-lm.forcing).subs(s.g, 0).applyfunc(lambda e: _plain(e, q, qd))
    assert (no_gravity - derive()["coriolis"]).applyfunc(sp.simplify) == sp.zeros(2, 1)


@pytest.fixture(scope="module")
def four_solids():
    return _two_link_arm(rotor2_on_link1=True)


@pytest.fixture(scope="module")
def four_torque(four_solids) -> sp.Matrix:
    """The four solids' Γ by LagrangesMethod (sympy, seconds): computed once for the tests that read it."""
    return _torque(*four_solids)


def test_appendix_four_solids_match_lagranges_method(four_solids, four_torque):
    lm, q, qd, extra = four_solids
    H_independent = lm.mass_matrix.applyfunc(lambda e: _plain(e, q, qd).xreplace(extra))
    assert (H_independent - appendix()["H_prime"]).applyfunc(sp.simplify) == sp.zeros(2, 2)
    Gamma_independent = four_torque
    residual = (Gamma_independent - appendix()["Gamma_prime_rigid"]).applyfunc(sp.simplify)
    assert residual == sp.zeros(2, 1)


def test_rotor_2_weighs_on_joint_1_in_the_vertical_plane(four_torque):
    """Its weight at r1 on link 1 gives g mr2 r1 cos θ1 at joint 1, nothing at joint 2."""
    Gamma = four_torque
    without = Gamma.subs(s.mr2, 0)
    weight = (Gamma - without).subs({**{v: 0 for v in (*s.qd, *s.qdd)}}).applyfunc(sp.simplify)
    assert weight == sp.Matrix([s.g * s.mr2 * s.r1 * sp.cos(s.q1), 0])


@pytest.mark.parametrize("plane", ["vertical", "horizontal"])
def test_the_notes_idm_with_the_four_reinterpreted_parameters_is_the_four_solids_idm(four_torque, plane):
    """Eq. (24) with zz1', mx1', zz2', Ia2' in place of zz1, mx1, zz2, Ia2 is exactly the IDM of the four
    solids (the independent LagrangesMethod model, plus the same friction), in both planes; with only
    the three parameters the note's eq. (45) reinterprets, the vertical plane is off by g mr2 r1 cos θ1."""
    g = {} if plane == "vertical" else {s.g: 0}
    regroup = {eq.lhs: eq.rhs for eq in appendix()["regroup"]}
    assert set(regroup) == set(s.primed)
    to_primed = {u: p for p, u in s.unprimed.items()}
    note = derive()["Gamma"].subs(to_primed)
    four = four_torque + derive()["friction"]
    assert (note.subs(regroup) - four).subs(g).applyfunc(sp.simplify) == sp.zeros(2, 1)
    three = {**regroup, s.mx1p: s.mx1}
    off = (note.subs(three) - four).subs(g).applyfunc(sp.simplify)
    expected = sp.zeros(2, 1) if plane == "horizontal" else sp.Matrix([-s.g * s.mr2 * s.r1 * sp.cos(s.q1), 0])
    assert off == expected


def test_each_step_is_kept_by_name_with_its_equation_number():
    d = derive()
    for key, eq in {"U": "(6)", "E1": "(12)", "E2": "(14)", "E": "(15)", "H": "(17)", "L": "(18)",
                    "dL_dq1": "(19)", "dL_dq2": "(20)", "ddt_dL_dqd1": "(21)", "ddt_dL_dqd2": "(22)",
                    "Gamma_rigid": "(23)", "Gamma": "(24)"}.items():  # fmt: skip
        assert d.step(key).eq == eq


def test_kinetic_energy_is_the_quadratic_form_of_H():
    d = derive()
    qd = sp.Matrix(s.qd)
    assert sp.expand((qd.T * d["H"] * qd)[0] / 2 - d["E"]) == 0


def test_power_balance_without_friction_symbolically():
    """q̇ᵀ Γ = d/dt (E + U) for any motion: the IDM neither creates nor destroys energy."""
    d = derive()
    power = (sp.Matrix(s.qd).T * d["Gamma_rigid"])[0]
    assert sp.simplify(power - ddt(d["E"] + d["U"])) == 0


def test_Hdot_minus_2C_is_skew_symmetric_symbolically():
    d = derive()
    Hdot = d["H"].applyfunc(ddt)
    N = (Hdot - 2 * d["C"]).applyfunc(sp.expand)
    assert (N + N.T).applyfunc(sp.simplify) == sp.zeros(2, 2)


def test_parts_sum_to_gamma():
    d = derive()
    total = d["inertial"] + d["coriolis"] + d["gravity"] + d["friction"]
    assert (total - d["Gamma"]).applyfunc(sp.expand) == sp.zeros(2, 1)
