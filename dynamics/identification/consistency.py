"""Step 7: is an estimate a robot that can exist, and the closest one that can when it is not.

Least squares knows nothing of physics: on data that excite a parameter poorly it may return a negative
rotor inertia or an inertia matrix that is not positive definite -- a fit that reproduces its own data
and predicts nonsense elsewhere. The test itself (H(q) positive definite for every q, rotor inertias and
friction not negative, each link's inertia about its centre of mass not negative) is
``dynamics.model.consistency``'s, beside the base parameters it judges; this module re-exports it.

The constrained fit minimises the same weighted residual under those constraints with SLSQP (scipy),
in variables scaled by the column norms of W so that all are of order one. The set is convex (a
rotated second-order cone and half-spaces), so a local optimum is the optimum.
"""

from __future__ import annotations

import numpy as np

from ..model.arrays import Array
from ..model.consistency import Consistency, check_consistency
from .estimation import Estimate, _residual_rms, _solve, joint_weights
from .excitation import normalised, normalised_cond
from .preprocessing import System

__all__ = ["Consistency", "check_consistency", "constrained_fit"]


def constrained_fit(system: System, l1: float, weights: Array | None = None) -> Estimate:
    """Weighted least squares under the physical constraints (SLSQP); ``weights`` are the row weights
    of each joint (by default WLS's, 1/σ_j from the OLS residuals).

    The covariance returned is the unconstrained one, σ² (WᵀW)⁻¹: an approximation where a constraint
    is active (the true uncertainty there is one-sided).
    """
    from scipy.optimize import minimize  # here, so that importing dynamics stays fast

    names = system.names
    if weights is None:
        weights, _ = joint_weights(system)
    w = np.repeat(np.asarray(weights, dtype=float), system.samples)
    Ww, Yw = system.W * w[:, None], system.Y * w
    Wn, norms = normalised(Ww)
    norms = np.where(norms > 0, norms, 1.0)
    G, h = Wn.T @ Wn, Wn.T @ Yw
    scale = float(np.sum(Yw**2)) or 1.0

    def objective(u: Array) -> tuple[float, Array]:
        return float((0.5 * u @ G @ u - h @ u) / scale), (G @ u - h) / scale

    idx = {n: names.index(n) for n in ("Ja", "zz2", "mx2", "Ia2", "Fs1", "Fv1", "Fs2", "Fv2") if n in names}
    constraints = []
    for n in ("Ja", "zz2", "Ia2", "Fs1", "Fv1", "Fs2", "Fv2"):
        if n in idx:
            e = np.zeros(len(names))
            e[idx[n]] = 1.0 / norms[idx[n]]
            constraints.append({"type": "ineq", "fun": lambda u, e=e: e @ u, "jac": lambda u, e=e: e})
    if {"Ja", "zz2", "mx2"} <= idx.keys():
        i, j, k = idx["Ja"], idx["zz2"], idx["mx2"]
        # Ja zz2 - (l1 mx2)² >= 0, in the scaled variables u = K · norms.
        cij = 1.0 / (norms[i] * norms[j])
        ck = (l1 / norms[k]) ** 2

        def det(u: Array) -> float:
            return cij * u[i] * u[j] - ck * u[k] ** 2

        def det_jac(u: Array) -> Array:
            g = np.zeros(len(u))
            g[i], g[j], g[k] = cij * u[j], cij * u[i], -2 * ck * u[k]
            return g

        constraints.append({"type": "ineq", "fun": det, "jac": det_jac})
    K0, inv, rank = _solve(Ww, Yw)  # the unconstrained optimum: the start, and the covariance
    result = minimize(
        objective,
        K0 * norms,
        jac=True,
        method="SLSQP",
        constraints=constraints,
        options={"maxiter": 500, "ftol": 1e-15},
    )
    K = result.x / norms
    for n in ("Ia2", "Fs1", "Fv1", "Fs2", "Fv2"):  # SLSQP meets a bound to rounding: put it on it
        if n in idx:
            K[idx[n]] = max(K[idx[n]], 0.0)
    if not result.success:
        raise RuntimeError(f"the constrained fit did not converge: {result.message}")
    r, b = Ww.shape
    sigma2 = float(np.sum((Yw - Ww @ K) ** 2) / (r - b))
    return Estimate(
        names,
        K,
        sigma2 * inv,
        "constrained",
        rank,
        normalised_cond(Ww),
        _residual_rms(system, K),
        (float(1 / w[0]), float(1 / w[-1])),
    )
