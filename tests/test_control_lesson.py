"""What lesson 16 says each imperfect model does to computed torque, against the lab's own runs.

The lesson's forcing terms, filtered by the error equation ë + Kv ė + Kp e = -f that it states, must
give the simulated tracking error: f = H⁻¹ (δJa v1, 0) for Ja 20 % too large (not δJa v1 / H11), and
f = -H⁻¹ F(θ̇) for friction left uncompensated. Each run is the lesson's own button (its set-up). And H is
read off W only once the torque at rest, W(θ, 0, 0) K, is subtracted.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import lsim

from dynamics import inertia_matrix, parameter_vector, regressor
from dynamics.lab.control import lab_arm, run_lab, true_model
from lessons.course import lesson

ARM = lab_arm(0)


def _button(**match):
    setups = [c for c in lesson("control").controls if all(getattr(c, k) == v for k, v in match.items())]
    assert len(setups) == 1, match
    return setups[0]


def _filtered(forcing: np.ndarray, t: np.ndarray, Kp: float, Kv: float) -> np.ndarray:
    """e with ë + Kv ė + Kp e = -forcing, from rest (scipy's own linear simulation)."""
    return np.stack([lsim(([-1.0], [1.0, Kv, Kp]), forcing[:, j], t)[1] for j in (0, 1)], axis=-1)


def _relative_rms(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    settled = slice(len(a) // 10, None)  # after the first second of ten
    return np.sqrt(np.mean((a - b)[settled] ** 2, 0) / np.mean(b[settled] ** 2, 0))


@pytest.mark.slow
def test_ja_20_percent_too_large_forces_the_error_by_the_inverse_of_h():
    setup = _button(parameter="Ja")
    r = run_lab(setup.settings())
    Kp, Kv = float(r.gains.Kp[0]), float(r.gains.Kv[0])
    e, ed = r.q_ref - r.q, r.qd_ref - r.qd
    v1 = r.qdd_ref[:, 0] + Kv * ed[:, 0] + Kp * e[:, 0]  # what the controller asks joint 1 for
    dJa = setup.percent / 100 * true_model(ARM).value("Ja")
    H = inertia_matrix(r.q, ARM)
    lesson_forcing = np.linalg.inv(H)[:, :, 0] * (dJa * v1)[:, None]  # H⁻¹ (δJa v1, 0)
    assert np.all(_relative_rms(_filtered(lesson_forcing, r.t, Kp, Kv), e) < 0.1)
    printed_before = (dJa * v1 / H[:, 0, 0])[:, None] * [1.0, 0.0]  # δJa v1 / H11: joint 1 only
    assert _relative_rms(_filtered(printed_before, r.t, Kp, Kv), e)[0] > 0.2


@pytest.mark.slow
def test_uncompensated_friction_costs_an_error_of_h_inverse_f_over_kp():
    setup = _button(controller="computed_torque", friction_compensation=False)
    r = run_lab(setup.settings())
    Kp, Kv = float(r.gains.Kp[0]), float(r.gains.Kv[0])
    e = r.q_ref - r.q
    p = ARM
    F = np.stack(
        [
            p.Fs1 * np.sign(r.qd[:, 0]) + p.o1 + p.Fv1 * r.qd[:, 0],
            p.Fs2 * np.sign(r.qd[:, 1]) + p.o2 + p.Fv2 * r.qd[:, 1],
        ],
        axis=-1,
    )
    forcing = -np.einsum("nij,nj->ni", np.linalg.inv(inertia_matrix(r.q, p)), F)  # θ̈ - v = -H⁻¹ F
    assert np.all(_relative_rms(_filtered(forcing, r.t, Kp, Kv), e) < 0.1)
    # The quasi-static size the lesson gives, (H⁻¹ F)_j / Kp, in rad (Kp in 1/s²), is the error's:
    assert np.all(_relative_rms(-forcing / Kp, e) < 0.3)


def test_the_gravity_compensation_button_leaves_friction_to_the_pd_as_the_lesson_says():
    """The prose: 'the PD is left with the inertial, Coriolis/centrifugal and friction torques'."""
    setup = _button(controller="pd_gravity")
    c = setup.settings().controller
    assert not c.friction_compensation and "friction compensated" not in c.describe()
    assert "friction left to the PD" in setup.title


@pytest.mark.parametrize("q", [(0.3, -1.1), (-2.0, 2.5)])
def test_h_is_read_off_w_only_after_the_torque_at_rest_is_subtracted(q):
    """Lesson 16: H's column j is W(θ, 0, u_j) K - W(θ, 0, 0) K; W(θ, 0, u_j) K alone holds gravity and the
    offsets o_j too."""
    K = parameter_vector(ARM, "vertical_friction")
    at_rest = regressor(q, [0, 0], [0, 0], ARM, "vertical_friction") @ K
    columns = [regressor(q, [0, 0], u, ARM, "vertical_friction") @ K for u in ([1, 0], [0, 1])]
    H = inertia_matrix(q, ARM)
    np.testing.assert_allclose(np.stack(columns, -1) - at_rest[:, None], H, rtol=1e-12, atol=1e-15)
    assert np.abs(np.stack(columns, -1) - H).min() > 1e-3  # without the subtraction it is not H
