"""A second route to the joint torques: the recursive Newton–Euler algorithm, beside Lagrange's.

``rnea(q, qd, qdd, p)`` gives Γ (numpy, any leading shape); ``recursion(...)`` every named quantity of
the algorithm at a state (ω_j, ω̇_j, v̇_Oj, F_j, N_j, f_j, n_j...); ``derive()`` the same steps in
sympy, each with its formula (loaded on first call: importing this package does not import sympy);
``STEPS`` names, frames and units of the steps, for tables.

>>> import numpy as np
>>> from dynamics import Params, idm
>>> q, qd, qdd = np.array([0.3, -0.5]), np.array([1.0, 2.0]), np.array([0.5, -1.0])
>>> bool(np.allclose(rnea(q, qd, qdd, Params()), idm(q, qd, qdd, Params()), rtol=1e-13))
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .recursion import recursion, rnea
from .steps import STEPS, StepInfo

if TYPE_CHECKING:
    from ..derivation import Derivation


def derive() -> Derivation:
    """The recursion in sympy, step by step (see ``dynamics.model.newton_euler.symbolic``; cached)."""
    from .symbolic import derive as _derive

    return _derive()


__all__ = ["STEPS", "StepInfo", "derive", "recursion", "rnea"]
