"""The properties of the model: Ḣ - 2C skew-symmetric (and a C for which it is not), the power balance."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import Params, breakdown, coriolis_matrix, inertia_matrix, kinetic_energy, potential_energy
from dynamics.control.release import release
from dynamics.model.properties import (
    coriolis_matrix_alt,
    coriolis_powers,
    inertia_rate,
    power_balance,
    skew_test,
)
from dynamics.simulation import sinusoid


def _states(rng: np.random.Generator, n: int = 500):
    return rng.uniform(-np.pi, np.pi, (n, 2)), rng.uniform(-5, 5, (n, 2)), rng.uniform(-20, 20, (n, 2))


def test_inertia_rate_is_the_derivative_of_H_along_a_motion(rng):
    q, qd, _ = _states(rng, 50)
    h = 1e-6
    numeric = (inertia_matrix(q + h * qd, Params()) - inertia_matrix(q - h * qd, Params())) / (2 * h)
    np.testing.assert_allclose(inertia_rate(q, qd, Params()), numeric, rtol=1e-7, atol=1e-9)


def test_hdot_minus_2c_is_skew_symmetric_for_the_christoffel_c(rng):
    q, qd, _ = _states(rng)
    N = skew_test(q, qd, Params())
    np.testing.assert_allclose(N, -np.swapaxes(N, -1, -2), atol=1e-15)
    assert np.abs(N).max() > 0.01  # and not because it is zero
    # Hence q̇ᵀ C q̇ = ½ q̇ᵀ Ḣ q̇ (not zero: see the next test); what does no work is (C - ½Ḣ)q̇.
    Cq = np.einsum("...i,...ij,...j->...", qd, coriolis_matrix(q, qd, Params()), qd)
    Hq = np.einsum("...i,...ij,...j->...", qd, inertia_rate(q, qd, Params()), qd)
    np.testing.assert_allclose(Cq, 0.5 * Hq, atol=1e-12)


def test_the_coriolis_torques_take_the_power_half_qd_hdot_qd_and_only_c_minus_half_hdot_does_no_work(rng):
    """Independently: C q̇ from the breakdown, Ḣ from H by finite differences, and dE/dt at q̈ = 0 from
    the kinetic energy itself: the motors' power for C q̇ is the rate of E as H(θ2) changes."""
    q, qd, _ = _states(rng, 200)
    p, h = Params(), 1e-6
    w = coriolis_powers(q, qd, p)
    Cqd = breakdown(q, qd, np.zeros_like(q), p)["coriolis"]
    np.testing.assert_allclose(w["coriolis"], (qd * Cqd).sum(-1), rtol=1e-12, atol=1e-12)
    Hdot = (inertia_matrix(q + h * qd, p) - inertia_matrix(q - h * qd, p)) / (2 * h)
    half = 0.5 * np.einsum("...i,...ij,...j->...", qd, Hdot, qd)
    np.testing.assert_allclose(w["half_Hdot"], half, rtol=1e-6, atol=1e-8)
    dE = (kinetic_energy(q + h * qd, qd, p) - kinetic_energy(q - h * qd, qd, p)) / (2 * h)
    np.testing.assert_allclose(w["coriolis"], dE, rtol=1e-6, atol=1e-8)
    assert np.mean(np.abs(w["coriolis"]) > 1e-3) > 0.9  # not zero: the Coriolis torques do work
    assert np.all(np.abs(w["rest"]) <= 1e-13 * (1 + np.abs(w["coriolis"])))  # (C - ½Ḣ)q̇ does none
    # At the lesson's scene (two-routes: 20°, 60°, 1.5 and -1 rad/s), l1 mx2 sin θ2 θ̇1 θ̇2 (θ̇1 + θ̇2)
    # with the opposite sign, written out:
    pd = Params()
    q2, qd1, qd2 = np.radians(60), 1.5, -1.0
    expected = -pd.l1 * pd.mx2 * np.sin(q2) * qd1 * qd2 * (qd1 + qd2)
    at_scene = coriolis_powers(np.radians([20, 60]), [qd1, qd2], pd)
    np.testing.assert_allclose(at_scene["coriolis"], expected, rtol=1e-12)


def test_the_second_c_gives_the_same_torques_but_no_skew_symmetry(rng):
    q, qd, qdd = _states(rng)
    p = Params()
    C2 = coriolis_matrix_alt(q, qd, p)
    np.testing.assert_allclose(
        np.einsum("...ij,...j->...i", C2, qd), breakdown(q, qd, qdd, p)["coriolis"], atol=1e-12
    )
    N2 = skew_test(q, qd, p, "alternative")
    asym = np.abs(N2 + np.swapaxes(N2, -1, -2)).max(axis=(-1, -2))
    assert (asym > 1e-6).mean() > 0.99  # not skew wherever sin θ2 and the speeds are not zero
    with pytest.raises(ValueError, match="choice"):
        skew_test(q, qd, p, "other")


@pytest.mark.parametrize("gravity", [True, False])
@pytest.mark.parametrize("friction", [True, False])
def test_the_power_balance_holds_at_every_state(gravity, friction, rng):
    q, qd, qdd = _states(rng)
    b = power_balance(q, qd, qdd, Params(), gravity, friction)
    scale = np.abs(b["kinetic"]) + np.abs(b["potential"]) + np.abs(b["friction"])
    assert np.all(np.abs(b["residual"]) <= 1e-12 * scale + 1e-13)
    if not friction:
        assert np.all(b["friction"] == 0)
    if not gravity:
        assert np.all(b["potential"] == 0)


def test_the_energy_rates_are_the_derivatives_of_the_energies_along_a_sinusoid():
    p = Params()
    t = np.linspace(0.0, 2.0, 20001)
    m = sinusoid(t, [0.3, -0.4], [1.0, 1.5], [0.7, 1.1])
    b = power_balance(m.q, m.qd, m.qdd, p)
    E, U = kinetic_energy(m.q, m.qd, p), potential_energy(m.q, p)
    dt = t[1] - t[0]
    inner = slice(2, -2)
    np.testing.assert_allclose(np.gradient(E, dt)[inner], b["kinetic"][inner], rtol=1e-4, atol=1e-4)
    np.testing.assert_allclose(np.gradient(U, dt)[inner], b["potential"][inner], rtol=1e-4, atol=1e-4)


def test_a_released_arm_without_friction_takes_no_power():
    """Γ = 0: the motors give nothing, so dE/dt = -dU/dt all along the swing."""
    sim = release([0.5, 0.3], [0.0, 0.0], Params(), 1.0, dt=1e-3, friction=False)
    m = sim.motion
    b = power_balance(m.q, m.qd, m.qdd, Params(), friction=False)
    np.testing.assert_allclose(b["motors"], 0.0, atol=1e-9)
    np.testing.assert_allclose(b["kinetic"], -b["potential"], atol=1e-9)
