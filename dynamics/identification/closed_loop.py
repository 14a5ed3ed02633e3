"""Closed-loop data: the arm driven by a PD tracking controller, integrated with the direct model.

Open-loop data (Γ = IDM(reference)) are what the theory assumes; a real arm is driven by a controller, so
it follows the reference only approximately and the torque is whatever the controller commands. The
identification does not care, because it uses the motion that was measured, not the reference: this
module lets a student see that.

The controller is the usual one of identification experiments: feedforward of the IDM with the nominal
(catalogue) parameters along the reference, plus PD on the tracking error,

    Γ_k = IDM_nominal(q_ref, q̇_ref, q̈_ref)(t_k) + Kp (q_ref - q)(t_k) + Kd (q̇_ref - q̇)(t_k),

updated ``substeps`` times per sample and held in between (zero-order hold) while the true arm,
q̈ = DDM(q, q̇, Γ), is integrated by fourth-order Runge-Kutta, one step per control period: the control
lab's compiled closed loop (``dynamics.control``, the law 'pd_feedforward' with these gains, the
reference's q̈ sampled as it is).
The torque recorded at a sample is the mean of the held torques over the sample period centred on it
(see ``_centred_mean``), and the recorded q̈ is the one that torque gives at the sampled state, so
Γ_k = IDM_true(q_k, q̇_k, q̈_k) holds exactly. The PD acts on the true state (an ideal sensor): the
measurement model adds the encoder and current noise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.arrays import Array
from ..model.four_solids import FourSolidArm, Rotor2, four_solids_ddm
from ..model.numeric import ddm as ddm_numeric
from ..model.params import Params
from .trajectory import FourierTrajectory


@dataclass(frozen=True)
class PDGains:
    """PD gains per joint, N·m/rad and N·m·s/rad (the defaults give 9-11 Hz, ζ ≈ 0.6-0.7 on this arm),
    and how many times per sample the controller updates its torque."""

    kp: tuple[float, float] = (200.0, 40.0)
    kd: tuple[float, float] = (4.0, 0.8)
    substeps: int = 4

    def __post_init__(self) -> None:
        if int(self.substeps) != self.substeps or self.substeps < 1:
            raise ValueError(f"substeps must be a whole number >= 1, got {self.substeps}")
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
    rotor: Rotor2 | None = None,
) -> tuple[Array, Array, Array, Array]:
    """Simulate the arm ``p`` tracking ``reference`` on the grid ``t``: q, q̇, q̈, Γ, each (N, 2).

    ``nominal`` is what the controller believes the arm to be (the defaults when None); with ``rotor``
    the true arm is the four solids of the appendix (``dynamics.model.four_solids``), not the note's.
    """
    from ..control import ClosedLoop, Controller, Gains, Hardware  # the compiled loop, loaded on first use

    gains = gains or PDGains()
    m = gains.substeps
    if len(t) < 2:
        raise ValueError(f"the sampling grid needs at least 2 instants, got {len(t)}")
    period = float(t[1] - t[0])
    controller = Controller(
        "pd_feedforward", gains=Gains(gains.kp, gains.kd), friction_compensation=True, zoh_feedforward=False
    )
    loop = ClosedLoop(
        reference,
        controller,
        len(t) * period,
        Hardware(rate=m / period),
        t0=float(t[0]),
        gravity=gravity,
        friction=friction,
    )
    arm = p if rotor is None else FourSolidArm(p, rotor)
    run = loop.run(arm, nominal or Params())
    q, qd = run.q[::m], run.qd[::m]  # a sample: the state the sensors see at this instant
    Gamma = _centred_mean(run.Gamma, m)
    if rotor is not None:
        return q, qd, four_solids_ddm(q, qd, Gamma, p, rotor, gravity, friction), Gamma
    return q, qd, ddm_numeric(q, qd, Gamma, p, gravity, friction), Gamma


def _centred_mean(applied: Array, m: int) -> Array:
    """Mean of the torques held over the sample period centred on each sample (m control periods).

    Why: a held torque steps at every control update, so the acceleration just after a sample is not
    the one that the positions around it show (their central differences average both sides); the
    mismatch, ½ dΓ/dt per sample period, correlates with q̇ (dΓ/dt follows the jerk, -ω² q̇) and biases
    Fv by several per cent. A current sensor that averages over the sample period (anti-aliasing)
    reports the torque that the motion around the sample reflects.
    """
    if m == 1:
        return applied.copy()
    lo = m // 2
    padded = np.concatenate(
        [np.repeat(applied[:1], lo, axis=0), applied, np.repeat(applied[-1:], m - lo, axis=0)]
    )
    c = np.cumsum(np.concatenate([np.zeros((1, 2)), padded]), axis=0)
    starts = np.arange(0, len(applied), m)  # window [k m - lo, k m - lo + m) in applied's indices
    return (c[starts + m] - c[starts]) / m
