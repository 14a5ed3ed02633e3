"""DIDIM: closed-loop output error on the torques, by Gauss-Newton on the base parameters.

Gautier, Janot and Vandanjon, "A new closed-loop output error method for parameter identification of
robot dynamics", IEEE Trans. Control Systems Technology 21(2), 2013.

The measured torque is compared with the torque of the simulated closed loop -- the same reference, the
same controller, the estimate K as the arm -- and K is chosen to make them agree in least squares:

    min_K ‖Y - Γ_s(K)‖²,   Γ_s(K) = W(q_s(K), q̇_s(K), q̈_s(K)) K  (the simulated arm obeys its own IDM).

Gauss-Newton needs ∂Γ_s/∂K; DIDIM takes it as W_s = W(q_s, q̇_s, q̈_s), the regressor along the
simulated motion (a closed loop keeps the motion close to the reference whatever K is, so q_s depends
little on K), and each step becomes a linear least squares:

    K_{k+1} = K_k + (W_sᵀ W_s)⁻¹ W_sᵀ (Y - W_s K_k) = (W_sᵀ W_s)⁻¹ W_sᵀ Y.

No q̇, q̈ is taken from the measurements: only the measured torques are fitted, so the filter of the
positions does not matter at all. The covariance is σ² (W_sᵀ W_s)⁻¹, σ² from the output error
Y - W_s K. The same per-joint weights as WLS, the same rows as the data (``instrumental.simulated_system``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..model.arrays import Array
from ..model.text import N_
from .estimation import Estimate, _residual_rms, _solve, joint_weights
from .excitation import normalised_cond
from .instrumental import Iterated, simulated_system
from .loop_model import SimulatedLoop
from .preprocessing import FilterConfig, System

Progress = Callable[[str, float], None]


def didim(
    system: System,
    loop: SimulatedLoop,
    start: Estimate,
    data_t: Array,
    fs: float,
    bandwidth: float,
    filters: FilterConfig,
    iterations: int = 8,
    tolerance: float = 0.01,
    progress: Progress | None = None,
) -> Iterated:
    """DIDIM from ``start``: simulate with K, fit Y on the simulated W, until K moves less than
    ``tolerance`` σ (at most ``iterations`` simulations)."""
    weights = joint_weights(system)[0]
    w = np.repeat(weights, system.samples)
    Yw = system.Y * w
    K = start.K.copy()
    history = [K]
    converged = False
    Z = None
    cov = np.full((len(K), len(K)), np.inf)
    for i in range(iterations):
        if progress is not None:
            progress(N_("DIDIM: simulating the closed loop with the estimate"), i / iterations)
        q, qd, qdd, Gamma = loop(K)
        Z = simulated_system(data_t, (q, qd, qdd), Gamma, system, fs, bandwidth, loop.constants, filters)
        Zw = Z.W * w[:, None]
        K_new, inv, _ = _solve(Zw, Yw)
        r, b = Zw.shape
        sigma2 = float(np.sum((Yw - Zw @ K_new) ** 2) / (r - b))
        cov = sigma2 * inv
        step = np.abs(K_new - K) / np.sqrt(np.diag(cov))
        K = K_new
        history.append(K)
        if np.max(step) < tolerance:
            converged = True
            break
    assert Z is not None
    # The output error of the last simulation, per joint: what DIDIM minimised.
    e = Estimate(
        system.names, K, cov, "didim", len(K), normalised_cond(Z.W), _residual_rms(Z, K),
        (float(1 / weights[0]), float(1 / weights[1])),
    )  # fmt: skip
    return Iterated(e, len(history) - 1, converged, np.array(history), Z)
