"""DFKI's own model of their double pendulum, with their identified values: what it is, and no truth.

Their plant (``double_pendulum/model/plant.py`` of the repository named in ``double_pendulum``, the
"UnderactuatedLecture" formulas) writes, with their q1 = θ1 + π/2 (from hanging straight down), q2 = θ2:

    M11 = I1 + I2 + m2 l1² + 2 m2 l1 r2 cos q2 + gr² Ir + Ir,   M12 = I2 + m2 l1 r2 cos q2 - gr Ir,
    M22 = I2 + gr² Ir,   τ = M q̈ + C q̇ - G(q) + b q̇ + cf atan(100 q̇)

There is no m_j r_j² term: their I1, I2 are inertias about the joint axes, the note's zz1, zz2, and
their r_j m_j its mx_j. So their set, read in the note's standard parameters (``standard_parameters``),
has I2 = 0.0539 < m2 r2² = 0.0582 kg·m²: a negative inertia about G2, which ``check_consistency`` says.
Their friction cf·atan(100 q̇) saturates at cf·π/2, the note's Coulomb level Fs (cf itself is not).

``compare_on`` puts their model beside the lab's least-squares fit on one recording, on the same rows
(the lab's filters, parallel filtering and decimation): the torque each leaves unexplained.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..model.arrays import Array
from ..model.consistency import Consistency, check_consistency
from ..model.params import STANDARD_NAMES
from .double_pendulum import CONSTANTS
from .estimation import estimate
from .preprocessing import build_system, lowpass, trim_slice
from .recording import Recording, RecordingConfig, bandwidth_of, read_recording


@dataclass(frozen=True)
class TheirParameters:
    """Their ``identified_parameters_model_3.0.yml`` (SI units, their names)."""

    I1: float = 0.02671076499939512  # kg·m², link 1 about joint 1
    I2: float = 0.053878129629650884  # kg·m², link 2 about joint 2
    Ir: float = 9.937281205437459e-05  # kg·m², each rotor
    b1: float = 0.001  # N·m·s/rad
    b2: float = 0.001
    cf1: float = 0.093  # N·m: cf·atan(100 q̇)
    cf2: float = 0.078
    g: float = 9.81
    gr: float = 6.0
    l1: float = 0.2
    l2: float = 0.3  # m, link 2's length (for comparisons; the model needs r2 only)
    m1: float = 0.6416937799349799
    m2: float = 0.563935954099688
    r1: float = 0.2
    r2: float = 0.3212669909674605


def standard_parameters(theirs: TheirParameters | None = None) -> tuple[tuple[str, ...], Array]:
    """Their set as the note's standard parameters (``STANDARD_NAMES``): zz_j = I_j, mx_j = m_j r_j,
    Ia_j = Ir, Fs_j = cf_j π/2 (the saturation of their atan), Fv_j = b_j, no offsets.

    >>> names, K = standard_parameters()
    >>> round(float(K[names.index("Fs1")]), 3), round(float(K[names.index("Fs2")]), 3)
    (0.146, 0.123)
    """
    d = theirs or TheirParameters()
    values = {
        "zz1": d.I1, "mx1": d.m1 * d.r1, "m1": d.m1, "Ia1": d.Ir,
        "zz2": d.I2, "mx2": d.m2 * d.r2, "m2": d.m2, "Ia2": d.Ir,
        "Fs1": d.cf1 * math.pi / 2, "o1": 0.0, "Fv1": d.b1,
        "Fs2": d.cf2 * math.pi / 2, "o2": 0.0, "Fv2": d.b2,
    }  # fmt: skip
    return STANDARD_NAMES, np.array([values[n] for n in STANDARD_NAMES])


def their_consistency(theirs: TheirParameters | None = None) -> Consistency:
    """The lab's physical-consistency test on their set.

    >>> their_consistency().problems[0].split(":")[0]
    'zz2 - mx2²/m2 = 0.0539 - 0.0582 = -0.00433 kg·m² < 0'
    """
    names, K = standard_parameters(theirs)
    return check_consistency(names, K, (theirs or TheirParameters()).l1)


def their_torque(q: Array, qd: Array, qdd: Array, theirs: TheirParameters | None = None) -> Array:
    """Their plant's inverse dynamics in the note's angles (θ1 from the horizontal), N·m, shape (..., 2)."""
    d = theirs or TheirParameters()
    q1, q2 = q[..., 0] + np.pi / 2, q[..., 1]
    qd1, qd2 = qd[..., 0], qd[..., 1]
    qdd1, qdd2 = qdd[..., 0], qdd[..., 1]
    h = d.m2 * d.l1 * d.r2
    c, s = np.cos(q2), np.sin(q2)
    M11 = d.I1 + d.I2 + d.m2 * d.l1**2 + 2 * h * c + d.gr**2 * d.Ir + d.Ir
    M12 = d.I2 + h * c - d.gr * d.Ir
    M22 = d.I2 + d.gr**2 * d.Ir
    C1 = -2 * h * s * qd1 * qd2 - h * s * qd2**2
    C2 = h * s * qd1**2
    G1 = -d.g * (d.m1 * d.r1 * np.sin(q1) + d.m2 * (d.l1 * np.sin(q1) + d.r2 * np.sin(q1 + q2)))
    G2 = -d.g * d.m2 * d.r2 * np.sin(q1 + q2)
    F1 = d.b1 * qd1 + d.cf1 * np.arctan(100 * qd1)
    F2 = d.b2 * qd2 + d.cf2 * np.arctan(100 * qd2)
    return np.stack([M11 * qdd1 + M12 * qdd2 + C1 - G1 + F1, M12 * qdd1 + M22 * qdd2 + C2 - G2 + F2], axis=-1)


@dataclass(frozen=True)
class ModelComparison:
    """Torque left unexplained on one recording, per joint (N·m RMS), on the same filtered rows."""

    name: str
    theirs: tuple[float, float]  # their model, their values
    least_squares: tuple[float, float]  # the lab's fit (WLS) on the whole recording
    rows: int


def _rms(r: Array) -> tuple[float, float]:
    value = np.sqrt(np.mean(r**2, axis=0))
    return float(value[0]), float(value[1])


def compare_on(rec: Recording | str | Path, theirs: TheirParameters | None = None) -> ModelComparison:
    """Their model and the lab's least squares on one whole recording: the states from the lab's
    position filter, their torque and the measured one through the same parallel filter, decimated."""
    rec = rec if isinstance(rec, Recording) else read_recording(rec)
    c = CONSTANTS
    config = RecordingConfig(l1=c["l1"], g=c["g"], n1=c["n1"], n2=c["n2"])
    f = config.filters
    bandwidth = bandwidth_of(rec.q, rec.fs)
    fc, fp = f.cutoffs(bandwidth, rec.fs)
    system, states = build_system(
        rec.t, rec.q, rec.Gamma, rec.fs, bandwidth, config.constants, config.model, f
    )
    fit = estimate(system, "wls")
    keep = trim_slice(len(rec.t), rec.fs, f.trim_for(fc, fp))
    keep = slice(keep.start, keep.stop, f.decimation(rec.fs, fp))
    residual = lowpass(rec.Gamma - their_torque(*states, theirs), fp, rec.fs, f.order)[keep]
    fit_residual = (system.Y - system.W @ fit.K).reshape(2, -1).T
    return ModelComparison(rec.name, _rms(residual), _rms(fit_residual), len(residual))
