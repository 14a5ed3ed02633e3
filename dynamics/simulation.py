"""Motions of the arm, and what a simulation of it may fail with.

``sinusoid`` gives q, q̇, q̈ in closed form, so the IDM along it is exact. ``Motion`` is a sampled
motion, prescribed or simulated. The integration itself is one compiled loop above this module
(``dynamics.control.simulate``): the control lab, the identification lab's closed-loop data and the
released arm of the motion player (``dynamics.control.release``) all run it, and all stop with
``SimulationError`` when the speeds pass ``MAX_SPEED``. This module imports none of them: the model
below, simulation, then control.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .model.arrays import Array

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
