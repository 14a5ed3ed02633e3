"""The Durbin-Wu-Hausman test: is least squares biased on these data?

Janot, Vandanjon and Gautier, "A revised Durbin-Wu-Hausman test for industrial robot identification",
Control Engineering Practice 48, 2016.

LS is unbiased when the columns of W are uncorrelated with the error (exogenous). IV (``instrumental``)
is unbiased either way, if its instruments Z are valid -- correlated with W, not with the error -- but
pays for it in variance. The test asks whether the data show a difference that the noise cannot explain.
In its regression form (Wu, 1973; Hausman, 1978), each column of W is split into what the instruments
explain, Ŵ = Z (ZᵀZ)⁻¹ Zᵀ W, and the rest V = W - Ŵ (noise, when the instruments are good); then

    Y = W K + V δ + e,      H0: δ = 0 (V carries nothing of Y: W is exogenous, LS is unbiased),

and the F statistic of the nested fits, F = ((RSS_LS - RSS_aug) / k) / (RSS_aug / (r - b - k)), follows
F(k, r - b - k) under H0 (k: the columns of V that are not zero; the constant columns of the offsets are
their own instruments). The revised test of the paper first checks the instruments, then the
exogeneity, through the QR factorisation of the augmented matrix [W V Y]; here the instruments are
called valid when they explain each column of W with R² >= ``MIN_R2`` (strong instruments).

The verdict asks two things. The F test alone answers "is W correlated with the error at all?", and on
10⁴ rows with instruments this good (the simulated closed loop reproduces the motion to a few
microradians) it says yes even for the lab's own well-filtered data, where IV and LS differ by a third
of LS's σ: a correlation far too small to matter. So "LS biased" is the rejection of H0 at the level
``alpha`` (1 %) *and* an LS estimate that sits more than ``MIN_SHIFT`` (one) of its own σ from the IV
estimate on some parameter -- a bias that LS's σ% does not cover. Both figures are reported. Both sides
are weighted per joint with WLS's weights, as the estimators are.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..model.arrays import Array
from ..model.linalg import tall_r
from ..model.text import Text
from .estimation import Estimate, joint_weights
from .preprocessing import System

MIN_R2 = 0.9
MIN_SHIFT = 1.0  # |K_IV - K_LS| / σ_LS beyond which a significant correlation is a bias that matters


@dataclass(frozen=True)
class DWH:
    """The test's figures and verdict."""

    statistic: float  # F
    dof: tuple[int, int]  # (k, r - b - k)
    p_value: float
    alpha: float
    tested: tuple[str, ...]  # the columns whose V entered the test
    r2: tuple[float, ...]  # how well the instruments explain each column of W
    instruments_valid: bool
    shift: float = 0.0  # max |K_IV - K_LS| / σ_LS over the parameters
    shift_name: str = ""  # where it is largest

    @property
    def significant(self) -> bool:
        """H0 rejected at the level alpha: W is correlated with the error."""
        return self.p_value < self.alpha

    @property
    def biased(self) -> bool:
        """The verdict: LS is biased on these data beyond its own σ (trust IV or DIDIM)."""
        return self.significant and self.shift > MIN_SHIFT

    def summary(self) -> str:
        weak = [f"{n} (R² {r:.3f})" for n, r in zip(self.tested, self.r2, strict=True) if r < MIN_R2]
        instruments = (
            Text("instruments valid") if self.instruments_valid
            else Text("instruments weak for {names}", names=", ".join(weak))
        )  # fmt: skip
        if self.biased:
            verdict = Text("LS is BIASED on these data (W is correlated with the error): use IV or DIDIM")
        elif self.significant:
            verdict = Text("a correlation too small to matter (LS within its σ of IV): LS is fine")
        else:
            verdict = Text("no evidence that LS is biased")
        return Text(
            "Durbin-Wu-Hausman: F = {F:.4g} on ({dof1}, {dof2}) degrees of freedom, p = {p:.3g} (level "
            "{alpha:g}); LS is at most {shift:.3g} σ from IV ({name}); {instruments}: {verdict}",
            F=self.statistic, dof1=self.dof[0], dof2=self.dof[1], p=self.p_value, alpha=self.alpha,
            shift=self.shift, name=self.shift_name, instruments=instruments, verdict=verdict,
        )  # fmt: skip

    def as_json(self) -> dict[str, Any]:
        return {
            "statistic": self.statistic,
            "dof": list(self.dof),
            "p_value": self.p_value,
            "alpha": self.alpha,
            "tested": list(self.tested),
            "r2": list(self.r2),
            "instruments_valid": self.instruments_valid,
            "shift_sigma": self.shift,
            "shift_parameter": self.shift_name,
            "significant": self.significant,
            "biased": self.biased,
            "verdict": "LS biased" if self.biased else "LS not shown biased",
        }


def _rss(A: Array, y: Array) -> float:
    """Residual sum of squares of least squares, from the R of a QR of [A y] (its last diagonal entry)."""
    R = tall_r(np.column_stack([A / np.where((n := np.linalg.norm(A, axis=0)) > 0, n, 1.0), y]))
    return float(R[-1, -1] ** 2)


def dwh_test(
    system: System, Z: System, ls: Estimate | None = None, iv: Estimate | None = None, alpha: float = 0.01
) -> DWH:
    """The test on the data ``system`` (W, Y) with the instruments ``Z.W`` (same rows); ``ls`` and ``iv``
    (the two estimates) give the shift |K_IV - K_LS| / σ_LS of the verdict (without them it is not
    measured and the verdict is the F test's alone)."""
    from scipy.stats import f as f_dist  # here, so that importing dynamics stays fast

    if not 0 < alpha < 0.5:
        raise ValueError(f"alpha must be in (0, 0.5), got {alpha}")
    if Z.W.shape != system.W.shape:
        raise ValueError("the instruments must have the data's rows and columns")
    weights = joint_weights(system)[0]
    w = np.repeat(weights, system.samples)[:, None]
    Ww, Yw, Zw = system.W * w, system.Y * w[:, 0], Z.W * w
    scale = np.linalg.norm(Zw, axis=0)
    coef, *_ = np.linalg.lstsq(Zw / np.where(scale > 0, scale, 1.0), Ww, rcond=None)
    V = Ww - (Zw / np.where(scale > 0, scale, 1.0)) @ coef
    norms_W = np.linalg.norm(Ww, axis=0)
    norms_V = np.linalg.norm(V, axis=0)
    keep = norms_V > 1e-9 * norms_W
    centred = np.linalg.norm(Ww - Ww.mean(axis=0), axis=0)
    r2 = 1 - (norms_V / np.where(centred > 0, centred, 1.0)) ** 2
    tested = tuple(n for n, k in zip(system.names, keep, strict=True) if k)
    r, b = Ww.shape
    k = int(keep.sum())
    shift, shift_name = np.inf, ""
    if ls is not None and iv is not None:
        ratio = np.abs(iv.K - ls.K) / ls.sigma
        i = int(np.argmax(ratio))
        shift, shift_name = float(ratio[i]), system.names[i]
    if k == 0:  # the instruments are W itself: nothing to test
        return DWH(0.0, (0, r - b), 1.0, alpha, (), (), True, shift, shift_name)
    rss_ls = _rss(Ww, Yw)
    rss_aug = _rss(np.column_stack([Ww, V[:, keep]]), Yw)
    dof = (k, r - b - k)
    F = ((rss_ls - rss_aug) / k) / (rss_aug / dof[1])
    p = float(f_dist.sf(F, *dof))
    r2_tested = tuple(float(x) for x, kk in zip(r2, keep, strict=True) if kk)
    return DWH(float(F), dof, p, alpha, tested, r2_tested, min(r2_tested) >= MIN_R2, shift, shift_name)
