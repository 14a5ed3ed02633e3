"""The energy model: E + U = h K derived and generated, the power balance in regressor form, and the
energy estimator of the identification lab against the IDM route on the same data."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from dynamics import Params, kinetic_energy, parameter_vector, potential_energy, regressor
from dynamics.identification import FilterConfig, LabConfig, MeasurementConfig, run
from dynamics.identification.trajectory import FourierTrajectory
from dynamics.model import symbols as s
from dynamics.model.energy_form import energy, energy_regressor, friction_power_regressor, power_regressor
from dynamics.model.energy_model import energy_regressor as h_numeric
from dynamics.model.energy_model import friction_power_regressor as pi_numeric
from dynamics.model.linear_form import K_symbols
from dynamics.model.linear_models import MODELS


@pytest.mark.parametrize("model", list(MODELS))
def test_h_times_K_is_the_energy_of_the_derivation(model):
    h = energy_regressor(model)
    EU = energy(MODELS[model].gravity)
    from dynamics.model.linear_form import REGROUPED

    assert sp.expand((h * sp.Matrix(K_symbols(model)))[0].subs(REGROUPED) - EU) == 0


@pytest.mark.parametrize("model", list(MODELS))
def test_numeric_h_gives_the_energies(model, rng):
    p = Params()
    q, qd = rng.uniform(-3, 3, (200, 2)), rng.uniform(-5, 5, (200, 2))
    E_U = kinetic_energy(q, qd, p) + potential_energy(q, p, MODELS[model].gravity)
    np.testing.assert_allclose(h_numeric(q, qd, p, model) @ parameter_vector(p, model), E_U, rtol=1e-12)


@pytest.mark.parametrize("model", list(MODELS))
def test_power_row_is_qd_transpose_W(model, rng):
    """d/dt(h K) + π K = q̇ᵀ W K: the numeric h by finite differences along a motion, against W."""
    p = Params()
    q0, qd, qdd = rng.uniform(-3, 3, 2), rng.uniform(-5, 5, 2), rng.uniform(-10, 10, 2)
    dt = 1e-6
    h = [h_numeric(q0 + qd * t + 0.5 * qdd * t**2, qd + qdd * t, p, model) for t in (-dt, dt)]
    row = (h[1] - h[0]) / (2 * dt) + pi_numeric(qd, p, model)
    np.testing.assert_allclose(row, qd @ regressor(q0, qd, qdd, p, model), rtol=1e-6, atol=1e-7)
    assert power_regressor(model).shape == (1, len(K_symbols(model)))


def test_friction_stores_no_energy_and_dissipates_its_power():
    h, pi = energy_regressor("vertical_friction"), friction_power_regressor("vertical_friction")
    names = [k.name for k in K_symbols("vertical_friction")]
    for j, name in enumerate(names):
        if name in ("Fs1", "o1", "Fv1", "Fs2", "o2", "Fv2"):
            assert h[0, j] == 0 and pi[0, j] != 0
        else:
            assert pi[0, j] == 0
    assert pi[0, names.index("Fs1")] == s.qd1 * sp.sign(s.qd1)  # |θ̇1| >= 0: Coulomb friction takes power


@pytest.fixture(scope="module")
def trajectory(optimised) -> FourierTrajectory:
    return optimised.trajectory  # tests/conftest.py: computed once for the suite


def test_energy_estimator_is_exact_on_exact_data(trajectory):
    config = LabConfig(
        estimator="energy", derivatives="exact", measurement=MeasurementConfig.with_noise("none")
    )
    r = run(config, trajectory=trajectory)
    assert r.estimate.method == "energy" and r.estimate.rank == 11
    assert np.abs(r.error_pct).max() < 1e-3


def test_an_interval_that_divides_the_period_repeats_the_same_equations(trajectory):
    """A 2 s period cut in 0.2 s intervals gives 10 distinct equations for 11 parameters."""
    config = LabConfig(estimator="energy", energy_interval=0.2, derivatives="exact")
    r = run(config, trajectory=trajectory)
    assert r.estimate.rank == 10
    assert np.isinf(r.estimate.sigma).all()


def test_with_the_default_filter_the_idm_route_is_the_more_precise(trajectory):
    idm = run(LabConfig(), trajectory=trajectory).estimate
    en = run(LabConfig(estimator="energy"), trajectory=trajectory).estimate
    for name in ("zz2", "mx2", "Ia2", "Fs1", "Fs2"):
        i = idm.names.index(name)
        assert en.sigma_pct[i] > 1.5 * idm.sigma_pct[i], name


def test_with_noisy_positions_the_energy_model_escapes_the_bias_of_q_dd(trajectory):
    """High position noise under a high cutoff: q̈ is noisy, the IDM's W is biased (errors in
    variables); the energy model needs no q̈ and stays near the truth."""
    idm_err, en_err = [], []
    for seed in range(3):
        noisy = dict(measurement=MeasurementConfig.with_noise("high"), filters=FilterConfig(cutoff=100.0))
        r_idm = run(LabConfig(seed=seed, **noisy), trajectory=trajectory)
        r_en = run(LabConfig(seed=seed, estimator="energy", **noisy), trajectory=trajectory)
        i = r_idm.names.index("zz2")
        idm_err.append(r_idm.error_pct[i])
        en_err.append(r_en.error_pct[i])
        # The IDM's error is far beyond its own σ: σ% does not reveal a bias.
        assert abs(r_idm.error_pct[i]) > 5 * r_idm.estimate.sigma_pct[i]
    assert np.mean(idm_err) < -10  # zz2 biased low by the noise in q̈
    assert np.abs(en_err).max() < 5
