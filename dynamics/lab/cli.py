"""The control lab from the command line: ``python -m dynamics.control``.

Simulates the lab's arm tracking a reference under one controller (or all four with ``--compare``) and
prints the tracking error, the torque and the time at the motors' limits per joint, or with ``--json``
one JSON object. Defaults: computed torque with the true model, ω = 100 rad/s, ζ = 1, friction
compensated, the identification lab's optimised Fourier trajectory (designed first, a few seconds),
10 s at 1 kHz.

    python -m dynamics.control --compare
    python -m dynamics.control --model identified --seed 0         # runs the identification lab first
    python -m dynamics.control --model perturbed --perturb 20 --parameter Ja
    python -m dynamics.control --controller pd --kp 300 40 --kv 6 1 --reference sinusoid --json
    python -m dynamics.control --delay --omega 700                   # what breaks: it diverges

Bad options print a message naming the option and exit with status 2; a run that diverges says when,
and exits with status 1.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence

import numpy as np

from ..control.controllers import CONTROLLERS, Controller
from ..control.gains import GAIN_MAX, OMEGA_MAX, Gains
from ..control.reference import Sinusoid
from ..control.simulate import RATE_RANGE, Hardware, Run
from ..simulation import SimulationError
from .control import (
    BASE_NAMES,
    MODELS,
    PERCENT_MAX,
    REFERENCES,
    LabSettings,
    identified_model,
    lab_arm,
    run_lab,
)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m dynamics.control",
        description="Track a reference with the 2R arm under a controller that uses (or not) its model.",
    )
    g = ap.add_argument_group("controller")
    g.add_argument(
        "--controller", default="computed_torque", choices=list(CONTROLLERS), help="(default %(default)s)"
    )
    g.add_argument(
        "--compare", action="store_true", help="run all four controllers and print them side by side"
    )
    g.add_argument(
        "--omega", type=float, default=100.0, help="natural frequency of the error, rad/s (default 100)"
    )
    g.add_argument("--zeta", type=float, default=1.0, help="damping ratio (default 1: critical)")
    g.add_argument(
        "--kp", type=float, nargs=2, metavar=("KP1", "KP2"), help="gains instead of ω, ζ (with --kv)"
    )
    g.add_argument("--kv", type=float, nargs=2, metavar=("KV1", "KV2"), help="derivative gains (with --kp)")
    g.add_argument("--no-friction-compensation", action="store_true", help="leave friction to the PD")
    g.add_argument(
        "--no-zoh-feedforward", action="store_true", help="ask for q̈_r(t_k), not its mean over the period"
    )
    g = ap.add_argument_group("the model the controller believes")
    g.add_argument("--model", default="true", choices=list(MODELS), help="(default %(default)s)")
    g.add_argument("--perturb", type=float, default=20.0, help="perturbation, %% (default 20)")
    g.add_argument(
        "--parameter", default="all", choices=["all", *BASE_NAMES], help="which base parameter to perturb"
    )
    g.add_argument("--perturb-seed", type=int, default=0, help="seed of the perturbation's signs (default 0)")
    g.add_argument(
        "--seed", type=int, default=0, help="the lab's robot, and the identification's noise (default 0)"
    )
    g = ap.add_argument_group("hardware")
    g.add_argument("--rate", type=float, default=1000.0, help="control updates per second, Hz (default 1000)")
    g.add_argument("--substeps", type=int, default=1, help="RK4 steps per control period (default 1)")
    g.add_argument("--delay", action="store_true", help="apply each torque one period late")
    g.add_argument("--counts", type=int, help="encoder counts per motor revolution (default: exact sensors)")
    g.add_argument("--saturation", type=float, nargs=2, metavar=("G1", "G2"), help="motor limits, N·m")
    g = ap.add_argument_group("reference")
    g.add_argument("--reference", default="fourier", choices=list(REFERENCES), help="(default %(default)s)")
    g.add_argument(
        "--centre-deg", type=float, nargs=2, default=(0.0, 30.0), help="sinusoid's centre, degrees"
    )
    g.add_argument(
        "--amplitude-deg", type=float, nargs=2, default=(45.0, 45.0), help="sinusoid's amplitude, degrees"
    )
    g.add_argument("--frequency", type=float, nargs=2, default=(0.5, 0.7), help="sinusoid's frequency, Hz")
    g.add_argument("--duration", type=float, default=10.0, help="s (default 10)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    return ap


def _check(ap: argparse.ArgumentParser, a: argparse.Namespace) -> None:
    """The checks whose message must name the option."""

    def finite(flag: str, values: Sequence[float]) -> None:
        if not all(math.isfinite(v) for v in values):
            ap.error(f"{flag} must be finite numbers, got {list(values)}")

    if (a.kp is None) != (a.kv is None):
        ap.error("--kp and --kv go together: give both gains (or neither, for ω and ζ)")
    for flag, values in (("--kp", a.kp), ("--kv", a.kv)):
        if values is not None:
            finite(flag, values)
            if min(values) < 0 or max(values) > GAIN_MAX:
                ap.error(f"{flag} must be two gains between 0 and {GAIN_MAX:g}, got {values}")
    if not (math.isfinite(a.omega) and 0 < a.omega <= OMEGA_MAX):
        ap.error(f"--omega must be a natural frequency in (0, {OMEGA_MAX:g}] rad/s, got {a.omega:g}")
    if not (math.isfinite(a.zeta) and 0 <= a.zeta <= 10):
        ap.error(f"--zeta must be a damping ratio in [0, 10], got {a.zeta:g}")
    if not (math.isfinite(a.perturb) and abs(a.perturb) <= PERCENT_MAX):
        ap.error(f"--perturb must be within ±{PERCENT_MAX:g} %, got {a.perturb:g}")
    lo, hi = RATE_RANGE
    if not (math.isfinite(a.rate) and lo <= a.rate <= hi):
        ap.error(f"--rate must be in [{lo:g}, {hi:g}] Hz, got {a.rate:g}")
    if not 1 <= a.substeps <= 100:
        ap.error(f"--substeps must be from 1 to 100, got {a.substeps}")
    if a.counts is not None and a.counts < 1:
        ap.error(f"--counts must be a positive number of counts per revolution, got {a.counts}")
    if a.saturation is not None:
        finite("--saturation", a.saturation)
        if min(a.saturation) <= 0:
            ap.error(f"--saturation must be two positive torques (N·m), got {a.saturation}")
    if not (math.isfinite(a.duration) and 0 < a.duration <= 60):
        ap.error(f"--duration must be in (0, 60] s, got {a.duration:g}")
    for flag in ("--seed", "--perturb-seed"):
        value = getattr(a, flag[2:].replace("-", "_"))
        if not 0 <= value < 2**31:
            ap.error(f"{flag} must be a whole number from 0 to 2³¹ - 1, got {value}")
    for flag, values in (("--centre-deg", a.centre_deg), ("--amplitude-deg", a.amplitude_deg)):
        finite(flag, values)
        if max(abs(v) for v in values) > 360:
            ap.error(f"{flag} must be within ±360°, got {list(values)}")
    finite("--frequency", a.frequency)
    if min(a.amplitude_deg) < 0 or min(a.frequency) < 0 or max(a.frequency) > 20:
        ap.error("--amplitude-deg must be >= 0 and --frequency within [0, 20] Hz")


def settings_from_args(a: argparse.Namespace, kind: str) -> LabSettings:
    """The LabSettings the options describe, for the controller ``kind``."""
    gains = Gains(tuple(a.kp), tuple(a.kv)) if a.kp is not None else None
    controller = Controller(
        kind,
        omega=a.omega,
        zeta=a.zeta,
        gains=gains,
        friction_compensation=not a.no_friction_compensation,
        zoh_feedforward=not a.no_zoh_feedforward,
    )
    hardware = Hardware(
        rate=a.rate,
        substeps=a.substeps,
        delay=a.delay,
        counts=a.counts,
        saturation=None if a.saturation is None else tuple(a.saturation),
    )
    sinusoid = Sinusoid(
        tuple(np.deg2rad(a.centre_deg)), tuple(np.deg2rad(a.amplitude_deg)), tuple(a.frequency)
    )
    return LabSettings(
        controller=controller,
        model=a.model,
        percent=a.perturb,
        parameter=a.parameter,
        perturbation_seed=a.perturb_seed,
        seed=a.seed,
        reference=a.reference,
        sinusoid=sinusoid,
        duration=a.duration,
        hardware=hardware,
    )


def table(runs: list[Run]) -> str:
    """The runs as a readable table: one row per run, joint 1 and joint 2 side by side."""
    first = runs[0]
    hw = first.hardware
    extras = [f"{hw.rate:g} Hz"]
    if hw.delay:
        extras.append("one period late")
    if hw.counts:
        extras.append(f"{hw.counts} counts/rev")
    if hw.saturation:
        extras.append(f"limits {hw.saturation[0]:g}, {hw.saturation[1]:g} N·m")
    lines = [
        f"model: {first.label}; {len(first.t) * hw.dt:g} s, {', '.join(extras)}",
        f"{'controller':<34} {'RMS error [rad]':>22} {'max error [rad]':>22} {'RMS Γ [N·m]':>16}"
        f" {'saturated [s]':>14} {'simulated':>10}",
    ]

    def pair(x: np.ndarray, fmt: str) -> str:
        return f"{x[0]:{fmt}} {x[1]:{fmt}}"

    for r in runs:
        lines.append(
            f"{r.controller.title:<34} {pair(r.rms_error, '10.3e'):>22} {pair(r.max_error, '10.3e'):>22}"
            f" {pair(r.rms_torque, '7.3f'):>16} {pair(r.saturated_s, '6.2f'):>14} {r.seconds * 1e3:7.1f} ms"
        )
    gains = ", ".join(f"{r.controller.kind}: Kp {r.gains.Kp[0]:.4g}, {r.gains.Kp[1]:.4g}" for r in runs)
    lines.append(f"gains (joint 1, 2) -- {gains}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    ap = _parser()
    a = ap.parse_args(argv)
    _check(ap, a)
    kinds = list(CONTROLLERS) if a.compare else [a.controller]
    try:
        all_settings = [settings_from_args(a, kind) for kind in kinds]
        estimate, arm = identified_model(a.seed) if a.model == "identified" else (None, lab_arm(a.seed))
        runs = [run_lab(s, estimate, arm) for s in all_settings]
    except SimulationError as exc:  # a loop that diverged: the settings are legal, the result is not
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except ValueError as exc:  # a setting that does not fit the others, or a model no arm could have
        ap.error(str(exc))
    if a.json:
        out = runs[0].summary() if len(runs) == 1 else {"runs": [r.summary() for r in runs]}
        print(json.dumps(out, indent=2, ensure_ascii=False))
    else:
        print(table(runs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
