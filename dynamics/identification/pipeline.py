"""The identification lab end to end: one config in, every intermediate result out.

``run(LabConfig())`` goes through the lab's steps in order -- trajectory, true robot and measurements,
pre-processing, base parameters, estimation, physical consistency, validation -- and returns a
``LabResult`` holding each step's output, so that a GUI can plot any of them and a test can check any
of them. Each step is also a plain function of its own module, for a GUI that runs them one at a time.

Randomness: ``seed`` drives the measurement noise and the validation trajectory; ``robot_seed``
(defaults to ``seed``) draws the hidden true robot, so a teacher can give a class one robot and each
student their own noise. The optimiser has its own seed (``OptimiserConfig.seed``), so the default
trajectory is the same for everyone.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Literal, get_args

import numpy as np

from ..model.arrays import Array
from ..model.base_params import BaseParameters
from ..model.consistency import Consistency, check_consistency
from ..model.four_solids import Rotor2
from ..model.linear_models import MODELS, model_spec
from ..model.params import Params
from ..model.regressor import regressor, stack
from ..model.text import N_, Text
from .base_set import base_of_data, identifiable
from .consistency import constrained_fit
from .energy import INTERVAL, energy_estimate, energy_system
from .estimation import Estimate, estimate, ols
from .excitation import Excitation, excitation_of
from .measurement import MeasurementConfig, Measurements, measure
from .optimisation import OptimiserConfig, optimise_trajectory
from .preprocessing import FilterConfig, System, build_system, system_from_states, trim_slice
from .torque_limits import NominalTorque
from .trajectory import (
    POOR_KINDS,
    FourierTrajectory,
    JointLimits,
    poor_trajectory,
    random_trajectory,
    sample_times,
)
from .truth import TrueModel, check_true_model, recoverable, true_params
from .validation import Validation, validate

Progress = Callable[[str, float], None]
# 'energy': the energy model, no q̈ (``energy``); 'iv', 'didim': closed-loop data only
Estimator = Literal["wls", "ols", "energy", "iv", "didim"]
ESTIMATORS: tuple[Estimator, ...] = get_args(Estimator)
TRAJECTORIES: tuple[str, ...] = ("optimised", "random", *POOR_KINDS)


@dataclass(frozen=True)
class LabConfig:
    """Every choice of a lab session; the defaults are the textbook ones (optimised trajectory, standard
    noise, WLS, a perturbed true robot drawn from the seed)."""

    model: str = "vertical_friction"
    seed: int = 0
    robot_seed: int | None = None  # None: the same as seed
    true_robot: Literal["perturbed", "defaults"] = "perturbed"
    true_model: TrueModel = "note"  # or "appendix": the data from the four solids of §4 (rotor 2 a solid)
    rotor: Rotor2 = field(default_factory=Rotor2)  # rotor 2 of the four solids
    spread: float = 0.2  # relative perturbation of the true robot
    trajectory: str = "optimised"  # or 'random', 'single_sine', 'one_joint_still', 'one_sign_speeds'
    optimiser: OptimiserConfig = field(default_factory=OptimiserConfig)
    limits: JointLimits = field(default_factory=JointLimits)
    measurement: MeasurementConfig = field(default_factory=MeasurementConfig)
    filters: FilterConfig = field(default_factory=FilterConfig)
    derivatives: Literal["estimated", "exact"] = "estimated"
    estimator: Estimator = "wls"
    energy_interval: float = INTERVAL  # s, the integration interval of the energy model
    constrained: bool = False  # also fit under the physical constraints

    def __post_init__(self) -> None:
        model_spec(self.model)
        if self.true_robot not in ("perturbed", "defaults"):
            raise ValueError(f"true_robot must be 'perturbed' or 'defaults', got {self.true_robot!r}")
        check_true_model(self.true_model)
        if self.trajectory not in TRAJECTORIES:
            raise ValueError(f"trajectory must be one of {', '.join(TRAJECTORIES)}, got {self.trajectory!r}")
        if self.derivatives not in ("estimated", "exact"):
            raise ValueError(f"derivatives must be 'estimated' or 'exact', got {self.derivatives!r}")
        if self.estimator not in ESTIMATORS:
            raise ValueError(f"estimator must be one of {', '.join(ESTIMATORS)}, got {self.estimator!r}")
        if self.estimator in ("iv", "didim") and self.measurement.source != "closed_loop":
            raise ValueError(
                Text(
                    "estimator {estimator} needs closed-loop data (source 'closed_loop'): it simulates the "
                    "lab's "
                    "PD tracking loop with each new estimate",
                    estimator=repr(self.estimator),
                )
            )
        if not (np.isfinite(self.energy_interval) and 0 < self.energy_interval <= 1):
            raise ValueError(f"energy_interval must be in (0, 1] s, got {self.energy_interval}")
        if not 0 <= self.spread < 1:
            raise ValueError(f"spread must be in [0, 1) (0.2 = ±20%), got {self.spread}")
        fs = self.measurement.fs
        for name in ("cutoff", "parallel_cutoff"):
            value = getattr(self.filters, name)
            if value is not None and value >= fs / 2:
                raise ValueError(
                    Text(
                        "{name} must be below the Nyquist frequency fs/2 = {nyquist:g} Hz, got {value:g} Hz",
                        name=name,
                        nyquist=fs / 2,
                        value=value,
                    )
                )

    @property
    def nominal_torque(self) -> NominalTorque:
        """The robot the torque limits are checked on: the nominal one, with the model's physics."""
        return NominalTorque.for_model(Params(), self.model)

    @property
    def robot(self) -> Params:
        """The hidden true robot of this session."""
        if self.true_robot == "defaults":
            return Params()
        return true_params(self.seed if self.robot_seed is None else self.robot_seed, self.spread)


@dataclass(frozen=True, eq=False)
class LabResult:
    """Everything a session produced, step by step."""

    config: LabConfig
    truth: Params
    trajectory: FourierTrajectory
    excitation: Excitation  # of the reference, on the sampling grid
    data: Measurements
    states: tuple[Array, Array, Array]  # estimated q, q̇, q̈ at full rate (or the exact ones)
    system: System
    base: BaseParameters  # of the standard model on this motion, pivoted QR
    base_note: BaseParameters | None  # the same in the note's column order (Ja, MXa appear); see below
    true_K: Array  # the true values of ``names`` (for the four solids, those of the primed parameters)
    ols: Estimate
    estimate: Estimate  # the chosen estimator's
    consistency: Consistency
    validation_data: Measurements
    validation: Validation
    constrained: Estimate | None = None
    constrained_consistency: Consistency | None = None
    constrained_validation: Validation | None = None

    @property
    def names(self) -> tuple[str, ...]:
        return self.estimate.names

    @property
    def error_pct(self) -> Array:
        """100 (K̂ - K) / |K| per parameter."""
        return 100 * (self.estimate.K - self.true_K) / np.abs(self.true_K)

    @property
    def beyond_3sigma(self) -> tuple[bool, ...]:
        """Per parameter: is the error larger than 3σ? Where it is, σ% does not tell the truth (a bias
        the noise model does not explain: a filter, a model error, an errors-in-variables problem)."""
        e = self.estimate
        return tuple(
            bool(abs(k - true) > 3 * s) for k, true, s in zip(e.K, self.true_K, e.sigma, strict=True)
        )


def make_trajectory(config: LabConfig, t: Array, progress: Progress | None = None) -> FourierTrajectory:
    """Step 1: the trajectory ``config.trajectory`` names, feasible on the grid ``t``.

    'optimised' runs the optimiser (seconds; ``progress`` is told after each restart); 'random'
    draws from the session's seed; the poor kinds are fixed shapes.
    """
    kind, o = config.trajectory, config.optimiser
    torque = config.nominal_torque
    if kind == "optimised":
        noise = config.measurement.torque_noise
        return optimise_trajectory(
            t, config.robot, config.model, config.limits, o, noise, progress, torque=torque
        ).trajectory
    if kind == "random":
        rng = np.random.default_rng([config.seed, 1])
        return random_trajectory(rng, t, o.harmonics, o.base_frequency, config.limits, torque)
    return poor_trajectory(kind, t, config.limits, o.base_frequency, torque)


def base_parameters_of_motion(
    states: tuple[Array, Array, Array], p: Params
) -> tuple[BaseParameters, BaseParameters | None]:
    """Step 4 on a motion: rank and base set of the standard model, by pivoted QR and in the note's order.

    On the motion as designed (the reference), not on the estimated states: noise in q̇ and q̈ would
    make a column that the motion cannot excite look independent (a still joint's columns become
    noise), hiding the very rank loss this step is there to show. 200 instants show the base set as
    well as 10^4. The note-order QR of ``dynamics.model.base_params`` can refuse a motion whose columns are
    dependent only to rounding (its column test and the SVD rank use different tolerances): then
    ``None`` is returned for it.
    """
    keep = slice(None, None, max(len(states[0]) // 200, 1))
    q, qd, qdd = (s[keep] for s in states)
    W = stack(regressor(q, qd, qdd, p, "standard"))
    return base_of_data(W, p, "standard", "pivoted"), base_of_data(W, p, "standard", "note")


def identify(
    config: LabConfig,
    data: Measurements,
    truth: Params,
    progress: Progress | None = None,
) -> tuple[System, tuple[Array, Array, Array], Estimate, Estimate]:
    """Steps 3 and 5 on one data set: the system, the states it came from, OLS and the chosen estimate.

    The IDM's system and OLS are always built (validation and the residuals judge every estimator on
    them); 'energy' then identifies from the same estimated q, q̇ and the measured torques, on the same
    samples, by the energy model; 'iv' and 'didim' start from WLS and go through the simulated closed
    loop (``progress`` is told of their simulations).
    """
    if config.derivatives == "exact":
        states = (data.q_true, data.qd_true, data.qdd_true)
        system = system_from_states(data.t, *states, data.Gamma, truth, config.model)
        keep = slice(None)
    else:
        system, states = build_system(
            data.t, data.q, data.Gamma, data.fs, data.reference.bandwidth, truth, config.model, config.filters
        )
        f = config.filters
        keep = trim_slice(len(data.t), data.fs, f.trim_for(*f.cutoffs(data.reference.bandwidth, data.fs)))
    first = ols(system)
    if config.estimator == "energy":  # the same states and torques, integrated instead of differentiated
        es = energy_system(
            data.t, states[0], states[1], data.Gamma, truth, config.model, system.columns, system.names, keep,
            config.energy_interval,
        )  # fmt: skip
        return system, states, first, energy_estimate(es, system)
    if config.estimator in ("iv", "didim"):  # from WLS, through the simulated closed loop
        from .closed_loop_methods import closed_loop_estimate

        start = estimate(system, "wls")
        method, filters = config.estimator, config.filters
        chosen = closed_loop_estimate(
            method, data, system, start, truth, config.model, filters, progress
        ).estimate
    else:
        chosen = first if config.estimator == "ols" else estimate(system, config.estimator)
    return system, states, first, chosen


def run(
    config: LabConfig | None = None,
    trajectory: FourierTrajectory | None = None,
    progress: Progress | None = None,
) -> LabResult:
    """Run a whole session. ``trajectory`` overrides ``config.trajectory`` (e.g. one optimised once and
    reused); ``progress(step, fraction)`` is called as each step starts, fraction in [0, 1].

    Only l1, g, n1, n2 of the true robot reach the identification (as known constants); the rest of it
    is used to generate the data and to judge the estimate.
    """
    config = config or LabConfig()

    def report(step: str, fraction: float) -> None:
        if progress is not None:
            progress(step, fraction)

    m = config.measurement
    t = sample_times(m.duration, m.fs)
    truth = config.robot
    report(N_("trajectory"), 0.0)
    if trajectory is None:
        sub = None if progress is None else (lambda step, f: progress(step, 0.6 * f))
        trajectory = make_trajectory(config, t, sub)
    ref_states = trajectory.evaluate(t)
    excitation = excitation_of(*ref_states, truth, config.model)

    report(N_("measure"), 0.6)
    rng = np.random.default_rng(config.seed)
    data = measure(trajectory, truth, m, rng, config.model, config.true_model, config.rotor)

    report(N_("pre-process and estimate"), 0.7)
    sub = None if progress is None else (lambda step, f: progress(step, 0.7 + 0.1 * f))
    system, states, first, chosen = identify(config, data, truth, sub)

    report(N_("base parameters"), 0.8)
    base, base_note = base_parameters_of_motion(ref_states, truth)

    true_K = recoverable(truth, config.model, config.true_model, config.rotor)
    consistency = check_consistency(chosen.names, chosen.K, truth.l1)

    report(N_("validate"), 0.9)
    o = config.optimiser
    val_traj = random_trajectory(
        np.random.default_rng([config.seed, 2]),
        t,
        o.harmonics,
        o.base_frequency,
        config.limits,
        config.nominal_torque,
    )
    val_data = measure(val_traj, truth, m, rng, config.model, config.true_model, config.rotor)
    exact = config.derivatives == "exact"
    columns = system.columns
    val = validate(chosen.K, columns, val_data, truth, config.model, config.filters, exact)

    result = LabResult(
        config, truth, trajectory, excitation, data, states, system, base, base_note, true_K, first, chosen,
        consistency, val_data, val,
    )  # fmt: skip
    if config.constrained:
        report(N_("constrained fit"), 0.95)
        c = constrained_fit(system, truth.l1, None if config.estimator != "ols" else np.ones(2))
        result = replace(
            result,
            constrained=c,
            constrained_consistency=check_consistency(c.names, c.K, truth.l1),
            constrained_validation=validate(
                c.K, columns, val_data, truth, config.model, config.filters, exact
            ),
        )
    report(N_("done"), 1.0)
    return result


__all__ = [
    "ESTIMATORS",
    "MODELS",
    "TRAJECTORIES",
    "LabConfig",
    "LabResult",
    "base_parameters_of_motion",
    "identifiable",
    "identify",
    "make_trajectory",
    "run",
]
