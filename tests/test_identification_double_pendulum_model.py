"""DFKI's own model and identified values: the values are theirs (read back from their file), their
torque is the note's IDM where the two models coincide, their set is refused by the lab's consistency
check for a negative inertia about G2, and on the real recordings their model leaves several times the
torque the lab's least squares leaves."""

from __future__ import annotations

from dataclasses import asdict, replace

import numpy as np
import pytest

from dynamics import Params, idm
from dynamics.identification import check_consistency
from dynamics.identification.double_pendulum import RECORDINGS
from dynamics.identification.double_pendulum_model import (
    TheirParameters,
    compare_on,
    standard_parameters,
    their_consistency,
    their_torque,
)
from dynamics.identification.recording import parse_recording
from tests.test_identification_recording import SOURCE

# 200 states, the same at every run: a generator of their own, not one shared by the module's tests.
Q, QD, QDD = np.random.default_rng(3).uniform(-3, 3, (3, 200, 2))


@pytest.mark.skipif(not SOURCE.exists(), reason="the shared data folder is not beside this checkout")
def test_the_values_are_those_of_their_file():
    pairs = (
        line.split(":") for line in (SOURCE / "identified_parameters_model_3.0.yml").read_text().splitlines()
    )
    theirs = {k.strip(): float(v) for k, v in pairs}
    for name, value in asdict(TheirParameters()).items():
        assert value == theirs[name], name


def test_without_rotors_and_coulomb_their_torque_is_the_notes_idm():
    """Their I_j about the joint axis is the note's zz_j, their m_j r_j its mx_j: with Ir = 0 and cf = 0
    (the parts where the two models differ) the torques agree, gravity and angle convention included."""
    d = replace(TheirParameters(), Ir=0.0, cf1=0.0, cf2=0.0, I2=0.07, b1=0.02, b2=0.03)
    p = Params(l1=d.l1, g=d.g, zz1=d.I1, mx1=d.m1 * d.r1, m1=d.m1, Ia1=0.0, zz2=d.I2, mx2=d.m2 * d.r2,
               m2=d.m2, Ia2=0.0, Fs1=0.0, o1=0.0, Fv1=d.b1, Fs2=0.0, o2=0.0, Fv2=d.b2)  # fmt: skip
    np.testing.assert_allclose(their_torque(Q, QD, QDD, d), idm(Q, QD, QDD, p), rtol=1e-12, atol=1e-12)


def test_their_rotor_terms_are_a_rotor_turning_with_link_one():
    """Ir enters as a rotor 1 at gr θ̇1 and a rotor 2 at θ̇1 - gr θ̇2: ½ Ir ((gr θ̇1)² + (θ̇1 - gr θ̇2)²)."""
    d = TheirParameters()
    gravity_free = replace(d, g=0.0, b1=0.0, b2=0.0, cf1=0.0, cf2=0.0)
    without = replace(gravity_free, Ir=0.0)
    extra = their_torque(Q, QD, QDD, gravity_free) - their_torque(Q, QD, QDD, without)
    gr, Ir = d.gr, d.Ir
    M = Ir * np.array([[gr**2 + 1, -gr], [-gr, gr**2]])  # from the rotors' kinetic energy above
    np.testing.assert_allclose(extra, QDD @ M.T, rtol=1e-10, atol=1e-15)


def test_their_friction_saturates_at_cf_pi_over_2():
    names, K = standard_parameters()
    fast = their_torque(np.zeros(2), np.array([1e3, -1e3]), np.zeros(2), replace(TheirParameters(), g=0.0))
    b = np.array([TheirParameters().b1, TheirParameters().b2])
    coulomb = np.abs(fast - b * [1e3, -1e3] - 0.0)
    # far from zero speed, atan(100 q̇) is π/2 to 1e-5; the Coriolis terms at q2 = 0 vanish
    np.testing.assert_allclose(coulomb, [K[names.index("Fs1")], K[names.index("Fs2")]], rtol=1e-4)


def test_the_consistency_check_refuses_their_set_for_a_negative_inertia_about_G2():
    c = their_consistency()
    d = TheirParameters()
    assert d.m2 * d.r2**2 > d.I2  # the fact, from their numbers
    assert not c.physical and len(c.problems) == 1
    assert "zz2 - mx2²/m2" in c.problems[0] and "G2" in c.problems[0]
    consistent = their_consistency(replace(d, I2=d.m2 * d.r2**2 + 1e-3))
    assert consistent.physical, consistent.problems


def test_the_parallel_axis_test_applies_to_any_standard_set():
    names, K = standard_parameters(replace(TheirParameters(), I1=0.01, I2=0.07))
    problems = check_consistency(names, K, 0.2).problems
    assert len(problems) == 1 and problems[0].startswith("zz1 - mx1²/m1") and "G1" in problems[0]
    K[names.index("m2")] = -0.1
    assert any(p.startswith("m2 = -0.1 kg") for p in check_consistency(names, K, 0.2).problems)


def test_their_model_explains_a_recording_it_made():
    """A recording whose torque is their model's: their residual is the filter's only, far below the
    real recordings' (the pipeline of the comparison, checked on data with a known answer)."""
    t = np.arange(0.0, 20.0, 2e-3)
    w = 2 * np.pi * np.array([0.3, 0.7, 1.1])
    q = np.stack([0.8 * np.sin(w[0] * t) + 0.3 * np.sin(w[2] * t), 1.2 * np.sin(w[1] * t + 0.4)], axis=-1)
    qd = np.stack([0.8 * w[0] * np.cos(w[0] * t) + 0.3 * w[2] * np.cos(w[2] * t),
                   1.2 * w[1] * np.cos(w[1] * t + 0.4)], axis=-1)  # fmt: skip
    qdd = np.stack([-0.8 * w[0] ** 2 * np.sin(w[0] * t) - 0.3 * w[2] ** 2 * np.sin(w[2] * t),
                    -1.2 * w[1] ** 2 * np.sin(w[1] * t + 0.4)], axis=-1)  # fmt: skip
    Gamma = their_torque(q, qd, qdd)
    rows = [",".join(f"{x:.12g}" for x in row) for row in np.column_stack([t, q, Gamma])]
    rec = parse_recording("\n".join(["t_s,q1_rad,q2_rad,Gamma1_Nm,Gamma2_Nm", *rows]), "theirs.csv")
    c = compare_on(rec)
    assert max(c.theirs) < 0.01, c  # N·m; the real recordings: 0.1-0.2


@pytest.mark.parametrize("name", sorted(RECORDINGS))
def test_on_the_real_recordings_their_model_leaves_more_than_least_squares(name):
    c = compare_on(RECORDINGS[name])
    assert c.rows > 100
    assert c.theirs[0] > 2.5 * c.least_squares[0] and c.theirs[1] > 1.5 * c.least_squares[1], c
