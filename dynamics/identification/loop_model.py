"""The closed loop of the lab with an estimate as the arm: what the closed-loop estimators simulate.

IDIM-IV and DIDIM (``instrumental``, ``didim``) both need, many times, the motion and torques that the
lab's experiment would have produced if the arm were the current estimate K̂: the same reference, the
same controller (nominal feedforward plus PD, ``closed_loop.track``), the same sampling grid -- only the
arm changes. This module is that one call, ``SimulatedLoop(...)(K)``, so that the estimators never see
how the loop is simulated: a faster simulator, or one that takes K̂ directly, drops in here.

Today the loop takes a ``Params``, so K̂ (base parameters) is realised as one: any standard parameters
whose base combinations are K̂ give the same motion, because the dynamics depend on the standard
parameters only through them (the note's regrouping). For 'vertical_friction' the choice is
Ia1 = 0, zz2, mx2, Ia2 and the friction as estimated, m2 between mx2²/zz2 and Ja/l1² (their geometric
mean), mx1 = MXa - l1 m2, zz1 = Ja - l1² m2 and m1 large enough that link 1's inertia about its centre of
mass is positive. Such an m2 exists exactly when Ja·zz2 > (l1·mx2)², the condition for H(q) to be
positive definite (``consistency``): an estimate that is not a possible robot cannot be simulated, and
the error says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.arrays import Array
from ..model.linear_models import model_spec
from ..model.params import Params
from ..model.text import Text
from .closed_loop import PDGains, track
from .trajectory import FourierTrajectory

_FRICTION = ("Fs1", "o1", "Fv1", "Fs2", "o2", "Fv2")


def _impossible(name: str, value: float) -> Text:
    return Text(
        "the estimate has {name} = {value:.3g} < 0: no arm can be simulated with it", name=name, value=value
    )


def params_from_base(names: tuple[str, ...], K: Array, constants: Params) -> Params:
    """A ``Params`` whose base parameters of the model with ``names`` are ``K`` (known constants from
    ``constants``); ValueError in words when no robot has them.

    >>> from dynamics import parameter_names, parameter_vector
    >>> names = parameter_names("vertical_friction")
    >>> K = parameter_vector(Params(), "vertical_friction")
    >>> bool(np.allclose(parameter_vector(params_from_base(names, K, Params()), "vertical_friction"), K))
    True
    """
    v = dict(zip(names, (float(x) for x in K), strict=True))
    c = constants
    out = {k: getattr(c, k) for k in ("l1", "l2", "g", "n1", "n2")}
    for name in _FRICTION:
        out[name] = v.get(name, 0.0)
    for name in ("Fs1", "Fv1", "Fs2", "Fv2"):
        if out[name] < 0:
            raise ValueError(_impossible(name, out[name]))
    zz2, mx2 = v.get("zz2", c.zz2), v.get("mx2", c.mx2)
    Ia2 = v.get("Ia2", 0.0)
    if Ia2 < 0:
        raise ValueError(_impossible("Ia2", Ia2))
    if "Ja" in v:
        Ja, MXa = v["Ja"], v.get("MXa", 0.0)
        lo = mx2 * mx2 / zz2 if zz2 > 0 else math.inf
        hi = Ja / c.l1**2
        if not (zz2 > 0 and Ja > 0 and lo < hi):
            raise ValueError(
                Text(
                    "the estimate is not a possible robot (Ja·zz2 = {product:.3g} must exceed (l1·mx2)² = "
                    "{square:.3g}): its closed loop cannot be simulated",
                    product=Ja * zz2,
                    square=(c.l1 * mx2) ** 2,
                )
            )
        m2 = math.sqrt(max(lo, 1e-12 * hi) * hi)
        mx1 = MXa - c.l1 * m2
        zz1 = Ja - c.l1**2 * m2
        m1 = max(1.0, 2 * mx1 * mx1 / zz1)
        out.update(zz1=zz1, mx1=mx1, m1=m1, Ia1=0.0, zz2=zz2, mx2=mx2, m2=m2, Ia2=Ia2)
    else:  # the standard model's names are Params' own
        out.update(
            {k: v.get(k, getattr(c, k)) for k in ("zz1", "mx1", "m1", "Ia1", "zz2", "mx2", "m2", "Ia2")}
        )
    return Params(**out)


@dataclass(frozen=True, eq=False)
class SimulatedLoop:
    """The lab's closed-loop experiment as a function of the arm: ``loop(K)`` -> q, q̇, q̈, Γ (N, 2).

    ``reference``, ``t``, ``gains`` and ``nominal`` (what the controller's feedforward believes) are the
    experiment's; ``constants`` supplies l1, g, n1, n2; ``model`` the names of K and the physics.
    """

    reference: FourierTrajectory
    t: Array
    gains: PDGains
    constants: Params
    model: str
    names: tuple[str, ...]
    nominal: Params | None = None

    def arm(self, K: Array) -> Params:
        return params_from_base(self.names, K, self.constants)

    def __call__(self, K: Array) -> tuple[Array, Array, Array, Array]:
        spec = model_spec(self.model)
        p = self.arm(np.asarray(K, dtype=np.float64))
        return track(self.reference, p, self.t, self.gains, self.nominal, spec.gravity, spec.friction)
