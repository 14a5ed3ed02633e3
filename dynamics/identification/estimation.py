"""Step 5: least-squares estimates of K and how far to trust them.

Ordinary least squares solves min ‖Y - W K‖² (by QR on W with unit-norm columns, so that the 2500-fold
scale of Ia2's column does not cost digits). Its covariance is σ² (WᵀW)⁻¹ with
σ² = ‖Y - W K̂‖² / (r - b) (r rows, b parameters): valid when the residuals are independent and of one
variance, which is why the data are decimated (``preprocessing``) and why WLS exists.

Weighted least squares (Gautier, "Dynamic identification of robots with power model", ICRA 1997; Gautier
& Poignet 2001): the two joints' torques have different noise (0.05 and 0.02 N·m here), so each joint's
rows are divided by its own σ_j, estimated from that joint's OLS residuals,
σ_j² = ‖Y_j - W_j K̂_ols‖² / (r_j - b r_j / r); then OLS again on the weighted system. The quieter joint
then counts more, and the σ of each parameter is honest for both joints at once.

σ% = 100 σ_i / |K̂_i|, the relative standard deviation: a parameter whose σ% is large is poorly
identified (or near zero, like the Coulomb offsets o_i).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.arrays import Array
from ..model.linalg import tall_r
from ..model.text import Text
from .excitation import normalised, normalised_cond
from .preprocessing import System


@dataclass(frozen=True, eq=False)
class Estimate:
    """An estimate of the base parameters with its covariance, residuals and conditioning."""

    names: tuple[str, ...]
    K: Array  # (b,)
    cov: Array  # (b, b); inf when the rank is lost
    method: str  # 'ols', 'wls' or 'constrained'
    rank: int
    cond: float  # of W with unit-norm columns
    residual_rms: tuple[float, float]  # N·m, per joint, on the rows used
    joint_sigma: tuple[float, float] | None = None  # WLS: the σ_j used as weights, N·m

    @property
    def sigma(self) -> Array:
        """Standard deviation of each parameter."""
        return np.sqrt(np.diag(self.cov))

    @property
    def sigma_pct(self) -> Array:
        """σ% = 100 σ / |K̂| (inf when K̂ = 0)."""
        with np.errstate(divide="ignore"):
            return 100 * self.sigma / np.abs(self.K)

    def as_dict(self) -> dict[str, float]:
        return dict(zip(self.names, self.K.tolist(), strict=True))


def _solve(W: Array, Y: Array) -> tuple[Array, Array, int]:
    """K̂, (WᵀW)⁻¹ and the rank, from the QR of [Wn | Y] (Wn: W with unit-norm columns)."""
    Wn, norms = normalised(W)
    b = W.shape[1]
    R_aug = tall_r(np.column_stack([Wn, Y]))
    R, z = R_aug[:b, :b], R_aug[:b, b]  # Wn K = Y in least squares <=> R K = z
    U, s, Vt = np.linalg.svd(R)
    tol = s.max() * max(W.shape) * np.finfo(np.float64).eps if s.size else 0.0
    rank = int((s > tol).sum())
    inv_s = np.where(s > tol, 1 / np.where(s > tol, s, 1), 0.0)
    scale = np.where(norms > 0, norms, 1.0)
    K = (Vt.T @ (inv_s * (U.T @ z))) / scale
    if rank < b:
        return K, np.full((b, b), np.inf), rank
    inv = (Vt.T * inv_s**2) @ Vt
    return K, inv / np.outer(scale, scale), rank


def _residual_rms(system: System, K: Array) -> tuple[float, float]:
    rho = system.Y - system.W @ K
    r1, r2 = (float(np.sqrt(np.mean(rho[system.joint_rows(j)] ** 2))) for j in (0, 1))
    return r1, r2


def ols(system: System) -> Estimate:
    """Ordinary least squares, with σ² = ‖Y - W K̂‖² / (r - b) pooled over both joints.

    Exact data give the exact parameters:

    >>> from dynamics import Params, parameter_vector
    >>> from dynamics.model.base_params import random_states
    >>> from dynamics.identification.preprocessing import system_from_states
    >>> from dynamics import idm
    >>> q, qd, qdd = random_states(200, np.random.default_rng(0))
    >>> s = system_from_states(np.arange(200), q, qd, qdd, idm(q, qd, qdd, Params()), Params())
    >>> bool(np.allclose(ols(s).K, parameter_vector(Params()), rtol=1e-10))
    True
    """
    W, Y = system.W, system.Y
    r, b = W.shape
    if r <= b:
        raise ValueError(
            Text(
                "{r} rows for {b} parameters: least squares needs more rows than parameters (the record "
                "keeps "
                "{samples} instants, one in {decimation} after decimation); lengthen the record, raise the "
                "cutoff or turn decimation off",
                r=r,
                b=b,
                samples=system.samples,
                decimation=system.decimation,
            )
        )
    K, inv, rank = _solve(W, Y)
    sigma2 = float(np.sum((Y - W @ K) ** 2) / (r - b))
    return Estimate(system.names, K, sigma2 * inv, "ols", rank, normalised_cond(W), _residual_rms(system, K))


def joint_noise(system: System, K: Array) -> tuple[float, float]:
    """σ_j of each joint's residuals, with that joint's share of the b degrees of freedom removed."""
    r, b = system.W.shape
    rho = system.Y - system.W @ K
    out = []
    for j in (0, 1):
        rows = system.joint_rows(j)
        r_j = rows.stop - rows.start
        out.append(float(np.sqrt(np.sum(rho[rows] ** 2) / (r_j - b * r_j / r))))
    return out[0], out[1]


def joint_weights(system: System, first: Estimate | None = None) -> tuple[Array, Array]:
    """Gautier's row weights 1/σ_j per joint, and the σ_j themselves, from the OLS residuals.

    With residuals that vanish on a joint (exact data) the weights are left equal: there is no noise
    to weigh, and OLS is already exact.
    """
    first = first or ols(system)
    sj = np.array(joint_noise(system, first.K))
    floor = 1e-9 * float(np.sqrt(np.mean(system.Y**2)) or 1.0)
    return (np.ones(2) if (sj <= floor).any() else 1.0 / sj), sj


def wls(system: System, first: Estimate | None = None) -> Estimate:
    """Weighted least squares with per-joint weights 1/σ_j from the OLS residuals (Gautier)."""
    weights, sj = joint_weights(system, first)
    w = np.repeat(weights, system.samples)
    Ww, Yw = system.W * w[:, None], system.Y * w
    r, b = Ww.shape
    K, inv, rank = _solve(Ww, Yw)
    sigma2 = float(np.sum((Yw - Ww @ K) ** 2) / (r - b))
    return Estimate(
        system.names,
        K,
        sigma2 * inv,
        "wls",
        rank,
        normalised_cond(Ww),
        _residual_rms(system, K),
        (float(sj[0]), float(sj[1])),
    )


def estimate(system: System, method: str = "wls") -> Estimate:
    """OLS or WLS by name ('ols', 'wls')."""
    if method == "ols":
        return ols(system)
    if method == "wls":
        return wls(system)
    raise ValueError(f"estimator must be 'ols' or 'wls', got {method!r}")
