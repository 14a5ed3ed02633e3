"""The properties of the model a student checks, in numbers: Ḣ - 2C skew-symmetric, a C for which it
is not, the power of C q̇ (½ q̇ᵀḢ q̇, not zero), and the power balance q̇ᵀΓ = dE/dt + dU/dt + q̇ᵀF.

The matrices come from kernels generated from ``dynamics.model.properties_form`` (Ḣ differentiated from H,
the second C read off the Lagrange equation term by term); ``coriolis_matrix`` is the breakdown's own C.
All functions take (..., 2) joint arrays and return arrays of the same leading shape, in SI units.
"""

from __future__ import annotations

import numpy.typing as npt

from . import _kernels as k
from ._engine import evaluate
from .arrays import Array
from .numeric import _state, coriolis_matrix, effective, idm
from .params import Params

CHOICES = ("christoffel", "alternative")


def inertia_rate(q: npt.ArrayLike, qd: npt.ArrayLike, p: Params) -> Array:
    """Ḣ(q, q̇) = Σ_k ∂H/∂θk θ̇k; shape (..., 2, 2), kg·m²/s."""
    return evaluate(k.inertia_rate, _state(q=q, qd=qd), effective(p))


def coriolis_matrix_alt(q: npt.ArrayLike, qd: npt.ArrayLike, p: Params) -> Array:
    """A second C(q, q̇), C'_ij = Ḣ_ij - ½ Σ_k ∂H_kj/∂θi θ̇k: the same C q̇ as the breakdown's, but
    Ḣ - 2C' is not skew-symmetric; shape (..., 2, 2), N·m·s/rad."""
    return evaluate(k.coriolis_matrix_alt, _state(q=q, qd=qd), effective(p))


def skew_test(q: npt.ArrayLike, qd: npt.ArrayLike, p: Params, choice: str = "christoffel") -> Array:
    """Ḣ - 2C for the breakdown's C ('christoffel': skew-symmetric) or the second one ('alternative').

    >>> N = skew_test([0.3, 1.0], [1.0, -2.0], Params())
    >>> bool(abs(N[0, 0]) + abs(N[1, 1]) == 0 and N[0, 1] == -N[1, 0])
    True
    """
    if choice not in CHOICES:
        raise ValueError(f"choice must be one of {', '.join(CHOICES)}, got {choice!r}")
    C = coriolis_matrix(q, qd, p) if choice == "christoffel" else coriolis_matrix_alt(q, qd, p)
    return inertia_rate(q, qd, p) - 2 * C


def coriolis_powers(q: npt.ArrayLike, qd: npt.ArrayLike, p: Params) -> dict[str, Array]:
    """The powers of ``dynamics.model.properties_form``'s steps P_C, P_Hdot and P_C_rest at the state(s),
    each of shape (...), W.

    'coriolis' = q̇ᵀC q̇, what the motors give the Coriolis and centrifugal torques (not zero);
    'half_Hdot' = ½ q̇ᵀḢ q̇, the part of dE/dt due to H(θ2) changing, equal to it (Ḣ - 2C is skew);
    'rest' = q̇ᵀ(C - ½Ḣ)q̇, the power of the part that does no work: zero to rounding. Each is computed
    from the matrices C and Ḣ, so 'rest' shows the rounding and not a symbolic zero.

    >>> w = coriolis_powers([0.3, 1.0], [1.0, -2.0], Params())
    >>> bool(abs(w["coriolis"]) > 0.01 and abs(w["rest"]) < 1e-15)
    True
    """
    qd_ = _state(q=q, qd=qd)["qd"]
    C, Hdot = coriolis_matrix(q, qd, p), inertia_rate(q, qd, p)

    def power(M: Array) -> Array:
        return (qd_ * (M @ qd_[..., None])[..., 0]).sum(axis=-1)

    return {"coriolis": power(C), "half_Hdot": 0.5 * power(Hdot), "rest": power(C - 0.5 * Hdot)}


def power_balance(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    qdd: npt.ArrayLike,
    p: Params,
    gravity: bool = True,
    friction: bool = True,
) -> dict[str, Array]:
    """The terms of q̇ᵀΓ = dE/dt + dU/dt + q̇ᵀF at the state(s), each of shape (...), W.

    'motors' = q̇ᵀΓ with Γ from ``idm``; 'kinetic' = dE/dt and 'potential' = dU/dt, differentiated from
    the energies; 'friction' = q̇ᵀF; 'residual' = motors - (kinetic + potential + friction), zero to
    rounding.

    >>> b = power_balance([0.3, -0.5], [1.0, 2.0], [0.5, -1.0], Params())
    >>> bool(abs(b["residual"]) < 1e-12)
    True
    """
    x = _state(q=q, qd=qd, qdd=qdd)
    pe = effective(p, gravity, friction)
    terms = evaluate(k.power_terms, x, pe)
    Gamma = idm(q, qd, qdd, p, gravity, friction)
    out = {
        "motors": (x["qd"] * Gamma).sum(axis=-1),
        "kinetic": terms[..., 0],
        "potential": terms[..., 1],
        "friction": terms[..., 2],
    }
    out["residual"] = out["motors"] - out["kinetic"] - out["potential"] - out["friction"]
    return out
