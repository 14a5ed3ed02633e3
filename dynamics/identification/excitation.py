"""How well a motion excites the parameters: rank and condition number of the stacked regressor, and why.

The least-squares estimate of K from Y = W K + e has covariance σ² (WᵀW)⁻¹: a W close to rank-deficient
(a large condition number) amplifies the noise, and a lost rank leaves some combination of parameters
with no information at all. The raw condition number depends on units (Ia2's column is n2² times
larger than zz2's), so it is taken on W with unit-norm columns (Gautier & Khalil, "Exciting trajectories
for the identification of base inertial parameters of robots", Int. J. Robotics Research 11(4), 1992).

The reasons are found in the data, not in how the trajectory was built, so they hold for measured
motions too: a joint that never moves, a speed that keeps one sign (sgn(q̇j) is then a constant column,
the same as oj's), an acceleration proportional to the position (one sine per joint), and in every case
the parameters that the weakest singular direction mixes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.arrays import Array
from ..model.linalg import svd_of_tall
from ..model.params import Params
from ..model.regressor import regressor, stack
from ..model.text import Text
from .base_set import identifiable

# Above this normalised condition number the estimate is called poorly conditioned: random feasible
# Fourier trajectories of this arm stay well below it, optimised ones lower still, and the poor ones lose
# the rank or go far above (python -m tests.benchmarks.accuracy prints the figures).
POOR_COND = 30.0


@dataclass(frozen=True)
class Excitation:
    """Rank, normalised condition number and, when the motion excites badly, the reasons in words."""

    model: str
    names: tuple[str, ...]
    rank: int
    cond: float  # of W with unit-norm columns; inf when the rank is lost
    cond_raw: float  # of W as it is, in SI units: depends on the units, shown for contrast
    reasons: tuple[str, ...]

    @property
    def full_rank(self) -> bool:
        return self.rank == len(self.names)

    @property
    def poor(self) -> bool:
        return not self.full_rank or self.cond > POOR_COND

    def headline(self) -> Text:
        """Rank, condition number and verdict in one line (its verdict a Text of its own)."""
        verdict = Text("rank lost") if not self.full_rank else Text("poor") if self.poor else Text("good")
        return Text(
            "rank {rank}/{n}, normalised cond {cond:.3g} ({verdict})",
            rank=self.rank, n=len(self.names), cond=self.cond, verdict=verdict,
        )  # fmt: skip

    def summary(self) -> str:
        """One line for a status bar, then the reasons."""
        return "\n".join([self.headline(), *(f"- {r}" for r in self.reasons)])


def normalised(W: Array) -> tuple[Array, Array]:
    """W with each column divided by its 2-norm (zero columns left at zero), and those norms."""
    norms = np.linalg.norm(W, axis=0)
    return W / np.where(norms > 0, norms, 1.0), norms


def _rank_tol(s: Array, shape: tuple[int, ...]) -> float:
    """numpy's relative rank tolerance, σ_max · max(rows, cols) · eps."""
    return float(s.max() * max(shape) * np.finfo(np.float64).eps) if s.size else 0.0


def normalised_cond(W: Array) -> float:
    """Condition number of W with unit-norm columns: σ_max / σ_min (inf for a zero or lost column).

    >>> bool(normalised_cond(np.array([[1.0, 0.0], [0.0, 1e-6]])) == 1.0)  # units do not matter
    True
    """
    Wn, norms = normalised(W)
    sv, _ = svd_of_tall(Wn)
    if (norms == 0).any() or sv[-1] <= _rank_tol(sv, W.shape):
        return float("inf")
    return float(sv[0] / sv[-1])


def _joint_reasons(q: Array, qd: Array, qdd: Array) -> list[str]:
    out: list[str] = []
    omega = [0.0, 0.0]
    for j in range(2):
        n = j + 1
        speed = np.abs(qd[:, j]).max()
        if speed == 0:
            lost = "Ia2, Fs2, Fv2" if n == 2 else "Ja, Fs1, Fv1"
            out.append(
                Text(
                    "joint {n} never moves (q̇{n} = 0): its acceleration and speed columns are zero, so "
                    "{lost} "
                    "and the terms of q̈{n} cannot be seen",
                    n=n, lost=lost,
                )
            )  # fmt: skip
            continue
        if (qd[:, j] >= 0).all() or (qd[:, j] <= 0).all():
            out.append(
                Text(
                    "q̇{n} never changes sign: sgn(q̇{n}) is the same column as the constant 1, so Fs{n} and "
                    "o{n} cannot be told apart",
                    n=n,
                )
            )
        # A single sine: q̈ = -ω² (q - q0) exactly; fit q̈ on [q, 1] and look at what is left.
        dq, dqdd = q[:, j] - q[:, j].mean(), qdd[:, j] - qdd[:, j].mean()
        slope = float(dq @ dqdd / max(dq @ dq, 1e-300))  # least squares of q̈ on [q, 1]
        rest = np.linalg.norm(dqdd - slope * dq) / max(np.linalg.norm(qdd[:, j]), 1e-300)
        if rest < 1e-3 and slope < 0:
            omega[j] = np.sqrt(-slope)
            out.append(
                Text(
                    "q̈{n} = -ω²(q{n} - q0{n}) with ω = 2π·{f:.3g} Hz: joint {n} is a single sine, its "
                    "acceleration carries no information its position does not",
                    n=n, f=omega[j] / (2 * np.pi),
                )
            )  # fmt: skip
    if omega[0] and omega[1] and abs(omega[0] - omega[1]) <= 1e-3 * omega[0]:
        out.append(
            Text(
                "both joints are sines of one frequency: every q̇j and q̈j is a combination of sin ωt and "
                "cos ωt, so the inertial columns (Ja, zz2, Ia2: q̈) and the viscous ones (Fv1, Fv2: q̇) are "
                "linearly dependent"
            )
        )
    return out


def _weakest_direction(sv: Array, Vt: Array, norms: Array, names: tuple[str, ...], rank: int) -> list[str]:
    """The parameters that the smallest singular direction(s) of the normalised W combine."""
    out = []
    zero = [names[i] for i in np.flatnonzero(norms == 0)]
    if zero:
        out.append(
            Text("the columns of {names} are zero: no motion here excites them", names=", ".join(zero))
        )
    lost = len(names) - rank
    for k in range(len(names) - max(lost, 1), len(names)):
        v = Vt[k]
        big = [i for i in np.argsort(-np.abs(v)) if abs(v[i]) > 0.1 and names[i] not in zero][:5]
        if len(big) < 2:
            continue
        terms = " ".join(f"{'+' if v[i] > 0 else '-'} {abs(v[i]):.2f}·{names[i]}" for i in big)
        combination = terms.lstrip("+ ")
        if k >= rank:
            out.append(
                Text("no information on the combination {terms} (normalised columns)", terms=combination)
            )
        else:
            out.append(
                Text(
                    "least information (σ = {sigma:.2g}) on the combination {terms} (normalised columns)",
                    sigma=sv[k], terms=combination,
                )
            )  # fmt: skip
    return out


def excitation_of(
    q: Array, qd: Array, qdd: Array, p: Params | None = None, model: str = "vertical_friction"
) -> Excitation:
    """Rank, normalised condition number and reasons for the samples (N, 2) of a motion.

    ``p`` supplies only the known constants l1, g, n1, n2. For the 'standard' model only its 11 base
    columns are judged: the other three are dependent whatever the motion (m1, Ia1, m2 regroup).

    >>> t = np.linspace(0, 5, 500)
    >>> q = np.column_stack([np.sin(t), np.zeros_like(t)])
    >>> qd = np.column_stack([np.cos(t), np.zeros_like(t)])
    >>> e = excitation_of(q, qd, -q)
    >>> e.rank < 11, e.poor
    (True, True)
    """
    p = p or Params()
    columns, names = identifiable(p, model)
    W = stack(regressor(q, qd, qdd, p, model))[:, list(columns)]
    Wn, norms = normalised(W)
    sv, Vt = svd_of_tall(Wn)
    rank = int((sv > _rank_tol(sv, W.shape)).sum())
    reasons = _joint_reasons(q, qd, qdd)
    cond = float(sv[0] / sv[-1]) if rank == len(names) and (norms > 0).all() else float("inf")
    if rank < len(names) or cond > POOR_COND:
        reasons += _weakest_direction(sv, Vt, norms, names, rank)
    sv_raw, _ = svd_of_tall(W)
    cond_raw = float(sv_raw[0] / sv_raw[-1]) if sv_raw[-1] > 0 else float("inf")
    return Excitation(model, names, rank, cond, cond_raw, tuple(reasons))
