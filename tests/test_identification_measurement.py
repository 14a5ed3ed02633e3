"""The hidden true robot, the sensors (encoder counts through the gear, noise) and closed-loop data."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import Params, idm
from dynamics.identification.closed_loop import track
from dynamics.identification.measurement import MeasurementConfig, measure, quantisation_step
from dynamics.identification.trajectory import random_trajectory, sample_times
from dynamics.identification.truth import perturbed_params, true_params
from dynamics.model.params import STANDARD_NAMES, problems

T = sample_times(10.0, 1000.0)
TRAJ = random_trajectory(np.random.default_rng(7), T)


def test_quantisation_step_is_one_motor_count_through_the_gear():
    p = Params(n1=50.0, n2=20.0)
    step = quantisation_step(4096, p)
    np.testing.assert_allclose(step, [2 * np.pi / (4096 * 50), 2 * np.pi / (4096 * 20)], rtol=1e-15)
    data = measure(TRAJ, p, MeasurementConfig(q_noise=0.0, torque_noise=(0.0, 0.0)), np.random.default_rng(0))
    counts = data.q / step
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-6)  # whole counts
    assert np.abs(data.q - data.q_true).max() <= step.max() / 2 * (1 + 1e-9)
    err = data.q - data.q_true  # uniform over one count: standard deviation step/√12
    np.testing.assert_allclose(err.std(axis=0), step / np.sqrt(12), rtol=0.05)


def test_noise_levels_are_the_configured_ones():
    config = MeasurementConfig(counts=None, q_noise=np.deg2rad(1e-2), torque_noise=(0.05, 0.02))
    data = measure(TRAJ, Params(), config, np.random.default_rng(1))
    np.testing.assert_allclose((data.q - data.q_true).std(axis=0), np.deg2rad(1e-2), rtol=0.03)
    np.testing.assert_allclose((data.Gamma - data.Gamma_true).std(axis=0), [0.05, 0.02], rtol=0.03)
    np.testing.assert_allclose(data.Gamma_true, idm(data.q_true, data.qd_true, data.qdd_true, Params()))


def test_defaults_are_the_issues():
    c = MeasurementConfig()
    assert (c.fs, c.duration, c.counts, c.torque_noise) == (1000.0, 10.0, 4096, (0.05, 0.02))
    assert np.rad2deg(c.q_noise) == pytest.approx(1e-3)
    assert len(T) == 10_000


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"fs": -1.0}, "fs must be a positive"),
        ({"counts": 0}, "counts must be a positive whole number"),
        ({"torque_noise": (0.1, -0.1)}, "torque_noise must be two non-negative"),
        ({"source": "magic"}, "source must be"),
    ],
)
def test_bad_measurement_settings_are_refused_with_a_reason(changes, message):
    with pytest.raises(ValueError, match=message):
        MeasurementConfig(**changes)


def test_the_true_robot_is_a_valid_perturbation_fixed_by_its_seed():
    base = Params()
    robots = [true_params(seed) for seed in range(30)]
    assert true_params(None) == base
    assert true_params(5) == true_params(5)
    assert len({r for r in robots}) == 30
    for r in robots:
        assert problems(r) == []
        for name in STANDARD_NAMES:
            ratio = getattr(r, name) / getattr(base, name)
            assert 0.8 <= ratio <= 1.2
        for name in ("l1", "l2", "g", "n1", "n2"):  # the known constants stay known
            assert getattr(r, name) == getattr(base, name)
    # The draw is redone, not clamped, when zz_j < mx_j²/m_j: the factors of zz1 are not piled at a bound.
    f = np.array([r.zz1 / base.zz1 for r in robots])
    assert f.std() > 0.05
    with pytest.raises(ValueError, match="spread"):
        perturbed_params(np.random.default_rng(0), spread=1.5)


def test_closed_loop_data_obey_the_idm_and_differ_from_the_reference():
    p = true_params(2)
    t = sample_times(3.0, 1000.0)
    q, qd, qdd, Gamma = track(TRAJ, p, t)
    np.testing.assert_allclose(idm(q, qd, qdd, p), Gamma, atol=1e-9)  # the data set's contract
    q_ref, *_ = TRAJ.evaluate(t)
    error = np.abs(q - q_ref).max(axis=0)
    assert (error > 1e-4).all() and (error < 0.05).all(), error  # it tracks, imperfectly
    # The recorded q̇ and q̈ are those of the motion: the trapezoid of q̇ gives each step of q (to 1e-5
    # rad against steps of ~5e-3 rad), and the central second differences of q give q̈ to a few per cent
    # (the held torque makes q̈ step at each control update; the record is its mean over the sample).
    np.testing.assert_allclose(np.diff(q, axis=0), (qd[1:] + qd[:-1]) / 2 * 1e-3, atol=1e-5)
    qdd_fd = (q[2:] - 2 * q[1:-1] + q[:-2]) * 1e6
    rms = np.sqrt(np.mean((qdd_fd - qdd[1:-1]) ** 2, axis=0))
    assert (rms < 0.05 * np.sqrt(np.mean(qdd**2, axis=0))).all(), rms
