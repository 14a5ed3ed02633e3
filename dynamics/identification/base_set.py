"""Step 4: which parameters the data can identify, and what each base parameter stands for.

Gautier & Khalil, "Direct calculation of minimum set of inertial parameters of serial robots", IEEE
Trans. Robotics and Automation 6(3), 1990; numerically by QR of the stacked regressor (Gautier, "Numerical
calculation of the base inertial parameters of robots", J. Robotic Systems 8(4), 1991). The rank test and
the QR are ``dynamics.model.base_params``; this module applies them to the identification data and gives the
base parameters of the standard model the note's names: with the columns in the note's order, the kept
zz1 stands for zz1 + n1² Ia1 + l1² m2 = Ja and the kept mx1 for mx1 + l1 m2 = MXa, eqs. (28), (34).
"""

from __future__ import annotations

from ..model.arrays import Array
from ..model.base_params import BaseParameters, base_parameters, base_parameters_of
from ..model.linear_models import parameter_names
from ..model.params import Params


def base_labels(b: BaseParameters, p: Params) -> tuple[str, ...]:
    """Names for the base parameters: the note's Ja and MXa where a kept column stands for them
    (``BaseParameters.labels``, from the structure of W).

    >>> b = base_parameters(Params(), "standard", order="note")
    >>> base_labels(b, Params())[:5]
    ('Ja', 'MXa', 'zz2', 'mx2', 'Ia2')
    """
    return b.labels(p)


def structural_base(p: Params, model: str) -> BaseParameters:
    """The base set of ``model`` from random states (what any exciting motion identifies), note order."""
    return base_parameters(p, model, order="note", samples=100, seed=0)


def identifiable(p: Params, model: str) -> tuple[tuple[int, ...], tuple[str, ...]]:
    """Columns of ``model``'s W that carry the base parameters, and their names.

    Every column for the regrouped models (their K is already a base set); the 11 kept columns of the
    standard model, named Ja, MXa, zz2, ... (so that its estimates read like the note's).

    >>> identifiable(Params(), "standard")[1]
    ('Ja', 'MXa', 'zz2', 'mx2', 'Ia2', 'Fs1', 'o1', 'Fv1', 'Fs2', 'o2', 'Fv2')
    """
    if model != "standard":
        names = parameter_names(model)
        return tuple(range(len(names))), names
    b = structural_base(p, model)
    return b.independent, base_labels(b, p)


def true_base_vector(p: Params, model: str) -> Array:
    """The true values of the identifiable parameters of ``model`` for the robot ``p``.

    >>> true_base_vector(Params(), "standard")[:2].round(6).tolist()  # Ja and MXa
    [0.04225, 0.165]
    """
    from ..model.regressor import parameter_vector

    return structural_base(p, model).base_vector(parameter_vector(p, model))


def base_of_data(W: Array, p: Params, model: str = "standard", order: str = "pivoted") -> BaseParameters:
    """Rank and base parameters of the data's own stacked regressor (columns of ``model``)."""
    return base_parameters_of(W, parameter_names(model), order, model)
