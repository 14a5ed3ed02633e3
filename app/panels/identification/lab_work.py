"""The lab's heavy work, as jobs for ``app.serving.jobs``: the functions a worker process runs, and
what they return.

Kept apart from the panels so that a worker imports only ``dynamics`` (not viser, not the other panels):
a panel submits :func:`lab_job` or :func:`recording_job` with plain, picklable arguments; the worker
designs, generates, identifies; the panel shows the outcome. Everything a panel shows of a trajectory
(its excitation, the limits it reaches, its plots) is computed here too: the server only lays it out.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from dynamics.identification import (
    FourierTrajectory,
    LabConfig,
    LabResult,
    excitation_of,
    make_trajectory,
    run,
    sample_times,
    violations,
)
from dynamics.identification.closed_loop_methods import Comparison, compare
from dynamics.identification.double_pendulum import RECORDINGS
from dynamics.identification.energy import INTERVAL
from dynamics.identification.monte_carlo import MonteCarlo, monte_carlo
from dynamics.identification.recording import (
    Recording,
    RecordingConfig,
    RecordingResult,
    cross_validate,
    identify_recording,
    parse_recording,
    read_recording,
)
from dynamics.identification.trajectory import binding_limits
from dynamics.identification.validation import Validation
from dynamics.model.text import N_

from ...serving.jobs import Progress

PLOT_POINTS = 400
LabJob = Literal["design", "run", "monte_carlo", "compare"]


def thin(*arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    """Every n-th sample, so that a plot gets about PLOT_POINTS of them (contiguous float64 for uPlot)."""
    step = max(1, len(arrays[0]) // PLOT_POINTS)
    return tuple(np.ascontiguousarray(a[::step], dtype=np.float64) for a in arrays)


def design_key(config: LabConfig) -> LabConfig:
    """What the designed trajectory depends on: the config without the knobs of later steps."""
    return replace(
        config, seed=0, robot_seed=0, estimator="wls", energy_interval=INTERVAL, constrained=False,
        true_model="note",
    )  # fmt: skip


@dataclass(frozen=True)
class TrajectoryView:
    """What the lab shows of a trajectory: its excitation (the headline, then the reasons), the limits it
    reaches and those it breaks (dynamics' messages, translated by the page that shows them), the
    angles' plot and the nominal torque's plot with its ±limit lines."""

    excitation: tuple[str, ...]
    binding: tuple[str, ...]
    broken: tuple[str, ...]
    angles: tuple[np.ndarray, ...]  # t, θ1 [deg], θ2 [deg]
    torques: tuple[np.ndarray, ...]  # t, Γ1, Γ2, +L1, −L1, +L2, −L2
    limited: bool  # whether there are torque limits to draw


def trajectory_view(config: LabConfig, trajectory: FourierTrajectory) -> TrajectoryView:
    t = sample_times(config.measurement.duration, config.measurement.fs)
    q, qd, qdd = trajectory.evaluate(t)
    ex = excitation_of(q, qd, qdd, config.robot, config.model)
    torque, limits = config.nominal_torque, config.limits
    G = torque(q, qd, qdd)
    L1, L2 = limits.Gamma_max if limits.Gamma_max is not None else (0.0, 0.0)
    lines = tuple(np.full(len(t), v) for v in (L1, -L1, L2, -L2))
    return TrajectoryView(
        (ex.headline(), *ex.reasons),
        tuple(b.text() for b in binding_limits(trajectory, limits, t, torque)),
        tuple(violations(trajectory, limits, t, torque)),
        thin(t, np.rad2deg(q[:, 0]), np.rad2deg(q[:, 1])),
        thin(t, G[:, 0], G[:, 1], *lines),
        limits.Gamma_max is not None,
    )


@dataclass(frozen=True)
class LabOutcome:
    """What a lab job sends back: the designed trajectory (kept for the next job), the one measured
    (scaled by the amplitude knob) and its view, and the job's own result."""

    designed: FourierTrajectory
    trajectory: FourierTrajectory
    view: TrajectoryView
    result: LabResult | None = None  # run, compare
    monte_carlo: MonteCarlo | None = None
    comparison: Comparison | None = None


def lab_job(
    config: LabConfig,
    amplitude: float,
    designed: FourierTrajectory | None,
    job: LabJob,
    repetitions: int,
    progress: Progress,
) -> LabOutcome:
    """The lab's heavy work, run by a job worker: design (unless ``designed`` is given), then the job.

    'design' stops there; 'run' identifies; 'monte_carlo' repeats the lab ``repetitions`` times with
    new noise; 'compare' identifies closed-loop data by LS, then IV and DIDIM, and the DWH test."""
    t = sample_times(config.measurement.duration, config.measurement.fs)
    if designed is None:
        designed = make_trajectory(config, t, progress)
    trajectory = designed.scaled((amplitude, amplitude))  # of the amplitude about q0; speeds follow
    done = LabOutcome(designed, trajectory, trajectory_view(config, trajectory))
    if job == "design":
        return done
    if job == "monte_carlo":
        return replace(done, monte_carlo=monte_carlo(config, repetitions, trajectory, progress=progress))
    if job == "compare":
        ls = replace(config, estimator="wls" if config.estimator not in ("ols", "wls") else config.estimator)
        result = run(ls, trajectory=trajectory, progress=lambda s, f: progress(s, 0.2 * f))
        comparison = compare(result, progress=lambda s, f: progress(s, 0.2 + 0.8 * f))
        return replace(done, result=result, comparison=comparison)
    return replace(done, result=run(config, trajectory=trajectory, progress=progress))


# -- a recording ---------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RecordingOutcome:
    recording: Recording
    result: RecordingResult
    cross: tuple[str, Validation] | None  # an example's estimate predicting the other example


# Where a recording comes from: one of the examples (its key), a file uploaded (its bytes and name), or
# one read before (its Recording).
RecordingSource = (
    tuple[Literal["example"], str]
    | tuple[Literal["upload"], tuple[bytes, str]]
    | tuple[Literal["loaded"], Recording]
)


def recording_job(source: RecordingSource, config: RecordingConfig, progress: Progress) -> RecordingOutcome:
    """Read a recording and identify it (``source``: see :data:`RecordingSource`)."""
    progress(N_("Reading the recording"), 0.0)
    if source[0] == "example":
        rec = read_recording(RECORDINGS[source[1]])
    elif source[0] == "upload":
        content, name = source[1]
        rec = parse_recording(content, name)  # a RecordingError (a ValueError) says what is wrong
    else:
        rec = source[1]
    progress(N_("Identifying"), 0.5)
    result = identify_recording(rec, config)
    names = {p.name: key for key, p in RECORDINGS.items()}
    key = names.get(result.recording.name)
    cross = None
    if key is not None:
        other = next(p for k, p in RECORDINGS.items() if k != key)
        cross = (other.name, cross_validate(result, read_recording(other)))
    return RecordingOutcome(rec, result, cross)
