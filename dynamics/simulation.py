"""Motions of the arm: a prescribed sinusoid per joint, and the free motion under the direct model.

``sinusoid`` gives q, q̇, q̈ in closed form, so the IDM along it is exact. ``release`` integrates the
direct dynamic model of eq. (2), q̈ = g(q, q̇, Γ), from a state with Γ = 0 (the motors let go): the arm
swings under gravity, and without friction its energy E + U stays constant -- a check of the model and
of the integrator at once.

Integration: classical Runge-Kutta (RK4) with a fixed step. Coulomb friction makes q̈ jump when a
speed changes sign; an adaptive integrator then shrinks its step without end, while a fixed step just
chatters by a negligible amount around a stop (θ̇ of order Fs·dt/H). At exactly zero speed the friction
offsets o_i are not applied (see ``release``). 1 ms steps keep the energy drift
without friction below 1e-8 of E + U over 10 s for the default arm (tests/test_simulation.py).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _kernels as k
from ._engine import Array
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
        return tuple((1 - w) * a[lo] + w * a[hi] for a in (self.q, self.qd, self.qdd))  # type: ignore[return-value]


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

    ``torque(t, q, qd)`` gives Γ (default: zero, the motors let go).

    >>> sim = release([0.0, 0.0], [0.0, 0.0], Params(), duration=1.0, friction=False)
    >>> bool(sim.motion.q[-1, 0] < 0)  # it falls
    True
    """
    if not (np.isfinite(duration) and 0 < duration <= 600):
        raise ValueError(f"duration must be in (0, 600] s, got {duration}")
    if not (np.isfinite(dt) and 0 < dt <= 0.05):
        raise ValueError(f"dt must be in (0, 0.05] s, got {dt}")
    pe = effective(p, gravity, friction)
    # At rest (θ̇_i = 0 exactly) eq. (24) still gives the offset o_i: a constant torque that would start
    # a motion by itself. A friction force cannot, so here it is zero at exactly zero speed.
    at_rest = {(s1, s2): pe.replace(o1=pe.o1 * s1, o2=pe.o2 * s2) for s1 in (0.0, 1.0) for s2 in (0.0, 1.0)}
    n = round(duration / dt) + 1
    t = np.arange(n) * dt
    x = np.zeros((n, 4))  # q1, q2, qd1, qd2
    x[0, :2], x[0, 2:] = np.asarray(q0, dtype=np.float64), np.asarray(qd0, dtype=np.float64)
    if not np.isfinite(x[0]).all():
        raise ValueError(f"the initial state must be finite, got q0={q0}, qd0={qd0}")
    Gamma = np.zeros((n, 2))

    def f(ti: float, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        G = np.zeros(2) if torque is None else np.asarray(torque(ti, xi[:2], xi[2:]), dtype=np.float64)
        pi = at_rest[float(xi[2] != 0.0), float(xi[3] != 0.0)]
        qdd = np.array(k.ddm(xi[0], xi[1], xi[2], xi[3], G[0], G[1], pi), dtype=np.float64)
        return np.concatenate([xi[2:], qdd]), G

    with np.errstate(all="ignore"):
        for i in range(n - 1):
            xi, ti = x[i], t[i]
            k1, Gamma[i] = f(ti, xi)
            k2, _ = f(ti + dt / 2, xi + dt / 2 * k1)
            k3, _ = f(ti + dt / 2, xi + dt / 2 * k2)
            k4, _ = f(ti + dt, xi + dt * k3)
            x[i + 1] = xi + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            if not np.isfinite(x[i + 1]).all() or np.abs(x[i + 1, 2:]).max() > MAX_SPEED:
                raise SimulationError(
                    f"the direct model could not be integrated past t = {ti:.3f} s (q = {xi[:2].round(3)}"
                    f" rad): the speeds ran away. Is H(q) nearly singular (zz_j = mx_j²/m_j with no rotor)?"
                )
        Gamma[-1] = f(t[-1], x[-1])[1]
    q, qd = x[:, :2], x[:, 2:]
    qdd = np.array(k.ddm(q[:, 0], q[:, 1], qd[:, 0], qd[:, 1], Gamma[:, 0], Gamma[:, 1], pe)).T
    motion = Motion(t, q, qd, qdd)
    return Simulation(motion, Gamma, kinetic_energy(q, qd, p), potential_energy(q, p, gravity))
