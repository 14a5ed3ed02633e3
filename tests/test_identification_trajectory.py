"""Exciting trajectories: Swevers' Fourier series against finite differences, the joint limits on the
sampling grid, the condition number of poor and optimised trajectories, and the reasons given."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import Params
from dynamics.identification.excitation import POOR_COND, excitation_of, normalised_cond
from dynamics.identification.optimisation import OptimiserConfig, optimise_trajectory
from dynamics.identification.trajectory import (
    POOR_KINDS,
    FourierTrajectory,
    JointLimits,
    limit_ratios,
    poor_trajectory,
    random_trajectory,
    sample_times,
    scale_to_limits,
    violations,
)

T = sample_times(10.0, 1000.0)


def test_derivatives_agree_with_finite_differences_of_q():
    """q̇ and q̈ of the series against fourth-order central differences of q on a fine grid."""
    traj = random_trajectory(np.random.default_rng(4), T)
    h = 1e-3
    t = np.linspace(0.5, 9.5, 301)
    q = {k: traj.evaluate(t + k * h)[0] for k in (-2, -1, 1, 2)}
    q0, qd, qdd = traj.evaluate(t)
    qd_fd = (q[-2] - 8 * q[-1] + 8 * q[1] - q[2]) / (12 * h)
    qdd_fd = (-q[-2] + 16 * q[-1] - 30 * q0 + 16 * q[1] - q[2]) / (12 * h**2)
    np.testing.assert_allclose(qd_fd, qd, atol=1e-7 * np.abs(qd).max())
    np.testing.assert_allclose(qdd_fd, qdd, atol=1e-5 * np.abs(qdd).max())


def test_the_series_is_periodic_and_its_mean_position_is_q0():
    traj = FourierTrajectory(0.5, [[0.3, -0.2], [0.1, 0.4]], [[0.2, 0.1], [-0.3, 0.05]], [0.4, -0.2])
    t = np.arange(2000) / 1000.0  # one period, 2 s
    q, qd, qdd = traj.evaluate(t)
    for a, b in zip(traj.evaluate(t + traj.period), (q, qd, qdd), strict=True):
        np.testing.assert_allclose(a, b, atol=1e-12)
    np.testing.assert_allclose(q.mean(axis=0), [0.4, -0.2], atol=1e-12)
    assert traj.bandwidth == 1.0


def test_scaling_reaches_a_limit_on_each_joint_and_breaks_none():
    limits = JointLimits()
    traj = scale_to_limits(
        FourierTrajectory(0.5, [[3.0, 1.0], [0.2, 0.1]], [[0.0, 0.5], [1.0, 0.0]]), limits, T
    )
    assert violations(traj, limits, T) == []
    q, qd, qdd = traj.evaluate(T)
    np.testing.assert_allclose(limit_ratios(q, qd, qdd, traj.q0, limits), 1.0, atol=1e-8)
    too_big = traj.scaled([1.01, 1.0])
    assert len(violations(too_big, limits, T)) >= 1
    assert all("1" in v.split()[0] for v in violations(too_big, limits, T))  # it names joint 1


def test_limits_reject_nonsense():
    with pytest.raises(ValueError, match="qd_max must be positive"):
        JointLimits(qd_max=(0.0, 1.0))
    with pytest.raises(ValueError, match="shape"):
        FourierTrajectory(0.5, [[1.0, 2.0]], [[1.0]])


POOR = {
    "single_sine": (("zz2", "Fv1", "Fv2"), "single sine"),
    "one_joint_still": (("Ia2", "Fs2", "Fv2"), "never moves"),
    "one_sign_speeds": (("Fs1", "o1", "Fs2", "o2"), "never changes sign"),
}


def test_every_poor_kind_is_tested():
    assert set(POOR) == set(POOR_KINDS)


@pytest.mark.parametrize(("kind", "lost", "reason"), [(k, *v) for k, v in POOR.items()])
def test_poor_trajectories_lose_rank_and_say_why(kind, lost, reason):
    limits = JointLimits()
    traj = poor_trajectory(kind, T, limits)
    assert violations(traj, limits, T) == []
    e = excitation_of(*traj.evaluate(T))
    assert e.rank < len(e.names), e.summary()
    assert e.poor and e.cond == float("inf")
    text = " ".join(e.reasons)
    assert reason in text
    assert all(name in text for name in lost), text


def test_speeds_of_one_sign_with_one_zero_crossing_still_flagged():
    """A half period that starts at rest: full rank by one sample, but a condition number far above
    the threshold, and the sgn/constant reason."""
    traj = scale_to_limits(
        FourierTrajectory(0.05, np.zeros((2, 3)), [[1.0, 0.0, 0.3], [0.8, 0.0, -0.2]]), JointLimits(), T
    )
    e = excitation_of(*traj.evaluate(T))
    assert e.poor and e.cond > POOR_COND
    assert any("never changes sign" in r for r in e.reasons)


def test_normalised_condition_number_does_not_depend_on_units():
    traj = random_trajectory(np.random.default_rng(0), T)
    e = excitation_of(*traj.evaluate(T))
    from dynamics import regressor, stack

    W = stack(regressor(*traj.evaluate(T), Params()))
    scaled = W * np.logspace(-3, 3, W.shape[1])  # other units for each parameter
    assert normalised_cond(scaled) == pytest.approx(e.cond, rel=1e-9)
    assert np.linalg.cond(W) > 1000 * e.cond  # in SI units the raw one is decided by units (1.4e5 vs 3.8)


def test_optimiser_beats_the_median_random_trajectory():
    """The optimised trajectory's normalised cond is below the median of 20 random feasible ones."""
    limits = JointLimits()
    rng = np.random.default_rng(2024)
    random_conds = [
        excitation_of(*random_trajectory(rng, T, limits=limits).evaluate(T)).cond for _ in range(20)
    ]
    result = optimise_trajectory(T, limits=limits, config=OptimiserConfig())
    assert violations(result.trajectory, limits, T) == []
    cond = excitation_of(*result.trajectory.evaluate(T)).cond
    assert cond < np.median(random_conds), (cond, np.median(random_conds))
    assert cond < min(random_conds)


def test_precision_design_lowers_the_worst_predicted_sigma_against_its_bound(optimised):
    """The default criterion 'precision': the worst predicted σ% / bound (0.5 % inertial, 1.5 % friction)
    of the optimised trajectory is below that of every one of 20 random feasible trajectories, and it is
    designed for the nominal robot, not the hidden true one."""
    from dynamics.identification.optimisation import BOUNDS_PCT, nominal_prior, predicted_sigma_pct
    from dynamics.identification.truth import true_params

    names = excitation_of(*random_trajectory(np.random.default_rng(0), T).evaluate(T)).names
    bounds = np.array([BOUNDS_PCT.get(n, np.inf) for n in names])

    def worst(traj):
        return float(np.max(predicted_sigma_pct(*traj.evaluate(T)) / bounds))

    rng = np.random.default_rng(2024)
    random_worst = [worst(random_trajectory(rng, T)) for _ in range(20)]
    assert OptimiserConfig().criterion == "precision"
    best = worst(optimised.trajectory)  # optimise_trajectory(T), T as here (tests/conftest.py)
    assert best < min(random_worst), (best, min(random_worst))
    assert nominal_prior(true_params(3)) == Params()


def test_optimiser_config_rejects_nonsense():
    with pytest.raises(ValueError, match="criterion must be one of precision, cond, logdet"):
        OptimiserConfig(criterion="best")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="cond_max must be at least 1"):
        OptimiserConfig(cond_max=0.5)
    with pytest.raises(ValueError, match="sign_speed must be a non-negative speed"):
        OptimiserConfig(sign_speed=-1.0)
