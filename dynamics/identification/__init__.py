"""The identification lab: generate data on a hidden "true" arm, estimate its base
parameters, and judge the estimate -- headless, for the command line (``python -m dynamics.identification``),
the tests and the app's identification tab.

One module per step, each a plain function of typed, frozen inputs:

1. ``trajectory`` (Swevers' Fourier series, joint limits, poor trajectories), ``excitation`` (rank,
   normalised condition number and the reasons for a bad one), ``optimisation`` (scipy);
2. ``truth`` (the hidden robot, and whether the note's model or the appendix's four solids generate its
   data), ``measurement`` (encoders, torque noise, sampling), ``closed_loop`` (closed-loop PD data, on
   the control lab's compiled simulator);
3. ``preprocessing`` (filter, central differences, parallel filtering and decimation -> Y = W K);
4. ``base`` (rank and base parameters of the data, named as in the note);
5. ``estimation`` (OLS, WLS, σ%), ``energy`` (the energy model: integrated power, no q̈);
6. ``validation`` (torques predicted on a second trajectory, beside the noise floor);
7. ``consistency`` (is the estimate a possible robot; constrained least squares);

and beyond least squares: ``torque_limits`` (the design within the drives' torque), ``monte_carlo``
(is σ honest), ``essential`` (Pham & Gautier's essential parameters), ``recording`` (your own data;
``double_pendulum``: a real arm's recordings), ``loop_model``, ``instrumental``, ``didim`` and
``hausman`` (IDIM-IV, DIDIM and the Durbin-Wu-Hausman test on closed-loop data,
``closed_loop_methods`` side by side). ``monte_carlo.monte_carlo`` and ``didim.didim`` share their
module's name, so they are imported from their modules rather than from here;

and ``pipeline.run`` chains them, ``report`` turns the result into a table, JSON or CSV.

>>> from dynamics.identification import LabConfig, run
>>> from dynamics.identification.trajectory import random_trajectory, sample_times
>>> import numpy as np
>>> traj = random_trajectory(np.random.default_rng(1), sample_times(10.0, 1000.0))
>>> r = run(LabConfig(seed=1), trajectory=traj)
>>> r.names[:5], r.estimate.rank
(('Ja', 'zz2', 'mx2', 'MXa', 'Ia2'), 11)
>>> bool(abs(r.error_pct[0]) < 0.5), r.consistency.physical
(True, True)
"""

from .closed_loop import PDGains, track
from .closed_loop_methods import Comparison, compare
from .consistency import Consistency, check_consistency, constrained_fit
from .energy import EnergySystem, energy_estimate, energy_system
from .essential import Essential, essential_of, essential_parameters
from .estimation import Estimate, estimate, ols, wls
from .excitation import Excitation, excitation_of, normalised_cond
from .hausman import DWH, dwh_test
from .instrumental import iv
from .measurement import NOISE_LEVELS, MeasurementConfig, Measurements, measure, quantisation_step
from .monte_carlo import MonteCarlo
from .optimisation import CRITERIA, Optimised, OptimiserConfig, optimise_trajectory, predicted_sigma_pct
from .pipeline import (
    ESTIMATORS,
    TRAJECTORIES,
    LabConfig,
    LabResult,
    base_parameters_of_motion,
    identify,
    make_trajectory,
    run,
)
from .preprocessing import (
    FilterConfig,
    Parallel,
    System,
    build_system,
    estimate_derivatives,
    system_from_states,
)
from .recording import (
    Recording,
    RecordingConfig,
    RecordingError,
    RecordingResult,
    identify_recording,
    parse_recording,
    read_recording,
)
from .report import as_json, csv_text, data_from, table, write_csv
from .trajectory import (
    POOR_KINDS,
    FourierTrajectory,
    JointLimits,
    poor_trajectory,
    random_trajectory,
    sample_times,
    scale_to_limits,
    violations,
)
from .truth import TRUE_MODELS, perturbed_params, recoverable, true_params, true_torque
from .validation import Validation, predict, validate

__all__ = [
    "CRITERIA",
    "DWH",
    "ESTIMATORS",
    "NOISE_LEVELS",
    "POOR_KINDS",
    "TRAJECTORIES",
    "TRUE_MODELS",
    "Comparison",
    "Consistency",
    "EnergySystem",
    "Essential",
    "Estimate",
    "Excitation",
    "FilterConfig",
    "FourierTrajectory",
    "JointLimits",
    "LabConfig",
    "LabResult",
    "MeasurementConfig",
    "Measurements",
    "MonteCarlo",
    "Optimised",
    "OptimiserConfig",
    "PDGains",
    "Parallel",
    "Recording",
    "RecordingConfig",
    "RecordingError",
    "RecordingResult",
    "System",
    "Validation",
    "as_json",
    "base_parameters_of_motion",
    "build_system",
    "check_consistency",
    "compare",
    "constrained_fit",
    "csv_text",
    "data_from",
    "dwh_test",
    "energy_estimate",
    "energy_system",
    "essential_of",
    "essential_parameters",
    "estimate",
    "estimate_derivatives",
    "excitation_of",
    "identify",
    "identify_recording",
    "iv",
    "make_trajectory",
    "measure",
    "normalised_cond",
    "ols",
    "optimise_trajectory",
    "parse_recording",
    "perturbed_params",
    "poor_trajectory",
    "predict",
    "predicted_sigma_pct",
    "quantisation_step",
    "random_trajectory",
    "read_recording",
    "recoverable",
    "run",
    "sample_times",
    "scale_to_limits",
    "system_from_states",
    "table",
    "track",
    "true_params",
    "true_torque",
    "validate",
    "violations",
    "wls",
    "write_csv",
]
