"""The "true" robot of a lab session: the defaults, or a hidden random perturbation of them.

A teacher fixes the seed so that a whole class identifies the same unknown robot; each student's noise
can still differ (the measurement has its own seed). Each standard parameter is multiplied by an
independent factor drawn uniformly in [1 - spread, 1 + spread]; a draw that is not a valid robot (the
inertia of a link about its centre of mass, zz_j - mx_j²/m_j, would be negative) is drawn again, so the
result always passes ``Params`` validation. The known constants l1, l2, g, n1, n2 are not perturbed:
they are the geometry and gearing a lab knows from the data sheets (§3.1 of the note).

Which physics generates the data (``TRUE_MODELS``): "note", the note's model, where rotor 2 turns at
n2 θ̇2 and its mass is counted in link 1; or "appendix", the four solids of §4, rotor 2 a solid of its own
(``dynamics.model.four_solids``). Identified with the note's regressor, the data of the four solids give the
note's base parameters built from zz1', mx1', zz2', Ia2' (``recoverable``): what the appendix says an
identification finds.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

from ..model.arrays import Array
from ..model.four_solids import Rotor2, four_solids_idm, note_parameter_vector
from ..model.numeric import idm
from ..model.params import STANDARD_NAMES, Params, problems
from .base_set import structural_base, true_base_vector

TrueModel = Literal["note", "appendix"]
TRUE_MODELS: tuple[TrueModel, ...] = ("note", "appendix")


def perturbed_params(
    rng: np.random.Generator, spread: float = 0.2, base: Params | None = None, attempts: int = 1000
) -> Params:
    """A valid robot whose standard parameters are ``base``'s times U(1 - spread, 1 + spread).

    >>> p = perturbed_params(np.random.default_rng(1))
    >>> p == perturbed_params(np.random.default_rng(1)), p == Params()
    (True, False)
    >>> bool(0.8 <= p.zz2 / Params().zz2 <= 1.2)
    True
    """
    if not (0 <= spread < 1):
        raise ValueError(f"spread must be in [0, 1) (a fraction, 0.2 = ±20%), got {spread}")
    base = base or Params()
    values = base.as_dict()
    for _ in range(attempts):
        factors = rng.uniform(1 - spread, 1 + spread, len(STANDARD_NAMES))
        trial = values | {name: values[name] * f for name, f in zip(STANDARD_NAMES, factors, strict=True)}
        if not problems(trial):
            return Params(**trial)
    raise RuntimeError(f"no valid robot in {attempts} draws with spread {spread}")


def true_params(seed: int | None, spread: float = 0.2, base: Params | None = None) -> Params:
    """The robot for a session: ``base`` itself when ``seed`` is None, else its perturbation by that seed."""
    base = base or Params()
    return base if seed is None else perturbed_params(np.random.default_rng(seed), spread, base)


def check_true_model(true_model: str) -> None:
    if true_model not in TRUE_MODELS:
        raise ValueError(f"true_model must be one of {', '.join(TRUE_MODELS)}, got {true_model!r}")


def true_torque(
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    qdd: npt.ArrayLike,
    p: Params,
    true_model: TrueModel = "note",
    gravity: bool = True,
    friction: bool = True,
    rotor: Rotor2 | None = None,
) -> Array:
    """The torques the true arm needs for this motion: the note's IDM, or the four solids'."""
    check_true_model(true_model)
    if true_model == "appendix":
        return four_solids_idm(q, qd, qdd, p, rotor, gravity, friction)
    return idm(q, qd, qdd, p, gravity, friction)


def recoverable(p: Params, model: str, true_model: TrueModel = "note", rotor: Rotor2 | None = None) -> Array:
    """The base parameters of ``model`` that data of the true arm ``p`` hold, for the note's regressor:
    those of ``p``, or for the four solids those of the primed parameters.

    >>> a, b = (recoverable(Params(), "vertical_friction", m)[3] for m in TRUE_MODELS)  # MXa
    >>> round(float(b - a), 6)  # mr2 r1 of rotor 2: 20 g at 0.25 m
    0.005
    """
    check_true_model(true_model)
    if true_model == "note":
        return true_base_vector(p, model)
    return structural_base(p, model).base_vector(note_parameter_vector(p, rotor, model))
