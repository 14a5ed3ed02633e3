"""Closed-loop data: the arm driven by a PD tracking controller, integrated with the direct model.

Open-loop data (Γ = IDM(reference)) are what the theory assumes; a real arm is driven by a controller, so
it follows the reference only approximately and the torque is whatever the controller commands. The
identification does not care, because it uses the motion that was measured, not the reference: this
module lets a student see that.

The controller is the usual one of identification experiments: feedforward of the IDM with the nominal
(catalogue) parameters along the reference, plus PD on the tracking error,

    Γ_k = IDM_nominal(q_ref, q̇_ref, q̈_ref)(t_k) + Kp (q_ref - q)(t_k) + Kd (q̇_ref - q̇)(t_k),

held over each sample period (zero-order hold) while the true arm, q̈ = DDM(q, q̇, Γ), is integrated by
fourth-order Runge-Kutta. At each sample Γ_k = IDM_true(q_k, q̇_k, q̈_k) holds exactly, with q̈_k the
acceleration just after the update. The PD acts on the true state (an ideal sensor): the measurement
model adds the encoder and the current noise afterwards.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _kernels
from .._engine import Array
from ..numeric import effective, idm
from ..params import Params
from .trajectory import FourierTrajectory


@dataclass(frozen=True)
class PDGains:
    """PD gains per joint, N·m/rad and N·m·s/rad; the defaults give about 10 Hz, ζ ≈ 0.7 on this arm."""

    kp: tuple[float, float] = (200.0, 40.0)
    kd: tuple[float, float] = (4.0, 0.8)

    def __post_init__(self) -> None:
        for name in ("kp", "kd"):
            value = tuple(float(v) for v in getattr(self, name))
            if len(value) != 2 or min(value) < 0 or not np.isfinite(value).all():
                raise ValueError(f"{name} must be two non-negative gains (joint 1, joint 2), got {value}")
            object.__setattr__(self, name, value)


def track(
    reference: FourierTrajectory,
    p: Params,
    t: Array,
    gains: PDGains | None = None,
    nominal: Params | None = None,
    gravity: bool = True,
    friction: bool = True,
) -> tuple[Array, Array, Array, Array]:
    """Simulate the arm ``p`` tracking ``reference`` on the grid ``t``: q, q̇, q̈, Γ, each (N, 2).

    ``nominal`` is what the controller believes the arm to be (the defaults when None).
    """
    gains = gains or PDGains()
    pe = effective(p, gravity, friction)
    q_ref, qd_ref, qdd_ref = reference.evaluate(t)
    ff = idm(q_ref, qd_ref, qdd_ref, nominal or Params(), gravity, friction)
    kp1, kp2 = gains.kp
    kd1, kd2 = gains.kd
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    ddm = _kernels.ddm  # the generated kernel itself: on Python floats it costs ~2 µs a call

    def f(x: tuple[float, float, float, float], G1: float, G2: float) -> tuple[float, ...]:
        a1, a2 = ddm(x[0], x[1], x[2], x[3], G1, G2, pe)
        return x[2], x[3], float(a1), float(a2)

    n = len(t)
    q, qd, qdd, Gamma = (np.empty((n, 2)) for _ in range(4))
    x = (*(float(v) for v in q_ref[0]), *(float(v) for v in qd_ref[0]))
    for k in range(n):
        G1 = ff[k, 0] + kp1 * (q_ref[k, 0] - x[0]) + kd1 * (qd_ref[k, 0] - x[2])
        G2 = ff[k, 1] + kp2 * (q_ref[k, 1] - x[1]) + kd2 * (qd_ref[k, 1] - x[3])
        k1 = f(x, G1, G2)
        q[k], qd[k], qdd[k], Gamma[k] = x[:2], x[2:], k1[2:], (G1, G2)
        k2 = f(tuple(xi + dt / 2 * ki for xi, ki in zip(x, k1)), G1, G2)
        k3 = f(tuple(xi + dt / 2 * ki for xi, ki in zip(x, k2)), G1, G2)
        k4 = f(tuple(xi + dt * ki for xi, ki in zip(x, k3)), G1, G2)
        x = tuple(xi + dt / 6 * (a + 2 * b + 2 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4))
        if not np.isfinite(x).all():
            raise FloatingPointError(f"the closed-loop simulation diverged at t = {t[k]:.3f} s")
    return q, qd, qdd, Gamma
