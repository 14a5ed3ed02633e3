"""The identification lab from the command line: ``python -m dynamics.identification``.

Generates a data set on the (hidden) true robot, identifies its base parameters and judges the estimate,
then prints a table, or with ``--json`` one JSON object. ``--csv FILE`` also writes the data set
(t, measured q, measured Γ) for students' own tools. Defaults: the optimised trajectory, the standard
noise, WLS, a true robot perturbed by ±20 % with the seed.

    python -m dynamics.identification --seed 3
    python -m dynamics.identification --trajectory single_sine --constrained
    python -m dynamics.identification --noise high --cutoff 100          # errors-in-variables bias
    python -m dynamics.identification --json --csv lab.csv
    python -m dynamics.identification --estimator energy                 # the energy model, no q̈
    python -m dynamics.identification --true-model appendix --noise none --exact-derivatives

Bad options print a message naming the option and exit with status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

import numpy as np

from ..model.linear_models import MODELS
from ..model.params import Params
from .energy import INTERVAL
from .essential import essential_of
from .measurement import NOISE_LEVELS, MeasurementConfig
from .monte_carlo import MAX_REPETITIONS, monte_carlo
from .optimisation import CRITERIA, OptimiserConfig
from .pipeline import ESTIMATORS, TRAJECTORIES, LabConfig, run
from .preprocessing import FilterConfig
from .report import as_json, table, write_csv
from .trajectory import JointLimits
from .truth import TRUE_MODELS

MAX_SAMPLES = 1_000_000  # --duration × --fs: 1000 s at 1 kHz; each sample costs ~1 kB along the pipeline
MAX_SEED = 2**63 - 1
MAX_RESTARTS = 100
MIN_CUTOFF = 0.01  # Hz: below, the filters' trim alone exceeds any record
MAX_Q_NOISE_DEG, MAX_TORQUE_NOISE = 10.0, 100.0  # beyond, the data are noise and the fit breaks down


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m dynamics.identification",
        description="Identify the base parameters of the 2R arm on generated data, and judge the estimate.",
    )
    g = ap.add_argument_group("robot and trajectory")
    g.add_argument(
        "--model",
        default="vertical_friction",
        choices=list(MODELS),
        help="linear model (default %(default)s)",
    )
    g.add_argument(
        "--seed", type=int, default=0, help="seed of the noise and the validation trajectory (default 0)"
    )
    g.add_argument("--robot-seed", type=int, help="seed of the hidden true robot (default: --seed)")
    g.add_argument(
        "--true",
        dest="true_robot",
        default="perturbed",
        choices=["perturbed", "defaults"],
        help="true robot: the defaults perturbed by the robot seed, or the defaults themselves",
    )
    g.add_argument(
        "--true-model",
        default="note",
        choices=list(TRUE_MODELS),
        help="physics of the data: the note's model, or the appendix's four solids (rotor 2 a solid of its "
        "own; the note's regressor then recovers the primed parameters) (default %(default)s)",
    )
    g.add_argument(
        "--spread", type=float, default=0.2, help="relative perturbation of the true robot (default 0.2)"
    )
    g.add_argument(
        "--trajectory", default="optimised", choices=list(TRAJECTORIES), help="(default %(default)s)"
    )
    g.add_argument(
        "--harmonics",
        type=int,
        default=OptimiserConfig().harmonics,
        help="harmonics of the Fourier series (default %(default)s)",
    )
    g.add_argument(
        "--base-frequency",
        type=float,
        default=OptimiserConfig().base_frequency,
        help="base frequency, Hz (default %(default)s)",
    )
    g.add_argument(
        "--criterion",
        default=OptimiserConfig().criterion,
        choices=list(CRITERIA),
        help="optimiser criterion: precision (predicted σ%% of each parameter against the lab's bounds, "
        "normalised cond kept <= 3.6), cond (normalised condition number) or logdet (D-optimality) "
        "(default %(default)s)",
    )
    g.add_argument("--restarts", type=int, default=3, help="optimiser random starts (default 3)")
    g.add_argument(
        "--torque-limit",
        type=float,
        nargs=2,
        metavar=("T1", "T2"),
        help="|Γ1|, |Γ2| of the nominal robot may not exceed T1, T2 along the trajectory, N·m "
        "(default: no torque limit)",
    )
    g = ap.add_argument_group("measurement")
    g.add_argument("--duration", type=float, default=10.0, help="record length, s (default 10)")
    g.add_argument("--fs", type=float, default=1000.0, help="sampling rate, Hz (default 1000)")
    g.add_argument(
        "--noise",
        default="standard",
        choices=list(NOISE_LEVELS),
        help="noise preset: none (and no quantisation), standard, high (default standard)",
    )
    g.add_argument("--q-noise-deg", type=float, help="position noise, degrees (overrides the preset)")
    g.add_argument(
        "--torque-noise",
        type=float,
        nargs=2,
        metavar=("S1", "S2"),
        help="torque noise of joints 1 and 2, N·m (overrides the preset)",
    )
    g.add_argument("--counts", type=int, help="encoder counts per motor revolution (default 4096)")
    g.add_argument("--no-quantisation", action="store_true", help="positions not rounded to encoder counts")
    g.add_argument(
        "--source",
        default="idm",
        choices=["idm", "closed_loop"],
        help="torques from the IDM along the reference, or from a PD closed-loop simulation",
    )
    g = ap.add_argument_group("processing and estimation")
    g.add_argument("--cutoff", type=float, help="position low-pass cutoff, Hz (default 5 × the bandwidth)")
    g.add_argument("--parallel-cutoff", type=float, help="parallel filter cutoff, Hz (default: --cutoff)")
    g.add_argument(
        "--parallel",
        default="both",
        choices=["both", "torque", "none"],
        help="parallel filter on Γ and W ('torque': on Γ only, the classic mistake)",
    )
    g.add_argument(
        "--no-decimation", action="store_true", help="keep every filtered sample (σ%% too optimistic)"
    )
    g.add_argument("--no-filter", action="store_true", help="raw central differences, no filter at all")
    g.add_argument("--trim", type=float, help="seconds dropped at each end (default: enough for the filters)")
    g.add_argument("--exact-derivatives", action="store_true", help="use the true q, q̇, q̈ (noise-free check)")
    g.add_argument(
        "--estimator",
        default="wls",
        choices=list(ESTIMATORS),
        help="wls and ols on the IDM Γ = W K; energy: the energy model, power integrated over intervals, "
        "no q̈; with --source closed_loop also iv (instrumental variables from the simulated loop) or "
        "didim (closed-loop output error) (default wls)",
    )
    g.add_argument(
        "--energy-interval",
        type=float,
        default=INTERVAL,
        help="integration interval of the energy model, s (default %(default)s)",
    )
    g.add_argument(
        "--dwh",
        action="store_true",
        help="with --source closed_loop: LS, IV and DIDIM side by side and the Durbin-Wu-Hausman test",
    )
    g.add_argument("--constrained", action="store_true", help="also fit under the physical constraints")
    g.add_argument(
        "--essential",
        action="store_true",
        help="also the essential parameters (Pham & Gautier): drop the largest σ%% while the residual stays "
        "within the noise, and validate the reduced model",
    )
    g.add_argument(
        "--monte-carlo",
        type=int,
        metavar="N",
        help=f"also N repetitions with new noise (2 to {MAX_REPETITIONS}): is σ honest?",
    )
    g = ap.add_argument_group("your own data (instead of generated data)")
    g.add_argument(
        "--data",
        metavar="FILE",
        help="identify a recording: CSV with t_s, q1_rad, q2_rad, Gamma1_Nm, Gamma2_Nm (what --csv writes; "
        "the note's angles: θ1 from the horizontal); the last 30%% is held out for validation",
    )
    g.add_argument("--validate-on", metavar="FILE", help="with --data: also predict this other recording")
    d = Params()
    for name, unit in (("l1", "m"), ("g", "m/s²"), ("n1", "gear ratio"), ("n2", "gear ratio")):
        g.add_argument(
            f"--{name}",
            type=float,
            default=getattr(d, name),
            help=f"with --data: {name}, {unit} (default %(default)s)",
        )
    g = ap.add_argument_group("output")
    g.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    g.add_argument("--csv", metavar="FILE", help="write the data set (t, q, measured Γ) to FILE")
    return ap


def _check(ap: argparse.ArgumentParser, a: argparse.Namespace) -> None:
    """The checks whose message must name the option, before any config is built."""

    def positive(flag: str, value: float | None, unit: str = "") -> None:
        if value is not None and not (np.isfinite(value) and value > 0):
            ap.error(f"{flag} must be positive{unit}, got {value:g}")

    for flag, seed in (("--seed", a.seed), ("--robot-seed", a.robot_seed)):
        if seed is not None and not 0 <= seed <= MAX_SEED:
            ap.error(f"{flag} must be a whole number from 0 to 2**63 - 1, got {seed}")
    positive("--fs", a.fs, " (Hz)")
    positive("--duration", a.duration, " (s)")
    positive("--base-frequency", a.base_frequency, " (Hz)")
    if a.duration * a.fs > MAX_SAMPLES:
        ap.error(
            f"--duration × --fs must be at most {MAX_SAMPLES:,} samples (e.g. 1000 s at 1000 Hz), "
            f"got {a.duration:g} s × {a.fs:g} Hz = {a.duration * a.fs:.3g}"
        )
    nyquist = a.fs / 2
    for flag, value in (("--cutoff", a.cutoff), ("--parallel-cutoff", a.parallel_cutoff)):
        positive(flag, value, " (Hz)")
        if value is not None and value < MIN_CUTOFF:
            ap.error(f"{flag} must be at least {MIN_CUTOFF:g} Hz, got {value:g}")
        if value is not None and value >= nyquist:
            ap.error(f"{flag} must be below the Nyquist frequency fs/2 = {nyquist:g} Hz, got {value:g}")
    if a.q_noise_deg is not None and not 0 <= a.q_noise_deg <= MAX_Q_NOISE_DEG:
        ap.error(f"--q-noise-deg must be from 0 to {MAX_Q_NOISE_DEG:g} (degrees), got {a.q_noise_deg:g}")
    if a.torque_noise is not None and not all(0 <= s <= MAX_TORQUE_NOISE for s in a.torque_noise):
        top = MAX_TORQUE_NOISE
        ap.error(f"--torque-noise must be two values from 0 to {top:g} N·m, got {a.torque_noise}")
    if a.counts is not None and a.counts < 1:
        ap.error(f"--counts must be a positive number of counts per revolution, got {a.counts}")
    if not 1 <= a.harmonics <= 20:
        ap.error(f"--harmonics must be from 1 to 20, got {a.harmonics}")
    if not 1 <= a.restarts <= MAX_RESTARTS:
        ap.error(f"--restarts must be from 1 to {MAX_RESTARTS}, got {a.restarts}")
    for flag, wanted in (("--dwh", a.dwh), (f"--estimator {a.estimator}", a.estimator in ("iv", "didim"))):
        if wanted and a.source != "closed_loop":
            ap.error(
                f"{flag} needs closed-loop data: add --source closed_loop (IV and DIDIM simulate the lab's "
                "PD tracking loop with each new estimate)"
            )
    if a.monte_carlo is not None and a.estimator in ("iv", "didim"):
        ap.error(
            f"--monte-carlo repeats the identification: with --estimator {a.estimator} every run would "
            "simulate the closed loop several times; use --estimator wls or ols"
        )
    if a.monte_carlo is not None and not 2 <= a.monte_carlo <= MAX_REPETITIONS:
        ap.error(
            f"--monte-carlo must be a number of repetitions from 2 to {MAX_REPETITIONS}, got {a.monte_carlo}"
        )
    if a.torque_limit is not None and not all(np.isfinite(v) and v > 0 for v in a.torque_limit):
        ap.error(f"--torque-limit must be two positive torques (N·m), got {a.torque_limit}")
    if not 0 <= a.spread < 1:
        ap.error(f"--spread must be in [0, 1) (0.2 = ±20 %), got {a.spread:g}")
    if not (np.isfinite(a.energy_interval) and 0 < a.energy_interval <= 1):
        ap.error(f"--energy-interval must be in (0, 1] s, got {a.energy_interval:g}")
    if a.trim is not None and not (np.isfinite(a.trim) and a.trim >= 0):
        ap.error(f"--trim must be zero or positive (s), got {a.trim:g}")
    if a.no_filter and (a.cutoff is not None or a.parallel != "both"):
        ap.error("--no-filter turns every filter off: it cannot be combined with --cutoff or --parallel")
    bandwidth = a.harmonics * a.base_frequency
    if bandwidth >= nyquist:
        ap.error(
            f"the trajectory's bandwidth, --harmonics × --base-frequency = {bandwidth:g} Hz, "
            f"must be below fs/2 = {nyquist:g} Hz"
        )


def config_from_args(a: argparse.Namespace) -> LabConfig:
    """The LabConfig the options describe (ValueError on what only the configs can check)."""
    changes: dict[str, object] = {"fs": a.fs, "duration": a.duration, "source": a.source}
    if a.q_noise_deg is not None:
        changes["q_noise"] = float(np.deg2rad(a.q_noise_deg))
    if a.torque_noise is not None:
        changes["torque_noise"] = tuple(a.torque_noise)
    if a.counts is not None:
        changes["counts"] = a.counts
    if a.no_quantisation:
        changes["counts"] = None
    measurement = MeasurementConfig.with_noise(a.noise, **changes)
    filters = _filters(a)
    optimiser = OptimiserConfig(
        harmonics=a.harmonics, base_frequency=a.base_frequency, criterion=a.criterion, restarts=a.restarts
    )
    limits = JointLimits(Gamma_max=None if a.torque_limit is None else tuple(a.torque_limit))
    return LabConfig(
        model=a.model,
        limits=limits,
        seed=a.seed,
        robot_seed=a.robot_seed,
        true_robot=a.true_robot,
        true_model=a.true_model,
        spread=a.spread,
        trajectory=a.trajectory,
        optimiser=optimiser,
        measurement=measurement,
        filters=filters,
        derivatives="exact" if a.exact_derivatives else "estimated",
        estimator=a.estimator,
        energy_interval=a.energy_interval,
        constrained=a.constrained,
    )


def _recording(ap: argparse.ArgumentParser, a: argparse.Namespace) -> int:
    """``--data``: the lab's steps on a recording."""
    from .recording import RecordingConfig, RecordingError, cross_validate, identify_recording, read_recording

    generated = (("--monte-carlo", a.monte_carlo), ("--csv", a.csv), ("--dwh", a.dwh or None))
    for flag, value in (*generated, ("--torque-limit", a.torque_limit)):
        if value is not None:
            ap.error(
                f"{flag} needs generated data; a recording (--data) has its own motion and no hidden truth"
            )
    for flag in ("l1", "n1", "n2"):
        if not (np.isfinite(getattr(a, flag)) and getattr(a, flag) > 0):
            ap.error(f"--{flag} must be positive, got {getattr(a, flag):g}")
    if not (np.isfinite(a.g) and a.g >= 0):
        ap.error(f"--g must be zero or positive (m/s²), got {a.g:g}")
    if a.estimator not in ("ols", "wls"):
        ap.error(
            f"--estimator {a.estimator} needs the lab's own controller and reference: "
            "use ols or wls with --data"
        )
    try:
        config = RecordingConfig(
            l1=a.l1, g=a.g, n1=a.n1, n2=a.n2, model=a.model, filters=_filters(a), estimator=a.estimator
        )
    except ValueError as exc:
        ap.error(str(exc))
    try:
        rec = read_recording(a.data)
    except RecordingError as exc:
        ap.error(f"--data {a.data}: {exc}")
    other = None
    if a.validate_on:
        try:
            other = read_recording(a.validate_on)
        except RecordingError as exc:
            ap.error(f"--validate-on {a.validate_on}: {exc}")
    try:
        result = identify_recording(rec, config)
        cross = None if other is None else cross_validate(result, other)
    except ValueError as exc:
        ap.error(f"--data {a.data}: {exc}")
    doc, text = result.as_json(), [result.table()]
    if cross is not None:
        ratio = [None if x is None else float(x) for x in cross.ratio]
        doc["validate_on"] = {
            "file": other.name if other else None,
            "validation_rms": list(cross.rms),
            "torque_noise": list(cross.noise_floor),
            "validation_ratio": ratio,
        }
        text.append(
            f"predicting {other.name if other else ''}: RMS {cross.rms[0]:.4g} / {cross.rms[1]:.4g} N·m "
            f"against its estimated torque noise {cross.noise_floor[0]:.3g} / {cross.noise_floor[1]:.3g} N·m"
        )
    if a.essential:
        from .essential import essential_parameters

        e = essential_parameters(result.system, weighted=a.estimator != "ols")
        doc["essential"] = e.as_json()
        text += ["", f"essential parameters: {e.summary()}"]
    print(json.dumps(doc, indent=2, ensure_ascii=False) if a.json else "\n".join(text))
    return 0


def _filters(a: argparse.Namespace) -> FilterConfig:
    if a.no_filter:
        return FilterConfig(
            filter_positions=False, parallel="none", decimate=not a.no_decimation, trim=a.trim
        )
    return FilterConfig(
        cutoff=a.cutoff,
        parallel_cutoff=a.parallel_cutoff,
        parallel=a.parallel,
        decimate=not a.no_decimation,
        trim=a.trim,
    )


def main(argv: Sequence[str] | None = None) -> int:
    ap = _parser()
    a = ap.parse_args(argv)
    if a.data is None and a.validate_on is not None:
        ap.error("--validate-on goes with --data")
    if a.data is not None:
        if a.no_filter and (a.cutoff is not None or a.parallel != "both"):
            ap.error("--no-filter turns every filter off: it cannot be combined with --cutoff or --parallel")
        for flag, value in (("--cutoff", a.cutoff), ("--parallel-cutoff", a.parallel_cutoff)):
            if value is not None and not (np.isfinite(value) and value > 0):
                ap.error(f"{flag} must be positive (Hz), got {value:g}")
        return _recording(ap, a)
    _check(ap, a)
    try:
        config = config_from_args(a)
    except ValueError as exc:  # a setting that does not fit the others: the user's to change
        ap.error(str(exc))
    try:
        result = run(config)
    except ValueError as exc:
        if config.limits.Gamma_max is not None and "torque limit" in str(exc):
            ap.error(f"--torque-limit: {exc}")
        ap.error(str(exc))
    except (FloatingPointError, OverflowError, RuntimeError) as exc:  # a simulation or a fit that failed
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except MemoryError:
        print("error: not enough memory for this run; lower --duration or --fs", file=sys.stderr)
        return 1
    if a.csv:
        try:
            write_csv(result.data, a.csv)
        except OSError as exc:
            print(f"error: cannot write --csv {a.csv}: {exc.strerror or exc}", file=sys.stderr)
            return 1
    doc, text = as_json(result), [table(result)]
    try:
        if a.essential:
            essential, reduced = essential_of(result)
            doc["essential"] = essential.as_json() | {"validation_rms": list(reduced.rms)}
            text += ["", f"essential parameters: {essential.summary()}"]
            full = result.validation.rms
            text += [
                f"  validation RMS: full {full[0]:.4g} / {full[1]:.4g} N·m, "
                f"reduced {reduced.rms[0]:.4g} / {reduced.rms[1]:.4g} N·m"
            ]
        if a.dwh:
            from .closed_loop_methods import compare

            comparison = compare(result)
            doc["closed_loop"] = comparison.as_json()
            doc["dwh"] = comparison.dwh.as_json()
            text += ["", "LS, IV and DIDIM on these closed-loop data (error % against the hidden truth):"]
            text += [comparison.table()]
        if a.monte_carlo is not None:
            mc = monte_carlo(config, a.monte_carlo, result.trajectory)
            doc["monte_carlo"] = mc.as_json()
            text += ["", f"Monte Carlo ({mc.seconds:.2f} s):", mc.table()]
    except (ValueError, FloatingPointError, RuntimeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if a.json:
        print(json.dumps(doc, indent=2, ensure_ascii=False))
    else:
        print("\n".join(text))
    return 0


if __name__ == "__main__":
    sys.exit(main())
