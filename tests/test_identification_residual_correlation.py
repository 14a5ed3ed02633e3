"""What correlated residuals do to σ, checked against independent computations: the lag-1 coefficient
of synthetic white and AR(1) series, σ's growth under AR(1) noise against the scatter of many least-
squares fits (numpy's lstsq) on that noise, the Monte Carlo window against the exact chi-square law of a
sample standard deviation, and the lab: decimated residuals nearly white, undecimated ones not."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy import stats

from dynamics.identification import FilterConfig, LabConfig, make_trajectory, sample_times
from dynamics.identification.monte_carlo import monte_carlo
from dynamics.identification.preprocessing import System
from dynamics.identification.residual_correlation import ar1_covariance_factor, ar1_sigma_factor, lag1


def ar1(rho: float, n: int, size: int, rng: np.random.Generator) -> np.ndarray:
    """``size`` AR(1) series of unit marginal variance, by the recursion itself (not by the filter)."""
    e = rng.normal(size=(size, n))
    x = np.empty_like(e)
    x[:, 0] = e[:, 0]
    for k in range(1, n):
        x[:, k] = rho * x[:, k - 1] + np.sqrt(1 - rho**2) * e[:, k]
    return x


@pytest.mark.parametrize("rho", [0.0, 0.2, 0.6, -0.3])
def test_lag1_recovers_the_coefficient_of_a_synthetic_series(rho, rng):
    x = ar1(rho, 20000, 1, rng)[0]
    assert lag1(x) == pytest.approx(rho, abs=4 / np.sqrt(20000))


def test_the_ar1_covariance_is_the_dense_toeplitz_product(rng):
    X = rng.normal(size=(60, 4))
    for rho in (0.0, 0.5, -0.7):
        R = rho ** np.abs(np.subtract.outer(np.arange(60), np.arange(60)))
        np.testing.assert_allclose(ar1_covariance_factor(X, rho), X.T @ R @ X, rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="strictly between -1 and 1"):
        ar1_covariance_factor(X, 1.0)


def system_of(W1: np.ndarray, W2: np.ndarray) -> System:
    n = len(W1)
    W = np.vstack([W1, W2])
    names = tuple(f"k{i}" for i in range(W.shape[1]))
    return System(W, np.zeros(2 * n), names, tuple(range(W.shape[1])), np.arange(n) * 0.01, "synthetic")


def test_sigma_growth_under_ar1_noise_matches_the_scatter_of_many_fits(rng):
    """A slow column, a fast (alternating) one and a constant: under AR(1) noise of ρ = 0.5 the first
    and the constant's σ grow by about √3, the alternating one's shrinks; white noise changes nothing."""
    n, runs = 300, 3000
    k = np.arange(n)
    W1 = np.column_stack([np.sin(2 * np.pi * k / n), (-1.0) ** k, np.ones(n)])
    W2 = np.column_stack([np.cos(2 * np.pi * k / n), np.zeros(n), np.ones(n)])
    system = system_of(W1, W2)
    rho = 0.5
    factor = ar1_sigma_factor(system, np.ones(2), (rho, rho))
    noise = np.hstack([ar1(rho, n, runs, rng), ar1(rho, n, runs, rng)])  # (runs, 2n), unit variance
    fits = np.linalg.lstsq(system.W, noise.T, rcond=None)[0].T  # (runs, 3): the estimates' errors
    naive = np.sqrt(np.diag(np.linalg.inv(system.W.T @ system.W)))  # σ's formula with σ_e = 1
    measured = fits.std(axis=0) / naive
    np.testing.assert_allclose(factor, measured, rtol=0.06)  # 3000 runs: ±1.3 % on a std
    assert factor[0] == pytest.approx(np.sqrt((1 + rho) / (1 - rho)), rel=0.05)
    assert factor[1] < 0.7  # the alternating column averages the correlated noise out
    np.testing.assert_allclose(ar1_sigma_factor(system, np.ones(2), (0.0, 0.0)), 1.0, rtol=1e-12)


@pytest.mark.parametrize("N", [12, 100, 1000])
def test_the_window_holds_an_honest_ratio_in_99_7_percent_of_monte_carlos(N):
    """(N - 1) s²/σ² is chi-square with N - 1 degrees of freedom: the exact share of honest runs that
    the window exp(±3/√(2(N - 1))) accepts, close to the 99.73 % of ±3 standard errors."""
    from dynamics.identification.monte_carlo import MonteCarlo

    mc = MonteCarlo(("a",), np.zeros(1), np.zeros((N, 1)), np.ones((N, 1)), "ols")
    lo, hi = mc.ratio_interval
    inside = stats.chi2.cdf((N - 1) * hi**2, N - 1) - stats.chi2.cdf((N - 1) * lo**2, N - 1)
    assert inside == pytest.approx(0.9973, abs=0.004 if N >= 100 else 0.01)
    assert hi < 1.25 if N >= 100 else hi < 2  # far tighter than the former fixed window of 1.4


CONFIG = LabConfig(trajectory="random", seed=2)


@pytest.fixture(scope="module")
def trajectory():
    return make_trajectory(CONFIG, sample_times(10.0, 1000.0))


def test_the_labs_decimated_residuals_are_nearly_white_and_undecimated_ones_are_not(trajectory):
    mc = monte_carlo(CONFIG, 10, trajectory)
    assert mc.lag1 is not None and mc.lag1.shape == (10, 2)
    assert (np.abs(mc.residual_lag1) < 0.3).all(), mc.correlation_summary()
    assert (mc.ar1_factor < 1.3).all() and (mc.ar1_factor > 0.8).all()
    assert "lag-1 autocorrelation after decimation" in mc.correlation_summary()
    slow = monte_carlo(replace(CONFIG, filters=FilterConfig(decimate=False)), 5, trajectory)
    assert (slow.residual_lag1 > 0.9).all()  # 1 kHz rows of a 20 Hz filter: nearly the same noise
    assert (slow.ar1_factor > 2.5).all(), slow.table()  # the ratio measured there is about 5
