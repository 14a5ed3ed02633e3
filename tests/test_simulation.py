"""Motions: the sinusoid's derivatives, and the released arm obeying energy conservation."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import Params, idm
from dynamics.control.release import release
from dynamics.simulation import SimulationError, sinusoid


def test_sinusoid_derivatives_match_finite_differences():
    t = np.linspace(0, 2, 20001)
    m = sinusoid(t, [0.2, -0.3], [0.8, 0.5], [0.7, 1.3])
    dt = t[1] - t[0]
    np.testing.assert_allclose(np.gradient(m.q, dt, axis=0)[2:-2], m.qd[2:-2], atol=1e-6)
    np.testing.assert_allclose(np.gradient(m.qd, dt, axis=0)[2:-2], m.qdd[2:-2], atol=1e-5)


def test_released_arm_conserves_energy_without_friction():
    sim = release([0.3, 0.2], [0.0, 0.5], Params(), duration=10.0, friction=False)
    energy = sim.E + sim.U
    assert np.abs(energy - energy[0]).max() < 1e-8 * np.abs(energy).max()
    assert np.ptp(sim.motion.q[:, 0]) > 1.0  # it really swung


def test_released_arm_with_zero_torque_satisfies_the_idm():
    """Along the simulated motion, the IDM gives back the torque applied: zero."""
    sim = release([1.0, -0.5], [0.0, 0.0], Params(), duration=2.0, friction=False)
    m = sim.motion
    np.testing.assert_allclose(idm(m.q, m.qd, m.qdd, Params(), friction=False), 0.0, atol=1e-9)


def test_friction_dissipates_and_the_arm_comes_to_rest_below():
    sim = release([0.3, 0.2], [0.0, 0.0], Params(), duration=10.0)
    energy = sim.E + sim.U
    assert energy[-1] < energy[0] - 1.0
    assert np.abs(sim.motion.qd[-500:]).max() < 0.05
    assert sim.motion.q[-1, 0] < -1.0  # hanging down (θ1 = -π/2 is straight down)


def test_horizontal_plane_has_no_gravity_motion():
    sim = release([0.3, 0.2], [0.0, 0.0], Params(), duration=1.0, gravity=False)
    np.testing.assert_allclose(sim.motion.q[-1], [0.3, 0.2], atol=1e-9)


def test_singular_inertia_matrix_is_reported():
    # A point-mass link 2 (zz2 = mx2²/m2) on a massless-at-O1 link 1 and no rotors: H(θ2 = 0) is singular.
    p = Params(zz1=0.0, mx1=0.0, Ia1=0.0, Ia2=0.0, zz2=0.036**2 / 0.26)
    with pytest.raises(SimulationError, match="could not be integrated"):
        release([0.0, 0.0], [0.0, 0.0], p, duration=1.0, friction=False)


@pytest.mark.parametrize(("kw", "msg"), [({"duration": -1}, "duration"), ({"dt": 1.0}, "dt")])
def test_bad_settings_are_refused(kw, msg):
    with pytest.raises(ValueError, match=msg):
        release([0, 0], [0, 0], Params(), **kw)
