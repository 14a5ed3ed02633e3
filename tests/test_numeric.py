"""The numeric model: generated kernels against the lambdified derivation, and the physical facts."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from dynamics import (
    Params,
    breakdown,
    coriolis_matrix,
    ddm,
    idm,
    inertia_matrix,
    kinetic_energy,
    potential_energy,
)
from dynamics.model import symbols as s
from dynamics.model.derivation import derive

N = 200


def _states(rng: np.random.Generator, n: int = N):
    return rng.uniform(-np.pi, np.pi, (n, 2)), rng.uniform(-3, 3, (n, 2)), rng.uniform(-8, 8, (n, 2))


def _lambdified(expr: sp.Matrix, p: Params):
    """The derivation's expression as a plain numpy function of (q, qd, qdd): the reference."""
    values = {sym: getattr(p, name) for name, sym in s.by_name.items() if hasattr(p, name)}
    f = sp.lambdify([*s.q, *s.qd, *s.qdd], expr.subs(values), modules="numpy")

    def call(q, qd, qdd):
        out = [
            np.broadcast_to(np.asarray(f(*q.T, *qd.T, *qdd.T)[i][0], dtype=float), (len(q),))
            for i in range(expr.shape[0])
        ]
        return np.stack(out, axis=-1)

    return call


@pytest.fixture(scope="module")
def p() -> Params:
    return Params()


def test_idm_matches_the_lambdified_derivation(p, rng):
    q, qd, qdd = _states(rng)
    expected = _lambdified(derive()["Gamma"], p)(q, qd, qdd)
    np.testing.assert_allclose(idm(q, qd, qdd, p), expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("part", ["inertial", "coriolis", "gravity", "friction"])
def test_each_part_matches_the_lambdified_derivation(p, part, rng):
    q, qd, qdd = _states(rng)
    expected = _lambdified(derive()[part], p)(q, qd, qdd)
    np.testing.assert_allclose(breakdown(q, qd, qdd, p)[part], expected, rtol=1e-12, atol=1e-12)


def test_breakdown_sums_to_idm(p, rng):
    q, qd, qdd = _states(rng)
    parts = breakdown(q, qd, qdd, p)
    np.testing.assert_allclose(sum(parts.values()), idm(q, qd, qdd, p), rtol=1e-12, atol=1e-13)


def test_inertia_matrix_columns_from_idm_with_unit_accelerations(p, rng):
    """Modern Robotics' MassMatrix: column j of H is Γ(q, 0, e_j) minus the torque at rest."""
    q, _, _ = _states(rng)
    zero = np.zeros_like(q)
    at_rest = idm(q, zero, zero, p)
    H = inertia_matrix(q, p)
    for j in range(2):
        e_j = np.zeros_like(q)
        e_j[:, j] = 1.0
        np.testing.assert_allclose(idm(q, zero, e_j, p) - at_rest, H[:, :, j], rtol=1e-12, atol=1e-14)


def test_inertia_matrix_is_symmetric_positive_definite(rng):
    q, _, _ = _states(rng, 2000)
    for p in (Params(), Params(n1=1, n2=1, Ia1=0, Ia2=0), Params(mx2=0.051, zz2=0.0101, m2=0.26)):
        H = inertia_matrix(q, p)
        np.testing.assert_array_equal(H, np.swapaxes(H, -1, -2))
        assert np.linalg.eigvalsh(H).min() > 0


def test_Hdot_minus_2C_is_skew_symmetric(p, rng):
    q, qd, _ = _states(rng)
    h = 1e-6
    Hdot = (inertia_matrix(q + h * qd, p) - inertia_matrix(q - h * qd, p)) / (2 * h)
    N_ = Hdot - 2 * coriolis_matrix(q, qd, p)
    np.testing.assert_allclose(N_ + np.swapaxes(N_, -1, -2), 0, atol=1e-8)


def test_coriolis_part_is_C_times_qd(p, rng):
    q, qd, qdd = _states(rng)
    Cqd = np.einsum("nij,nj->ni", coriolis_matrix(q, qd, p), qd)
    np.testing.assert_allclose(breakdown(q, qd, qdd, p)["coriolis"], Cqd, rtol=1e-12, atol=1e-14)


def test_power_equals_rate_of_energy_along_a_trajectory(p):
    """Friction off: q̇ᵀΓ = dE/dt + dU/dt along q(t) = a sin(ωt) + b (central differences)."""
    t = np.linspace(0, 4, 40001)
    dt = t[1] - t[0]
    w = np.array([1.3, 2.1])
    a, b = np.array([0.9, 1.4]), np.array([0.2, -0.4])
    q = a * np.sin(np.outer(t, w)) + b
    qd = a * w * np.cos(np.outer(t, w))
    qdd = -a * w**2 * np.sin(np.outer(t, w))
    power = np.einsum("ni,ni->n", qd, idm(q, qd, qdd, p, friction=False))
    energy = kinetic_energy(q, qd, p) + potential_energy(q, p)
    rate = np.gradient(energy, dt)
    np.testing.assert_allclose(power[5:-5], rate[5:-5], atol=1e-5 * np.abs(power).max())


def test_ddm_inverts_idm(p, rng):
    q, qd, qdd = _states(rng)
    for gravity in (True, False):
        for friction in (True, False):
            Gamma = idm(q, qd, qdd, p, gravity, friction)
            np.testing.assert_allclose(ddm(q, qd, Gamma, p, gravity, friction), qdd, rtol=1e-9, atol=1e-9)


def test_horizontal_plane_is_gravity_zero(p, rng):
    q, qd, qdd = _states(rng)
    np.testing.assert_allclose(idm(q, qd, qdd, p, gravity=False), idm(q, qd, qdd, p.replace(g=0.0)))
    assert np.all(breakdown(q, qd, qdd, p, gravity=False)["gravity"] == 0)


def test_friction_is_coulomb_offset_viscous_with_sgn0_zero(p):
    q = np.zeros((3, 2))
    qd = np.array([[0.0, 0.0], [0.5, -0.5], [-2.0, 2.0]])
    F = breakdown(q, qd, np.zeros_like(q), p)["friction"]
    Fs, o, Fv = np.array([p.Fs1, p.Fs2]), np.array([p.o1, p.o2]), np.array([p.Fv1, p.Fv2])
    np.testing.assert_allclose(F, Fs * np.sign(qd) + o + Fv * qd)
    np.testing.assert_allclose(F[0], o)  # at rest only the offset remains


def test_one_state_many_states_and_broadcasting_agree(p, rng):
    q, qd, qdd = _states(rng, 12)
    batch = idm(q.reshape(3, 4, 2), qd.reshape(3, 4, 2), qdd.reshape(3, 4, 2), p)
    assert batch.shape == (3, 4, 2)
    for i in range(12):
        np.testing.assert_allclose(idm(q[i], qd[i], qdd[i], p), batch.reshape(12, 2)[i], rtol=1e-14)
    np.testing.assert_allclose(idm(q, qd[0], qdd[0], p)[3], idm(q[3], qd[0], qdd[0], p))


def test_large_inputs_use_chunks_and_agree_with_small(p, rng):
    q, qd, qdd = _states(rng, 100_003)
    big = idm(q, qd, qdd, p)
    np.testing.assert_allclose(big[-5:], idm(q[-5:], qd[-5:], qdd[-5:], p), rtol=1e-14)


@pytest.mark.parametrize(
    ("q", "message"),
    [([0.1, 0.2, 0.3], r"q must have shape \(\.\.\., 2\)"), (0.5, "q must have shape"), ("ab", "q must be")],
)
def test_wrong_shapes_get_a_clear_error(p, q, message):
    with pytest.raises(ValueError, match=message):
        idm(q, [0, 0], [0, 0], p)


def test_nan_gets_a_clear_error_naming_the_input(p):
    with pytest.raises(ValueError, match=r"qd holds a NaN or an infinity at index \(1\): nan"):
        idm([0, 0], [0, np.nan], [0, 0], p)
    q = np.zeros((50_000, 2))
    q[40_000, 1] = np.inf
    with pytest.raises(ValueError, match=r"q holds a NaN or an infinity at index \(40000, 1\)"):
        idm(q, np.zeros_like(q), np.zeros_like(q), p)


def test_shapes_that_do_not_broadcast_get_a_clear_error(p):
    with pytest.raises(ValueError, match="do not broadcast"):
        idm(np.zeros((3, 2)), np.zeros((4, 2)), [0, 0], p)


def test_parameters_must_be_params():
    with pytest.raises(TypeError, match=r"dynamics\.Params"):
        idm([0, 0], [0, 0], [0, 0], {"m2": 1.0})
