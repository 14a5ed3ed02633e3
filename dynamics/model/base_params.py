"""The rank test of §3.2 and the base (minimal) parameters, found from the numbers alone.

Stack W over random states as eq. (29) does; its numerical rank is the number of parameters that can be
identified. A QR decomposition then says which columns are independent and how the others depend on
them: W_dep = W_ind β, so Γ = W_ind (K_ind + β K_dep), and each base parameter is the combination
K_ind,i + Σ_j β_ij K_dep,j of standard parameters. On the standard model this is how Ja and MXa come
out of the numbers.

Two choices of the independent columns, both worth showing a student:
- ``order="note"``: keep a column when it is independent of the columns before it in the note's order
  (an unpivoted QR, as SymPyBotics does). zz1 is kept and absorbs Ia1 and m2: zz1 + n1² Ia1 + l1² m2 = Ja.
- ``order="pivoted"``: QR with column pivoting takes the largest remaining column first. Ia1's column is
  n1² times zz1's, so Ia1 is kept and stands for Ja / n1² -- the same information, scaled.

The rank needs enough samples (2N rows and, for friction, speeds of both signs: with every θ̇i > 0,
sgn(θ̇i) and the constant 1 are the same column, and Fs_i cannot be told from o_i).

The tolerance is relative (σ_max · max(rows, cols) · eps, numpy's choice): an absolute one breaks as
soon as units, gear ratios or sample counts change.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import base_structure
from .arrays import Array
from .base_structure import Monomial
from .linalg import tall_r
from .linear_models import MODELS, parameter_names
from .params import Params
from .regressor import regressor, stack


@dataclass(frozen=True)
class BaseParameters:
    """Result of the rank test: which parameters are identifiable and what each base parameter means."""

    model: str
    names: tuple[str, ...]  # the model's parameters (the columns of W)
    rank: int
    singular_values: Array
    tolerance: float
    independent: tuple[int, ...]  # columns kept, in the order of ``names``' base set
    dependent: tuple[int, ...]
    combination: Array  # (rank, n): base parameter i = combination[i] @ K
    order: str
    samples: int

    @property
    def base_names(self) -> tuple[str, ...]:
        return tuple(self.names[i] for i in self.independent)

    def base_vector(self, K: Array) -> Array:
        """The base parameters for a full parameter vector K of the model."""
        return self.combination @ np.asarray(K, dtype=np.float64)

    def exact(self, p: Params) -> tuple[tuple[Monomial | None, ...], ...] | None:
        """The combinations as exact monomials of l1, n1, n2, g (``dynamics.model.base_structure``), when
        they are those of the model's structure for this base set and agree with the numbers found
        for ``p``; None otherwise (a motion that excites less than the structure, an unnamed model)."""
        if self.model not in MODELS or self.names != MODELS[self.model].names:
            return None
        exact = base_structure.combination(self.model, self.independent)
        if exact is None:
            return None
        constants = {name: getattr(p, name) for name in base_structure.CONSTANTS}
        for i, row in enumerate(exact):
            for j, m in enumerate(row):
                if m is not None and not np.isclose(
                    base_structure.evaluate(m, constants), self.combination[i, j], rtol=1e-6, atol=1e-12
                ):
                    return None
        return exact

    def regrouping(self, i: int, p: Params) -> str | None:
        """'Ja', 'Ja/n1²', 'MXa'... when base parameter ``i`` is exactly (a monomial times) one of the
        note's regrouped parameters, by the structure of W (not by the numbers of ``p``); else None."""
        exact = self.exact(p)
        monomials = [m for m in exact[i] if m is not None] if exact is not None else []
        if exact is None or len(monomials) != len(exact[i]):
            return None
        row = {self.names[j]: m for j, m in enumerate(monomials) if m[0] != 0}
        kept = self.names[self.independent[i]]
        for name, terms in base_structure.regrouped().items():
            if kept not in terms:
                continue
            scale = base_structure.inverse(terms[kept])  # row = scale × the regrouped parameter
            if row == {std: base_structure.times(scale, m) for std, m in terms.items()}:
                if scale == (1, (0,) * len(base_structure.CONSTANTS)):
                    return name
                text = base_structure.label(scale)
                return f"{name}/{text[2:]}" if text.startswith("1/") else f"{text} {name}"
        return None

    def labels(self, p: Params) -> tuple[str, ...]:
        """Names for the base parameters: the note's Ja and MXa where a kept column stands exactly for
        one of them, the kept column's name otherwise.

        >>> base_parameters(Params(), "standard").labels(Params())[:3]
        ('Ja', 'MXa', 'zz2')
        """
        names = []
        for i, col in enumerate(self.independent):
            regrouped = self.regrouping(i, p)
            names.append(regrouped if regrouped in base_structure.regrouped() else self.names[col])
        return tuple(names)

    def describe(self, p: Params | None = None) -> list[str]:
        """One line a base parameter: 'zz1 -> zz1 + 2500 Ia1 (n1²) + 0.0625 m2 (l1²) = Ja'; the
        constants in brackets are read off the structure of W (``exact``), not guessed from numbers."""
        exact = self.exact(p) if p is not None else None
        lines = []
        for i, col in enumerate(self.independent):
            terms = [self.names[col]]
            for j in self.dependent:
                c = self.combination[i, j]
                if c == 0.0:
                    continue
                m = exact[i][j] if exact is not None else None
                known = f" ({base_structure.label((abs(m[0]), m[1]))})" if m is not None else ""
                sign = "-" if c < 0 else "+"
                terms.append(f"{sign} {abs(c):.6g} {self.names[j]}{known}")
            regrouped = self.regrouping(i, p) if p is not None and len(terms) > 1 else None
            lines.append(
                f"{self.names[col]} -> " + " ".join(terms) + (f" = {regrouped}" if regrouped else "")
            )
        return lines


def random_states(n: int, rng: np.random.Generator) -> tuple[Array, Array, Array]:
    """n random states, with speeds of both signs: q in [-π, π], q̇ in [-2, 2], q̈ in [-5, 5]."""
    q = rng.uniform(-np.pi, np.pi, (n, 2))
    qd = rng.uniform(-2.0, 2.0, (n, 2))
    qdd = rng.uniform(-5.0, 5.0, (n, 2))
    return q, qd, qdd


def stacked_regressor(q: Array, qd: Array, qdd: Array, p: Params, model: str) -> Array:
    """W_all of eq. (29): the regressor of every sample, all Γ1 rows first, then all Γ2 rows."""
    return stack(regressor(q, qd, qdd, p, model))


def numerical_rank(W: Array) -> tuple[int, Array, float]:
    """Rank of W with numpy's relative tolerance; also its singular values and that tolerance.

    The singular values are those of the R of W = QR (``dynamics.model.linalg.tall_r``): the same numbers,
    without an SVD of the whole tall matrix.
    """
    sv = np.asarray(np.linalg.svd(tall_r(W), compute_uv=False) if W.size else np.zeros(0), dtype=np.float64)
    tol = float(sv.max() * max(W.shape) * np.finfo(np.float64).eps) if sv.size else 0.0
    return int((sv > tol).sum()), sv, tol


def base_parameters_of(
    W: Array, names: tuple[str, ...], order: str = "note", model: str = ""
) -> BaseParameters:
    """Rank and base parameters of a stacked regressor W (2N x n) whose columns are ``names``."""
    if order not in ("note", "pivoted"):
        raise ValueError(f"order must be 'note' or 'pivoted', got {order!r}")
    import scipy.linalg  # here, not at the top: `import dynamics` stays fast

    rank, sv, tol = numerical_rank(W)
    n = W.shape[1]
    if order == "pivoted":
        piv = np.asarray(scipy.linalg.qr(W, mode="economic", pivoting=True)[-1])  # (Q, R, pivots)
        independent = tuple(int(i) for i in piv[:rank])
    else:
        # Keep a column when it raises the rank of the columns kept before it, judged with the very
        # tolerance that gave the rank of W: so the count always comes out equal to that rank.
        R = tall_r(W)
        kept: list[int] = []
        for j in range(n):
            sv_j = np.linalg.svd(R[:, [*kept, j]], compute_uv=False)
            if int((sv_j > tol).sum()) > len(kept):
                kept.append(j)
        independent = tuple(kept)
    dependent = tuple(i for i in range(n) if i not in independent)
    combination = np.zeros((rank, n))
    combination[np.arange(rank), list(independent)] = 1.0
    if dependent:
        beta, *_ = np.linalg.lstsq(W[:, list(independent)], W[:, list(dependent)], rcond=None)
        beta[np.abs(beta) < 1e-9 * max(1.0, np.abs(beta).max())] = 0.0
        combination[:, list(dependent)] = beta
    return BaseParameters(
        model, names, rank, sv, tol, independent, dependent, combination, order, W.shape[0] // 2
    )


def base_parameters(
    p: Params | None = None,
    model: str = "standard",
    order: str = "note",
    samples: int = 100,
    seed: int = 0,
) -> BaseParameters:
    """The rank test on ``samples`` random states (speeds of both signs) for ``model``.

    >>> b = base_parameters(Params(), "standard")
    >>> b.rank, b.base_names[:2]
    (11, ('zz1', 'mx1'))
    >>> b.describe(Params())[0]
    'zz1 -> zz1 + 2500 Ia1 (n1²) + 0.0625 m2 (l1²) = Ja'
    """
    p = p or Params()
    q, qd, qdd = random_states(samples, np.random.default_rng(seed))
    W = stacked_regressor(q, qd, qdd, p, model)
    return base_parameters_of(W, parameter_names(model), order, model)


def minimum_samples(p: Params | None = None, model: str = "standard", seed: int = 0, limit: int = 50) -> int:
    """Smallest number of random states whose stacked W reaches the model's full rank.

    >>> minimum_samples(Params(), "horizontal")
    2
    """
    p = p or Params()
    full = base_parameters(p, model, samples=max(limit, 20), seed=seed).rank
    q, qd, qdd = random_states(limit, np.random.default_rng(seed + 1))
    for n in range(1, limit + 1):
        if numerical_rank(stacked_regressor(q[:n], qd[:n], qdd[:n], p, model))[0] == full:
            return n
    raise RuntimeError(f"{model}: full rank {full} not reached with {limit} samples")
