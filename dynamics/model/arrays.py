"""The array type of the library and the checks every public function applies to its joint inputs.

``Array`` is what the functions of ``dynamics`` take and return: float64 arrays whose last axis is the
joint (shape (..., 2)) or a matrix (..., 2, 2), any leading shape.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


def joint_array(x: npt.ArrayLike, name: str) -> Array:
    """``x`` as a float array of shape (..., 2), or a ValueError that says what is wrong."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of numbers of shape (..., 2): {exc}") from None
    if a.ndim == 0 or a.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2), one value per joint; got shape {a.shape}")
    return a


def check_finite(named: dict[str, Array], lead: tuple[int, ...] = (), offset: int = 0) -> None:
    """Raise a ValueError naming the first input that holds a NaN or an infinity, and where.

    ``named`` holds (n, 2) blocks that start at flat sample ``offset`` of inputs of leading shape ``lead``.
    """
    for name, a in named.items():
        if not np.isfinite(a).all():
            row, col = (int(i) for i in np.argwhere(~np.isfinite(a))[0])
            index = (*np.unravel_index(offset + row, lead), col) if lead else (col,)
            where = ", ".join(str(int(i)) for i in index)
            raise ValueError(f"{name} holds a NaN or an infinity at index ({where}): {a[row, col]}")
