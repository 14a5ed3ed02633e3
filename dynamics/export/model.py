"""What is exported: the known constants, the base parameters and friction, and the standard parameters
of each link when they are known (the page's parameters; not an identified estimate, which holds only
the base parameters Ja, MXa... that mix them).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..model.consistency import check_consistency
from ..model.linear_form import REGROUPED
from ..model.linear_models import parameter_names
from ..model.params import CONSTANT_NAMES, Params
from ..model.regressor import parameter_vector
from ..model.text import Text

MODEL = "vertical_friction"  # the base parameters of eq. (35): what the IDM depends on
BASE_NAMES: tuple[str, ...] = parameter_names(MODEL)
# The standard parameters each regrouped one absorbs (Ja: zz1, Ia1, m2; MXa: mx1, m2), from linear_form.
ABSORBED: dict[str, tuple[str, ...]] = {
    k.name: tuple(sorted(str(v) for v in e.free_symbols if str(v) not in CONSTANT_NAMES))
    for k, e in REGROUPED.items()
}


class ExportError(ValueError):
    """Input that cannot be exported, said in one line a student can act on."""


@dataclass(frozen=True)
class Exportable:
    """The model to export: ``constants`` l1, l2, g, n1, n2; ``base`` the vertical-friction K by name;
    ``params`` the standard parameters when known (URDF and MJCF need them), else None."""

    constants: dict[str, float]
    base: dict[str, float]
    params: Params | None
    source: str = "the parameters"

    def __post_init__(self) -> None:
        # The source (a file's name) is quoted in C and XML comments, a Python docstring and typst: only
        # letters, digits, spaces and ._-' pass, so no name can close a comment or a string ("*/", "--").
        clean = "".join(c if c.isalnum() or c in " ._'" else "_" for c in self.source)[:80]
        object.__setattr__(self, "source", clean.replace("__", "_") or "the parameters")

    @classmethod
    def from_params(cls, p: Params, source: str = "the parameters") -> Exportable:
        K = parameter_vector(p, MODEL)
        constants = {n: getattr(p, n) for n in CONSTANT_NAMES}
        return cls(constants, dict(zip(BASE_NAMES, (float(k) for k in K), strict=True)), p, source)

    @classmethod
    def from_estimate(
        cls, names: tuple[str, ...], K: Any, constants: Mapping[str, float], source: str = "the estimate"
    ) -> Exportable:
        """An identified estimate of the base parameters (names of the vertical-friction model or a
        subset: a horizontal model's estimate has no MXa, which is then 0, and g is 0)."""
        values = dict(zip(names, (float(k) for k in np.asarray(K, dtype=float)), strict=True))
        unknown = sorted(set(values) - set(BASE_NAMES))
        if unknown:
            raise ExportError(
                Text("cannot export an estimate of {names}: not base parameters", names=", ".join(unknown))
            )
        base = {n: values.get(n, 0.0) for n in BASE_NAMES}
        c = {**{n: getattr(Params(), n) for n in CONSTANT_NAMES}, **constants}
        if "MXa" not in values:
            c["g"] = 0.0  # a horizontal model: no gravity was identified
        return cls(c, base, None, source)

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any], source: str = "the parameters") -> Exportable:
        """A JSON object of parameter values with dynamics' names; missing ones take the defaults.

        The base parameters Ja, MXa may stand in for what they absorb (not beside it): then only the
        formats that need no link's mass or centre of mass can be written.
        """
        if not isinstance(values, Mapping):
            raise ExportError(f"{source} must be a JSON object of name: number, got {type(values).__name__}")
        known = set(Params.__dataclass_fields__) | set(REGROUPED_NAMES)
        unknown = sorted(str(n) for n in values if n not in known)
        if unknown:
            raise ExportError(
                f"unknown parameter name(s) in {source}: {', '.join(unknown)}; "
                f"known: {', '.join(sorted(known))}"
            )
        numbers: dict[str, float] = {}
        for name, value in values.items():
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ExportError(f"{name} in {source} must be a number, got {value!r}")
            numbers[name] = float(value)
        regrouped = {n: numbers.pop(n) for n in REGROUPED_NAMES if n in numbers}
        for name in regrouped:
            clash = [n for n in ABSORBED[name] if n in numbers]
            if clash:
                raise ExportError(
                    f"{source} gives both {name} and {', '.join(clash)}, which {name} holds: "
                    "give one or the other"
                )
        try:
            p = Params(**numbers)
        except ValueError as exc:
            raise ExportError(f"{source}: {exc}") from None
        out = cls.from_params(p, source)
        if not regrouped:
            return out
        base = {**out.base, **regrouped}
        found = check_consistency(BASE_NAMES, np.array([base[n] for n in BASE_NAMES]), p.l1).problems
        if found:
            raise ExportError(f"{source}: " + "; ".join(found))
        return cls(out.constants, base, None, source)

    def rigid_bodies(self, what: str) -> Params:
        """The standard parameters a format of rigid bodies needs, or an ExportError that says why not."""
        if self.params is None:
            raise ExportError(
                Text(
                    "{what} needs each link's mass, centre of mass and inertia (m1, mx1, zz1, m2, Ia1), but "
                    "{source} give(s) only the base parameters Ja, MXa, which mix them: give the standard "
                    "parameters instead",
                    what=what,
                    source=self.source,
                )
            )
        p = self.params
        K = np.array([getattr(p, n) for n in ("zz1", "mx1", "m1", "Ia1", "zz2", "mx2", "m2", "Ia2")])
        found = check_consistency(("zz1", "mx1", "m1", "Ia1", "zz2", "mx2", "m2", "Ia2"), K, p.l1).problems
        if found:  # Params already refuses these; kept so that a format never writes a body that cannot exist
            raise ExportError(Text("{what}: {problems}", what=what, problems="; ".join(found)))
        return p

    def values(self) -> dict[str, float]:
        """Every number the exported code uses, by name: constants then base parameters."""
        return {**self.constants, **self.base}


REGROUPED_NAMES: tuple[str, ...] = tuple(k.name for k in REGROUPED)
