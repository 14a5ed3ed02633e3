"""What correlated residuals do to σ: the lag-1 autocorrelation, and σ under an AR(1) noise.

Least squares' σ_i = √[σ² (WᵀW)⁻¹]_ii assumes residuals independent from row to row. After the parallel
filter and decimation to 2 f_p they are nearly so, not quite: a Butterworth filter is no brick wall, so
neighbouring decimated rows still share some noise (lag-1 autocorrelation ρ ≈ 0.2 on the lab's joint 2).
If each joint's residual is an AR(1) process, cov(e_k, e_l) = σ_j² ρ_j^|k-l|, the estimate's covariance
is the sandwich A Wᵀ Σ W A (A = (WᵀW)⁻¹) instead of σ² A, and σ_i grows by

    f_i = √([A Wᵀ R W A]_ii / A_ii),   R_kl = ρ^|k-l| within each joint's rows,

close to √((1 + ρ)/(1 - ρ)) for a column that varies slowly from row to row, 1 for one that alternates
(Hamilton, *Time Series Analysis*, 1994, §8.2; the same sandwich as Newey-West's, with the AR(1) model).
"""

from __future__ import annotations

import numpy as np

from ..model.arrays import Array
from .preprocessing import System


def lag1(r: Array) -> float:
    """Lag-1 autocorrelation Σ r_k r_k+1 / Σ r_k² of one residual series (0 for a series of zeros).

    >>> round(lag1(np.array([1.0, -1.0, 1.0, -1.0, 1.0])), 2)
    -0.8
    """
    r = np.asarray(r, dtype=float)
    total = float(r @ r)
    return float(r[:-1] @ r[1:]) / total if total > 0 else 0.0


def joint_lag1(system: System, K: Array) -> tuple[float, float]:
    """The residual's lag-1 autocorrelation per joint, on the rows of ``system`` (decimated if it was)."""
    rho = system.Y - system.W @ K
    return lag1(rho[system.joint_rows(0)]), lag1(rho[system.joint_rows(1)])


def ar1_covariance_factor(X: Array, rho: float) -> Array:
    """Xᵀ R X for R_kl = ρ^|k-l|, in O(rows): R x = f + b - x, with the forward recursion
    f_k = x_k + ρ f_k-1 and the backward one b_k = x_k + ρ b_k+1 (two first-order filters)."""
    from scipy.signal import lfilter  # here, so that importing dynamics stays fast

    if not -1 < rho < 1:
        raise ValueError(f"an AR(1) coefficient must lie strictly between -1 and 1, got {rho:g}")
    forward = lfilter([1.0], [1.0, -rho], X, axis=0)
    backward = lfilter([1.0], [1.0, -rho], X[::-1], axis=0)[::-1]
    return X.T @ (forward + backward - X)


def ar1_sigma_factor(system: System, weights: Array, rhos: tuple[float, float]) -> Array:
    """f_i per parameter: how much σ_i grows when each joint's residual is AR(1) with ``rhos``, for the
    rows weighted by ``weights`` (per joint; ones for OLS). 1 for white residuals."""
    blocks = [system.W[system.joint_rows(j)] * weights[j] for j in (0, 1)]
    norms = np.sqrt(sum((b**2).sum(axis=0) for b in blocks))
    blocks = [b / np.where(norms > 0, norms, 1.0) for b in blocks]  # f_i does not depend on the scale
    A = np.linalg.pinv(sum(b.T @ b for b in blocks))
    B = sum(ar1_covariance_factor(b, r) for b, r in zip(blocks, rhos, strict=True))
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = np.sqrt(np.clip(np.diag(A @ B @ A), 0.0, None) / np.diag(A))
    return np.where(np.isfinite(factor), factor, 1.0)
