"""Reference motions for the closed loop: anything that gives q_r, q̇_r, q̈_r at given times.

The identification lab's ``FourierTrajectory`` is one (the lab's default reference: an optimised,
exciting motion up to the joint limits); ``Sinusoid`` is the simple one, a sine per joint about a centre.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from ..model.arrays import Array
from ..model.text import Text
from ..simulation import sinusoid


class Reference(Protocol):
    def evaluate(self, t: npt.ArrayLike) -> tuple[Array, Array, Array]:
        """q_r, q̇_r, q̈_r at the times ``t`` (s); each (len(t), 2), rad, rad/s, rad/s²."""
        ...


@dataclass(frozen=True)
class Sinusoid:
    """q_r,i(t) = centre_i + amplitude_i sin(2π f_i t) (rad, rad, Hz).

    >>> q, qd, qdd = Sinusoid((0.0, 0.5), (1.0, 0.2), (0.5, 1.0)).evaluate([0.0])
    >>> q.tolist(), qd.round(6).tolist()
    ([[0.0, 0.5]], [[3.141593, 1.256637]])
    """

    centre: tuple[float, float] = (0.0, 0.0)
    amplitude: tuple[float, float] = (0.8, 0.8)
    frequency: tuple[float, float] = (0.5, 0.7)

    def __post_init__(self) -> None:
        for name, high in (("centre", 2 * math.pi), ("amplitude", 2 * math.pi), ("frequency", 20.0)):
            value = tuple(float(v) for v in getattr(self, name))
            if len(value) != 2 or not all(math.isfinite(v) and abs(v) <= high for v in value):
                raise ValueError(
                    Text(
                        "{name} must be two numbers within ±{high:g}, got {value}",
                        name=name,
                        high=high,
                        value=getattr(self, name),
                    )
                )
            object.__setattr__(self, name, value)
        if min(self.amplitude) < 0 or min(self.frequency) < 0:
            raise ValueError(Text("amplitudes and frequencies cannot be negative"))

    def evaluate(self, t: npt.ArrayLike) -> tuple[Array, Array, Array]:
        m = sinusoid(np.asarray(t, dtype=np.float64).reshape(-1), self.centre, self.amplitude, self.frequency)
        return m.q, m.qd, m.qdd
