"""The numeric 2R model: Γ, its four parts, H, C, the direct model and the energies, for any leading shape.

Every function takes ``q``, ``qd``, ``qdd`` of shape (..., 2) (broadcast together; one state or a
million) and returns arrays of the same leading shape, in SI units. The numbers come from the kernels
generated from the symbolic derivation (``dynamics.model.codegen``): there is no second copy of the physics.

``gravity=False`` is the arm in a horizontal plane (g = 0); ``friction=False`` drops eq. (24)'s
friction, leaving eq. (23).
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from . import _kernels as k
from ._engine import evaluate
from .arrays import Array, joint_array
from .glossary import PARTS
from .params import FRICTION_NAMES, Params

_NO_FRICTION = dict.fromkeys(FRICTION_NAMES, 0.0)


def effective(p: Params, gravity: bool = True, friction: bool = True) -> Params:
    """``p`` with g = 0 when ``gravity`` is off and zero friction when ``friction`` is off."""
    if not isinstance(p, Params):
        raise TypeError(f"p must be a dynamics.Params, got {type(p).__name__}")
    return _effective(p, bool(gravity), bool(friction))


@lru_cache(maxsize=64)
def _effective(p: Params, gravity: bool, friction: bool) -> Params:
    changes = {} if gravity else {"g": 0.0}
    if not friction:
        changes |= _NO_FRICTION
    return replace(p, **changes) if changes else p


def _state(**named: npt.ArrayLike) -> dict[str, Array]:
    arrays = {name: joint_array(x, name) for name, x in named.items()}
    try:
        np.broadcast_shapes(*(a.shape for a in arrays.values()))
    except ValueError:
        shapes = ", ".join(f"{n} {a.shape}" for n, a in arrays.items())
        raise ValueError(f"shapes do not broadcast together: {shapes}") from None
    return arrays


def idm(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    qdd: npt.ArrayLike,
    p: Params,
    gravity: bool = True,
    friction: bool = True,
) -> Array:
    """Joint torques Γ = f(q, q̇, q̈) of the inverse dynamic model, eq. (24); shape (..., 2), N·m.

    >>> p = Params()
    >>> idm([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], p, friction=False)  # arm held out horizontally
    array([1.97181, 0.35316])
    >>> bool(np.isclose(idm([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], p, friction=False)[1], p.g * p.mx2))
    True
    """
    x = _state(q=q, qd=qd, qdd=qdd)
    return evaluate(k.idm, x, effective(p, gravity, friction))


def breakdown(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    qdd: npt.ArrayLike,
    p: Params,
    gravity: bool = True,
    friction: bool = True,
) -> dict[str, Array]:
    """Γ split into its physical parts, each of shape (..., 2), N·m; they sum to ``idm``.

    'inertial' = H(q) q̈, 'coriolis' = C(q, q̇) q̇ (Coriolis and centrifugal), 'gravity' = ∂U/∂q,
    'friction' = Fs sgn(q̇) + o + Fv q̇.

    >>> parts = breakdown([0.3, -0.5], [1.0, 2.0], [0.5, -1.0], Params())
    >>> total = sum(parts.values())
    >>> bool(np.allclose(total, idm([0.3, -0.5], [1.0, 2.0], [0.5, -1.0], Params())))
    True
    """
    x = _state(q=q, qd=qd, qdd=qdd)
    out = evaluate(k.breakdown, x, effective(p, gravity, friction))
    return {name: out[..., i, :] for i, name in enumerate(PARTS)}


def inertia_matrix(q: npt.ArrayLike, p: Params) -> Array:
    """Inertia matrix H(q) of eq. (17), symmetric positive definite; shape (..., 2, 2), kg·m².

    >>> H = inertia_matrix([0.0, 0.0], Params())
    >>> bool(H[0, 1] == H[1, 0])
    True
    """
    return evaluate(k.inertia_matrix, _state(q=q), effective(p))


def coriolis_matrix(q: npt.ArrayLike, qd: npt.ArrayLike, p: Params) -> Array:
    """C(q, q̇) from the Christoffel symbols of H, so that C q̇ is the Coriolis/centrifugal torque and
    Ḣ - 2C is skew-symmetric; shape (..., 2, 2), N·m·s/rad."""
    x = _state(q=q, qd=qd)
    return evaluate(k.coriolis_matrix, x, effective(p))


def ddm(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    Gamma: npt.ArrayLike,
    p: Params,
    gravity: bool = True,
    friction: bool = True,
) -> Array:
    """Joint accelerations q̈ = g(q, q̇, Γ) of the direct dynamic model, eq. (2); shape (..., 2), rad/s².

    >>> p, q, qd = Params(), [0.3, -0.5], [1.0, 2.0]
    >>> qdd = ddm(q, qd, idm(q, qd, [0.5, -1.0], p), p)
    >>> bool(np.allclose(qdd, [0.5, -1.0]))
    True
    """
    x = _state(q=q, qd=qd, Gamma=Gamma)
    return evaluate(k.ddm, x, effective(p, gravity, friction))


def kinetic_energy(q: npt.ArrayLike, qd: npt.ArrayLike, p: Params) -> Array:
    """E = ½ q̇ᵀ H(q) q̇, eq. (16), rotors included; shape (...), J."""
    x = _state(q=q, qd=qd)
    return evaluate(k.energies, x, effective(p))[..., 0]


def potential_energy(q: npt.ArrayLike, p: Params, gravity: bool = True) -> Array:
    """U of eq. (6), zero with the arm extended horizontally; shape (...), J."""
    x = _state(q=q, qd=np.zeros(2))
    return evaluate(k.energies, x, effective(p, gravity))[..., 1]
