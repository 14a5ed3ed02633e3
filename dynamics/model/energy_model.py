"""The energy model in numbers: h(q, q̇) with E + U = h K, and π(q̇) with the friction power q̇ᵀF = π K.

Evaluated by kernels generated from ``dynamics.model.energy_form`` (the gradient of the derived E + U with
respect to K), so ``energy_regressor(q, qd, p, model) @ parameter_vector(p, model)`` is E + U to rounding.
Used by the identification lab's energy estimator (``dynamics.identification.energy``), which needs q
and q̇ but no q̈.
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


def energy_regressor(
    q: npt.ArrayLike, qd: npt.ArrayLike, p: Params, model: str = "vertical_friction"
) -> Array:
    """h(q, q̇) of ``model``; shape (..., n), zero in the friction columns. ``p`` supplies l1, g, n1, n2.

    >>> from dynamics import kinetic_energy, parameter_vector, potential_energy
    >>> q, qd = [0.3, -0.5], [1.0, 2.0]
    >>> h = energy_regressor(q, qd, Params(), "vertical_friction")
    >>> E_U = kinetic_energy(q, qd, Params()) + potential_energy(q, Params())
    >>> bool(np.isclose(h @ parameter_vector(Params(), "vertical_friction"), E_U))
    True
    """
    model_spec(model)
    return evaluate(getattr(k, f"energy_regressor_{model}"), _state(q=q, qd=qd), effective(p))


def friction_power_regressor(qd: npt.ArrayLike, p: Params, model: str = "vertical_friction") -> Array:
    """π(q̇) of ``model``, with q̇ᵀF = π K (|θ̇j|, θ̇j, θ̇j² under Fs_j, o_j, Fv_j); shape (..., n)."""
    names = parameter_names(model)
    x = _state(qd=qd)
    kernel = getattr(k, f"friction_power_{model}", None)
    if kernel is None:  # a model without friction: no power lost
        return np.zeros((*x["qd"].shape[:-1], len(names)))
    return evaluate(kernel, x, effective(p))
