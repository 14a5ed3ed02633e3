"""IDIM-IV: instrumental variables built from a simulation of the closed loop (closed-loop data).

Janot, Vandanjon and Gautier, "A generic instrumental variable approach for industrial robot
identification", IEEE Trans. Control Systems Technology 22(1), 2014.

Least squares on Y = W K + e is unbiased only when W is uncorrelated with e. W is built from the
measured positions -- filtered, differentiated twice -- so it carries noise of its own, and that noise
is in the torques too whenever the residual contains what W's noise explains (errors in variables: a
cutoff far too high makes q̈ noisy and biases the inertial parameters, by several per cent, with a σ that
does not show it). Instruments Z are a matrix as correlated with W as possible and not at all with the
noise. On a robot in closed loop the best one is W itself, built from the motion that the *simulated*
closed loop makes -- the same reference, the same controller, the previous estimate as the arm -- which
follows the real motion closely and has no measurement noise in it:

    K_IV = (Zᵀ W)⁻¹ Zᵀ Y,    Z = W(q_s, q̇_s, q̈_s) filtered and decimated exactly as W,

iterated: each estimate drives the next simulation, until K settles (a change below ``tolerance`` of
its σ). The covariance is σ² (ZᵀW)⁻¹ ZᵀZ (WᵀZ)⁻¹, σ² from the residual Y - W K_IV. Both sides are
weighted per joint with the WLS weights of the first fit (Gautier's), so the estimators share a scale.

The simulated rows must be the data's rows: ``simulated_system`` applies the data's own parallel filter,
decimation and trim to the simulated W, and checks that the instants agree.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..model.arrays import Array
from ..model.params import Params
from ..model.regressor import regressor, stack
from ..model.text import N_
from .estimation import Estimate, _residual_rms, joint_weights
from .excitation import normalised, normalised_cond
from .loop_model import SimulatedLoop
from .preprocessing import FilterConfig, System, lowpass, trim_slice

Progress = Callable[[str, float], None]


@dataclass(frozen=True, eq=False)
class Iterated:
    """A closed-loop estimate, its iterations and the last simulation's system."""

    estimate: Estimate
    iterations: int
    converged: bool
    history: Array  # (iterations + 1, b): K at each step, the first one the start
    simulated: System  # Z (the simulated W) and, as Y, the simulated torques, on the data's rows


def simulated_system(
    data_t: Array,
    states: tuple[Array, Array, Array],
    Gamma: Array,
    like: System,
    fs: float,
    bandwidth: float,
    p: Params,
    filters: FilterConfig,
) -> System:
    """W and Γ of a simulated motion (exact states), processed into the rows of the data's ``like``."""
    fc, fp = filters.cutoffs(bandwidth, fs)
    W = regressor(*states, p, like.model)[..., list(like.columns)]
    Y = np.asarray(Gamma, dtype=np.float64)
    if filters.parallel in ("both", "torque"):
        Y = lowpass(Y, fp, fs, filters.order)
    if filters.parallel == "both":
        W = lowpass(W, fp, fs, filters.order)
    nd = filters.decimation(fs, fp)
    keep = trim_slice(len(data_t), fs, filters.trim_for(fc, fp))
    keep = slice(keep.start, keep.stop, nd)
    t = np.asarray(data_t)[keep]
    if len(t) != like.samples or not np.allclose(t, like.t):
        raise ValueError("the simulated rows do not match the data's: the simulation has another time grid")
    return System(stack(W[keep]), stack(Y[keep]), like.names, like.columns, t, like.model, nd,
                  like.cutoff, like.parallel_cutoff)  # fmt: skip


def _weighted(system: System, weights: Array) -> tuple[Array, Array]:
    w = np.repeat(weights, system.samples)
    return system.W * w[:, None], system.Y * w


def iv_step(system: System, Z: System, weights: Array) -> tuple[Array, Array, float]:
    """One IV solve: K, its covariance and σ², with both systems weighted per joint."""
    Ww, Yw = _weighted(system, weights)
    Zw = Z.W * np.repeat(weights, system.samples)[:, None]
    _, norms = normalised(Ww)
    scale = np.where(norms > 0, norms, 1.0)
    A = (Zw / scale).T @ (Ww / scale)  # (ZᵀW) in scaled columns: the 2500-fold scale of Ia2 cancels
    Ai = np.linalg.inv(A)
    K = (Ai @ ((Zw / scale).T @ Yw)) / scale
    r, b = Ww.shape
    sigma2 = float(np.sum((Yw - Ww @ K) ** 2) / (r - b))
    Zs = Zw / scale
    cov = sigma2 * (Ai @ (Zs.T @ Zs) @ Ai.T) / np.outer(scale, scale)
    return K, cov, sigma2


def iv(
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
    """IDIM-IV from ``start`` (an LS estimate): simulate, build Z, solve, until K moves less than
    ``tolerance`` σ (at most ``iterations`` simulations)."""
    weights = joint_weights(system)[0]
    K = start.K.copy()
    history = [K]
    converged = False
    Z = None
    cov = np.full((len(K), len(K)), np.inf)
    for i in range(iterations):
        if progress is not None:
            progress(N_("IV: simulating the closed loop with the estimate"), i / iterations)
        q, qd, qdd, Gamma = loop(K)
        Z = simulated_system(data_t, (q, qd, qdd), Gamma, system, fs, bandwidth, loop.constants, filters)
        K_new, cov, _ = iv_step(system, Z, weights)
        step = np.abs(K_new - K) / np.sqrt(np.diag(cov))
        K = K_new
        history.append(K)
        if np.max(step) < tolerance:
            converged = True
            break
    assert Z is not None
    e = Estimate(
        system.names, K, cov, "iv", len(K), normalised_cond(Z.W), _residual_rms(system, K),
        (float(1 / weights[0]), float(1 / weights[1])),
    )  # fmt: skip
    return Iterated(e, len(history) - 1, converged, np.array(history), Z)
