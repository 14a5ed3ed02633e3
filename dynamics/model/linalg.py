"""The R of a QR decomposition for tall matrices: stacked regressors of 10^2-10^4 rows and ~11 columns.

Why in blocks (TSQR: the R of each block of rows, then the R of those R's stacked): the result is the
same R (up to the signs of its rows), but each LAPACK call stays small. On a machine whose cores are
busy, OpenBLAS's threads made one large tall QR tens of times slower than on one thread, while up to a
few hundred rows it stays on one thread: hence blocks of 256 rows.

Everything the pipeline needs follows from R: the singular values and right singular vectors of W are
those of R, and with the right-hand side appended as a last column, [W | Y] = Q [[R, z], [0, ρ]] gives
the least-squares solution R K = z and the residual norm |ρ|.
"""

from __future__ import annotations

from typing import cast

import numpy as np

from .arrays import Array

BLOCK = 256


def _r(A: Array) -> Array:
    """R of A = QR (mode 'r' returns R alone; numpy's type hints say (Q, R))."""
    return cast(Array, np.linalg.qr(A, mode="r"))


def tall_r(A: Array, block: int = BLOCK) -> Array:
    """R (n x n, upper triangular) of A = QR for A of shape (m, n), computed block by block.

    >>> A = np.random.default_rng(0).standard_normal((5000, 4))
    >>> bool(np.allclose(np.abs(tall_r(A)), np.abs(np.linalg.qr(A, mode="r"))))
    True
    """
    m = A.shape[0]
    if m <= block:
        return _r(A)
    Rs = [_r(A[i : i + block]) for i in range(0, m, block)]
    return tall_r(np.vstack(Rs), block)


def svd_of_tall(A: Array) -> tuple[Array, Array]:
    """Singular values and right singular vectors (rows of Vt) of a tall A, from the SVD of its R."""
    _, s, Vt = np.linalg.svd(tall_r(A))
    return s, Vt
