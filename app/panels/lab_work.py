"""The lab's heavy work, as a job for ``app.jobs``: the function a worker process runs, and what it returns.

Kept apart from the panel so that a worker imports only ``dynamics`` (not viser, not the other panels):
the panel submits :func:`lab_job`, the worker designs and runs, the panel shows the :class:`LabOutcome`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from dynamics.identification import (
    FourierTrajectory,
    LabConfig,
    LabResult,
    excitation_of,
    make_trajectory,
    run,
    sample_times,
)

from ..jobs import Progress

PLOT_POINTS = 400


def thin(*arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    """Every n-th sample, so that a plot gets about PLOT_POINTS of them (contiguous float64 for uPlot)."""
    step = max(1, len(arrays[0]) // PLOT_POINTS)
    return tuple(np.ascontiguousarray(a[::step], dtype=np.float64) for a in arrays)


def design_key(config: LabConfig) -> LabConfig:
    """What the designed trajectory depends on: the config without the knobs of later steps."""
    return replace(config, seed=0, robot_seed=0, estimator="wls", constrained=False)


@dataclass(frozen=True)
class LabOutcome:
    """What a lab job sends back: the designed trajectory (kept for the next run), what to show of it,
    and the pipeline's result (None for a design only)."""

    designed: FourierTrajectory
    trajectory: FourierTrajectory  # the designed one scaled by the amplitude knob: the one measured
    excitation: str
    plot: tuple[np.ndarray, ...]  # t, θ1 [deg], θ2 [deg], thinned
    result: LabResult | None


def lab_job(
    config: LabConfig,
    amplitude: float,
    designed: FourierTrajectory | None,
    design_only: bool,
    progress: Progress,
) -> LabOutcome:
    """The lab's heavy work, run by a job worker: design (unless ``designed`` is given), then run."""
    t = sample_times(config.measurement.duration, config.measurement.fs)
    if designed is None:
        designed = make_trajectory(config, t, progress)
    trajectory = designed.scaled((amplitude, amplitude))  # of the amplitude about q0; speeds follow
    q, qd, qdd = trajectory.evaluate(t)
    excitation = excitation_of(q, qd, qdd, config.robot, config.model).summary()
    plot = thin(t, np.rad2deg(q[:, 0]), np.rad2deg(q[:, 1]))
    result = None if design_only else run(config, trajectory=trajectory, progress=progress)
    return LabOutcome(designed, trajectory, excitation, plot, result)
