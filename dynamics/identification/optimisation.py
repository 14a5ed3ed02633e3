"""Step 1b: an exciting trajectory by optimisation (scipy), as Swevers et al. (1997) and BIRDy do.

The coefficients (a, b) of the Fourier series are the variables; any coefficients are first scaled,
joint by joint, to just reach their first limit (position, speed or acceleration), so the optimiser
searches shapes and never leaves the feasible set. That scaling uses a p-norm (p = 16) of the limit
ratios over a coarse grid of one period, a smooth stand-in for their maximum; the result is scaled
exactly on the real sampling grid at the end. The search is Powell's derivative-free method from a few
random starts: the sgn(q̇) columns make the criterion jump wherever a zero crossing of q̇ passes a grid
point, which defeats the line searches of gradient methods (L-BFGS-B stops after a few iterations).

Criteria:
- 'cond': the condition number of W with unit-norm columns (Gautier & Khalil 1992), the figure the lab
  shows; minimising it makes the columns as independent as the limits allow. The search minimises the
  smooth bound ‖Wn‖_F ‖Wn⁺‖_F = (b · trace((WnᵀWn)⁻¹))^½ and reports the true condition number.
- 'logdet': D-optimality, -log det(Wᵀ Σ⁻¹ W) with Σ the torque noise of each joint: the volume of the
  confidence ellipsoid of K. Column scaling (units) shifts it by a constant only, so its optimum does
  not depend on units; unlike 'cond' it also rewards large motions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .._engine import Array
from ..params import Params
from ..regressor import regressor, stack
from .base import identifiable
from .excitation import normalised
from .trajectory import FourierTrajectory, JointLimits, random_trajectory, scale_to_limits

Criterion = Literal["cond", "logdet"]
CRITERIA: tuple[str, ...] = ("cond", "logdet")
Progress = Callable[[str, float], None]

_P_NORM = 16
_SINGULAR = 1e3  # the criterion's value for a singular W: worse than any trajectory's


@dataclass(frozen=True)
class OptimiserConfig:
    """The trajectory family (harmonics, base frequency) and the search (criterion, restarts, seed)."""

    harmonics: int = 5
    base_frequency: float = 0.5  # Hz: with 5 harmonics the bandwidth is 2.5 Hz
    criterion: Criterion = "cond"
    restarts: int = 3
    maxfev: int = 4000  # criterion evaluations per restart (about 0.3 ms each)
    points_per_harmonic: int = 60  # grid of one period for the optimiser
    seed: int = 0

    def __post_init__(self) -> None:
        if int(self.harmonics) != self.harmonics or not 1 <= self.harmonics <= 20:
            raise ValueError(f"harmonics must be a whole number from 1 to 20, got {self.harmonics}")
        if not (np.isfinite(self.base_frequency) and self.base_frequency > 0):
            raise ValueError(f"base_frequency must be a positive number of Hz, got {self.base_frequency}")
        if self.criterion not in CRITERIA:
            raise ValueError(f"criterion must be one of {', '.join(CRITERIA)}, got {self.criterion!r}")
        if self.restarts < 1 or self.maxfev < 1 or self.points_per_harmonic < 8:
            raise ValueError("restarts and maxfev must be at least 1, points_per_harmonic at least 8")


@dataclass(frozen=True, eq=False)
class Optimised:
    """The optimised trajectory, where the search started and what it reached."""

    trajectory: FourierTrajectory
    criterion: str
    start_value: float  # the criterion at the best random start (for 'cond': ½ log trace((WnᵀWn)⁻¹))
    value: float  # the criterion at the optimum (coarse grid)
    evaluations: int


class _Objective:
    """The criterion as a function of the flattened coefficients x = (a, b), on a coarse grid.

    q - q0, q̇ and q̈ are linear in x: they are products of fixed sine and cosine bases with x, and the
    per-joint scaling to the limits multiplies them, so no trajectory object is built per evaluation.
    """

    def __init__(
        self,
        config: OptimiserConfig,
        p: Params,
        model: str,
        limits: JointLimits,
        noise: tuple[float, float],
    ) -> None:
        self.config, self.p, self.model, self.limits = config, p, model, limits
        self.columns = list(identifiable(p, model)[0])
        H = config.harmonics
        n = config.points_per_harmonic * H
        self.t = np.arange(n) / n / config.base_frequency
        w = 2 * np.pi * config.base_frequency * np.arange(1, H + 1)
        phase = np.multiply.outer(self.t, w)
        self.S, self.C, self.w = np.sin(phase), np.cos(phase), w
        self.q0 = limits.centre
        self.span_up = np.array(limits.q_max) - self.q0
        self.span_down = self.q0 - np.array(limits.q_min)
        self.row_weight = np.repeat(1.0 / np.maximum(np.asarray(noise, dtype=float), 1e-12), n)[:, None]
        self.evaluations = 0

    def coefficients(self, x: Array) -> tuple[Array, Array]:
        H = self.config.harmonics
        return x[: 2 * H].reshape(2, H), x[2 * H :].reshape(2, H)

    def motion(self, x: Array) -> tuple[Array, Array, Array, Array]:
        """q, q̇, q̈ on the grid after the soft scaling to the limits, and the scale factors (2,)."""
        a, b = self.coefficients(x)
        dq = self.S @ (a / self.w).T - self.C @ (b / self.w).T
        qd = self.C @ a.T + self.S @ b.T
        qdd = -(self.S @ (a * self.w).T) + self.C @ (b * self.w).T
        r = np.concatenate(
            [
                np.maximum(dq / self.span_up, -dq / self.span_down),
                np.abs(qd) / np.array(self.limits.qd_max),
                np.abs(qdd) / np.array(self.limits.qdd_max),
            ]
        )
        m = r.max(axis=0)
        m = np.where(m > 0, m, 1.0)
        scale = 1 / (m * np.mean((r / m) ** _P_NORM, axis=0) ** (1 / _P_NORM))
        return self.q0 + dq * scale, qd * scale, qdd * scale, scale

    def trajectory(self, x: Array) -> FourierTrajectory:
        a, b = self.coefficients(x)
        scale = self.motion(x)[3][:, None]
        return FourierTrajectory(self.config.base_frequency, a * scale, b * scale, self.q0)

    def __call__(self, x: Array) -> float:
        self.evaluations += 1
        q, qd, qdd, _ = self.motion(x)
        W = stack(regressor(q, qd, qdd, self.p, self.model))[:, self.columns]
        if self.config.criterion == "cond":
            # ‖Wn‖_F ‖Wn⁺‖_F = (b · trace((WnᵀWn)⁻¹))^½, a smooth bound on the condition number of Wn.
            Wn = normalised(W)[0]
            eig = np.linalg.eigvalsh(Wn.T @ Wn)
            return float(0.5 * np.log(np.sum(1 / eig))) if eig[0] > 0 else _SINGULAR
        Ww = W * self.row_weight
        sign, logdet = np.linalg.slogdet(Ww.T @ Ww)
        return float(-logdet) if sign > 0 else _SINGULAR


def optimise_trajectory(
    t: Array,
    p: Params | None = None,
    model: str = "vertical_friction",
    limits: JointLimits | None = None,
    config: OptimiserConfig | None = None,
    noise: tuple[float, float] = (0.05, 0.02),
    progress: Progress | None = None,
) -> Optimised:
    """The best trajectory found from ``config.restarts`` random starts, feasible on the grid ``t``.

    ``p`` supplies the known constants (l1, g, n1, n2); ``noise`` (N·m per joint) weighs the rows for
    'logdet'. ``progress(step, fraction)`` is called after each restart.
    """
    from scipy.optimize import minimize  # here, so that importing dynamics stays fast

    p, limits, config = p or Params(), limits or JointLimits(), config or OptimiserConfig()
    f = _Objective(config, p, model, limits, noise)
    rng = np.random.default_rng(config.seed)
    best, start_value = None, np.inf
    for i in range(config.restarts):
        start = random_trajectory(rng, f.t, config.harmonics, config.base_frequency, limits)
        x0 = np.concatenate([start.a.ravel(), start.b.ravel()])
        start_value = min(start_value, f(x0))
        result = minimize(
            f, x0, method="Powell", options={"xtol": 1e-3, "ftol": 1e-4, "maxfev": config.maxfev}
        )
        if best is None or result.fun < best.fun:
            best = result
        if progress is not None:
            progress("optimise trajectory", (i + 1) / config.restarts)
    assert best is not None
    trajectory = scale_to_limits(f.trajectory(best.x), limits, t)
    return Optimised(trajectory, config.criterion, float(start_value), float(best.fun), f.evaluations)
