"""Each pre-processing step of the lab matters: its knob produces a measurable failure.

Numbers measured on this trajectory (seed 0 of the lab) are quoted in each test; the bounds leave room
for the seed but not for the failure to vanish.
"""

from __future__ import annotations

import numpy as np
import pytest

from dynamics.identification import (
    FilterConfig,
    LabConfig,
    MeasurementConfig,
    random_trajectory,
    run,
    sample_times,
)

T = sample_times(10.0, 1000.0)


@pytest.fixture(scope="module")
def trajectory():
    return random_trajectory(np.random.default_rng(11), T)


def err(result, name: str) -> float:
    return float(result.error_pct[result.names.index(name)])


def sigma_pct(result, name: str) -> float:
    return float(result.estimate.sigma_pct[result.names.index(name)])


def test_without_any_filter_the_estimate_falls_apart(trajectory):
    """Central differences of raw encoder positions: q̈ noise of ~50 rad/s² against a signal of ~30."""
    good = run(LabConfig(), trajectory=trajectory)
    raw = run(LabConfig(filters=FilterConfig.unfiltered()), trajectory=trajectory)
    inertial = ("Ja", "zz2", "mx2", "MXa", "Ia2")
    assert max(abs(err(good, n)) for n in inertial) < 0.5
    assert max(abs(err(raw, n)) for n in inertial) > 20  # measured ~100 %
    assert raw.validation.ratio[0] > 3  # and the model predicts badly


def test_cutoff_far_too_high_with_high_noise_biases_zz2_and_sigma_hides_it(trajectory):
    """Errors in variables: noise in q̈ shrinks the inertial estimates, and σ% knows nothing of it."""
    high = MeasurementConfig.with_noise("high")
    right = run(LabConfig(measurement=high), trajectory=trajectory)
    wrong = run(LabConfig(measurement=high, filters=FilterConfig(cutoff=100.0)), trajectory=trajectory)
    assert abs(err(right, "zz2")) < 3 * sigma_pct(right, "zz2")  # honest at the default cutoff
    assert err(wrong, "zz2") < -10
    assert abs(err(wrong, "zz2")) > 5 * sigma_pct(wrong, "zz2")  # σ% says a few %: it does not reveal it


def test_filtering_the_torques_but_not_w_biases_friction_without_any_noise(trajectory):
    clean = MeasurementConfig.with_noise("none")
    both = run(LabConfig(measurement=clean), trajectory=trajectory)
    torque_only = run(
        LabConfig(measurement=clean, filters=FilterConfig(parallel="torque")), trajectory=trajectory
    )
    friction = ("Fs1", "Fv1", "Fs2", "Fv2")
    assert max(abs(err(both, n)) for n in friction) < 0.05
    assert max(abs(err(torque_only, n)) for n in friction) > 3
    assert abs(err(torque_only, "Fs1")) > 3 and abs(err(torque_only, "Fs2")) > 3


def test_low_pass_without_decimation_makes_sigma_too_optimistic(trajectory):
    """σ shrinks by √(fs / 2 fp) (6.3 at 1 kHz and 12.5 Hz) while the errors do not: over seeds the
    errors are then many reported σ's (RMS of error/σ ≈ 7), against ≈ 1 with decimation."""
    z_dec, z_nodec, ratios = [], [], []
    for seed in range(8):
        dec = run(LabConfig(seed=seed), trajectory=trajectory)
        nodec = run(LabConfig(seed=seed, filters=FilterConfig(decimate=False)), trajectory=trajectory)
        z_dec.append((dec.estimate.K - dec.true_K) / dec.estimate.sigma)
        z_nodec.append((nodec.estimate.K - nodec.true_K) / nodec.estimate.sigma)
        ratios.append(dec.estimate.sigma / nodec.estimate.sigma)
    fp = dec.system.parallel_cutoff
    assert np.mean(ratios) == pytest.approx(np.sqrt(1000 / (2 * fp)), rel=0.15)
    assert np.sqrt(np.mean(np.square(z_dec))) < 1.5
    assert np.sqrt(np.mean(np.square(z_nodec))) > 4


def test_cutoff_at_or_above_nyquist_is_refused_with_the_numbers():
    with pytest.raises(
        ValueError, match=r"cutoff must be below the Nyquist frequency fs/2 = 500 Hz, got 800"
    ):
        LabConfig(filters=FilterConfig(cutoff=800.0))
    with pytest.raises(ValueError, match=r"trim = 0\.5 s at each end leaves"):
        run(LabConfig(trajectory="random", measurement=MeasurementConfig(duration=1.0)))


@pytest.mark.parametrize("kind", ["single_sine", "one_joint_still", "one_sign_speeds"])
def test_a_poor_trajectory_is_flagged_before_and_fails_after(kind):
    """Flagged on the motion (rank lost, in the excitation and the base step); the fit then predicts the
    validation torques far above the noise floor. The normalised cond of the *estimated* W can look fine
    (with a still joint its noise columns seem independent): it is the motion's rank that tells."""
    r = run(LabConfig(trajectory=kind))
    assert r.excitation.rank < 11 and r.base.rank < 11 and r.excitation.reasons
    assert max(r.validation.ratio) > 10
