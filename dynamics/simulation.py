"""Motions of the arm: a prescribed sinusoid per joint, and the free motion under the direct model.

``sinusoid`` gives q, q̇, q̈ in closed form, so the IDM along it is exact. ``release`` integrates the
direct dynamic model of eq. (2), q̈ = g(q, q̇, Γ), from a state with Γ = 0 (the motors let go): the arm
swings under gravity, and without friction its energy E + U stays constant -- a check of the model and
of the integrator at once.

Integration (``Integrator``, also used for the closed-loop data of the identification lab): classical
Runge-Kutta (RK4) with a fixed step. Coulomb friction makes q̈ jump when a speed changes sign; an
adaptive integrator then shrinks its step without end, while a fixed step just chatters by a negligible
amount around a stop (θ̇ of order Fs·dt/H). 1 ms steps keep the energy drift
without friction below 1e-8 of E + U over 10 s for the default arm (tests/test_simulation.py).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _kernels as k
from .arrays import Array
from .four_solids import FourSolidArm, Rotor2
from .numeric import effective, kinetic_energy, potential_energy
from .params import Params

MAX_SPEED = 1e3  # rad/s: beyond this the motion is not a motion of an arm any more


class SimulationError(ValueError):
    """The direct model could not be integrated (singular H, runaway speeds...)."""


@dataclass(frozen=True)
class Motion:
    """A sampled motion: t (n,), q, qd, qdd (n, 2), in s, rad, rad/s, rad/s²."""

    t: Array
    q: Array
    qd: Array
    qdd: Array

    def at(self, time: float) -> tuple[Array, Array, Array]:
        """The state at ``time`` (linear interpolation between samples, clamped to the ends)."""
        i = float(np.interp(time, self.t, np.arange(len(self.t))))
        lo = int(np.floor(i))
        hi = min(lo + 1, len(self.t) - 1)
        w = i - lo
        q, qd, qdd = ((1 - w) * a[lo] + w * a[hi] for a in (self.q, self.qd, self.qdd))
        return q, qd, qdd


def sinusoid(
    t: npt.ArrayLike, center: npt.ArrayLike, amplitude: npt.ArrayLike, frequency: npt.ArrayLike
) -> Motion:
    """q_i(t) = center_i + amplitude_i sin(2π f_i t), with its exact derivatives (rad, Hz).

    >>> m = sinusoid([0.0, 0.25], [0.0, 0.0], [1.0, 0.5], [1.0, 1.0])
    >>> m.q[1].round(12).tolist(), m.qdd[0].tolist()
    ([1.0, 0.5], [-0.0, -0.0])
    """
    t = np.asarray(t, dtype=np.float64)
    c, a, f = (np.asarray(x, dtype=np.float64) for x in (center, amplitude, frequency))
    w = 2 * np.pi * f
    phase = np.outer(t, w)
    return Motion(t, c + a * np.sin(phase), a * w * np.cos(phase), -a * w**2 * np.sin(phase))


@dataclass(frozen=True)
class Simulation:
    """The result of ``release``: the motion, the torques applied and the energies along it."""

    motion: Motion
    Gamma: Array  # (n, 2), N·m
    E: Array  # kinetic energy, J
    U: Array  # potential energy, J


class Integrator:
    """RK4 steps of the direct model q̈ = g(q, q̇, Γ) for one arm, the torque held over each step.

    The state is (q1, q2, qd1, qd2) as Python floats: the generated kernel costs ~2 µs a call on floats,
    against ~40 µs through the checked ``ddm``, and a motion takes tens of thousands of calls.
    At rest (θ̇_i = 0 exactly) eq. (24) still gives the friction offset o_i: a constant torque that would
    start a motion by itself. A friction force cannot, so here it is zero at exactly zero speed.
    """

    def __init__(
        self, p: Params, gravity: bool = True, friction: bool = True, rotor: Rotor2 | None = None
    ) -> None:
        pe = effective(p, gravity, friction)
        at_rest = {
            (m1, m2): pe.replace(o1=pe.o1 * m1, o2=pe.o2 * m2) for m1 in (0.0, 1.0) for m2 in (0.0, 1.0)
        }
        # The note's arm, or with ``rotor`` the four solids of the appendix (dynamics.four_solids).
        self._kernel = k.ddm if rotor is None else k.four_solids_ddm
        self._p = at_rest if rotor is None else {key: FourSolidArm(v, rotor) for key, v in at_rest.items()}

    def accel(self, x: tuple[float, ...], G1: float, G2: float) -> tuple[float, float]:
        p = self._p[float(x[2] != 0.0), float(x[3] != 0.0)]
        a1, a2 = self._kernel(x[0], x[1], x[2], x[3], G1, G2, p)
        return float(a1), float(a2)

    def step(self, x: tuple[float, ...], G1: float, G2: float, dt: float) -> tuple[float, ...]:
        def f(y: tuple[float, ...]) -> tuple[float, ...]:
            return (y[2], y[3], *self.accel(y, G1, G2))

        k1 = f(x)
        k2 = f(tuple(xi + dt / 2 * ki for xi, ki in zip(x, k1, strict=True)))
        k3 = f(tuple(xi + dt / 2 * ki for xi, ki in zip(x, k2, strict=True)))
        k4 = f(tuple(xi + dt * ki for xi, ki in zip(x, k3, strict=True)))
        return tuple(
            xi + dt / 6 * (a + 2 * b + 2 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4, strict=True)
        )


def release(
    q0: npt.ArrayLike,
    qd0: npt.ArrayLike,
    p: Params,
    duration: float = 10.0,
    dt: float = 1e-3,
    gravity: bool = True,
    friction: bool = True,
    torque: Callable[[float, Array, Array], Array] | None = None,
) -> Simulation:
    """Integrate q̈ = g(q, q̇, Γ) from (q0, q̇0) for ``duration`` s with RK4 steps of ``dt`` s.

    ``torque(t, q, qd)`` gives Γ, held over each step (default: zero, the motors let go).

    >>> sim = release([0.0, 0.0], [0.0, 0.0], Params(), duration=1.0, friction=False)
    >>> bool(sim.motion.q[-1, 0] < 0)  # it falls
    True
    """
    if not (np.isfinite(duration) and 0 < duration <= 600):
        raise ValueError(f"duration must be in (0, 600] s, got {duration}")
    if not (np.isfinite(dt) and 0 < dt <= 0.05):
        raise ValueError(f"dt must be in (0, 0.05] s, got {dt}")
    x0 = np.concatenate([np.asarray(q0, dtype=np.float64), np.asarray(qd0, dtype=np.float64)])
    if x0.shape != (4,) or not np.isfinite(x0).all():
        raise ValueError(
            f"the initial state must be two finite angles and two speeds, got q0={q0}, qd0={qd0}"
        )
    model = Integrator(p, gravity, friction)
    n = round(duration / dt) + 1
    t = np.arange(n) * dt
    x = np.empty((n, 4))
    Gamma = np.zeros((n, 2))
    xi = tuple(float(v) for v in x0)
    for i in range(n):
        x[i] = xi
        if torque is not None:
            Gamma[i] = np.asarray(torque(t[i], x[i, :2], x[i, 2:]), dtype=np.float64)
        if i == n - 1:
            break
        with np.errstate(all="ignore"):
            xi = model.step(xi, float(Gamma[i, 0]), float(Gamma[i, 1]), dt)
        if not all(np.isfinite(xi)) or max(abs(xi[2]), abs(xi[3])) > MAX_SPEED:
            raise SimulationError(
                f"the direct model could not be integrated past t = {t[i]:.3f} s (q = {x[i, :2].round(3)}"
                f" rad): the speeds ran away. Is H(q) nearly singular (zz_j = mx_j²/m_j with no rotor)?"
            )
    q, qd = x[:, :2], x[:, 2:]
    qdd = np.array([model.accel(tuple(xi), *G) for xi, G in zip(x, Gamma, strict=True)])
    motion = Motion(np.asarray(t, dtype=np.float64), q, qd, qdd)
    return Simulation(motion, Gamma, kinetic_energy(q, qd, p), potential_energy(q, p, gravity))
