"""OLS and WLS: exactness, the per-joint noise of Gautier's WLS against the filter's noise bandwidth,
and what a lost rank does to σ."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import integrate

from dynamics import Params, idm, parameter_vector
from dynamics.identification import (
    LabConfig,
    ols,
    random_trajectory,
    run,
    sample_times,
    system_from_states,
    wls,
)
from dynamics.model.base_params import random_states

T = sample_times(10.0, 1000.0)


@pytest.fixture(scope="module")
def result():
    return run(LabConfig(seed=4), trajectory=random_trajectory(np.random.default_rng(3), T))


def test_wls_noise_of_each_joint_is_the_filtered_torque_noise(result):
    """σ_j of the filtered, decimated residuals = σ_Γj √(2 B / fs), B the noise bandwidth of the
    zero-phase Butterworth, ∫ |H(f)|⁴ df = fp ∫ dx / (1 + x⁸)² (computed here by quadrature)."""
    B = result.system.parallel_cutoff * integrate.quad(lambda x: 1 / (1 + x**8) ** 2, 0, np.inf)[0]
    expected = np.array(result.config.measurement.torque_noise) * np.sqrt(2 * B / 1000.0)
    np.testing.assert_allclose(result.estimate.joint_sigma, expected, rtol=0.1)


def test_wls_uses_the_quieter_joint(result):
    """Pooled OLS gives the joint-2 parameters the σ of the noisier joint 1; WLS does not."""
    first = ols(result.system)
    for name in ("Ia2", "Fs2", "Fv2"):
        i = result.names.index(name)
        assert result.estimate.sigma[i] < 0.8 * first.sigma[i]


def test_a_lost_rank_is_reported_and_sigma_is_infinite():
    q, qd, qdd = random_states(100, np.random.default_rng(0))
    q[:, 1], qd[:, 1], qdd[:, 1] = 0.3, 0.0, 0.0  # joint 2 still
    p = Params()
    s = system_from_states(np.arange(100), q, qd, qdd, idm(q, qd, qdd, p), p)
    e = wls(s)
    assert e.rank < 11 and np.isinf(e.sigma).all()


def test_too_few_rows_is_a_clear_error():
    q, qd, qdd = random_states(4, np.random.default_rng(0))
    p = Params()
    s = system_from_states(np.arange(4), q, qd, qdd, idm(q, qd, qdd, p), p)
    with pytest.raises(ValueError, match="8 rows for 11 parameters"):
        ols(s)


def test_exact_data_need_no_weights():
    q, qd, qdd = random_states(300, np.random.default_rng(1))
    p = Params()
    s = system_from_states(np.arange(300), q, qd, qdd, idm(q, qd, qdd, p), p)
    np.testing.assert_allclose(wls(s).K, parameter_vector(p), rtol=1e-9)
