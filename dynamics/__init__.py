"""Headless dynamics of the planar 2R arm, after the course note *Inverse Dynamic Model of the 2R robot
with gravity using Lagrange's method* (G. Garcia, M. Stein, ECN/RWU 2022).

The documented surface is what this module exports:

>>> import numpy as np
>>> from dynamics import Params, idm, breakdown, regressor, parameter_names, parameter_vector, ddm
>>> p = Params()
>>> q, qd, qdd = np.array([0.3, -0.5]), np.array([1.0, 2.0]), np.array([0.5, -1.0])
>>> Gamma = idm(q, qd, qdd, p)
>>> Gamma.shape
(2,)
>>> W = regressor(q, qd, qdd, p, "standard")
>>> bool(np.allclose(W @ parameter_vector(p, "standard"), Gamma))
True

The same torques by a second route, the recursive Newton–Euler algorithm:

>>> from dynamics import rnea
>>> bool(np.allclose(rnea(q, qd, qdd, p), Gamma, rtol=1e-13))
True

The symbolic derivations (sympy) are loaded only when asked for: ``dynamics.model.derivation.derive()``,
``dynamics.model.newton_euler.derive()``; importing this package does not import sympy, nor anything of the
GUI.
"""

from .model.arrays import Array
from .model.base_params import BaseParameters, base_parameters, minimum_samples
from .model.energy_model import energy_regressor, friction_power_regressor
from .model.glossary import GLOSSARY, PARTS, Entry
from .model.kinematics import elbow_position, tip_position
from .model.linear_models import MODELS, Model, parameter_names
from .model.newton_euler import recursion, rnea
from .model.numeric import (
    breakdown,
    coriolis_matrix,
    ddm,
    idm,
    inertia_matrix,
    kinetic_energy,
    potential_energy,
)
from .model.params import CHI_NAMES, FRICTION_NAMES, PARAM_GROUPS, STANDARD_NAMES, Params, problems
from .model.properties import coriolis_matrix_alt, coriolis_powers, inertia_rate, power_balance, skew_test
from .model.regressor import parameter_vector, regressor, stack

__all__ = [
    "CHI_NAMES",
    "FRICTION_NAMES",
    "GLOSSARY",
    "MODELS",
    "PARAM_GROUPS",
    "PARTS",
    "STANDARD_NAMES",
    "Array",
    "BaseParameters",
    "Entry",
    "Model",
    "Params",
    "base_parameters",
    "breakdown",
    "coriolis_matrix",
    "coriolis_matrix_alt",
    "coriolis_powers",
    "ddm",
    "elbow_position",
    "energy_regressor",
    "friction_power_regressor",
    "idm",
    "inertia_matrix",
    "inertia_rate",
    "kinetic_energy",
    "minimum_samples",
    "parameter_names",
    "parameter_vector",
    "potential_energy",
    "power_balance",
    "problems",
    "recursion",
    "regressor",
    "rnea",
    "skew_test",
    "stack",
    "tip_position",
]
