"""Is a set of parameters a robot that can exist: the physical-consistency test of base parameters.

For this arm the kinetic energy ½ q̇ᵀ H(q) q̇ is positive for every q and q̇ exactly when (the note's eq.
(17) with c = cos q2 ranging over [-1, 1]):

    H(q) = Ja e1 e1ᵀ + zz2 v vᵀ + c l1 mx2 (e1 vᵀ + v e1ᵀ) + n2² Ia2 e2 e2ᵀ,   v = e1 + e2,

so H(q) ⪰ 0 for all q if [[Ja, l1·mx2], [l1·mx2, zz2]] ⪰ 0 and Ia2 >= 0 (Sousa & Cortesão,
"Physical feasibility of robot base inertial parameter identification", IJRR 33(6), 2014, treat the
general case with LMIs). Friction dissipates: Fs_i >= 0 and Fv_i >= 0. The offsets o_i have no sign.
A set of standard parameters (m_j, mx_j and zz_j of one link, the latter about the joint axis) says
more: m_j > 0 and, by the parallel-axis theorem, zz_j - mx_j²/m_j >= 0, the inertia about the centre of
mass -- which a positive definite H(q) alone does not show (DFKI's identified set fails only that test).

It sits beside the base parameters it judges (``base_params``), below what uses it: the identification
lab judges its estimates with it, the control lab refuses a controller's model that fails it
(``control.arms.LinearArm.problems``). The constrained fit that meets it is identification's
(``identification.consistency.constrained_fit``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .arrays import Array
from .text import Text

_ROUNDING = 1e-9


@dataclass(frozen=True)
class Consistency:
    """Whether an estimate is physically possible, and every reason it is not, in words."""

    physical: bool
    problems: tuple[str, ...]
    min_eigenvalue: float | None  # of [[Ja, l1 mx2], [l1 mx2, zz2]], kg·m² (None if not in the model)


def _value(names: tuple[str, ...], K: Array, name: str) -> float | None:
    return float(K[names.index(name)]) if name in names else None


def check_consistency(names: tuple[str, ...], K: Array, l1: float) -> Consistency:
    """The physical-consistency test of an estimate K of the parameters ``names``.

    >>> from dynamics import Params, parameter_names, parameter_vector
    >>> names = parameter_names("vertical_friction")
    >>> check_consistency(names, parameter_vector(Params()), 0.25).physical
    True
    >>> K = parameter_vector(Params()).copy(); K[names.index("Ia2")] = -1e-7
    >>> check_consistency(names, K, 0.25).problems
    ('Ia2 = -1e-07 kg·m² < 0: a rotor inertia cannot be negative',)
    """
    problems = []
    Ja, zz2, mx2 = (_value(names, K, n) for n in ("Ja", "zz2", "mx2"))
    min_eig = None
    if Ja is not None and zz2 is not None and mx2 is not None:
        M = np.array([[Ja, l1 * mx2], [l1 * mx2, zz2]])
        min_eig = float(np.linalg.eigvalsh(M)[0])
        if min_eig < -_ROUNDING * np.abs(M).max():  # a fit on the boundary is physical, to rounding
            problems.append(
                Text(
                    "H(q) is not positive definite for every q: [[Ja, l1·mx2], [l1·mx2, zz2]] has the "
                    "eigenvalue {eig:.3g} kg·m² < 0 (Ja·zz2 = {product:.3g}, (l1·mx2)² = {square:.3g}): "
                    "some motion would have a negative kinetic energy",
                    eig=min_eig, product=Ja * zz2, square=(l1 * mx2) ** 2,
                )
            )  # fmt: skip
    problems += _link_problems(names, K)
    for name in ("Ia1", "Ia2"):
        Ia = _value(names, K, name)
        if Ia is not None and Ia < 0:
            problems.append(
                Text(
                    "{name} = {value:.3g} kg·m² < 0: a rotor inertia cannot be negative", name=name, value=Ia
                )
            )
    for name in ("Fs1", "Fv1", "Fs2", "Fv2"):
        value = _value(names, K, name)
        if value is not None and value < 0:
            problems.append(
                Text(
                    "{name} = {value:.3g} < 0: Coulomb friction cannot push the joint (it dissipates)",
                    name=name,
                    value=value,
                )
                if name.startswith("Fs")
                else Text(
                    "{name} = {value:.3g} < 0: viscous friction cannot push the joint (it dissipates)",
                    name=name,
                    value=value,
                )
            )
    return Consistency(not problems, tuple(problems), min_eig)


def _link_problems(names: tuple[str, ...], K: Array) -> list[str]:
    """Mass and parallel-axis tests of each link whose m_j, mx_j and zz_j are all in the set."""
    out = []
    for j in (1, 2):
        m, mx, zz = (_value(names, K, f"{n}{j}") for n in ("m", "mx", "zz"))
        if m is None or mx is None or zz is None:
            continue
        if m <= 0:
            out.append(Text("m{j} = {m:.3g} kg: a mass must be positive", j=j, m=m))
            continue
        zz_G = zz - mx**2 / m
        if zz_G < -_ROUNDING * zz:
            out.append(
                Text(
                    "zz{j} - mx{j}²/m{j} = {zz:.3g} - {shift:.3g} = {zz_G:.3g} kg·m² < 0: link {j}'s inertia "
                    "about its centre of mass G{j} would be negative (zz{j} is about the joint axis)",
                    j=j, zz=zz, shift=mx**2 / m, zz_G=zz_G,
                )
            )  # fmt: skip
    return out
