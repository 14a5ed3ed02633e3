"""Step 6: does the estimate predict torques it was not fitted to?

A fit is judged on a second, different trajectory: its positions are measured and processed exactly as
the identification data were (same filter, same differences), the torques are predicted with K̂,
Γ̂ = W(q, q̇, q̈) K̂, and compared with the torques measured there. The residual can never fall below the
torque noise itself, so the RMS error of each joint is set beside that noise floor: a ratio near 1 means
the model explains everything but the noise; a good fit on the identification data with a large ratio
here is the sign of an estimate that only fits its own data (a poorly exciting trajectory).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.arrays import Array
from ..model.params import Params
from ..model.regressor import regressor
from .measurement import Measurements
from .preprocessing import FilterConfig, estimate_derivatives, trim_slice


@dataclass(frozen=True, eq=False)
class Validation:
    """Measured and predicted torques on the validation trajectory (full rate, edges trimmed)."""

    t: Array  # (m,), s
    measured: Array  # (m, 2), N·m
    predicted: Array  # (m, 2), N·m
    noise_floor: tuple[float, float]  # N·m: RMS of (measured - true torque), the best any model can do

    @property
    def rms(self) -> tuple[float, float]:
        """RMS of (predicted - measured) per joint, N·m."""
        e = np.sqrt(np.mean((self.predicted - self.measured) ** 2, axis=0))
        return float(e[0]), float(e[1])

    @property
    def ratio(self) -> tuple[float | None, float | None]:
        """rms / noise floor per joint (None without noise)."""
        r1, r2 = (r / f if f > 0 else None for r, f in zip(self.rms, self.noise_floor, strict=True))
        return r1, r2


def predict(
    K: Array, columns: tuple[int, ...], q: Array, qd: Array, qdd: Array, p: Params, model: str
) -> Array:
    """Γ̂ = W(q, q̇, q̈) K̂ for the identifiable ``columns`` of ``model``; shape (N, 2), N·m."""
    return regressor(q, qd, qdd, p, model)[..., list(columns)] @ np.asarray(K)


def validate(
    K: Array,
    columns: tuple[int, ...],
    data: Measurements,
    p: Params,
    model: str = "vertical_friction",
    config: FilterConfig | None = None,
    exact: bool = False,
) -> Validation:
    """Predict the torques of ``data`` with K̂ and compare them with the measured ones.

    ``p`` supplies only the known constants; ``exact`` uses the true q, q̇, q̈ instead of estimates.
    """
    config = config or FilterConfig()
    fs = data.fs
    fc, fp = config.cutoffs(data.reference.bandwidth, fs)
    if exact:
        states = (data.q_true, data.qd_true, data.qdd_true)
    else:
        states = estimate_derivatives(data.q, fs, fc if config.filter_positions else None, config.order)
    keep = trim_slice(len(data.t), fs, config.trim_for(fc, fp))
    q, qd, qdd = (s[keep] for s in states)
    predicted = predict(K, columns, q, qd, qdd, p, model)
    floor = np.sqrt(np.mean((data.Gamma[keep] - data.Gamma_true[keep]) ** 2, axis=0))
    return Validation(data.t[keep], data.Gamma[keep], predicted, (float(floor[0]), float(floor[1])))
