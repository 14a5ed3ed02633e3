"""Gains from a natural frequency ω and a damping ratio ζ: what the closed-loop error should do.

With computed torque and an exact model, each joint's error obeys ë + Kv ė + Kp e = 0
(``dynamics.control.derivation`` derives it). Matching its characteristic polynomial s² + Kv s + Kp
with s² + 2ζω s + ω², the standard second-order system, gives

    Kp = ω²,   Kv = 2ζω        (in 1/s² and 1/s: they multiply the error before H(q) does).

A PD without the model sees joint j as an inertia J_j: J_j ë + Kv ė + Kp e ≈ 0, so the same ω and ζ
need Kp = J_j ω², Kv = 2ζω J_j (N·m/rad, N·m·s/rad). J_j is the diagonal entry H_jj(q̄) of the inertia
matrix the controller believes, at the mean posture q̄ of the reference: the coupling H12 and the
change of H11 with θ2 are what such a decentralised design leaves out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..model.text import Text

OMEGA_MAX = 1e4  # rad/s: far beyond what a 1 kHz loop can hold (it shows what breaks), finite
GAIN_MAX = 1e8


def _pair(value: object, name: str, high: float) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in value)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(
            Text("{name} must be two numbers (joint 1, joint 2), got {value!r}", name=name, value=value)
        ) from None
    for v in (a, b):
        if not (math.isfinite(v) and 0 <= v <= high):
            raise ValueError(
                Text(
                    "{name} must be two gains between 0 and {high:g}, got ({a:g}, {b:g})",
                    name=name,
                    high=high,
                    a=a,
                    b=b,
                )
            )
    return a, b


@dataclass(frozen=True)
class Gains:
    """Kp and Kv per joint. Their units follow the law: 1/s² and 1/s for computed torque (they set the
    acceleration v), N·m/rad and N·m·s/rad for the PD laws (they set a torque).

    >>> Gains.from_natural_frequency(10.0, 0.7)
    Gains(Kp=(100.0, 100.0), Kv=(14.0, 14.0))
    >>> Gains.from_natural_frequency(10.0, 1.0, inertia=(0.05, 0.01)).Kp
    (5.0, 1.0)
    >>> Gains.from_natural_frequency(0.0, 1.0)
    Traceback (most recent call last):
    ...
    ValueError: ω must be a natural frequency in (0, 10000] rad/s, got 0
    """

    Kp: tuple[float, float]
    Kv: tuple[float, float]

    def __post_init__(self) -> None:
        object.__setattr__(self, "Kp", _pair(self.Kp, "Kp", GAIN_MAX))
        object.__setattr__(self, "Kv", _pair(self.Kv, "Kv", GAIN_MAX))

    @classmethod
    def from_natural_frequency(
        cls, omega: float, zeta: float, inertia: tuple[float, float] = (1.0, 1.0)
    ) -> Gains:
        """Kp = J ω², Kv = 2 ζ ω J per joint (J = 1 for computed torque)."""
        check_omega_zeta(omega, zeta)
        J = _pair(inertia, "inertia", math.inf)
        return cls(tuple(j * omega**2 for j in J), tuple(2 * zeta * omega * j for j in J))  # type: ignore[arg-type]


def check_omega_zeta(omega: float, zeta: float) -> None:
    """A ValueError, in words, for an ω or a ζ that no second-order system has."""
    if not (isinstance(omega, int | float) and math.isfinite(omega) and 0 < omega <= OMEGA_MAX):
        raise ValueError(
            Text(
                "ω must be a natural frequency in (0, {high:g}] rad/s, got {omega:g}",
                high=OMEGA_MAX,
                omega=omega,
            )
        )
    if not (isinstance(zeta, int | float) and math.isfinite(zeta) and 0 <= zeta <= 10):
        raise ValueError(
            Text("ζ must be a damping ratio in [0, 10] (1: critical damping), got {zeta:g}", zeta=zeta)
        )
