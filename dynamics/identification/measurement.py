"""Step 2: what the sensors of the "true" robot report along a trajectory.

- Positions: an incremental encoder on each motor, ``counts`` per motor revolution, seen through the
  gear n_j, so one count is 2π/(counts n_j) rad at the joint (4096 counts and 50:1 give 3.07e-5 rad,
  0.0018°); plus white noise of ``q_noise`` rad (electrical noise, backlash, flexibility).
- Torques: Γ from the motor currents, with white noise of ``torque_noise`` N·m on each joint.
- Sampling at ``fs`` Hz for ``duration`` s.

The torques come from the IDM along the reference (open loop, what the theory assumes) or from a
closed-loop simulation (``dynamics.identification.closed_loop``), where the arm only follows the
reference approximately. Defaults (the "standard" lab of the recipe): 1 kHz, 10 s, 4096 counts, 1e-3°,
0.05 N·m on joint 1 and 0.02 N·m on joint 2.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

from ..model.arrays import Array
from ..model.four_solids import Rotor2
from ..model.linear_models import model_spec
from ..model.params import Params
from .closed_loop import PDGains, track
from .trajectory import FourierTrajectory, sample_times
from .truth import TrueModel, check_true_model, true_torque

Source = Literal["idm", "closed_loop"]

# The noise levels of the recipe: (q noise in degrees, torque noise per joint in N·m).
NOISE_LEVELS: dict[str, tuple[float, tuple[float, float]]] = {
    "none": (0.0, (0.0, 0.0)),
    "standard": (1e-3, (0.05, 0.02)),
    "high": (1e-2, (0.2, 0.1)),
}


@dataclass(frozen=True)
class MeasurementConfig:
    """The sensors and the sampling; every knob of the measurement model, SI units (q_noise in rad).

    >>> MeasurementConfig(fs=0)
    Traceback (most recent call last):
    ...
    ValueError: fs must be a positive sampling rate in Hz, got 0
    """

    fs: float = 1000.0  # Hz
    duration: float = 10.0  # s
    counts: int | None = 4096  # encoder counts per motor revolution; None: no quantisation
    q_noise: float = float(np.deg2rad(1e-3))  # rad, standard deviation
    torque_noise: tuple[float, float] = (0.05, 0.02)  # N·m, standard deviation per joint
    source: Source = "idm"
    gains: PDGains = field(default_factory=PDGains)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.fs) and self.fs > 0):
            raise ValueError(f"fs must be a positive sampling rate in Hz, got {self.fs}")
        if not (np.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"duration must be a positive number of seconds, got {self.duration}")
        if self.duration * self.fs < 10:
            raise ValueError(
                f"duration × fs must give at least 10 samples, got {self.duration} s × {self.fs} Hz"
            )
        if self.counts is not None and (int(self.counts) != self.counts or self.counts < 1):
            raise ValueError(
                f"counts must be a positive whole number of counts per revolution, got {self.counts}"
            )
        if not (np.isfinite(self.q_noise) and self.q_noise >= 0):
            raise ValueError(f"q_noise must be a non-negative standard deviation in rad, got {self.q_noise}")
        noise = tuple(float(s) for s in self.torque_noise)
        if len(noise) != 2 or not all(np.isfinite(s) and s >= 0 for s in noise):
            raise ValueError(f"torque_noise must be two non-negative N·m values, got {self.torque_noise}")
        object.__setattr__(self, "torque_noise", noise)
        if self.source not in ("idm", "closed_loop"):
            raise ValueError(f"source must be 'idm' or 'closed_loop', got {self.source!r}")

    @classmethod
    def with_noise(cls, level: str, **changes: Any) -> MeasurementConfig:
        """The config at a level of the recipe: 'none' (no noise, no quantisation), 'standard', 'high'."""
        if level not in NOISE_LEVELS:
            raise ValueError(f"unknown noise level {level!r}; choose one of {', '.join(NOISE_LEVELS)}")
        q_deg, torque = NOISE_LEVELS[level]
        base = replace(cls(), q_noise=float(np.deg2rad(q_deg)), torque_noise=torque)
        if level == "none":
            base = replace(base, counts=None)
        return replace(base, **changes)


def quantisation_step(counts: int, p: Params) -> Array:
    """One encoder count seen at each joint, 2π / (counts n_j), rad; shape (2,).

    >>> quantisation_step(4096, Params()).round(10).tolist()
    [3.06796e-05, 3.06796e-05]
    """
    return 2 * np.pi / (counts * np.array([p.n1, p.n2]))


def quantise(q: Array, step: Array) -> Array:
    """q rounded to whole encoder counts (the encoder's zero at q = 0)."""
    return step * np.round(q / step)


@dataclass(frozen=True, eq=False)
class Measurements:
    """A generated data set: what the sensors said (``q``, ``Gamma``) and, for judging, the truth."""

    t: Array  # (N,), s
    q: Array  # (N, 2), rad: measured (quantised, noisy)
    Gamma: Array  # (N, 2), N·m: measured
    q_true: Array  # (N, 2), the motion that really happened (the reference in open loop)
    qd_true: Array
    qdd_true: Array
    Gamma_true: Array  # (N, 2), N·m: IDM of the true robot (the note's, or the four solids') along it
    reference: FourierTrajectory
    config: MeasurementConfig

    @property
    def fs(self) -> float:
        return self.config.fs


def measure(
    reference: FourierTrajectory,
    p: Params,
    config: MeasurementConfig,
    rng: np.random.Generator,
    model: str = "vertical_friction",
    true_model: TrueModel = "note",
    rotor: Rotor2 | None = None,
) -> Measurements:
    """Drive the true robot ``p`` along ``reference`` and record it with the sensors of ``config``.

    ``model`` chooses the physics of the data (a horizontal arm has g = 0, a frictionless one no
    friction), so that the data and the identified model agree; ``true_model`` whether the arm is the
    note's or the appendix's four solids (rotor 2 a solid of its own, ``rotor``).
    """
    spec = model_spec(model)
    check_true_model(true_model)
    four = (rotor or Rotor2()) if true_model == "appendix" else None
    t = sample_times(config.duration, config.fs)
    if config.source == "closed_loop":
        q, qd, qdd, Gamma = track(reference, p, t, config.gains, None, spec.gravity, spec.friction, four)
    else:
        q, qd, qdd = reference.evaluate(t)
        Gamma = true_torque(q, qd, qdd, p, true_model, spec.gravity, spec.friction, four)
    q_meas, Gamma_meas = sense(q, Gamma, p, config, rng)
    return Measurements(t, q_meas, Gamma_meas, q, qd, qdd, Gamma, reference, config)


def sense(
    q: Array, Gamma: Array, p: Params, config: MeasurementConfig, rng: np.random.Generator
) -> tuple[Array, Array]:
    """What the sensors report of a motion q and its torques Γ: quantised, noisy q and noisy Γ.

    The motion does not depend on the sensors' noise (the controller sees the true state), so a Monte
    Carlo run draws new readings of one motion with this alone.
    """
    q_meas = quantise(q, quantisation_step(config.counts, p)) if config.counts else q.copy()
    if config.q_noise > 0:
        q_meas = q_meas + rng.normal(0.0, config.q_noise, q.shape)
    Gamma_meas = Gamma + rng.standard_normal(Gamma.shape) * np.array(config.torque_noise)
    return q_meas, Gamma_meas
