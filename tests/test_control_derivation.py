"""Computed torque derived with sympy, against the numbers the control lab computes with."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from dynamics import Params, parameter_names, parameter_vector
from dynamics.control import Gains, LinearArm
from dynamics.control.arms import param_tuple
from dynamics.control.derivation import closed_loop
from dynamics.model import symbols as s

D = closed_loop()


def test_the_exact_model_leaves_the_linear_error_equation():
    e = D["error"]
    for j in (0, 1):
        Kp, Kv = (s.Kp1, s.Kv1) if j == 0 else (s.Kp2, s.Kv2)
        err, rate = (s.e1, s.ed1) if j == 0 else (s.e2, s.ed2)
        assert sp.expand(e[j] + Kv * rate + Kp * err) == 0


@pytest.mark.parametrize(("omega", "zeta"), [(10.0, 0.7), (100.0, 1.0), (3.0, 0.0)])
def test_numeric_gains_are_the_derivations(omega, zeta):
    gains = Gains.from_natural_frequency(omega, zeta)
    values = {s.omega: omega, s.zeta: zeta}
    assert gains.Kp == pytest.approx((float(D["Kp"].subs(values)),) * 2, rel=1e-15)
    assert gains.Kv == pytest.approx((float(D["Kv"].subs(values)),) * 2, rel=1e-15)


def test_the_compiled_regressor_product_is_the_derived_computed_torque():
    """The loop's W(q, q̇, v) K̂ (compiled) against the derivation's expression, at random states."""
    from dynamics.control import _loop

    p = Params()
    arm = LinearArm.from_params(p)
    K = arm.standard_vector()
    values = dict(
        zip((s.by_name[n] for n in parameter_names("vertical_friction")), parameter_vector(p), strict=True)
    )
    values |= {s.l1: p.l1, s.g: p.g, s.n2: p.n2}
    rng = np.random.default_rng(0)
    for _ in range(5):
        q1, q2, qd1, qd2, v1, v2 = rng.uniform(-3, 3, 6)
        compiled = _loop.torque_from_regressor(q1, q2, qd1, qd2, v1, v2, param_tuple(p), K)
        at = values | {s.q1: q1, s.q2: q2, s.qd1: qd1, s.qd2: qd2, s.v1: v1, s.v2: v2}
        derived = [float(D["computed_torque"][j].subs(at)) for j in (0, 1)]
        np.testing.assert_allclose(compiled, derived, rtol=1e-12)


def test_a_gravity_compensated_pd_is_left_with_everything_but_gravity():
    from dynamics.model.derivation import derive

    d = derive()
    for j in (0, 1):
        rest = d["inertial"][j] + d["coriolis"][j] + d["friction"][j]
        assert sp.expand(D["pd_share"][j] - rest) == 0
