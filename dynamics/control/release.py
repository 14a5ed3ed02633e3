"""The released arm: the free motion under the direct model from a state with Γ = 0 (the motors let go).

``release`` integrates the direct dynamic model of eq. (2), q̈ = g(q, q̇, Γ), with Γ = 0: the arm swings
under gravity, and without friction its energy E + U stays constant -- a check of the model and of the
integrator at once.

Integration: classical Runge-Kutta (RK4) with a fixed step, in the compiled loop that every simulation
of the project shares (``simulate.integrate``: the control lab and the identification lab's
closed-loop data use it too), run here in open loop. Coulomb friction makes q̈ jump when a speed changes
sign; an adaptive integrator then shrinks its step without end, while a fixed step just chatters by a
negligible amount around a stop (θ̇ of order Fs·dt/H). 1 ms steps keep the energy drift without friction
below 1e-8 of E + U over 10 s for the default arm (tests/test_simulation.py). At rest (θ̇_i = 0 exactly)
eq. (24) still gives the friction offset o_i, a constant torque that would start a motion by itself; a
friction force cannot, so the integration takes it as zero at exactly zero speed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..model.arrays import Array
from ..model.numeric import kinetic_energy, potential_energy
from ..model.params import Params
from ..model.text import Text
from ..simulation import Motion, SimulationError
from .arms import arm_ddm, param_tuple
from .simulate import integrate


@dataclass(frozen=True)
class Simulation:
    """The result of ``release``: the motion, the torques applied and the energies along it."""

    motion: Motion
    Gamma: Array  # (n, 2), N·m
    E: Array  # kinetic energy, J
    U: Array  # potential energy, J


def release(
    q0: npt.ArrayLike,
    qd0: npt.ArrayLike,
    p: Params,
    duration: float = 10.0,
    dt: float = 1e-3,
    gravity: bool = True,
    friction: bool = True,
) -> Simulation:
    """Integrate q̈ = g(q, q̇, Γ = 0) from (q0, q̇0) for ``duration`` s with RK4 steps of ``dt`` s.

    >>> sim = release([0.0, 0.0], [0.0, 0.0], Params(), duration=1.0, friction=False)
    >>> bool(sim.motion.q[-1, 0] < 0)  # it falls
    True
    """
    if not (np.isfinite(duration) and 0 < duration <= 600):
        raise ValueError(Text("duration must be in (0, 600] s, got {duration}", duration=duration))
    if not (np.isfinite(dt) and 0 < dt <= 0.05):
        raise ValueError(Text("dt must be in (0, 0.05] s, got {dt}", dt=dt))
    x0 = np.concatenate([np.asarray(q0, dtype=np.float64), np.asarray(qd0, dtype=np.float64)])
    if x0.shape != (4,) or not np.isfinite(x0).all():
        raise ValueError(
            Text(
                "the initial state must be two finite angles and two speeds, got q0={q0}, qd0={qd0}",
                q0=q0,
                qd0=qd0,
            )
        )
    arm = param_tuple(p, gravity, friction)
    n = round(duration / dt) + 1
    t = np.arange(n) * dt
    xs, _, _, diverged = integrate(arm, x0, n - 1, dt)  # Γ = 0 throughout
    if diverged >= 0:
        x = xs[diverged]
        raise SimulationError(
            Text(
                "the direct model could not be integrated past t = {t:.3f} s (q = {q} rad): the speeds ran "
                "away. Is H(q) nearly singular (zz_j = mx_j²/m_j with no rotor)?",
                t=float(t[diverged]),
                q=x[:2].round(3),
            )
        )
    q, qd = xs[:, :2], xs[:, 2:]
    Gamma = np.zeros((n, 2))
    at_rest = np.where(qd == 0.0, np.array([arm.o1, arm.o2]), 0.0)  # as the integration: no offset at rest
    qdd = arm_ddm(arm, q, qd, Gamma + at_rest)
    motion = Motion(np.asarray(t, dtype=np.float64), q, qd, qdd)
    return Simulation(motion, Gamma, kinetic_energy(q, qd, p), potential_energy(q, p, gravity))
