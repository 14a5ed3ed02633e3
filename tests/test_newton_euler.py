"""The Newton–Euler route against the Lagrange route, and against the laws it is built from."""

from __future__ import annotations

import subprocess
import sys
from itertools import pairwise

import numpy as np
import pytest
import sympy as sp

from dynamics import Params, breakdown, idm, inertia_matrix
from dynamics.model import symbols as s
from dynamics.model.derivation import derive as lagrange
from dynamics.model.newton_euler import STEPS, derive, recursion, rnea
from dynamics.model.newton_euler.cost import (
    inline,
    lagrange_closed_form,
    lagrange_cost,
    newton_euler_cost,
    newton_euler_program,
)


def _states(rng: np.random.Generator, n: int):
    return rng.uniform(-np.pi, np.pi, (n, 2)), rng.uniform(-10, 10, (n, 2)), rng.uniform(-50, 50, (n, 2))


def _rotate(angle, v):  # ʲ⁻¹A_j v, written again here to bring vectors back to R0
    c, sn = np.cos(angle), np.sin(angle)
    return np.stack([c * v[..., 0] - sn * v[..., 1], sn * v[..., 0] + c * v[..., 1], v[..., 2]], axis=-1)


@pytest.mark.parametrize("joint", [0, 1])
def test_the_two_derivations_have_the_same_terms(joint):
    ne = sp.Add.make_args(sp.expand(derive()["Gamma"][joint]))
    lg = sp.Add.make_args(sp.expand(lagrange()["Gamma"][joint]))
    assert set(ne) == set(lg)
    assert len(ne) == len(lg)


def test_gamma_from_the_joint_moments_is_gamma():
    d = derive()
    nz = {s.n1z: d["moment1"][2], s.n2z: d["moment2"][2]}
    assert (d["Gamma_n"].subs(nz) - d["Gamma"]).applyfunc(sp.expand) == sp.zeros(2, 1)


@pytest.mark.parametrize("gravity", [True, False])
@pytest.mark.parametrize("friction", [True, False])
def test_rnea_equals_idm_to_rounding_on_ten_thousand_states(rng, gravity, friction):
    q, qd, qdd = _states(rng, 10_000)
    ne, lg = rnea(q, qd, qdd, Params(), gravity, friction), idm(q, qd, qdd, Params(), gravity, friction)
    rel = np.linalg.norm(ne - lg, axis=-1) / np.linalg.norm(lg, axis=-1)
    assert rel.max() < 1e-12


def test_every_numeric_step_is_its_symbolic_formula(rng):
    p = Params()
    values = {sym: getattr(p, name) for name, sym in s.by_name.items() if hasattr(p, name)}
    values |= {s.c1: p.mx1 / p.m1, s.c2: p.mx2 / p.m2}
    q, qd, qdd = _states(rng, 50)
    numeric = recursion(q, qd, qdd, p)
    d = derive()
    for st in STEPS:
        f = sp.lambdify([*s.q, *s.qd, *s.qdd], d[st.key].subs(values), modules="numpy")
        expected = np.stack(
            [np.broadcast_to(np.asarray(f(*x, *y, *z), dtype=float).ravel(), (3 if st.key != "Gamma" else 2,))
             for x, y, z in zip(q, qd, qdd, strict=True)]
        )  # fmt: skip
        np.testing.assert_allclose(numeric[st.key], expected, rtol=1e-12, atol=1e-12, err_msg=st.key)


def test_columns_of_H_from_unit_accelerations(rng):
    """Modern Robotics' check: with q̇ = 0, no gravity, no friction, Γ = H e_i is H's column i."""
    q = rng.uniform(-np.pi, np.pi, (20, 2))
    H = inertia_matrix(q, Params())
    for i in (0, 1):
        e = np.zeros((20, 2))
        e[:, i] = 1.0
        np.testing.assert_allclose(rnea(q, 0 * q, e, Params(), False, False), H[..., i], rtol=1e-13)


def test_the_base_carries_the_weight_of_the_arm_at_rest(rng):
    p = Params()
    q = rng.uniform(-np.pi, np.pi, (20, 2))
    r = recursion(q, 0 * q, 0 * q, p, friction=False)
    f0 = _rotate(q[:, 0], r["force1"])  # in R0
    np.testing.assert_allclose(f0, np.broadcast_to([0.0, (p.m1 + p.m2) * p.g, 0.0], f0.shape), atol=1e-12)


def test_newton_for_the_whole_arm(rng):
    """f1 = m1 a_G1 + m2 a_G2 - (m1 + m2) g: the base's force moves the centres of mass, all in R0."""
    p = Params()
    q, qd, qdd = _states(rng, 100)
    r = recursion(q, qd, qdd, p)
    aG1 = _rotate(q[:, 0], r["vdG1"])
    aG2 = _rotate(q[:, 0], _rotate(q[:, 1], r["vdG2"]))
    expected = p.m1 * aG1 + p.m2 * aG2 - (p.m1 + p.m2) * np.array([0.0, -p.g, 0.0])
    np.testing.assert_allclose(_rotate(q[:, 0], r["force1"]), expected, rtol=1e-12, atol=1e-10)


def test_the_acceleration_of_G2_is_the_second_derivative_of_its_position():
    p = Params()
    q0, qd, qdd = np.array([0.4, -1.1]), np.array([1.3, -0.7]), np.array([2.0, 3.0])
    h = 1e-4

    def G2(t):  # position of G2 in R0 along q(t) = q0 + qd t + qdd t²/2
        a = q0 + qd * t + 0.5 * qdd * t**2
        c2 = p.mx2 / p.m2
        return np.array(
            [p.l1 * np.cos(a[0]) + c2 * np.cos(a.sum()), p.l1 * np.sin(a[0]) + c2 * np.sin(a.sum()), 0.0]
        )

    numeric = (G2(h) - 2 * G2(0.0) + G2(-h)) / h**2
    r = recursion(q0, qd, qdd, p)
    np.testing.assert_allclose(_rotate(q0[0], _rotate(q0[1], r["vdG2"])), numeric, rtol=1e-6, atol=1e-6)


def test_shapes_and_bad_inputs():
    p = Params()
    assert rnea([0.1, 0.2], [0.0, 0.0], [0.0, 0.0], p).shape == (2,)
    assert rnea(np.zeros((3, 4, 2)), [1.0, 2.0], [0.0, 0.0], p).shape == (3, 4, 2)
    assert recursion(np.zeros((5, 2)), np.zeros(2), np.zeros(2), p)["moment2"].shape == (5, 3)
    with pytest.raises(ValueError, match="qd holds a NaN"):
        rnea([0.0, 0.0], [np.nan, 0.0], [0.0, 0.0], p)
    with pytest.raises(ValueError, match="shape"):
        rnea(np.zeros((3, 2)), np.zeros((4, 2)), np.zeros(2), p)
    with pytest.raises(TypeError):
        rnea([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], {"m1": 1.0})


def test_the_torque_parts_by_newton_euler(rng):
    """Each part of the breakdown from the recursion with what it needs: gravity at rest, and so on."""
    p = Params()
    q, qd, qdd = _states(rng, 100)
    parts = breakdown(q, qd, qdd, p)
    z = np.zeros_like(q)
    np.testing.assert_allclose(rnea(q, z, z, p, friction=False), parts["gravity"], atol=1e-12)
    np.testing.assert_allclose(rnea(q, qd, z, p, False, False), parts["coriolis"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(rnea(q, z, qdd, p, False, False), parts["inertial"], rtol=1e-12, atol=1e-12)


def test_importing_the_route_does_not_import_sympy():
    code = "import sys, dynamics.model.newton_euler; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_both_cost_programs_compute_the_2R_torques():
    assert (lagrange_closed_form(2) - lagrange()["Gamma"]).applyfunc(sp.expand) == sp.zeros(2, 1)
    program, Gamma = newton_euler_program(2)
    diff = (inline(program, Gamma, 2) - lagrange()["Gamma"]).applyfunc(lambda e: sp.simplify(e))
    assert diff == sp.zeros(2, 1)


def test_newton_euler_cost_grows_linearly_and_lagrange_faster():
    ne = [newton_euler_cost(n) for n in range(1, 7)]
    muls = {b.multiplications - a.multiplications for a, b in pairwise(ne)}
    assert len(muls) == 1  # the same number of multiplications for each joint added: O(n)
    adds = {b.additions - a.additions for a, b in pairwise(ne[1:])}
    assert len(adds) == 1  # from two joints on (one joint passes nothing inwards)
    lg = [lagrange_cost(n).multiplications for n in range(1, 6)]
    steps = [b - a for a, b in pairwise(lg)]
    assert all(b > 1.5 * a for a, b in pairwise(steps))  # each joint costs more than the one before
    (per_joint,) = muls
    assert steps[-1] > 5 * per_joint
    assert lagrange_cost(2).multiplications < newton_euler_cost(2).multiplications  # two joints: closed form
    assert lagrange_cost(3).multiplications > newton_euler_cost(3).multiplications  # three: the recursion
