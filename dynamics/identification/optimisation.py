"""Step 1b: an exciting trajectory by optimisation (scipy), as Swevers et al. (1997) and BIRDy do.

The coefficients (a, b) of the Fourier series are the variables; any coefficients are first scaled,
joint by joint, to just reach their first limit (position, speed or acceleration), so the optimiser
searches shapes and never leaves the feasible set. For 'cond' and 'logdet' that scaling uses a p-norm
(p = 16) of the limit ratios over a coarse grid of one period, a smooth stand-in for their maximum; for
'precision' it is the maximum itself (see below). The result is scaled exactly on the real sampling grid
at the end. The search is Powell's derivative-free method from a few random starts: the sgn(q̇) columns
make the criterion jump wherever a zero crossing of q̇ passes a grid point, which defeats the line
searches of gradient methods (L-BFGS-B stops after a few iterations).

Criteria:
- 'precision' (the default): relative precision, a weighted minimax (E/A-like) design aimed at the
  lab's accuracy bounds b_i (0.5 % of each inertial base parameter, 1.5 % of each Fs_j and Fv_j; the
  offsets o_j, near zero, have none). For each bounded parameter it predicts r_i = σ_i / (b_i |K_i|),
  the standard deviation as a fraction of the bound (r_i = 1/3: the bound is 3σ), with
  σ_i² = [(Wᵀ Σ⁻¹ W)⁻¹]_ii the Cramér-Rao variance of exact data (Σ: the torque noise of each joint) on
  the N samples of the record -- the grid of one period, n instants, stands for them: the information
  is N/n times the grid's -- and K the nominal values (``prior``: the defaults of ``Params`` with the
  known constants; the true robot is hidden). It minimises ‖r‖₈ ≥ max_i r_i, a smooth bound on the
  worst ratio (at most 9^⅛ = 1.32 times above it), plus (cond - cond_max)² when the normalised
  condition number of W exceeds ``cond_max`` (3.6): unconstrained, the most precise trajectories have a
  cond above most random ones, and the lab shows cond as its headline figure; with 8 harmonics the cap
  costs little precision. Two details keep the design honest:
  - the scaling to the limits is by the exact maximum: a p-norm, below the maximum, let the search gain
    amplitude (hence precision) that the final scaling took back;
  - sgn(q̇j) counts as tanh(q̇j / ``sign_speed``), 0.1 rad/s: the sign of a speed that crosses zero
    slowly is the least certain part of the data (the estimated q̇ errs there, and a real arm's
    friction is not Coulomb's at such speeds), and without it the search made slow crossings, where a
    single sample of the wrong sign cost o1 a visible error on exact data.
  WLS on the pipeline's data measures σ close to the prediction (python -m tests.benchmarks.accuracy).
- 'cond': the condition number of W with unit-norm columns (Gautier & Khalil 1992), the figure the lab
  shows; minimising it makes the columns as independent as the limits allow. The search minimises the
  smooth bound ‖Wn‖_F ‖Wn⁺‖_F = (b · trace((WnᵀWn)⁻¹))^½ and reports the true condition number.
- 'logdet': D-optimality, -log det(Wᵀ Σ⁻¹ W) with Σ the torque noise of each joint: the volume of the
  confidence ellipsoid of K. Column scaling (units) shifts it by a constant only, so its optimum does
  not depend on units; unlike 'cond' it also rewards large motions.

Torque limits (``JointLimits.Gamma_max``): after the scaling to the kinematic limits, both joints are
scaled down by one factor until the nominal robot's torque fits (``torque_limits``), so every shape the
search sees is feasible; ``Optimised.binding`` says which limits the result reaches.

Neither 'cond' nor 'logdet' looks at what the accuracy bounds are about: with 8 harmonics 'cond' leaves
Ia2 at σ% 0.30 (against 0.5 %), 'logdet' Fs1 at 0.82 % (against 1.5 %); 'precision' balances the ratios
σ% / bound (Ia2 0.17 %, Fs1 0.62 %). Measured over 200 seeds: 96.5 % of them meet both bounds, against
90 % ('cond') and 89 % ('logdet'); see the README.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from ..model.arrays import Array
from ..model.params import Params
from ..model.regressor import regressor, stack
from ..model.text import N_
from .base_set import identifiable, true_base_vector
from .excitation import normalised
from .torque_limits import Binding, NominalTorque, approximate_factor, check_feasible, nominal_prior
from .trajectory import FourierTrajectory, JointLimits, binding_limits, random_trajectory, scale_to_limits

Criterion = Literal["precision", "cond", "logdet"]
CRITERIA: tuple[Criterion, ...] = get_args(Criterion)

# The lab's accuracy bounds that 'precision' designs for, % of each parameter; the o_j have none.
BOUNDS_PCT: dict[str, float] = {
    "Ja": 0.5, "zz2": 0.5, "mx2": 0.5, "MXa": 0.5, "Ia2": 0.5, "Fs1": 1.5, "Fv1": 1.5, "Fs2": 1.5, "Fv2": 1.5,
}  # fmt: skip
_PRECISION_NORM = 8  # ‖r‖₈: a smooth stand-in for max r_i
Progress = Callable[[str, float], None]

_P_NORM = 16
_SINGULAR = 1e6  # the criterion's value for a singular W: worse than any trajectory's


@dataclass(frozen=True)
class OptimiserConfig:
    """The trajectory family (harmonics, base frequency) and the search (criterion, restarts, seed)."""

    harmonics: int = 8
    base_frequency: float = 0.5  # Hz: with 8 harmonics the bandwidth is 4 Hz
    criterion: Criterion = "precision"
    cond_max: float | None = 3.6  # 'precision' only: the normalised cond it may not exceed (None: any)
    sign_speed: float = 0.1  # rad/s, 'precision' only: sgn(q̇) counts as tanh(q̇ / sign_speed) (0: sgn)
    restarts: int = 3
    maxfev: int = 4000  # criterion evaluations per restart
    points_per_harmonic: int = 30  # grid of one period for the optimiser (240 instants)
    seed: int = 0

    def __post_init__(self) -> None:
        if int(self.harmonics) != self.harmonics or not 1 <= self.harmonics <= 20:
            raise ValueError(f"harmonics must be a whole number from 1 to 20, got {self.harmonics}")
        if not (np.isfinite(self.base_frequency) and self.base_frequency > 0):
            raise ValueError(f"base_frequency must be a positive number of Hz, got {self.base_frequency}")
        if self.criterion not in CRITERIA:
            raise ValueError(f"criterion must be one of {', '.join(CRITERIA)}, got {self.criterion!r}")
        if self.cond_max is not None and not (np.isfinite(self.cond_max) and self.cond_max >= 1):
            raise ValueError(f"cond_max must be at least 1 (or None), got {self.cond_max}")
        if not (np.isfinite(self.sign_speed) and self.sign_speed >= 0):
            raise ValueError(f"sign_speed must be a non-negative speed in rad/s, got {self.sign_speed}")
        if self.restarts < 1 or self.maxfev < 1 or self.points_per_harmonic < 8:
            raise ValueError("restarts and maxfev must be at least 1, points_per_harmonic at least 8")


@dataclass(frozen=True, eq=False)
class Optimised:
    """The optimised trajectory, where the search started and what it reached."""

    trajectory: FourierTrajectory
    criterion: str
    start_value: float  # the criterion at the best random start (for 'cond': ½ log trace((WnᵀWn)⁻¹),
    # for 'precision': ‖r‖₈ plus the cond penalty)
    value: float  # the criterion at the optimum (coarse grid)
    evaluations: int
    binding: tuple[Binding, ...] = ()  # the limits the result reaches on the sampling grid

    def binding_text(self) -> str:
        """The limits that bind, in words, joint by joint."""
        return "; ".join(str(b) for b in self.binding) or "no limit reached"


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
        samples: int,
        prior: Params,
        torque: NominalTorque | None = None,
    ) -> None:
        self.config, self.p, self.model, self.limits = config, p, model, limits
        self.torque = torque
        columns, names = identifiable(p, model)
        self.columns = list(columns)
        H = config.harmonics
        n = config.points_per_harmonic * H
        self.t = np.arange(n) / n / config.base_frequency
        w = 2 * np.pi * config.base_frequency * np.arange(1, H + 1)
        phase = np.multiply.outer(self.t, w)
        self.S, self.C, self.w = np.sin(phase), np.cos(phase), w
        self.q0 = limits.centre
        self.span_up = np.array(limits.q_max) - self.q0
        self.span_down = self.q0 - np.array(limits.q_min)
        self.noise_weight = 1.0 / np.maximum(np.asarray(noise, dtype=float), 1e-12) ** 2  # Σ⁻¹ per joint
        self.row_weight = np.repeat(np.sqrt(self.noise_weight), n)[:, None]
        # 'precision': r_i = σ_i / (b_i |K_i|), σ_i from the grid's information times samples / n.
        self.bounded = [i for i, name in enumerate(names) if name in BOUNDS_PCT]
        self.coulomb = [(j, names.index(f"Fs{j + 1}")) for j in (0, 1) if f"Fs{j + 1}" in names]
        K = true_base_vector(prior, model)
        b = np.array([BOUNDS_PCT[names[i]] / 100 for i in self.bounded])
        self.inv_bound = np.sqrt(n / samples) / (b * np.abs(K[self.bounded]))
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
        if self.config.criterion == "precision":  # amplitude counts: the exact maximum, not a p-norm
            scale = 1 / m
        else:
            scale = 1 / (m * np.mean((r / m) ** _P_NORM, axis=0) ** (1 / _P_NORM))
        if self.limits.Gamma_max is not None and self.torque is not None:
            scale = scale * approximate_factor(
                self.q0, dq * scale, qd * scale, qdd * scale, self.limits.Gamma_max, self.torque
            )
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
        if self.config.criterion == "precision":
            if self.config.sign_speed > 0:  # the Coulomb columns, sgn(q̇j) in joint j's rows
                n = len(q)
                for j, i in self.coulomb:
                    W[j * n : (j + 1) * n, i] = np.tanh(qd[:, j] / self.config.sign_speed)
            return self._precision(W)
        Ww = W * self.row_weight
        sign, logdet = np.linalg.slogdet(Ww.T @ Ww)
        return float(-logdet) if sign > 0 else _SINGULAR

    def _precision(self, W: Array) -> float:
        """‖r‖₈ + (cond - cond_max)₊², r_i = σ_i / (b_i |K_i|) for the bounded parameters."""
        n = len(W) // 2
        G1, G2 = W[:n].T @ W[:n], W[n:].T @ W[n:]  # each joint's rows: Σ⁻¹ weighs them
        r = sigma_of_information(G1 * self.noise_weight[0] + G2 * self.noise_weight[1])
        r = r[self.bounded] * self.inv_bound
        if not np.isfinite(r).all():
            return _SINGULAR
        worst = r.max()
        value = float(worst * np.sum((r / worst) ** _PRECISION_NORM) ** (1 / _PRECISION_NORM))
        if self.config.cond_max is not None:  # of W with unit-norm columns, as the lab shows it
            G = G1 + G2
            d = np.sqrt(np.diag(G))
            eig = np.linalg.eigvalsh(G / np.outer(d, d))
            cond = np.sqrt(eig[-1] / eig[0]) if eig[0] > 0 else np.inf
            value += max(0.0, cond - self.config.cond_max) ** 2
        return value


def sigma_of_information(M: Array) -> Array:
    """√diag(M⁻¹) for an information matrix M = Wᵀ Σ⁻¹ W: the standard deviations of least squares (inf
    when M is singular). Through M scaled to a unit diagonal and its Cholesky factor, so that units (the
    2500-fold scale of Ia2's column) do not cost digits.

    >>> sigma_of_information(np.diag([4.0, 0.25, 2.0**-20])).tolist()
    [0.5, 2.0, 1024.0]
    """
    d = np.sqrt(np.diag(M))
    if not (d > 0).all():
        return np.full(len(M), np.inf)
    try:
        L = np.linalg.cholesky(M / np.outer(d, d))
    except np.linalg.LinAlgError:
        return np.full(len(M), np.inf)
    Li = np.linalg.inv(L)  # (M / d dᵀ)⁻¹ = Liᵀ Li
    return np.sqrt(np.sum(Li**2, axis=0)) / d


def predicted_sigma_pct(
    q: Array,
    qd: Array,
    qdd: Array,
    p: Params | None = None,
    model: str = "vertical_friction",
    noise: tuple[float, float] = (0.05, 0.02),
    prior: Params | None = None,
) -> Array:
    """σ% of each identifiable parameter of ``model`` that exact data at these samples would give
    (Cramér-Rao, with the torque ``noise`` of each joint), at the ``prior``'s values (default: the
    nominal robot with ``p``'s known constants). The pipeline keeps fewer samples (the trimmed ends)
    and filters, so it measures slightly more (see 'precision' above).
    """
    p = p or Params()
    prior = prior or nominal_prior(p)
    columns = list(identifiable(p, model)[0])
    W = regressor(q, qd, qdd, p, model)[..., columns]  # (N, 2, b)
    weight = 1.0 / np.maximum(np.asarray(noise, dtype=float), 1e-12) ** 2
    M = weight[0] * W[:, 0].T @ W[:, 0] + weight[1] * W[:, 1].T @ W[:, 1]  # information matrix
    with np.errstate(divide="ignore"):
        return 100 * sigma_of_information(M) / np.abs(true_base_vector(prior, model))


def optimise_trajectory(
    t: Array,
    p: Params | None = None,
    model: str = "vertical_friction",
    limits: JointLimits | None = None,
    config: OptimiserConfig | None = None,
    noise: tuple[float, float] = (0.05, 0.02),
    progress: Progress | None = None,
    prior: Params | None = None,
    torque: NominalTorque | None = None,
) -> Optimised:
    """The best trajectory found from ``config.restarts`` random starts, feasible on the grid ``t``.

    ``p`` supplies the known constants (l1, g, n1, n2) only; ``noise`` (N·m per joint) weighs the rows
    for 'precision' and 'logdet'; ``prior`` is the robot 'precision' designs for (default: the nominal
    one, ``nominal_prior(p)``: the true robot stays hidden); ``torque`` the robot the torque limits are
    checked on (default: the same nominal robot with ``model``'s physics). ``progress(step, fraction)``
    is called after each restart.
    """
    from scipy.optimize import minimize  # here, so that importing dynamics stays fast

    p, limits, config = p or Params(), limits or JointLimits(), config or OptimiserConfig()
    torque = torque or NominalTorque.for_model(p, model)
    if limits.Gamma_max is not None:
        check_feasible(limits.centre, limits.Gamma_max, torque)
    f = _Objective(config, p, model, limits, noise, len(t), prior or nominal_prior(p), torque)
    rng = np.random.default_rng(config.seed)
    best, start_value = None, np.inf
    for i in range(config.restarts):
        start = random_trajectory(rng, f.t, config.harmonics, config.base_frequency, limits, torque)
        x0 = np.concatenate([start.a.ravel(), start.b.ravel()])
        start_value = min(start_value, f(x0))
        result = minimize(
            f, x0, method="Powell", options={"xtol": 1e-3, "ftol": 1e-4, "maxfev": config.maxfev}
        )
        if best is None or result.fun < best.fun:
            best = result
        if progress is not None:
            progress(N_("optimise trajectory"), (i + 1) / config.restarts)
    assert best is not None
    trajectory = scale_to_limits(f.trajectory(best.x), limits, t, torque)
    binding = binding_limits(trajectory, limits, t, torque)
    return Optimised(
        trajectory, config.criterion, float(start_value), float(best.fun), f.evaluations, binding
    )
