"""Torque limits in the trajectory design: |Γ_j| <= Gamma_max_j along the motion, for the nominal robot.

A motor and its drive give at most so much torque; an exciting trajectory that asks for more is cut
short by the drive's saturation (the arm then leaves the reference, and the identification sees a
motion nobody designed). The true robot is hidden, so the design checks the torque of the *nominal*
robot (the defaults of ``Params`` with the known constants l1, g, n1, n2: ``nominal_prior``) along the
reference, through the model's own IDM (gravity and friction as the model has them).

Why a common factor: q - q0, q̇ and q̈ scale linearly with the Fourier coefficients, but Γ does not
(gravity follows cos θ, the Coriolis terms go as q̇², Coulomb friction stays ±Fs at any speed), and
each joint's torque depends on both joints' motion. So after each joint has been scaled to its first
kinematic limit, both are scaled down by one factor s in (0, 1] until the largest |Γ_j| / Gamma_max_j
is 1 (bisection on the sampling grid; a few secant steps inside the optimiser, which the final
bisection then makes exact). Holding the arm still at q0 already takes |G(q0)| plus Coulomb friction:
a limit below that is refused with that figure.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.arrays import Array
from ..model.linear_models import model_spec
from ..model.numeric import idm
from ..model.params import Params
from ..model.text import N_, Text

# Below this factor the motion would be too small to identify anything: the limit is refused.
MIN_FACTOR = 1e-3
# Fraction of the limit the final bisection aims at (rounding must not put a sample above it).
_MARGIN = 1 - 1e-9


def nominal_prior(p: Params) -> Params:
    """The parameter values a design may assume: the defaults, with ``p``'s known constants."""
    return Params().replace(l1=p.l1, l2=p.l2, g=p.g, n1=p.n1, n2=p.n2)


@dataclass(frozen=True)
class NominalTorque:
    """Γ of the nominal robot ``p`` with the model's gravity and friction: what the design checks.

    >>> z = np.zeros((1, 2))
    >>> NominalTorque()(z, z, z).round(5).tolist()  # held out horizontally: gravity, and the offsets o_j
    [[1.98181, 0.34716]]
    """

    p: Params = field(default_factory=Params)
    gravity: bool = True
    friction: bool = True

    @classmethod
    def for_model(cls, p: Params, model: str) -> NominalTorque:
        """The nominal robot of ``p``'s known constants, with ``model``'s physics."""
        spec = model_spec(model)
        return cls(nominal_prior(p), spec.gravity, spec.friction)

    def __call__(self, q: Array, qd: Array, qdd: Array) -> Array:
        return idm(q, qd, qdd, self.p, self.gravity, self.friction)


def torque_ratio(Gamma: Array, Gamma_max: tuple[float, float]) -> float:
    """max over samples and joints of |Γ_j| / Gamma_max_j."""
    return float(np.max(np.abs(Gamma) / np.asarray(Gamma_max)))


def holding_torque(q0: Array, torque: NominalTorque) -> Array:
    """|Γ| needed at q0 while barely moving either way: |G(q0) ± Fs + o|, the worse sign; (2,) N·m."""
    q = np.repeat(np.asarray(q0, dtype=float)[None], 2, axis=0)
    tiny = np.array([[1e-12, 1e-12], [-1e-12, -1e-12]])
    return np.abs(torque(q, tiny, np.zeros_like(q))).max(axis=0)


def check_feasible(q0: Array, Gamma_max: tuple[float, float], torque: NominalTorque) -> None:
    """Raise a ValueError naming the joint when holding the arm at q0 already exceeds its limit."""
    hold = holding_torque(q0, torque)
    for j in (0, 1):
        if hold[j] >= Gamma_max[j] * (1 - MIN_FACTOR):
            raise ValueError(
                Text(
                    "torque limit of joint {j}, {limit:g} N·m, is below what holding the nominal arm at q0 = "
                    "{q0} rad takes ({hold:.3g} N·m: gravity and Coulomb friction): raise it above "
                    "{hold:.3g} N·m",
                    j=j + 1, limit=Gamma_max[j], q0=str(np.asarray(q0).round(3).tolist()), hold=hold[j],
                )
            )  # fmt: skip


def _scaled(q0: Array, dq: Array, qd: Array, qdd: Array, s: float) -> tuple[Array, Array, Array]:
    return q0 + s * dq, s * qd, s * qdd


def common_factor(
    q0: Array,
    dq: Array,
    qd: Array,
    qdd: Array,
    Gamma_max: tuple[float, float],
    torque: NominalTorque,
    steps: int = 50,
) -> float:
    """The largest s in (0, 1] (to 2^-steps) with |Γ(q0 + s dq, s q̇, s q̈)| <= Gamma_max on the samples.

    Bisection on feasibility (1 when the motion already fits). ``q0`` (2,), the others (N, 2).
    """
    if torque_ratio(torque(*_scaled(q0, dq, qd, qdd, 1.0)), Gamma_max) <= _MARGIN:
        return 1.0
    lo, hi = 0.0, 1.0
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if torque_ratio(torque(*_scaled(q0, dq, qd, qdd, mid)), Gamma_max) <= _MARGIN:
            lo = mid
        else:
            hi = mid
    if lo < MIN_FACTOR:
        raise ValueError(
            Text(
                "the torque limits {limits} N·m leave less than {least:g} of the motion: raise them or lower "
                "the "
                "speed and acceleration limits",
                limits=str(list(Gamma_max)), least=MIN_FACTOR,
            )
        )  # fmt: skip
    return lo


def approximate_factor(
    q0: Array,
    dq: Array,
    qd: Array,
    qdd: Array,
    Gamma_max: tuple[float, float],
    torque: NominalTorque,
    iterations: int = 3,
) -> float:
    """A cheap estimate of ``common_factor`` for the optimiser: secant steps on ρ(s) = 1, a little low.

    ρ(s) = max |Γ_j| / Gamma_max_j is close to affine in s (inertia and viscous friction grow with s,
    gravity and Coulomb friction stay); three secant steps from s = 1 and s = 1/ρ(1) bring it within
    a fraction of a per cent, and the final ``common_factor`` on the real grid is exact.
    """
    s_a, r_a = 1.0, torque_ratio(torque(*_scaled(q0, dq, qd, qdd, 1.0)), Gamma_max)
    if r_a <= 1.0:
        return 1.0
    s_b = 1.0 / r_a
    best = 0.0
    for _ in range(iterations):
        r_b = torque_ratio(torque(*_scaled(q0, dq, qd, qdd, s_b)), Gamma_max)
        if r_b <= 1.0:
            best = max(best, s_b)
        if abs(r_b - 1.0) < 1e-3 or r_b == r_a:
            break
        s_next = s_b + (1.0 - r_b) * (s_b - s_a) / (r_b - r_a)
        s_a, r_a, s_b = s_b, r_b, float(np.clip(s_next, MIN_FACTOR, 1.0))
    return best if best > 0 else max(s_b * 0.98, MIN_FACTOR)


@dataclass(frozen=True)
class Binding:
    """One limit that the motion reaches: joint (1 or 2), what, the value reached and the bound."""

    joint: int
    quantity: str  # 'q_max', 'q_min', 'qd_max', 'qdd_max' or 'Gamma_max'
    value: float
    bound: float
    unit: str

    def text(self) -> Text:
        """In words, translatable: which limit, and its bound."""
        template = {
            "q_max": N_("q{joint} reaches its upper limit {bound:.4g} {unit}"),
            "q_min": N_("q{joint} reaches its lower limit {bound:.4g} {unit}"),
            "qd_max": N_("|q̇{joint}| reaches its limit {bound:.4g} {unit}"),
            "qdd_max": N_("|q̈{joint}| reaches its limit {bound:.4g} {unit}"),
            "Gamma_max": N_("|Γ{joint}| of the nominal robot reaches its limit {bound:.4g} {unit}"),
        }[self.quantity]
        return Text(template, joint=self.joint, bound=self.bound, unit=self.unit)

    def __str__(self) -> str:
        return str(self.text())
