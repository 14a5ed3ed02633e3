"""Numeric regressors W and parameter vectors K of §3, with Γ = W K, and the stacking of eq. (29).

W is evaluated by the kernels generated from ``dynamics.model.linear_form`` (the Jacobian of the derived Γ
with respect to K), so ``regressor(...) @ parameter_vector(p, model)`` equals ``idm(...)`` to rounding.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from . import _kernels as k
from ._engine import evaluate
from .arrays import Array
from .linear_models import model_spec, parameter_names
from .numeric import _state, effective
from .params import Params

__all__ = ["parameter_names", "parameter_vector", "regressor", "stack"]


def regressor(
    q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike, p: Params, model: str = "vertical_friction"
) -> Array:
    """W(q, q̇, q̈) of ``model``; shape (..., 2, n) with n = len(parameter_names(model)).

    ``p`` supplies only the known constants l1, g, n1, n2 (the inertial and friction parameters are in
    K, not in W).

    >>> p = Params()
    >>> q, qd, qdd = [0.3, -0.5], [1.0, 2.0], [0.5, -1.0]
    >>> W = regressor(q, qd, qdd, p, "vertical_friction")
    >>> W.shape
    (2, 11)
    >>> from dynamics import idm
    >>> bool(np.allclose(W @ parameter_vector(p, "vertical_friction"), idm(q, qd, qdd, p)))
    True
    """
    model_spec(model)
    return evaluate(getattr(k, f"regressor_{model}"), _state(q=q, qd=qd, qdd=qdd), effective(p))


def parameter_vector(p: Params, model: str = "vertical_friction") -> Array:
    """K of ``model`` for the parameters ``p``, shape (n,), in the order of ``parameter_names(model)``.

    >>> K = parameter_vector(Params(), "horizontal")
    >>> dict(zip(parameter_names("horizontal"), K.round(6).tolist()))
    {'Ja': 0.04225, 'zz2': 0.0062, 'mx2': 0.036, 'Ia2': 1e-06}
    """
    model_spec(model)
    if not isinstance(p, Params):
        raise TypeError(f"p must be a dynamics.Params, got {type(p).__name__}")
    return np.array(getattr(k, f"parameter_vector_{model}")(p), dtype=np.float64)


def stack(per_sample: npt.ArrayLike) -> Array:
    """Stack per-sample rows as eq. (29) does: all Γ1 rows first, then all Γ2 rows.

    ``per_sample`` is (N, 2, n) for regressors (-> (2N, n)) or (N, 2) for torques (-> (2N,)).

    >>> stack(np.array([[1.0, 2.0], [3.0, 4.0]]))
    array([1., 3., 2., 4.])
    """
    a = np.asarray(per_sample, dtype=np.float64)
    if a.ndim not in (2, 3) or a.shape[1] != 2:
        raise ValueError(f"expected shape (N, 2) or (N, 2, n), got {a.shape}")
    return np.concatenate([a[:, 0], a[:, 1]], axis=0)
