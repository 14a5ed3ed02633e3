"""The four linear-in-parameters forms Γ = W K of §3, their parameter vectors K and the regroupings.

Pure data, no sympy: ``dynamics.model.linear_form`` derives W from these specifications, and the numeric
regressors are generated from that derivation.
"""

from __future__ import annotations

from dataclasses import dataclass

from .params import FRICTION_NAMES, STANDARD_NAMES
from .text import N_


@dataclass(frozen=True)
class Model:
    """One linear form of the IDM: which parameters K holds (in the note's order), with or without
    gravity and friction, and where the note writes it."""

    name: str
    names: tuple[str, ...]
    gravity: bool
    friction: bool
    eq: str
    title: str
    rank: int  # the rank the note announces for the stacked W of eq. (29)


MODELS: dict[str, Model] = {  # titles marked for the catalogues (dynamics.model.text)
    m.name: m
    for m in (
        Model(
            "horizontal", ("Ja", "zz2", "mx2", "Ia2"), False, False, "(26)-(28)",
            N_("horizontal plane, no friction"), 4,
        ),
        Model(
            "horizontal_friction", ("Ja", "zz2", "mx2", "Ia2", *FRICTION_NAMES), False, True, "(30)-(31)",
            N_("horizontal plane with friction"), 10,
        ),
        Model(
            "vertical_friction", ("Ja", "zz2", "mx2", "MXa", "Ia2", *FRICTION_NAMES), True, True, "(35)-(36)",
            N_("vertical plane with friction"), 11,
        ),
        Model(
            "standard", STANDARD_NAMES, True, True, "(37)-(38)",
            N_("vertical plane with friction, standard parameters (no regrouping)"), 11,
        ),
    )
}  # fmt: skip


def model_spec(model: str) -> Model:
    """The model of that name, or a ValueError that lists the known names."""
    try:
        return MODELS[model]
    except KeyError:
        raise ValueError(f"unknown model {model!r}; choose one of {', '.join(MODELS)}") from None


def parameter_names(model: str) -> tuple[str, ...]:
    """Names of the parameter vector K of ``model``, in the course note's order.

    >>> parameter_names("vertical_friction")
    ('Ja', 'zz2', 'mx2', 'MXa', 'Ia2', 'Fs1', 'o1', 'Fv1', 'Fs2', 'o2', 'Fv2')
    """
    return model_spec(model).names
