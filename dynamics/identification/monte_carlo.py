"""Is σ% honest? Many repetitions of one lab with new noise, and the spread they really have.

Least squares reports σ_i = √[σ² (WᵀW)⁻¹]_ii from one data set. That figure is a claim: it holds only if
the residuals are independent, of one variance per joint, and W is free of noise. A Monte-Carlo run
checks the claim the direct way: the same robot, the same trajectory (the same motion, for closed-loop
data: the controller sees the true state, so the motion does not depend on the sensors' noise), N new
draws of the encoder and torque noise, each identified exactly as the lab does. Per parameter:

- the spread of the N estimates, std(K̂_i), against the mean σ_i the runs reported: their ratio is about
  1 when σ is honest, and N runs know it only so well: for Gaussian estimates the log of the sample
  standard deviation has a standard error of 1/√(2(N - 1)) (±7 % for N = 100), so the verdict accepts
  the ratio within exp(±3/√(2(N - 1))) (0.81-1.24 for 100 runs, 0.93-1.07 for 1000): a parameter
  whose σ is honest falls outside it in 0.3 % of runs, one whose σ is 25 % off almost always does;
- the bias, mean(K̂_i) - K_i, in % of K_i and in standard errors of the mean (std / √N);
- the share of runs whose error is within 3 σ_i: 99.7 % for a Gaussian with an honest σ;
- the residuals' lag-1 autocorrelation per joint after decimation, and the factor by which σ_i would
  grow if each joint's residual were an AR(1) process of that coefficient (``residual_correlation``):
  the formula for σ assumes white residuals, and the ratio the runs measure follows that factor.

What makes σ dishonest here, as the README's failures show: no decimation after the parallel filter
(the residuals are correlated from sample to sample: σ too small by about √(fs / (2 f_p)), the ratio
about 5); a position cutoff far too high (noise in q̈ biases the inertial parameters: errors in
variables, a bias that no σ can show, so the share within 3σ falls).

The same check of σ by repetition: Gautier & Poignet, "Extended Kalman filtering and weighted least
squares dynamic identification of robot", Control Eng. Practice 9, 2001; Leboutet, Roux, Janot,
Guadarrama-Olvera and Cheng, "Inertial parameter identification in robotics: a survey", Applied
Sciences 11, 2021 (BIRDy's benchmark runs it for every estimator).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from ..model.arrays import Array
from ..model.text import N_, Text
from .estimation import joint_weights
from .measurement import Measurements, sense
from .pipeline import LabConfig, identify, make_trajectory
from .residual_correlation import ar1_sigma_factor, joint_lag1
from .trajectory import FourierTrajectory, sample_times

Progress = Callable[[str, float], None]
MAX_REPETITIONS = 2000
# The verdict's thresholds: spread / σ within exp(±RATIO_Z standard errors of a log standard deviation
# from N runs), 3σ share >= 0.95, |bias| <= half the spread (then the bias adds at most 12 % to the RMS
# error: a bias far below σ is real but harmless).
RATIO_Z = 3.0
HONEST_SHARE = 0.95
BIAS_SPREAD = 0.5


@dataclass(frozen=True, eq=False)
class MonteCarlo:
    """The N estimates and σ of a Monte-Carlo run, and the figures that judge σ."""

    names: tuple[str, ...]
    true_K: Array  # (b,)
    estimates: Array  # (N, b)
    sigmas: Array  # (N, b), the σ each run reported
    method: str
    seconds: float = 0.0
    lag1: Array | None = None  # (N, 2): each run's residual lag-1 autocorrelation per joint
    ar1_factors: Array | None = None  # (N, b): σ's growth under AR(1) residuals of that coefficient

    @property
    def repetitions(self) -> int:
        return len(self.estimates)

    @property
    def errors(self) -> Array:
        """K̂ - K of each run, (N, b)."""
        return self.estimates - self.true_K

    @property
    def spread(self) -> Array:
        """std of the N estimates of each parameter (ddof 1)."""
        return self.estimates.std(axis=0, ddof=1)

    @property
    def mean_sigma(self) -> Array:
        return self.sigmas.mean(axis=0)

    @property
    def ratio(self) -> Array:
        """spread / mean σ: about 1 when the reported σ is honest."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.spread / self.mean_sigma

    @property
    def ratio_interval(self) -> tuple[float, float]:
        """The ratios that N runs cannot tell from 1: exp(±3/√(2(N - 1)))."""
        half = RATIO_Z / np.sqrt(2.0 * (self.repetitions - 1))
        return float(np.exp(-half)), float(np.exp(half))

    @property
    def residual_lag1(self) -> Array:
        """Mean over the runs of the residuals' lag-1 autocorrelation, per joint (NaN if not measured)."""
        return np.full(2, np.nan) if self.lag1 is None else self.lag1.mean(axis=0)

    @property
    def ar1_factor(self) -> Array:
        """Mean over the runs of σ_i's growth under AR(1) residuals (NaN if not measured)."""
        return np.full(len(self.names), np.nan) if self.ar1_factors is None else self.ar1_factors.mean(axis=0)

    @property
    def bias(self) -> Array:
        return self.errors.mean(axis=0)

    @property
    def bias_pct(self) -> Array:
        return 100 * self.bias / np.abs(self.true_K)

    @property
    def bias_se(self) -> Array:
        """The bias in standard errors of the mean, bias / (spread / √N)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.bias / (self.spread / np.sqrt(self.repetitions))

    @property
    def within_3sigma(self) -> Array:
        """Share of runs with |K̂ - K| <= 3 σ̂ (their own σ̂)."""
        return (np.abs(self.errors) <= 3 * self.sigmas).mean(axis=0)

    @property
    def honest(self) -> npt.NDArray[np.bool_]:
        """Per parameter: is σ honest (ratio near 1, errors within 3σ, bias small beside the spread)?"""
        r = self.ratio
        lo, hi = self.ratio_interval
        return (
            (r <= hi)
            & (r >= lo)
            & (self.within_3sigma >= HONEST_SHARE)
            & (np.abs(self.bias) <= BIAS_SPREAD * self.spread)
        )

    def normalised_errors(self) -> Array:
        """(K̂ - K) / σ̂ of every run and parameter, flattened: N(0, 1) when σ is honest."""
        with np.errstate(divide="ignore", invalid="ignore"):
            z = self.errors / self.sigmas
        return z[np.isfinite(z)].ravel()

    def histogram(self, edges: Array | None = None) -> tuple[Array, Array, Array]:
        """Bin centres, the density of the normalised errors (clipped into the outer bins) and N(0, 1)'s."""
        edges = np.linspace(-6, 6, 49) if edges is None else edges
        z = np.clip(self.normalised_errors(), edges[0] + 1e-9, edges[-1] - 1e-9)
        counts, _ = np.histogram(z, edges)
        width = np.diff(edges)
        density = counts / max(len(z), 1) / width
        centres = (edges[:-1] + edges[1:]) / 2
        return centres, density, np.exp(-(centres**2) / 2) / np.sqrt(2 * np.pi)

    def summary(self) -> str:
        """One line: how many parameters have an honest σ, and the worst ratio."""
        honest = self.honest
        worst = int(np.nanargmax(np.abs(np.log(self.ratio))))
        return Text(
            "{runs} runs ({method}): σ honest for {honest} of {n} parameters; spread / σ from {low:.2f} to "
            "{high:.2f} (worst {worst}), errors within 3σ: {within_low:.0f}-{within_high:.0f} %",
            runs=self.repetitions, method=self.method.upper(), honest=int(honest.sum()), n=len(self.names),
            low=np.nanmin(self.ratio), high=np.nanmax(self.ratio), worst=self.names[worst],
            within_low=100 * self.within_3sigma.min(), within_high=100 * self.within_3sigma.max(),
        )  # fmt: skip

    def correlation_summary(self) -> str:
        """One line: the window the runs allow, the residuals' lag-1 autocorrelation and what it does to σ."""
        lo, hi = self.ratio_interval
        line = Text(
            "{runs} runs tell spread / σ from 1 only outside {low:.2f}-{high:.2f} (±3 standard errors, "
            "1/√(2(N - 1)) each)",
            runs=self.repetitions, low=lo, high=hi,
        )  # fmt: skip
        if self.lag1 is None:
            return line
        r1, r2 = self.residual_lag1
        f = self.ar1_factor
        worst = int(np.argmax(f))
        return Text(
            "{line}; residuals' lag-1 autocorrelation after decimation {r1:.2f} (joint 1), {r2:.2f} (joint "
            "2): "
            "the σ formula assumes 0; with AR(1) residuals of these coefficients σ would be "
            "{low:.2f}-{high:.2f} "
            "× larger ({worst} the most)",
            line=line, r1=r1, r2=r2, low=f.min(), high=f.max(), worst=self.names[worst],
        )  # fmt: skip

    def table(self) -> str:
        head = (
            f"{'param':<6} {'bias %':>9} {'bias/se':>8} {'spread':>11} {'mean σ':>11} {'spread/σ':>9} "
            f"{'≤3σ %':>6} {'AR(1) f':>8}  honest"
        )
        lines = [head]
        for i, name in enumerate(self.names):
            lines.append(
                f"{name:<6} {self.bias_pct[i]:>9.3f} {self.bias_se[i]:>8.1f} {self.spread[i]:>11.4g} "
                f"{self.mean_sigma[i]:>11.4g} {self.ratio[i]:>9.2f} {100 * self.within_3sigma[i]:>6.1f} "
                f"{self.ar1_factor[i]:>8.2f}  " + ("yes" if self.honest[i] else "NO")
            )
        return "\n".join([self.summary(), self.correlation_summary(), *lines])

    def as_json(self) -> dict[str, Any]:
        def nums(a: Array) -> list[float | None]:
            return [float(x) if np.isfinite(x) else None for x in np.asarray(a, dtype=float)]

        return {
            "repetitions": self.repetitions,
            "estimator": self.method,
            "seconds": self.seconds,
            "names": list(self.names),
            "true": nums(self.true_K),
            "mean_estimate": nums(self.estimates.mean(axis=0)),
            "bias_pct": nums(self.bias_pct),
            "bias_se": nums(self.bias_se),
            "spread": nums(self.spread),
            "mean_sigma": nums(self.mean_sigma),
            "spread_over_sigma": nums(self.ratio),
            "within_3sigma": nums(self.within_3sigma),
            "honest": [bool(h) for h in self.honest],
            "ratio_interval": list(self.ratio_interval),
            "residual_lag1": nums(self.residual_lag1),
            "ar1_sigma_factor": nums(self.ar1_factor),
        }


def monte_carlo(
    config: LabConfig,
    repetitions: int = 100,
    trajectory: FourierTrajectory | None = None,
    progress: Progress | None = None,
    cancelled: Callable[[], bool] | None = None,
) -> MonteCarlo:
    """``repetitions`` identifications of one motion of ``config``'s robot, each with new noise.

    The trajectory is ``config``'s (or ``trajectory``), the robot ``config.robot``; run i draws its noise
    from the seed (config.seed, i), so a run is reproducible and independent of the lab's own seed's
    draw. ``progress(step, fraction)`` is told every few runs; ``cancelled()`` stops the run early
    (what was done is returned).
    """
    import time

    if config.estimator in ("iv", "didim"):
        raise ValueError(
            Text(
                "a Monte Carlo of {estimator} would simulate the closed loop several times a run: run it "
                "with "
                "OLS or WLS",
                estimator=config.estimator.upper(),
            )
        )
    if int(repetitions) != repetitions or not 2 <= repetitions <= MAX_REPETITIONS:
        raise ValueError(
            Text(
                "repetitions must be a whole number from 2 to {most}, got {value}",
                most=MAX_REPETITIONS,
                value=repetitions,
            )
        )
    start = time.perf_counter()
    m = config.measurement
    t = sample_times(m.duration, m.fs)
    truth = config.robot
    if trajectory is None:
        trajectory = make_trajectory(config, t)
    # The motion once (for closed-loop data, the one slow simulation), then only new sensor readings.
    clean = _motion(config, trajectory, truth)
    K, S, L, F = [], [], [], []
    names: tuple[str, ...] = ()
    method = config.estimator
    for i in range(int(repetitions)):
        if cancelled is not None and cancelled():
            break
        rng = np.random.default_rng([config.seed, 7919, i])
        q_meas, Gamma_meas = sense(clean.q_true, clean.Gamma_true, truth, m, rng)
        data = replace(clean, q=q_meas, Gamma=Gamma_meas)
        system, _, _, chosen = identify(config, data, truth)
        names, method = chosen.names, chosen.method
        K.append(chosen.K)
        S.append(chosen.sigma)
        rhos = joint_lag1(system, chosen.K)
        weights = joint_weights(system)[0] if method == "wls" else np.ones(2)
        L.append(rhos)
        F.append(ar1_sigma_factor(system, weights, rhos))
        if progress is not None and (i % 5 == 4 or i == repetitions - 1):
            progress(N_("Monte Carlo"), (i + 1) / repetitions)
    if len(K) < 2:
        raise ValueError(Text("the Monte-Carlo run was stopped before two repetitions"))
    from .truth import recoverable

    return MonteCarlo(
        names,
        recoverable(truth, config.model, config.true_model, config.rotor),
        np.array(K),
        np.array(S),
        method,
        time.perf_counter() - start,
        np.array(L),
        np.array(F),
    )


def _motion(config: LabConfig, trajectory: FourierTrajectory, truth: Any) -> Measurements:
    """The motion and torques of the true robot (the noise of this draw is replaced run by run)."""
    from .measurement import measure

    rng = np.random.default_rng(0)
    return measure(trajectory, truth, config.measurement, rng, config.model, config.true_model, config.rotor)
