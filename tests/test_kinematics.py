"""The tip and the elbow in R0 (dynamics.model.kinematics) against the derivation and plane geometry:
their heights are the derivation's zG2 and zG1 with the centre of mass moved to the tip (c2 = l2) or to
O2 (c1 = l1); the tip's distance to O1 follows the law of cosines in θ2, and its direction turns with θ1."""

from __future__ import annotations

import numpy as np
import sympy as sp

from dynamics import Params, elbow_position, tip_position
from dynamics.model import symbols as s
from dynamics.model.derivation import derive


def test_the_heights_are_the_derivations_with_the_centre_of_mass_at_the_point(rng):
    d = derive()
    p = Params(l1=0.31, l2=0.17)
    q = rng.uniform(-np.pi, np.pi, size=(200, 2))
    tip_y = sp.lambdify((s.q1, s.q2), d["zG2"].subs({s.c2: p.l2, s.l1: p.l1}), "numpy")
    elbow_y = sp.lambdify((s.q1,), d["zG1"].subs({s.c1: p.l1}), "numpy")
    np.testing.assert_allclose(tip_position(q, p)[:, 1], tip_y(q[:, 0], q[:, 1]), atol=1e-12)
    np.testing.assert_allclose(elbow_position(q, p)[:, 1], elbow_y(q[:, 0]), atol=1e-12)


def test_the_tips_distance_is_the_law_of_cosines_and_its_direction_turns_with_theta1(rng):
    p = Params()
    q = rng.uniform(-np.pi, np.pi, size=(200, 2))
    tip = tip_position(q, p)
    r2 = p.l1**2 + p.l2**2 + 2 * p.l1 * p.l2 * np.cos(q[:, 1])
    np.testing.assert_allclose((tip**2).sum(axis=-1), r2, atol=1e-12)
    turned = tip_position(q + np.array([0.3, 0.0]), p)
    c, sn = np.cos(0.3), np.sin(0.3)
    np.testing.assert_allclose(turned, tip @ np.array([[c, sn], [-sn, c]]), atol=1e-12)
    assert tip_position((0.0, 0.0), p).tolist() == [p.l1 + p.l2, 0.0]
    assert tip_position(np.zeros((3, 4, 2)), p).shape == (3, 4, 2)
