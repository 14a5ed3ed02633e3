"""The robot's parameters: one frozen type, named as in the course note, SI units, validated on creation.

The note's companion report on the robot's parameters ([2] in the note) is not available, so the
defaults are estimated for a small lab arm built from stock parts; the estimate is written out below
so that a teacher can redo it for another arm.

Link 1 -- 6061 aluminium bar 250 x 30 x 10 mm (rho = 2700 kg/m³): 0.2025 kg, centre at 0.125 m; plus
motor 2's stator, gearbox and bracket, 0.30 kg at O2 (x1 = l1 = 0.25 m), which belong to link 1 (§2.3.2).
    m1  = 0.2025 + 0.30                              = 0.50 kg     (rounded)
    mx1 = 0.2025 * 0.125 + 0.30 * 0.25               = 0.100 kg·m
    zz1 = 0.2025 * (0.25² + 0.03²) / 3 + 0.30 * 0.25² + 6e-5 (stator about its own axis)
                                                     = 0.023 kg·m²
Link 2 -- the same bar, 200 mm long: 0.162 kg, centre at 0.10 m; plus a 0.10 kg tool at the tip (0.20 m).
    m2  = 0.262 -> 0.26 kg;  mx2 = 0.162 * 0.10 + 0.10 * 0.20 = 0.036 kg·m
    zz2 = 0.162 * (0.20² + 0.03²) / 3 + 0.10 * 0.20²  = 0.0062 kg·m²
Motors -- small brushed DC motors (rotor inertia about 1 g·cm² = 1e-6 kg·m², the first gear stage
included) behind 50:1 planetary gearheads, so n²·Ia = 2.5e-3 to 3e-3 kg·m²: about an eighth of zz1 and
half of zz2 -- not negligible, as the note insists after eq. (12).
Friction -- seen at the joint, through the gearhead: Coulomb 0.08-0.12 N·m, viscous 0.025-0.04
N·m·s/rad and a small asymmetry o_i, the orders of magnitude of such gearheads' no-load losses.

Validation rejects what no real arm can have (a negative mass, a NaN, zz_j < mx_j²/m_j, which would
mean a negative inertia about the centre of mass) with one message listing every problem.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from .glossary import GLOSSARY

# The one list of each kind of name; everything else (symbols, models, GUI, lessons) is built from these.
# The inertial parameters of the note's vector χ, eq. (3), in its order.
CHI_NAMES: tuple[str, ...] = ("zz1", "mx1", "m1", "Ia1", "zz2", "mx2", "m2", "Ia2")
# The friction parameters of eq. (24): Coulomb, its offset and viscous friction, joint by joint.
FRICTION_NAMES: tuple[str, ...] = ("Fs1", "o1", "Fv1", "Fs2", "o2", "Fv2")
# The standard parameter vector of eq. (37): χ followed by friction.
STANDARD_NAMES: tuple[str, ...] = CHI_NAMES + FRICTION_NAMES
# The known constants: measured or calibrated, never identified (§3.1 of the note).
CONSTANT_NAMES: tuple[str, ...] = ("l1", "l2", "g", "n1", "n2")

# Groups for display (GUI panels, tables), in the note's order within each group.
PARAM_GROUPS: dict[str, tuple[str, ...]] = {
    "geometry": ("l1", "l2", "g"),
    "link 1": CHI_NAMES[:3],
    "link 2": CHI_NAMES[4:7],
    "motors and gears": ("n1", "Ia1", "n2", "Ia2"),
    "friction": FRICTION_NAMES,
}

# Relative slack on zz_j >= mx_j²/m_j, so that a point mass (equality) built in floating point passes.
_INERTIA_SLACK = 1e-12


@dataclass(frozen=True)
class Params:
    """Parameters of the 2R arm, SI units, named as in the course note.

    >>> p = Params()
    >>> p.m2, p.mx2
    (0.26, 0.036)
    >>> Params(m2=1.0).m2
    1.0
    >>> Params(m2=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: invalid parameters: m2 = -1.0 kg: a mass must be positive

    Any real number is taken and stored as a float, numpy's scalars included:

    >>> import numpy as np
    >>> Params(m2=np.float32(0.5), n1=np.int64(30)).n1
    30.0
    """

    l1: float = 0.25
    l2: float = 0.20
    g: float = 9.81
    n1: float = 50.0
    n2: float = 50.0
    zz1: float = 0.023
    mx1: float = 0.100
    m1: float = 0.50
    Ia1: float = 1.2e-6
    zz2: float = 0.0062
    mx2: float = 0.036
    m2: float = 0.26
    Ia2: float = 1.0e-6
    Fs1: float = 0.12
    o1: float = 0.010
    Fv1: float = 0.040
    Fs2: float = 0.080
    o2: float = -0.006
    Fv2: float = 0.025

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if _real(value) and type(value) is not float and _finite(value):
                object.__setattr__(self, f.name, float(value))  # 30, np.float32(0.5) -> plain floats
        found = problems(self)
        if found:
            raise ValueError("invalid parameters: " + "; ".join(found))

    def replace(self, **changes: float) -> Params:
        """A copy with some fields changed (validated): ``p.replace(m2=1.0)``."""
        return replace(self, **changes)

    @property
    def c1(self) -> float:
        """Distance O1G1 along x1, m: mx1 = m1 c1 (§2.2)."""
        return self.mx1 / self.m1

    @property
    def c2(self) -> float:
        """Distance O2G2 along x2, m: mx2 = m2 c2 (§2.2)."""
        return self.mx2 / self.m2

    def as_dict(self) -> dict[str, float]:
        """Every field by name, in declaration order."""
        return asdict(self)

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> Params:
        """Build from a mapping (JSON, a form); unknown names and non-numbers are reported by name."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown parameter(s): {', '.join(unknown)}; known: {', '.join(sorted(known))}")
        converted = {}
        for name, value in values.items():
            try:
                converted[name] = float(value)
            except (TypeError, ValueError):
                raise ValueError(f"{name} must be a number, got {value!r}") from None
        return cls(**converted)


def _real(value: object) -> bool:
    """A real number: int, float or numpy's scalars (which register as numbers.Real); not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _finite(value: Any) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # an int beyond any float
        return False


def problems(p: Params | Mapping[str, float]) -> list[str]:
    """Every reason why these values cannot describe a real arm (empty when they can).

    Used by ``Params`` on creation and by the GUI to explain a rejected input without raising.
    """
    v = p.as_dict() if isinstance(p, Params) else dict(p)
    out: list[str] = []

    def unit(name: str) -> str:
        return GLOSSARY[name].unit

    for name, value in v.items():
        if not _real(value):
            out.append(f"{name} must be a number, got {value!r}")
        elif not _finite(value):
            shown = str(value) if len(str(value)) <= 24 else f"{str(value)[:8]}… ({len(str(value))} digits)"
            out.append(f"{name} = {shown} is not a finite number")
    if out:
        return out
    for name in ("l1", "l2"):
        if v[name] <= 0:
            out.append(f"{name} = {v[name]} {unit(name)}: a length must be positive")
    if v["g"] < 0:
        out.append(f"g = {v['g']} m/s²: gravity cannot be negative (use 0 for a horizontal arm)")
    for name in ("n1", "n2"):
        if v[name] <= 0:
            out.append(f"{name} = {v[name]}: a gear ratio must be positive")
    for name in ("m1", "m2"):
        if v[name] <= 0:
            out.append(f"{name} = {v[name]} {unit(name)}: a mass must be positive")
    offsets = ("o1", "o2")  # the asymmetry of Coulomb friction may have either sign (Fig. 3)
    for name in ("Ia1", "Ia2", *(f for f in FRICTION_NAMES if f not in offsets)):
        if v[name] < 0:
            out.append(f"{name} = {v[name]} {unit(name)}: {GLOSSARY[name].meaning} cannot be negative")
    for j in (1, 2):
        zz, mx, m = v[f"zz{j}"], v[f"mx{j}"], v[f"m{j}"]
        if m > 0 and zz < mx * mx / m * (1 - _INERTIA_SLACK):
            out.append(
                f"zz{j} = {zz:g} kg·m² is below mx{j}²/m{j} = {mx * mx / m:g} kg·m²: the inertia of link {j} "
                f"about its centre of mass, zz{j} - mx{j}²/m{j}, would be negative"
            )
    return out
