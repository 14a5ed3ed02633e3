"""The arm of the appendix (§4): four solids, rotor 2 a solid of its own on link 1.

The note's model (``dynamics.model.numeric``) lets rotor 2 turn at n2 θ̇2 and counts its mass in link 1. Here
rotor 2 is a solid of mass mr2 whose centre sits on link 1 at r1 from O1 (r1 = l1: the rotor is in motor
2, at O2); it turns at θ̇1 + n2 θ̇2, and weighs. ``Params`` then hold the links without it (zz1, mx1, m1
of link 1 with motor 2's stator only). Its IDM and DDM are generated from its own Lagrangian
(``dynamics.model.derivation.appendix``), not from the note's.

What makes it worth a model: the note's IDM (24) gives exactly these torques with four reinterpreted
parameters, zz1', mx1', zz2', Ia2' (``primed``), so an identification with the note's regressor on data
of this arm finds the primed ones.

Rotor 2's defaults: a small brushed DC motor's rotor with its first gear stage, about 20 g (with the
1e-6 kg·m² of ``Params.Ia2``, a radius of gyration of 7 mm), at O2.

>>> import numpy as np
>>> from dynamics import Params, idm
>>> p = Params()
>>> q, qd, qdd = np.array([0.0, 0.0]), np.zeros(2), np.zeros(2)
>>> extra = four_solids_idm(q, qd, qdd, p) - idm(q, qd, qdd, p)  # the arm held out horizontally
>>> bool(np.allclose(extra, [p.g * Rotor2().mr2 * Rotor2().r1, 0.0], atol=1e-12))  # rotor 2's weight
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
import numpy.typing as npt

from . import _kernels as k
from ._engine import evaluate
from .arrays import Array
from .numeric import _state, effective
from .params import Params

__all__ = ["FourSolidArm", "Rotor2", "four_solids_ddm", "four_solids_idm", "note_parameter_vector", "primed"]


@dataclass(frozen=True)
class Rotor2:
    """Rotor 2 as a solid of its own (SI units): its mass and the distance of its axis from O1.

    >>> Rotor2(mr2=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: invalid rotor 2: mr2 = -1.0 kg: a mass cannot be negative
    """

    mr2: float = 0.02  # kg
    r1: float = 0.25  # m, r1 = l1 by default: the rotor sits in motor 2, at O2

    def __post_init__(self) -> None:
        found = []
        for f in fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, int | float) or isinstance(value, bool) or not math.isfinite(value):
                found.append(f"{f.name} must be a finite number, got {value!r}")
        if not found:
            if self.mr2 < 0:
                found.append(f"mr2 = {self.mr2} kg: a mass cannot be negative")
            if self.r1 < 0:
                found.append(f"r1 = {self.r1} m: a distance cannot be negative")
        if found:
            raise ValueError("invalid rotor 2: " + "; ".join(found))


@dataclass(frozen=True)
class FourSolidArm:
    """What the generated four-solid kernels read as ``p``: the links' parameters and rotor 2's."""

    params: Params
    rotor: Rotor2

    def __getattr__(self, name: str) -> float:
        rotor = object.__getattribute__(self, "rotor")
        if name in ("mr2", "r1"):
            return getattr(rotor, name)
        return getattr(object.__getattribute__(self, "params"), name)


def _arm(p: Params, rotor: Rotor2, gravity: bool = True, friction: bool = True) -> FourSolidArm:
    if not isinstance(rotor, Rotor2):
        raise TypeError(f"rotor must be a dynamics.model.four_solids.Rotor2, got {type(rotor).__name__}")
    return FourSolidArm(effective(p, gravity, friction), rotor)


def four_solids_idm(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    qdd: npt.ArrayLike,
    p: Params,
    rotor: Rotor2 | None = None,
    gravity: bool = True,
    friction: bool = True,
) -> Array:
    """Joint torques of the four-solid arm, with the friction of eq. (24); shape (..., 2), N·m."""
    x = _state(q=q, qd=qd, qdd=qdd)
    return evaluate(k.four_solids_idm, x, _arm(p, rotor or Rotor2(), gravity, friction))


def four_solids_ddm(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    Gamma: npt.ArrayLike,
    p: Params,
    rotor: Rotor2 | None = None,
    gravity: bool = True,
    friction: bool = True,
) -> Array:
    """Joint accelerations of the four-solid arm for joint torques Γ; shape (..., 2), rad/s².

    >>> p, q, qd = Params(), [0.3, -0.5], [1.0, 2.0]
    >>> qdd = four_solids_ddm(q, qd, four_solids_idm(q, qd, [0.5, -1.0], p), p)
    >>> bool(np.allclose(qdd, [0.5, -1.0]))
    True
    """
    x = _state(q=q, qd=qd, Gamma=Gamma)
    return evaluate(k.four_solids_ddm, x, _arm(p, rotor or Rotor2(), gravity, friction))


def primed(p: Params, rotor: Rotor2 | None = None) -> dict[str, float]:
    """The values the note's model needs in place of zz1, mx1, zz2, Ia2 to give this arm's torques:
    zz1', mx1', zz2', Ia2' (eq. (45), and mx1' for the rotor's weight), by the standard name each
    replaces. (Not a ``Params``: zz1' holds (1 - n2) Ia2, no inertia of a body.)

    >>> {k: float(f"{v:.4g}") for k, v in primed(Params()).items()}
    {'zz1': 0.0242, 'mx1': 0.105, 'zz2': 0.00625, 'Ia2': 9.8e-07}
    """
    values = k.four_solids_primed(_arm(p, rotor or Rotor2()))
    return dict(zip(("zz1", "mx1", "zz2", "Ia2"), (float(v) for v in values), strict=True))


@dataclass(frozen=True)
class _Values:
    """Parameters by attribute, without the validation of Params (for the generated K)."""

    values: dict[str, float]

    def __getattr__(self, name: str) -> float:
        return object.__getattribute__(self, "values")[name]


def note_parameter_vector(p: Params, rotor: Rotor2 | None, model: str) -> Array:
    """K of the note's ``model`` (``dynamics.parameter_names(model)``) that gives this four-solid arm's
    torques: the note's K with the primed parameters.

    >>> K = note_parameter_vector(Params(), None, "vertical_friction")
    >>> round(float(K[3] - Params().mx1 - Params().l1 * Params().m2), 6)  # MXa' - MXa = mr2 r1
    0.005
    """
    kernel = getattr(k, f"parameter_vector_{model}", None)
    if kernel is None:
        raise ValueError(f"unknown model {model!r}")
    return np.array(kernel(_Values({**p.as_dict(), **primed(p, rotor)})), dtype=np.float64)
