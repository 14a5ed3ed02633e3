"""Essential parameters: the smallest model that explains the data as well as the full one.

Pham & Gautier, "Essential parameters of robots", IEEE Conference on Decision and Control, 1991. A base
parameter can be identifiable (its column is independent) and still contribute nothing the noise does
not drown: its σ% is large, and dropping it changes the fit by less than the noise. Removing such
parameters one at a time -- always the one of largest σ% in the current fit -- gives a model with
fewer, better-determined parameters that predicts as well.

When to stop: removing a set R of k parameters adds ΔRSS to the weighted residual sum of squares. If
those parameters really are zero, ΔRSS / σ̂² follows χ²(k), σ̂² being the full fit's residual variance
(the F test of nested linear models). The removal stops before the first step at which ΔRSS / σ̂²
exceeds χ²_k's ``level`` quantile (0.99): the residual then grows beyond what the noise explains.
The weights are the full fit's WLS weights throughout, so every step is judged on the same scale.

The reduced model's validation is shown beside the full one's: a model reduced too far predicts worse
on the validation trajectory; an honest reduction predicts as well.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..model.arrays import Array
from ..model.text import Text
from .estimation import Estimate, _residual_rms, _solve, joint_weights
from .excitation import normalised_cond
from .preprocessing import System


@dataclass(frozen=True)
class Step:
    """One removal tried: the parameter, its σ% then, the χ² statistic of all removals so far."""

    removed: str
    sigma_pct: float
    statistic: float  # ΔRSS / σ̂² of the full fit
    threshold: float  # χ²_k quantile it is compared with
    accepted: bool


@dataclass(frozen=True, eq=False)
class Essential:
    """The essential parameters of a system, the reduced fit and the steps that led to it."""

    names: tuple[str, ...]  # the full set, in W's column order
    kept: tuple[str, ...]
    estimate: Estimate  # the reduced fit (its names are ``kept``)
    steps: tuple[Step, ...]
    level: float

    @property
    def removed(self) -> tuple[str, ...]:
        return tuple(s.removed for s in self.steps if s.accepted)

    def K_full(self) -> Array:
        """The reduced estimate in the full set's order, zero for the removed parameters."""
        K = np.zeros(len(self.names))
        for name, value in zip(self.kept, self.estimate.K, strict=True):
            K[self.names.index(name)] = value
        return K

    def summary(self) -> str:
        if not self.removed:
            if not self.steps:
                return Text("nothing to remove")
            first = self.steps[0]
            return Text(
                "every one of the {n} base parameters is essential: removing {removed} (σ% {sigma:.3g}) "
                "would "
                "raise the residual beyond the noise (χ² {statistic:.3g} > {threshold:.3g})",
                n=len(self.names), removed=first.removed, sigma=first.sigma_pct, statistic=first.statistic,
                threshold=first.threshold,
            )  # fmt: skip
        last = self.steps[-1]
        fields = {"kept": len(self.kept), "n": len(self.names), "removed": ", ".join(self.removed)}
        if last.accepted:
            return Text(
                "{kept} essential parameters of {n}: removed {removed} (the residual grows by less than the "
                "noise)",
                **fields,
            )
        return Text(
            "{kept} essential parameters of {n}: removed {removed} (the residual grows by less than the "
            "noise); {stays} stays (χ² {statistic:.3g} > {threshold:.3g})",
            stays=last.removed, statistic=last.statistic, threshold=last.threshold, **fields,
        )  # fmt: skip

    def as_json(self) -> dict[str, Any]:
        return {
            "kept": list(self.kept),
            "removed": list(self.removed),
            "estimate": [float(x) for x in self.estimate.K],
            "sigma_pct": [float(x) if np.isfinite(x) else None for x in self.estimate.sigma_pct],
            "level": self.level,
            "steps": [
                {
                    "removed": s.removed,
                    "sigma_pct": float(s.sigma_pct) if np.isfinite(s.sigma_pct) else None,
                    "statistic": float(s.statistic),
                    "threshold": float(s.threshold),
                    "accepted": s.accepted,
                }
                for s in self.steps
            ],
        }


def _fit(Ww: Array, Yw: Array, keep: list[int]) -> tuple[Array, Array, int, float]:
    K, inv, rank = _solve(Ww[:, keep], Yw)
    rss = float(np.sum((Yw - Ww[:, keep] @ K) ** 2))
    return K, inv, rank, rss


def essential_parameters(system: System, level: float = 0.99, weighted: bool = True) -> Essential:
    """Remove the parameter of largest σ% one at a time while ΔRSS / σ̂² stays within χ²_k(level).

    ``weighted``: Gautier's WLS weights of the full fit (else OLS).
    """
    from scipy.stats import chi2  # here, so that importing dynamics stays fast

    if not 0.5 <= level < 1:
        raise ValueError(f"level must be in [0.5, 1), got {level}")
    weights = joint_weights(system)[0] if weighted else np.ones(2)
    w = np.repeat(weights, system.samples)
    Ww, Yw = system.W * w[:, None], system.Y * w
    r, b = Ww.shape
    keep = list(range(b))
    K, inv, rank, rss_full = _fit(Ww, Yw, keep)
    if rank < b:
        raise ValueError(Text("the data lose the rank: find the base parameters before the essential ones"))
    sigma2 = rss_full / (r - b)
    steps: list[Step] = []
    while len(keep) > 1:
        sigma = np.sqrt(np.diag(sigma2 * inv))
        with np.errstate(divide="ignore"):
            pct = 100 * sigma / np.abs(K)
        worst = int(np.argmax(pct))
        trial = keep[:worst] + keep[worst + 1 :]
        K_t, inv_t, _, rss = _fit(Ww, Yw, trial)
        k = b - len(trial)
        statistic = (rss - rss_full) / sigma2 if sigma2 > 0 else np.inf
        threshold = float(chi2.ppf(level, k))
        accepted = bool(statistic <= threshold)
        steps.append(
            Step(system.names[keep[worst]], float(pct[worst]), float(statistic), threshold, accepted)
        )
        if not accepted:
            break
        keep, K, inv = trial, K_t, inv_t
    rss = float(np.sum((Yw - Ww[:, keep] @ K) ** 2))
    s2 = rss / (r - len(keep))
    names = tuple(system.names[i] for i in keep)
    full = np.zeros(b)
    full[keep] = K
    reduced = Estimate(
        names,
        K,
        s2 * inv,
        "essential",
        len(keep),
        normalised_cond(Ww[:, keep]),
        _residual_rms(system, full),
        None if not weighted else (float(1 / weights[0]), float(1 / weights[1])),
    )
    return Essential(system.names, names, reduced, tuple(steps), level)


def essential_of(result: Any, level: float = 0.99) -> tuple[Essential, Any]:
    """The essential parameters of a lab session's system, and the reduced model's validation on the
    session's validation data (``validation.Validation``), to set beside ``result.validation``."""
    from .validation import validate

    c = result.config
    e = essential_parameters(result.system, level, weighted=c.estimator != "ols")
    v = validate(
        e.K_full(),
        result.system.columns,
        result.validation_data,
        result.truth,
        c.model,
        c.filters,
        c.derivatives == "exact",
    )
    return e, v
