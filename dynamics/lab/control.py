"""The control lab's set-up: the arm, the reference, and the three models a controller can believe.

- The arm is the identification lab's hidden robot for the lab's seed (``LabConfig(seed).robot``): the
  arm whose parameters the identification lab estimates, so that "identified" means identified on it.
- The reference is the identification lab's optimised Fourier trajectory (designed once per process,
  ~3-6 s; it uses only the known constants, so it is the same for every seed), or a sinusoid.
- The model: 'true' (the arm's own base parameters), 'perturbed' (every base parameter off by ±x %, the
  signs drawn from a seed, or one parameter off by x %) or 'identified' (the identification lab's
  estimate, as it is: base parameters only). An estimate that no arm could have is refused.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from functools import cache

import numpy as np

from ..control.arms import LinearArm, note_form
from ..control.controllers import Controller
from ..control.reference import Reference, Sinusoid
from ..control.simulate import ClosedLoop, Hardware, Run
from ..identification.pipeline import LabConfig, LabResult, make_trajectory, run
from ..identification.trajectory import sample_times
from ..model.four_solids import FourSolidArm
from ..model.linear_models import parameter_names
from ..model.params import Params
from ..model.text import N_, Text

# The words a page shows for each (N_: translated where they are shown).
MODELS: dict[str, str] = {
    "true": N_("the true model"),
    "perturbed": N_("a perturbed model"),
    "identified": N_("the identified model"),
}
REFERENCES: dict[str, str] = {
    "fourier": N_("the lab's optimised Fourier trajectory"),
    "sinusoid": N_("a sinusoid"),
}
BASE_NAMES: tuple[str, ...] = parameter_names("vertical_friction")
PERCENT_MAX = 90.0
_design_lock = threading.Lock()


def lab_arm(seed: int | None = 0) -> Params:
    """The identification lab's hidden robot for ``seed`` (its defaults perturbed by ±20 %)."""
    return LabConfig(seed=0 if seed is None else seed).robot


def lab_reference() -> Reference:
    """The identification lab's optimised trajectory, designed on first use and kept (thread-safe)."""
    with _design_lock:
        return _design()


@cache
def _design() -> Reference:
    config = LabConfig()
    return make_trajectory(config, sample_times(config.measurement.duration, config.measurement.fs))


def true_model(arm: Params | FourSolidArm) -> LinearArm:
    """The arm's own base parameters: the controller knows it exactly (for the appendix's four solids,
    the note's parameters that give exactly its torques, the primed ones)."""
    return note_form(arm, "vertical_friction", label="true")


def perturbed_model(
    arm: Params | FourSolidArm, percent: float, seed: int = 0, parameter: str = "all"
) -> LinearArm:
    """The arm's base parameters, each off by ±``percent`` % (signs from ``seed``), or only ``parameter``
    off by ``percent`` % (which may be negative).

    >>> m = perturbed_model(Params(), 20.0, parameter="Ja")
    >>> round(m.value("Ja") / true_model(Params()).value("Ja"), 12), m.label
    (1.2, 'Ja +20 %')
    """
    if not (isinstance(percent, int | float) and np.isfinite(percent) and abs(percent) <= PERCENT_MAX):
        raise ValueError(
            Text(
                "the perturbation must be within ±{most:g} %, got {value:g}", most=PERCENT_MAX, value=percent
            )
        )
    truth = true_model(arm)
    if parameter == "all":
        signs = np.random.default_rng(seed).choice([-1.0, 1.0], len(truth.names))
        values = dict(zip(truth.names, truth.K * (1 + signs * percent / 100), strict=True))
        label = f"every parameter ±{abs(percent):g} % (seed {seed})"
    elif parameter in truth.names:
        values = {parameter: truth.value(parameter) * (1 + percent / 100)}
        label = f"{parameter} {percent:+g} %"
    else:
        raise ValueError(
            Text(
                "perturb 'all' or one of {names}, got {value}",
                names=", ".join(truth.names),
                value=repr(parameter),
            )
        )
    return truth.with_values(values, label)


def estimate_model(result: object) -> LinearArm:
    """The identification lab's estimate (a ``LabResult``) as a model: its base parameters as they are."""
    if not isinstance(result, LabResult):
        raise TypeError(f"expected a dynamics.identification.LabResult, got {type(result).__name__}")
    seed = result.config.seed
    return LinearArm(result.names, result.estimate.K, result.truth, f"identified (seed {seed})")


def arm_of(result: object) -> Params | FourSolidArm:
    """The arm the identification lab's data came from: its true robot, as the note models it, or the
    appendix's four solids when the lab generated its data with them."""
    if not isinstance(result, LabResult):
        raise TypeError(f"expected a dynamics.identification.LabResult, got {type(result).__name__}")
    if result.config.true_model == "appendix":
        return FourSolidArm(result.truth, result.config.rotor)
    return result.truth


def identified_model(seed: int = 0) -> tuple[LinearArm, Params | FourSolidArm]:
    """Run the identification lab with its defaults and ``seed``: its estimate, and the arm it was run on."""
    trajectory = lab_reference()
    result = run(LabConfig(seed=seed), trajectory=trajectory)  # type: ignore[arg-type]
    return estimate_model(result), arm_of(result)


def check_physical(model: LinearArm) -> None:
    """Refuse a model no arm could have, with the reasons."""
    found = model.problems()
    if found:
        raise ValueError(
            Text(
                "the model '{label}' is not physically possible: {problems}. A controller built on it would "
                "push "
                "the arm with a negative inertia; use the identification lab's constrained fit, or another "
                "model.",
                label=model.label,
                problems="; ".join(found),
            )
        )


@dataclass(frozen=True)
class LabSettings:
    """Every choice of a control-lab run (the defaults: computed torque, the true model, the optimised
    reference, 10 s at 1 kHz, no delay, no saturation, exact sensors)."""

    controller: Controller = field(default_factory=Controller)
    model: str = "true"
    percent: float = 20.0  # for 'perturbed'
    parameter: str = "all"  # for 'perturbed': 'all' or one base parameter
    perturbation_seed: int = 0
    seed: int = 0  # the lab's robot (and the identification's noise, for 'identified')
    reference: str = "fourier"
    sinusoid: Sinusoid = field(default_factory=Sinusoid)
    duration: float = 10.0
    hardware: Hardware = field(default_factory=Hardware)

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise ValueError(f"unknown model {self.model!r}; choose one of {', '.join(MODELS)}")
        if self.reference not in REFERENCES:
            raise ValueError(f"unknown reference {self.reference!r}; choose one of {', '.join(REFERENCES)}")
        for name in ("seed", "perturbation_seed"):
            value = getattr(self, name)
            if not (isinstance(value, int) and 0 <= value < 2**31):
                raise ValueError(f"{name} must be a whole number from 0 to 2³¹ - 1, got {value!r}")
        if self.model == "perturbed":
            perturbed_model(Params(), self.percent, 0, self.parameter)  # checks percent and parameter
        if not (isinstance(self.duration, int | float) and 0 < self.duration <= 60):
            raise ValueError(f"duration must be in (0, 60] s, got {self.duration}")

    def make_reference(self) -> Reference:
        return lab_reference() if self.reference == "fourier" else self.sinusoid


def belief(settings: LabSettings, arm: Params | FourSolidArm, estimate: LinearArm | None = None) -> LinearArm:
    """The model the controller believes for these settings (``estimate`` for 'identified')."""
    if settings.model == "true":
        return true_model(arm)
    if settings.model == "perturbed":
        model = perturbed_model(arm, settings.percent, settings.perturbation_seed, settings.parameter)
    else:
        if estimate is None:
            raise ValueError(Text("the identified model needs an estimate: run the identification lab first"))
        model = estimate
    check_physical(model)
    return model


def run_lab(
    settings: LabSettings, estimate: LinearArm | None = None, arm: Params | FourSolidArm | None = None
) -> Run:
    """One control-lab run. ``arm`` defaults to the lab's robot for ``settings.seed``; for 'identified'
    without ``estimate``, the identification lab runs first (with its defaults and the seed)."""
    if settings.model == "identified" and estimate is None:
        estimate, arm = identified_model(settings.seed)
    arm = arm if arm is not None else lab_arm(settings.seed)
    model = belief(settings, arm, estimate)
    loop = ClosedLoop(settings.make_reference(), settings.controller, settings.duration, settings.hardware)
    return loop.run(arm, model, model.label)
