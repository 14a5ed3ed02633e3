"""The energy model as an estimator: identification from q and q̇ alone, no q̈ (Gautier's power model).

The torques' power goes into the energies or into friction: q̇ᵀΓ = d(E + U)/dt + q̇ᵀF, and E + U = h K,
q̇ᵀF = π K (``dynamics.model.energy_form``). Integrated over an interval [tₐ, t_b],

    ∫ q̇ᵀΓ dt = [h(t_b) - h(tₐ)] K + (∫ π dt) K,

one equation per interval, linear in the same base parameters K as the IDM's Γ = W K. The left side
needs the measured torques and q̇; the right side h at the two ends (q, q̇) and the integral of π (q̇):
q̈ never appears, so neither does the noise that differentiating twice puts into it. The price: one
scalar equation per interval where the IDM has two per sample (the power is Γ projected on q̇, so what
the torques do across q̇ is lost), and the torque noise enters multiplied by q̇.

Estimation: the intervals do not overlap, so their errors are independent; their variances are not
equal (an interval at high speed carries more torque noise, σ_j² ∫ q̇_j² dt dt), hence a weighted least
squares in two passes: OLS, then each row divided by its standard deviation predicted from the speeds,
with σ_j² fitted to the squared OLS residuals. The covariance of K̂ is that of the weighted system.

References: M. Gautier, "Dynamic identification of robots with power model", ICRA 1997; M. Gautier and
W. Khalil, "On the identification of the inertial parameters of robots", IEEE CDC 1988.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.arrays import Array
from ..model.energy_model import energy_regressor, friction_power_regressor
from ..model.params import Params
from ..model.text import Text
from .estimation import Estimate, _solve
from .excitation import normalised_cond
from .preprocessing import System

INTERVAL = 0.03  # s, the default length of an integration interval


@dataclass(frozen=True, eq=False)
class EnergySystem:
    """Y = W K of the energy model: one row per interval [t_a, t_b]."""

    W: Array  # (m, b): h(t_b) - h(t_a) + ∫ π dt, identifiable columns only
    Y: Array  # (m,): ∫ q̇ᵀΓ dt, J
    names: tuple[str, ...]
    columns: tuple[int, ...]
    t: Array  # (m + 1,), the ends of the intervals, s
    speed_energy: Array  # (m, 2): dt ∫ q̇_j² dt, what multiplies σ_j² in each row's variance


def energy_system(
    t: Array,
    q: Array,
    qd: Array,
    Gamma: Array,
    p: Params,
    model: str,
    columns: tuple[int, ...],
    names: tuple[str, ...],
    keep: slice,
    interval: float = INTERVAL,
) -> EnergySystem:
    """The energy model's system from estimated q, q̇ and measured Γ at full rate, on the samples ``keep``.

    Integrals by the trapezoidal rule on the samples; intervals of ``interval`` s (whole samples).
    """
    t, q, qd, Gamma = (np.asarray(a, dtype=np.float64)[keep] for a in (t, q, qd, Gamma))
    dt = float(np.median(np.diff(t)))
    step = max(2, 2 * round(interval / dt / 2))  # even, for Simpson's rule
    ends = np.arange(0, len(t), step)
    if len(ends) < len(columns) + 2:
        raise ValueError(
            Text(
                "{n} intervals of {seconds:g} s for {b} parameters: shorten the interval or lengthen the "
                "record",
                n=len(ends) - 1,
                seconds=step * dt,
                b=len(columns),
            )
        )
    cols = list(columns)
    h = energy_regressor(q[ends], qd[ends], p, model)[:, cols]
    pi = friction_power_regressor(qd, p, model)[:, cols]
    power = (qd * Gamma).sum(axis=1)

    # Simpson's rule over each interval (an even number of steps): its error, (ωh)⁴/180 of each
    # harmonic, stays below the noise; the trapezoids' (ωh)²/12 biased the offsets o_j by 1 % on exact data.
    samples = ends[:-1, None] + np.arange(step + 1)
    simpson = np.ones(step + 1)
    simpson[1:-1:2], simpson[2:-1:2] = 4.0, 2.0
    simpson *= dt / 3

    def integrate(x: Array) -> Array:
        """∫ x dt over each interval."""
        return np.einsum("k,mk...->m...", simpson, x[samples])

    W = np.diff(h, axis=0) + integrate(pi)
    Y = integrate(power)
    speed_energy = dt * integrate(qd**2)
    return EnergySystem(W, Y, names, columns, t[ends], speed_energy)


def _weights(es: EnergySystem, K: Array) -> Array:
    """1 / the standard deviation of each row, from σ_j² fitted to the squared residuals."""
    rho2 = (es.Y - es.W @ K) ** 2
    sig2, *_ = np.linalg.lstsq(es.speed_energy, rho2, rcond=None)
    floor = 1e-6 * max(float(sig2.max()), 1e-300)
    var = es.speed_energy @ np.maximum(sig2, floor)
    return 1.0 / np.sqrt(np.maximum(var, 1e-300))


def energy_estimate(es: EnergySystem, idm_system: System | None = None) -> Estimate:
    """Weighted least squares on the energy model (OLS first, for the weights).

    ``residual_rms`` is in N·m, on the IDM rows of ``idm_system`` (the same data), so that both routes
    are judged with one yardstick; without it, the energy rows' RMS (J) is given for both joints.
    """
    W, Y = es.W, es.Y
    r, b = W.shape
    K, _, rank = _solve(W, Y)
    w = _weights(es, K) if rank == b else np.ones(r)
    Ww, Yw = W * w[:, None], Y * w
    K, inv, rank = _solve(Ww, Yw)
    sigma2 = float(np.sum((Yw - Ww @ K) ** 2) / (r - b))
    if idm_system is not None:
        rho = idm_system.Y - idm_system.W @ K
        rms = tuple(float(np.sqrt(np.mean(rho[idm_system.joint_rows(j)] ** 2))) for j in (0, 1))
    else:
        e = float(np.sqrt(np.mean((Y - W @ K) ** 2)))
        rms = (e, e)
    return Estimate(es.names, K, sigma2 * inv, "energy", rank, normalised_cond(Ww), rms)  # type: ignore[arg-type]
