"""The simulated arm and the model the controller believes: a ``Params``, or base parameters K̂.

Control needs only Γ = W(q, q̇, q̈) K (§3 of the note): H(q), C(q, q̇) q̇, G(q) and F(q̇) all follow from
W and K -- H's column j is W(q, q̇, e_j) K - W(q, q̇, 0) K, the torque of a unit acceleration of joint j
(``LinearArm.inertia_matrix``). So an arm known only by its base parameters (the identification lab's
estimate, Ja and MXa included) is as good as one known by all its standard parameters, and the standard
parameters that cannot be identified never matter.

A ``LinearArm`` holds named parameters (any of the standard names, Ja and MXa) and the known constants
l1, g, n1, n2. Each name has a slot in the standard vector of eq. (37): Ja in zz1's (Ja = zz1 + n1² Ia1
+ l1² m2 with Ia1 = m2 = 0), MXa in mx1's; names it lacks are zero. Because the derived Γ depends on the
standard parameters only through the base combinations (``dynamics.model.linear_form`` proves it column by
column), the generated kernels evaluated on that standard vector give the arm's exact torques,
accelerations and energies: this is how the compiled loop integrates an arm given by K̂.
"""

from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..model import _kernels as k
from ..model._engine import evaluate
from ..model.arrays import Array
from ..model.consistency import check_consistency
from ..model.four_solids import FourSolidArm, note_parameter_vector
from ..model.glossary import PARTS
from ..model.linear_models import FRICTION_NAMES, parameter_names
from ..model.numeric import _state, effective
from ..model.params import STANDARD_NAMES, Params
from ..model.regressor import parameter_vector, regressor

# The parameters as the generated kernels read them (``p.zz1``...): a namedtuple of floats with the
# fields of ``Params``, and rotor 2's mr2 and r1 for the four solids of the appendix (zero otherwise).
# Unlike ``Params`` it is not validated: it may stand for an arm given by K̂.
ParamTuple = namedtuple("ParamTuple", (*Params.__dataclass_fields__, "mr2", "r1"))

SLOT: dict[str, str] = {"Ja": "zz1", "MXa": "mx1"}  # where a regrouped parameter sits in eq. (37)'s vector
KNOWN_NAMES: tuple[str, ...] = ("Ja", "MXa", *STANDARD_NAMES)
_CONSTANTS = ("l1", "l2", "g", "n1", "n2")
_FRICTION_SLOTS = np.array([STANDARD_NAMES.index(n) for n in FRICTION_NAMES])


@dataclass(frozen=True, eq=False)
class LinearArm:
    """An arm known through Γ = W K: parameter ``names`` (e.g. ``parameter_names("vertical_friction")``),
    their values ``K`` (SI units) and the known constants l1, g, n1, n2 (read from ``constants``).

    >>> from dynamics import Params, inertia_matrix
    >>> arm = LinearArm.from_params(Params())
    >>> arm.names[:4], round(arm.value("Ja"), 5)
    (('Ja', 'zz2', 'mx2', 'MXa'), 0.04225)
    >>> bool(np.allclose(arm.inertia_matrix([0.0, 0.5]), inertia_matrix([0.0, 0.5], Params())))
    True
    """

    names: tuple[str, ...]
    K: Array
    constants: Params = field(default_factory=Params)
    label: str = ""

    def __post_init__(self) -> None:
        names = tuple(self.names)
        unknown = [n for n in names if n not in KNOWN_NAMES]
        if unknown:
            raise ValueError(f"unknown parameter(s) {unknown}; a linear arm knows {', '.join(KNOWN_NAMES)}")
        slots = [SLOT.get(n, n) for n in names]
        clash = sorted({n for n in names if slots.count(SLOT.get(n, n)) > 1})
        if clash:
            raise ValueError(f"{', '.join(clash)} cannot be given together: they stand for the same slot")
        K = np.array(self.K, dtype=np.float64).reshape(-1)
        if K.shape != (len(names),):
            raise ValueError(f"K must hold one value per name ({len(names)}), got shape {K.shape}")
        if not np.isfinite(K).all():
            raise ValueError(f"K must be finite, got {K.tolist()}")
        if not isinstance(self.constants, Params):
            raise TypeError(f"constants must be a dynamics.Params, got {type(self.constants).__name__}")
        K.flags.writeable = False
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "K", K)

    @classmethod
    def from_params(cls, p: Params, model: str = "vertical_friction", label: str = "") -> LinearArm:
        """The parameters of ``model`` that ``p`` has: the arm ``p`` itself, written with base parameters."""
        return cls(parameter_names(model), parameter_vector(p, model), p, label)

    def value(self, name: str) -> float:
        """The value of one parameter (0 for a name not given)."""
        return float(self.K[self.names.index(name)]) if name in self.names else 0.0

    def with_values(self, values: dict[str, float], label: str | None = None) -> LinearArm:
        """A copy with some parameters changed (names of ``self.names``)."""
        unknown = sorted(set(values) - set(self.names))
        if unknown:
            raise ValueError(f"{unknown} not among this arm's parameters {self.names}")
        K = np.array([values.get(n, v) for n, v in zip(self.names, self.K, strict=True)])
        return LinearArm(self.names, K, self.constants, self.label if label is None else label)

    def standard_vector(self) -> Array:
        """The standard vector of eq. (37) that stands for this arm (Ja in zz1's slot, MXa in mx1's)."""
        out = np.zeros(len(STANDARD_NAMES))
        for name, value in zip(self.names, self.K, strict=True):
            out[STANDARD_NAMES.index(SLOT.get(name, name))] = value
        return out

    def base_vector(self) -> Array:
        """The base parameters of 'vertical_friction' (Ja, zz2, mx2, MXa, Ia2, friction) of this arm."""
        return np.array(k.parameter_vector_vertical_friction(param_tuple(self)))

    def problems(self) -> tuple[str, ...]:
        """Why this arm cannot exist (H(q) not positive definite for some q, negative friction...)."""
        names = parameter_names("vertical_friction")
        return check_consistency(names, self.base_vector(), self.constants.l1).problems

    def inertia_matrix(self, q: npt.ArrayLike) -> Array:
        """H(q) from W alone: column j is W(q, 0, e_j) K - W(q, 0, 0) K; shape (..., 2, 2), kg·m²."""
        q = np.asarray(q, dtype=np.float64)
        K, zero = self.standard_vector(), np.zeros_like(q)
        K[_FRICTION_SLOTS] = 0.0
        rest = regressor(q, zero, zero, self.constants, "standard") @ K
        columns = []
        for j in (0, 1):
            unit = np.zeros_like(q)
            unit[..., j] = 1.0
            columns.append(regressor(q, zero, unit, self.constants, "standard") @ K - rest)
        return np.stack(columns, axis=-1)


ArmLike = Params | LinearArm | FourSolidArm


def four_solids(arm: ArmLike) -> bool:
    """Whether ``arm`` moves by the appendix's four-solid model (``dynamics.model.four_solids``), not"
    " the note's."""
    return isinstance(arm, FourSolidArm)


def note_form(arm: ArmLike, model: str = "vertical_friction", label: str = "") -> LinearArm:
    """``arm`` written with the note's parameters of ``model``: its own, or for the appendix's four
    solids the reinterpreted (primed) ones, with which the note's IDM gives exactly its torques."""
    if isinstance(arm, FourSolidArm):
        K = note_parameter_vector(arm.params, arm.rotor, model)
        return LinearArm(parameter_names(model), K, arm.params, label)
    if isinstance(arm, LinearArm):
        return arm
    return LinearArm.from_params(arm, model, label)


def param_tuple(arm: ArmLike, gravity: bool = True, friction: bool = True) -> ParamTuple:
    """What the generated kernels read for ``arm``: its fields, or its standard vector and constants."""
    if isinstance(arm, Params):
        return ParamTuple(**effective(arm, gravity, friction).as_dict(), mr2=0.0, r1=0.0)
    if isinstance(arm, FourSolidArm):
        rotor = arm.rotor
        return ParamTuple(**effective(arm.params, gravity, friction).as_dict(), mr2=rotor.mr2, r1=rotor.r1)
    if not isinstance(arm, LinearArm):
        raise TypeError(
            f"an arm is a dynamics.Params, a LinearArm or a FourSolidArm, got {type(arm).__name__}"
        )
    values = dict(zip(STANDARD_NAMES, arm.standard_vector().tolist(), strict=True))
    c = arm.constants
    values |= {name: getattr(c, name) for name in _CONSTANTS}
    if not gravity:
        values["g"] = 0.0
    if not friction:
        values |= dict.fromkeys(FRICTION_NAMES, 0.0)
    return ParamTuple(**values, mr2=0.0, r1=0.0)


def standard_vector(arm: ArmLike, gravity: bool = True, friction: bool = True) -> Array:
    """K of the standard model for ``arm`` (friction zero when ``friction`` is off)."""
    t = param_tuple(arm, gravity, friction)
    return np.array([getattr(t, n) for n in STANDARD_NAMES])


def split_friction(K: Array) -> tuple[Array, Array]:
    """A standard vector as (rigid part, friction part): inertial and gravity parameters; Fs, o, Fv."""
    rigid, fric = K.copy(), np.zeros_like(K)
    fric[_FRICTION_SLOTS] = K[_FRICTION_SLOTS]
    rigid[_FRICTION_SLOTS] = 0.0
    return rigid, fric


def arm_ddm(arm: ParamTuple, q: Array, qd: Array, Gamma: Array, four: bool = False) -> Array:
    """q̈ of the direct model, eq. (2), for the kernel parameters ``arm`` (of the four solids of the
    appendix when ``four``); shape (..., 2)."""
    return evaluate(k.four_solids_ddm if four else k.ddm, _state(q=q, qd=qd, Gamma=Gamma), arm)


def arm_idm(arm: ParamTuple, q: Array, qd: Array, qdd: Array) -> Array:
    """Γ of the IDM, eq. (24), for the kernel parameters ``arm``; shape (..., 2)."""
    return evaluate(k.idm, _state(q=q, qd=qd, qdd=qdd), arm)


def arm_breakdown(arm: ParamTuple, q: Array, qd: Array, qdd: Array) -> dict[str, Array]:
    """Γ's four parts (inertial, coriolis, gravity, friction) for the kernel parameters ``arm``."""
    out = evaluate(k.breakdown, _state(q=q, qd=qd, qdd=qdd), arm)
    return {name: out[..., i, :] for i, name in enumerate(PARTS)}


def torque(arm: ParamTuple, q: Array, qd: Array, qdd: Array, K: Array) -> Array:
    """Γ = W(q, q̇, q̈) K with the standard W (constants from ``arm``) and a standard vector K."""
    return evaluate(k.regressor_standard, _state(q=q, qd=qd, qdd=qdd), arm) @ K
