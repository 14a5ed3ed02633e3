"""Physical consistency of an estimate, against H(q) recovered from the model itself, and the
constrained fit on a poorly exciting trajectory."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import Params, parameter_names, parameter_vector, regressor
from dynamics.identification import LabConfig, check_consistency, constrained_fit, run

NAMES = parameter_names("vertical_friction")


def min_eigenvalue_of_H_over_q(K: np.ndarray, p: Params) -> float:
    """H(q) column by column from the linear model with unit accelerations (Modern Robotics' trick):
    H e_k = W(q, 0, e_k) K - W(q, 0, 0) K, which removes gravity and the constant friction terms."""
    q2 = np.linspace(-np.pi, np.pi, 721)
    q = np.column_stack([np.zeros_like(q2), q2])
    zero = np.zeros_like(q)
    base = regressor(q, zero, zero, p) @ K
    cols = [regressor(q, zero, np.tile(e, (len(q2), 1)), p) @ K - base for e in np.eye(2)]
    H = np.stack(cols, axis=-1)  # (n, 2, 2)
    np.testing.assert_allclose(H, np.swapaxes(H, 1, 2), atol=1e-12)
    return float(np.linalg.eigvalsh(H).min())


def test_the_2x2_test_is_the_positive_definiteness_of_H_for_every_q():
    p = Params()
    rng = np.random.default_rng(0)
    K0 = parameter_vector(p)
    checked = {True: 0, False: 0}
    for _ in range(300):
        K = K0.copy()
        for name in ("Ja", "zz2", "mx2"):
            K[NAMES.index(name)] *= rng.uniform(-0.5, 2.5)
        K[NAMES.index("Ia2")] = 0.0  # so that the 2x2 matrix alone decides (Ia2 >= 0 only adds to H22)
        brute = min_eigenvalue_of_H_over_q(K, p)
        if abs(brute) < 1e-6:
            continue  # on the boundary: the grid decides, not the physics
        c = check_consistency(NAMES, K, p.l1)
        assert c.physical == (brute > 0), (K, brute, c)
        checked[c.physical] += 1
    assert min(checked.values()) > 30  # both sides were tried


def test_every_true_robot_is_physical_and_each_violation_is_named():
    p = Params()
    assert check_consistency(NAMES, parameter_vector(p), p.l1).physical
    K = parameter_vector(p).copy()
    K[NAMES.index("Fv2")] = -0.01
    K[NAMES.index("Fs1")] = -0.1
    K[NAMES.index("zz2")] = 1e-4  # Ja zz2 < (l1 mx2)²
    c = check_consistency(NAMES, K, p.l1)
    assert not c.physical and len(c.problems) == 3
    text = " ".join(c.problems)
    assert "H(q) is not positive definite" in text and "Fv2" in text and "Fs1" in text
    assert "o1" not in text  # the offsets have no sign


@pytest.fixture(scope="module")
def poor():
    return run(LabConfig(trajectory="single_sine", constrained=True))


def test_a_single_sine_gives_an_impossible_robot_and_the_constrained_fit_repairs_it(poor):
    assert poor.excitation.poor and not poor.consistency.physical
    assert poor.constrained_consistency is not None and poor.constrained_consistency.physical
    v, c = poor.validation.rms, poor.constrained_validation.rms
    assert c[0] < v[0] / 3 and c[1] < v[1] / 3, (v, c)


def test_the_constrained_fit_leaves_a_physical_estimate_alone():
    r = run(LabConfig(trajectory="random", seed=2))
    assert r.consistency.physical
    c = constrained_fit(r.system, r.truth.l1)  # WLS's weights
    np.testing.assert_allclose(c.K, r.estimate.K, rtol=1e-6, atol=1e-12)
