"""The closed-loop simulator against independent results: the Python loop it replaced, the linear error
equation of computed torque, the steady state of a PD, and the base parameters standing for the arm."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from dynamics import Params, idm, inertia_matrix, parameter_vector
from dynamics.control import ClosedLoop, Controller, Gains, Hardware, LinearArm, Sinusoid, simulate
from dynamics.control.arms import param_tuple, torque
from dynamics.identification import random_trajectory, sample_times, track, true_params
from dynamics.model.four_solids import FourSolidArm, Rotor2
from dynamics.simulation import SimulationError
from tests.benchmarks.closed_loop import baseline_track

SLOW = Sinusoid((0.3, 0.6), (0.6, 0.5), (0.3, 0.4))
P = true_params(1)


@pytest.mark.parametrize("rotor", [None, Rotor2()], ids=["note's arm", "four solids"])
def test_track_gives_the_data_of_the_python_loop_it_replaced(rotor):
    """The identification lab's closed-loop data, from the compiled loop and from the loop it replaced
    (kept in the benchmark), agree to rounding: for the note's arm and the appendix's four solids."""
    t = sample_times(1.0, 1000.0)
    reference = random_trajectory(np.random.default_rng(4), t)
    new, old = track(reference, P, t, rotor=rotor), baseline_track(reference, P, t, rotor=rotor)
    for a, b in zip(new, old, strict=True):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10)


def test_computed_torque_error_obeys_the_linear_error_equation():
    """With the exact model, ë + Kv ė + Kp e = 0 on each joint: from an initial error, e(t) is the damped
    oscillation of that equation, whatever the arm does. The sampled loop departs from it in proportion
    to the control period (the zero-order hold): half as much at 20 kHz as at 10 kHz."""
    omega, zeta, e0 = 20.0, 0.3, np.array([0.05, -0.03])
    q0, qd0, _ = SLOW.evaluate([0.0])
    controller = Controller("computed_torque", omega=omega, zeta=zeta)
    wd = omega * np.sqrt(1 - zeta**2)
    deviation = []
    for rate in (10_000, 20_000):
        # Friction off: its compensation is exact too, but sgn(q̇) may flip between two updates.
        loop = ClosedLoop(
            SLOW, controller, 1.0, Hardware(rate=rate), start=(q0[0] - e0, qd0[0]), friction=False
        )
        run = loop.run(P)
        decay = np.exp(-zeta * omega * run.t) * (np.cos(wd * run.t) + zeta * omega / wd * np.sin(wd * run.t))
        deviation.append(np.abs(run.error - np.outer(decay, e0)).max())
    assert np.abs(run.error[run.t > 0.05]).max() > 0.01  # the oscillation is there to be matched
    assert deviation[1] < 5e-4 * np.abs(e0).max()
    assert 1.8 < deviation[0] / deviation[1] < 2.2, deviation


def test_pd_alone_settles_where_its_spring_holds_the_weight():
    """PD alone on a still reference (no friction): at rest Kp e = G(q), so the arm sags below the
    reference by e = Kp⁻¹ G(q_r - e); with gravity compensation it does not sag."""
    still = Sinusoid((0.4, 0.3), (0.0, 0.0), (0.0, 0.0))
    gains = Gains((60.0, 20.0), (3.0, 0.5))
    run = simulate(still, P, controller=Controller("pd", gains=gains), duration=4.0, friction=False)
    e = run.error[-1]
    q = np.array([0.4, 0.3]) - e
    G = idm(q, [0.0, 0.0], [0.0, 0.0], P, friction=False)
    np.testing.assert_allclose(np.array(gains.Kp) * e, G, rtol=1e-6)
    assert np.abs(e).min() > 0.005  # a sag one can see
    compensated = simulate(
        still, P, controller=Controller("pd_gravity", gains=gains), duration=4.0, friction=False
    )
    assert np.abs(compensated.error[-1]).max() < 1e-9


def test_base_parameters_move_the_arm_as_the_arm_itself():
    """A LinearArm holding only the base parameters (or all 14 standard ones) is the same arm."""
    controller = Controller("computed_torque", omega=30.0)
    runs = [
        simulate(SLOW, arm, Params(), controller, 2.0)
        for arm in (P, LinearArm.from_params(P), LinearArm.from_params(P, "standard"))
    ]
    for other in runs[1:]:
        np.testing.assert_allclose(other.q, runs[0].q, atol=1e-12)
        np.testing.assert_allclose(other.Gamma, runs[0].Gamma, atol=1e-10)


def test_the_unidentifiable_combinations_never_matter():
    """Two beliefs with the same base parameters but different standard ones (zz1 traded for Ia1 and
    m2, mx1 for m2) command the same torques: the controller needs the base parameters only."""
    p = Params()
    d_Ia1, d_m2 = 2e-6, 0.05
    other = p.replace(
        Ia1=p.Ia1 + d_Ia1,
        m2=p.m2 + d_m2,
        zz1=p.zz1 - p.n1**2 * d_Ia1 - p.l1**2 * d_m2,
        mx1=p.mx1 - p.l1 * d_m2,
        m1=p.m1 + 0.2,  # m1 appears nowhere in the dynamics
    )
    assert other != p
    np.testing.assert_allclose(parameter_vector(other), parameter_vector(p), rtol=1e-12)
    for kind in ("pd_gravity", "pd_feedforward", "computed_torque"):
        a, b = (simulate(SLOW, P, belief, Controller(kind, omega=40.0), 2.0) for belief in (p, other))
        np.testing.assert_allclose(a.Gamma, b.Gamma, atol=1e-10)


def test_inertia_matrix_from_the_regressor_with_unit_accelerations():
    arm = LinearArm.from_params(P)
    q = np.random.default_rng(0).uniform(-3, 3, (50, 2))
    np.testing.assert_allclose(arm.inertia_matrix(q), inertia_matrix(q, P), rtol=1e-12, atol=1e-15)


def test_computed_torque_is_the_regressor_times_the_base_parameters():
    """Γ = W(q, q̇, v) K̂ equals the IDM at q̈ = v: the regressor form is the model, not an approximation."""
    rng = np.random.default_rng(1)
    q, qd, v = (rng.uniform(-3, 3, (20, 2)) for _ in range(3))
    K = LinearArm.from_params(P).standard_vector()
    np.testing.assert_allclose(torque(param_tuple(P), q, qd, v, K), idm(q, qd, v, P), rtol=1e-12)


def test_parts_add_up_to_the_applied_torque_and_qdd_is_the_motions():
    run = simulate(SLOW, P, controller=Controller("pd_gravity", omega=40.0), duration=2.0)
    np.testing.assert_allclose(sum(run.parts.values()), run.Gamma, atol=1e-9)
    # Γ is held over each period, so q̇ changes by about q̈ dt (friction off: Coulomb's sgn(q̇) makes
    # a joint near rest chatter, q̈ jumping by 2 Fs / H within a period).
    run = simulate(SLOW, P, controller=Controller("pd_gravity", omega=40.0), duration=2.0, friction=False)
    fd = np.diff(run.qd, axis=0) / run.hardware.dt
    rms = lambda x: np.sqrt(np.mean(x**2, axis=0))  # noqa: E731
    assert (rms(fd - run.qdd[:-1]) < 0.05 * rms(run.qdd)).all()


def test_saturation_caps_the_torque_and_is_counted():
    run = simulate(
        SLOW,
        P,
        controller=Controller("pd", omega=60.0),
        duration=3.0,
        hardware=Hardware(saturation=(0.8, 0.2)),
    )
    assert np.abs(run.Gamma[:, 0]).max() <= 0.8 and np.abs(run.Gamma[:, 1]).max() <= 0.2
    assert (run.saturated_s > 0.05).all()
    free = simulate(SLOW, P, controller=Controller("pd", omega=60.0), duration=3.0)
    assert (free.saturated_s == 0).all() and (run.rms_error > free.rms_error).all()


def test_what_breaks_a_sampled_loop():
    """A one-period delay and encoder counts cost tracking; a delay also eats the stability margin: a gain
    the loop holds without it diverges with it, and the run stops at the time it did, without NaNs."""
    controller = Controller("computed_torque", omega=100.0)
    ideal = simulate(SLOW, P, controller=controller, duration=2.0)
    late = simulate(SLOW, P, controller=controller, duration=2.0, hardware=Hardware(delay=True))
    coarse = simulate(SLOW, P, controller=controller, duration=2.0, hardware=Hardware(counts=512))
    assert (late.rms_error > 1.3 * ideal.rms_error).all()
    assert (coarse.rms_error > 3 * ideal.rms_error).all() and np.isfinite(coarse.q).all()
    stiff = Controller("computed_torque", omega=700.0)  # ω T = 0.7: inside the sampled loop's margin
    assert np.isfinite(simulate(SLOW, P, controller=stiff, duration=2.0).q).all()
    with pytest.raises(SimulationError, match=r"diverged at t = 0\.\d\d\d s") as err:
        simulate(SLOW, P, controller=stiff, duration=2.0, hardware=Hardware(delay=True))
    assert "nan" not in str(err.value).lower()


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Controller("computed_torque", omega=0.0), "ω must be a natural frequency"),
        (lambda: Controller("pd", zeta=-1.0), "ζ must be a damping ratio"),
        (lambda: Gains((-1.0, 1.0), (1.0, 1.0)), "Kp must be two gains between 0"),
        (lambda: Hardware(saturation=(0.0, 1.0)), "saturation must be two positive torques"),
        (lambda: Hardware(rate=5.0), "rate must be a control rate"),
        (lambda: Hardware(counts=0), "counts must be a whole number"),
        (lambda: ClosedLoop(SLOW, duration=-1.0), "duration must be a positive number"),
        (lambda: LinearArm(("Ja", "zz1"), [0.04, 0.02]), "cannot be given together"),
        (lambda: LinearArm(("Ja",), [np.nan]), "K must be finite"),
    ],
)
def test_bad_settings_are_refused_in_words(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_an_arm_that_cannot_exist_is_not_simulated():
    arm = LinearArm.from_params(P)
    bad = arm.with_values({"zz2": -0.001})
    with pytest.raises(ValueError, match="cannot be simulated: H\\(q\\) is not positive definite"):
        simulate(SLOW, bad, arm)


def test_importing_the_control_package_compiles_nothing():
    code = (
        "import sys, dynamics, dynamics.control, dynamics.simulation; "
        "print(sorted(m for m in ('numba', 'sympy', 'viser') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_appendix_arm_is_tracked_exactly_with_its_primed_parameters():
    """The four solids of the appendix move by their own model; computed torque with the note's form
    of them (the primed parameters) tracks as the exact model does, the unprimed ones do not, and the
    applied torque still splits exactly into four parts."""
    from dynamics.lab.control import true_model

    arm = FourSolidArm(P, Rotor2(mr2=0.08))
    ct = Controller("computed_torque", omega=60.0)
    primed = simulate(SLOW, arm, true_model(arm), ct, 2.0)
    note = simulate(SLOW, P, true_model(P), ct, 2.0)
    unprimed = simulate(SLOW, arm, true_model(P), ct, 2.0)
    assert primed.rms_error.max() < 2 * note.rms_error.max()
    assert (unprimed.rms_error > 5 * primed.rms_error).all()
    np.testing.assert_allclose(sum(primed.parts.values()), primed.Gamma, atol=1e-9)
