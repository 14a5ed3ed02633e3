"""Exciting trajectories: finite Fourier series per joint, kept inside the joint limits.

Swevers, Ganseman, Tükel, De Schutter and Van Brussel, "Optimal robot excitation and identification",
IEEE Trans. Robotics and Automation 13(5), 1997: each joint follows

    qj(t)   = q0j + Σ_l  a_jl/(ωf l) sin(ωf l t) - b_jl/(ωf l) cos(ωf l t)
    qdj(t)  =       Σ_l  a_jl cos(ωf l t) + b_jl sin(ωf l t)
    qddj(t) =       Σ_l -a_jl ωf l sin(ωf l t) + b_jl ωf l cos(ωf l t)

with ωf = 2π f_base and l = 1 … L harmonics. Why this form: the trajectory is periodic (data can be
averaged over periods), its bandwidth is known exactly (L f_base, which sets the filter cutoffs), and
q̇, q̈ are analytic, so the excitation can be judged before any data exist.

q - q0, q̇ and q̈ are linear in (a, b): scaling one joint's coefficients by s scales all three by s. That
is how ``scale_to_limits`` brings any coefficients inside (or up to) the position, speed and
acceleration limits, checked on the sampling grid itself. A torque limit (``JointLimits.Gamma_max``,
for the nominal robot) then scales both joints down together: see ``torque_limits``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..model.arrays import Array
from ..model.text import Text
from .torque_limits import Binding, NominalTorque, check_feasible, common_factor


def _pair(value: npt.ArrayLike, name: str) -> tuple[float, float]:
    a = np.broadcast_to(np.asarray(value, dtype=np.float64), (2,))
    if not np.isfinite(a).all():
        raise ValueError(f"{name} must be finite, got {a.tolist()}")
    return float(a[0]), float(a[1])


@dataclass(frozen=True)
class JointLimits:
    """Joint limits checked on the sampling grid: q_min <= q <= q_max, |q̇| <= qd_max, |q̈| <= qdd_max,
    and, when ``Gamma_max`` is given, |Γ_j| <= Gamma_max_j for the nominal robot (N·m; None: no limit).

    Defaults for the small lab arm of ``Params``: ±2.5 rad (143°) on each joint so that link 2 does not
    fold onto link 1; 10 rad/s at the joint is 500 rad/s (4800 rpm) at the motor behind the 50:1
    gearhead; 100 and 150 rad/s² (5000 and 7500 rad/s² at the motors). Identification wants large
    accelerations: n2² Ia2 = 2.5e-3 kg·m² shows in Γ2 only through q̈2, against 0.02 N·m of noise.

    >>> JointLimits().qd_max
    (10.0, 10.0)
    >>> JointLimits(q_min=(1.0, -1.0), q_max=(0.0, 1.0))
    Traceback (most recent call last):
    ...
    ValueError: q_min must be below q_max for each joint, got q_min = [1.0, -1.0], q_max = [0.0, 1.0]
    >>> JointLimits(Gamma_max=(3.0, -1.0))
    Traceback (most recent call last):
    ...
    ValueError: Gamma_max must be positive, got [3.0, -1.0]
    """

    q_min: tuple[float, float] = (-2.5, -2.5)
    q_max: tuple[float, float] = (2.5, 2.5)
    qd_max: tuple[float, float] = (10.0, 10.0)
    qdd_max: tuple[float, float] = (100.0, 150.0)
    Gamma_max: tuple[float, float] | None = None  # N·m, for the nominal robot

    def __post_init__(self) -> None:
        for name in ("q_min", "q_max", "qd_max", "qdd_max"):
            object.__setattr__(self, name, _pair(getattr(self, name), name))
        if self.Gamma_max is not None:
            object.__setattr__(self, "Gamma_max", _pair(self.Gamma_max, "Gamma_max"))
            if min(self.Gamma_max) <= 0:
                raise ValueError(f"Gamma_max must be positive, got {list(self.Gamma_max)}")
        if not all(lo < hi for lo, hi in zip(self.q_min, self.q_max, strict=True)):
            raise ValueError(
                f"q_min must be below q_max for each joint, got q_min = {list(self.q_min)}, "
                f"q_max = {list(self.q_max)}"
            )
        for name in ("qd_max", "qdd_max"):
            if min(getattr(self, name)) <= 0:
                raise ValueError(f"{name} must be positive, got {list(getattr(self, name))}")

    @property
    def centre(self) -> Array:
        return (np.array(self.q_min) + np.array(self.q_max)) / 2


@dataclass(frozen=True, eq=False)
class FourierTrajectory:
    """q(t) of Swevers' finite Fourier series; ``a`` and ``b`` have shape (2, L) (rad/s), ``q0`` (2,) rad.

    >>> traj = FourierTrajectory(0.5, a=[[1.0], [0.0]], b=[[0.0], [0.0]])
    >>> q, qd, qdd = traj.evaluate(np.array([0.0, 1.0]))
    >>> qd[:, 0].round(12).tolist()  # a cosine of period 2 s
    [1.0, -1.0]
    >>> traj.bandwidth
    0.5
    """

    base_frequency: float  # Hz
    a: Array
    b: Array
    q0: Array = field(default_factory=lambda: np.zeros(2))

    def __post_init__(self) -> None:
        if not (np.isfinite(self.base_frequency) and self.base_frequency > 0):
            raise ValueError(f"base_frequency must be a positive number of Hz, got {self.base_frequency}")
        a = np.array(self.a, dtype=np.float64, ndmin=2)
        b = np.array(self.b, dtype=np.float64, ndmin=2)
        if a.ndim != 2 or a.shape[0] != 2 or a.shape != b.shape or a.shape[1] == 0:
            raise ValueError(f"a and b must both have shape (2, harmonics), got {a.shape} and {b.shape}")
        q0 = np.array(_pair(self.q0, "q0"))
        if not (np.isfinite(a).all() and np.isfinite(b).all()):
            raise ValueError("the Fourier coefficients a and b must be finite")
        for name, value in (("a", a), ("b", b), ("q0", q0)):
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        object.__setattr__(self, "base_frequency", float(self.base_frequency))

    @property
    def harmonics(self) -> int:
        return self.a.shape[1]

    @property
    def period(self) -> float:
        """1 / f_base, s."""
        return 1.0 / self.base_frequency

    @property
    def bandwidth(self) -> float:
        """Highest frequency present, Hz: the highest harmonic with a non-zero coefficient."""
        used = np.flatnonzero((self.a != 0).any(axis=0) | (self.b != 0).any(axis=0))
        return self.base_frequency * (int(used[-1]) + 1 if used.size else 0)

    def evaluate(self, t: npt.ArrayLike) -> tuple[Array, Array, Array]:
        """q, q̇, q̈ at the times ``t`` (s); each of shape (len(t), 2), rad, rad/s, rad/s²."""
        t = np.asarray(t, dtype=np.float64).reshape(-1)
        w = 2 * np.pi * self.base_frequency * np.arange(1, self.harmonics + 1)  # ωf l, (L,)
        phase = np.multiply.outer(t, w)  # (N, L)
        s, c = np.sin(phase), np.cos(phase)
        q = self.q0 + (s @ (self.a / w).T) - (c @ (self.b / w).T)
        qd = c @ self.a.T + s @ self.b.T
        qdd = -(s @ (self.a * w).T) + c @ (self.b * w).T
        return q, qd, qdd

    def scaled(self, factors: npt.ArrayLike) -> FourierTrajectory:
        """The same shape with joint j's coefficients multiplied by factors[j] (q0 kept)."""
        f = np.asarray(factors, dtype=np.float64).reshape(2, 1)
        return FourierTrajectory(self.base_frequency, self.a * f, self.b * f, self.q0)


def sample_times(duration: float, fs: float) -> Array:
    """The sampling grid t_k = k / fs, k = 0 … round(duration fs) - 1, s."""
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be a positive number of seconds, got {duration}")
    if not (np.isfinite(fs) and fs > 0):
        raise ValueError(f"fs must be a positive sampling rate in Hz, got {fs}")
    return np.arange(round(duration * fs)) / fs


def limit_ratios(q: Array, qd: Array, qdd: Array, q0: Array, limits: JointLimits) -> Array:
    """For each joint, the largest factor its motion about q0 can be scaled by and stay within limits.

    Shape (2,); a ratio below 1 means the samples break a limit. A joint that does not move gets inf.
    """
    with np.errstate(divide="ignore"):
        up = (np.array(limits.q_max) - q0) / np.max(q - q0, axis=0).clip(min=0)
        down = (q0 - np.array(limits.q_min)) / np.max(q0 - q, axis=0).clip(min=0)
        speed = np.array(limits.qd_max) / np.max(np.abs(qd), axis=0)
        accel = np.array(limits.qdd_max) / np.max(np.abs(qdd), axis=0)
    return np.min(np.stack([up, down, speed, accel]), axis=0)


def violations(
    traj: FourierTrajectory, limits: JointLimits, t: Array, torque: NominalTorque | None = None
) -> list[str]:
    """Every limit the trajectory breaks on the grid ``t``, in words (empty when it is feasible).

    The torque limits are checked with ``torque`` (default: the nominal robot ``NominalTorque()``).
    """
    q, qd, qdd = traj.evaluate(t)
    out = []
    if limits.Gamma_max is not None:
        G = np.abs((torque or NominalTorque())(q, qd, qdd)).max(axis=0)
        for j in range(2):
            bound = limits.Gamma_max[j]
            if G[j] > bound * (1 + 1e-9):
                out.append(
                    Text(
                        "|Γ{j}| of the nominal robot reaches {value:.4g} N·m, above Gamma_max = {bound:.4g} "
                        "N·m",
                        j=j + 1, value=G[j], bound=bound,
                    )
                )  # fmt: skip
    for j in range(2):
        checks = (
            ("q", q[:, j].max(), limits.q_max[j], "rad", "above q_max"),
            ("q", q[:, j].min(), limits.q_min[j], "rad", "below q_min"),
            ("|q̇", np.abs(qd[:, j]).max(), limits.qd_max[j], "rad/s", "above qd_max"),
            ("|q̈", np.abs(qdd[:, j]).max(), limits.qdd_max[j], "rad/s²", "above qdd_max"),
        )
        for what, value, bound, unit, side in checks:
            slack = 1e-9 * max(abs(bound), 1.0)
            broken = value < bound - slack if side == "below q_min" else value > bound + slack
            if broken:
                name = f"{what}{j + 1}" + ("|" if what.startswith("|") else "")
                fields = {"name": name, "value": value, "bound": bound, "unit": unit}
                if side == "below q_min":
                    out.append(
                        Text("{name} reaches {value:.4g} {unit}, below q_min = {bound:.4g} {unit}", **fields)
                    )
                else:
                    limit = side.removeprefix("above ")
                    out.append(
                        Text(
                            "{name} reaches {value:.4g} {unit}, above {limit} = {bound:.4g} {unit}",
                            limit=limit,
                            **fields,
                        )
                    )
    return out


def scale_to_limits(
    traj: FourierTrajectory, limits: JointLimits, t: Array, torque: NominalTorque | None = None
) -> FourierTrajectory:
    """The trajectory with each moving joint scaled until its first limit is just reached on ``t``;
    then, with torque limits, both joints scaled down together until the nominal torque fits
    (``torque``: default ``NominalTorque()``).

    Raises if q0 itself lies outside the position limits, or holding the arm at q0 already takes more
    than a torque limit (no scaling can fix either).

    >>> t = sample_times(5.0, 100.0)
    >>> traj = scale_to_limits(FourierTrajectory(0.2, [[1.0], [1.0]], [[0.0], [0.0]]), JointLimits(), t)
    >>> violations(traj, JointLimits(), t)
    []
    """
    lo, hi = np.array(limits.q_min), np.array(limits.q_max)
    if ((traj.q0 <= lo) | (traj.q0 >= hi)).any():
        raise ValueError(
            Text("q0 = {q0} rad must lie strictly inside the position limits", q0=str(traj.q0.tolist()))
        )
    q, qd, qdd = traj.evaluate(t)
    ratio = limit_ratios(q, qd, qdd, traj.q0, limits)
    scaled = traj.scaled(np.where(np.isfinite(ratio), ratio * (1 - 1e-9), 1.0))
    if limits.Gamma_max is None:
        return scaled
    torque = torque or NominalTorque()
    check_feasible(traj.q0, limits.Gamma_max, torque)
    q, qd, qdd = scaled.evaluate(t)
    s = common_factor(scaled.q0, q - scaled.q0, qd, qdd, limits.Gamma_max, torque)
    return scaled.scaled([s, s])


def binding_limits(
    traj: FourierTrajectory,
    limits: JointLimits,
    t: Array,
    torque: NominalTorque | None = None,
    tolerance: float = 1e-6,
) -> tuple[Binding, ...]:
    """The limits the trajectory reaches on ``t`` (within ``tolerance``, relative): what stops it
    from being larger. A joint scaled to its limits reaches at least one; under a torque limit, that
    torque limit instead.
    """
    q, qd, qdd = traj.evaluate(t)
    out = []
    G = (torque or NominalTorque())(q, qd, qdd) if limits.Gamma_max is not None else None
    for j in range(2):
        reached = [
            ("q_max", q[:, j].max(), limits.q_max[j], "rad"),
            ("q_min", q[:, j].min(), limits.q_min[j], "rad"),
            ("qd_max", np.abs(qd[:, j]).max(), limits.qd_max[j], "rad/s"),
            ("qdd_max", np.abs(qdd[:, j]).max(), limits.qdd_max[j], "rad/s²"),
        ]
        if G is not None and limits.Gamma_max is not None:
            reached.append(("Gamma_max", np.abs(G[:, j]).max(), limits.Gamma_max[j], "N·m"))
        for quantity, value, bound, unit in reached:
            if abs(value - bound) <= tolerance * max(abs(bound), 1.0):
                out.append(Binding(j + 1, quantity, float(value), float(bound), unit))
    return tuple(out)


def random_trajectory(
    rng: np.random.Generator,
    t: Array,
    harmonics: int = 5,
    base_frequency: float = 0.5,
    limits: JointLimits | None = None,
    torque: NominalTorque | None = None,
) -> FourierTrajectory:
    """Random Gaussian coefficients, scaled to the limits: what one gets without optimising.

    The coefficients fall off as 1/l, so that each harmonic adds about as much to q̈ (a ωf l) and the
    slow ones still move the joint far (a / (ωf l) in q).
    """
    limits = limits or JointLimits()
    if harmonics < 1:
        raise ValueError(f"harmonics must be at least 1, got {harmonics}")
    scale = 1.0 / np.arange(1, harmonics + 1)
    a = rng.standard_normal((2, harmonics)) * scale
    b = rng.standard_normal((2, harmonics)) * scale
    return scale_to_limits(FourierTrajectory(base_frequency, a, b, limits.centre), limits, t, torque)


POOR_KINDS = ("single_sine", "one_joint_still", "one_sign_speeds")


def poor_trajectory(
    kind: str,
    t: Array,
    limits: JointLimits | None = None,
    base_frequency: float = 0.5,
    torque: NominalTorque | None = None,
) -> FourierTrajectory:
    """A trajectory that excites badly on purpose, for the lesson on why excitation matters.

    - 'single_sine': one sine per joint, both at ``base_frequency``: every q̇ and q̈ is then a combination
      of sin ωt and cos ωt, so the inertial and viscous columns are dependent (the rank is lost);
    - 'one_joint_still': joint 2 does not move (its inertia and friction columns vanish);
    - 'one_sign_speeds': less than half a period of harmonics 1 and 3 over the whole record, so that
      both speeds stay positive (sgn(q̇j) is then the constant column and Fs_j, o_j merge).
    """
    limits = limits or JointLimits()
    if kind == "single_sine":
        traj = FourierTrajectory(
            base_frequency, np.array([[1.0], [0.7]]), np.array([[0.0], [0.5]]), limits.centre
        )
    elif kind == "one_joint_still":
        a = np.array([[1.0, 0.5, 0.3], [0.0, 0.0, 0.0]])
        b = np.array([[0.2, -0.4, 0.3], [0.0, 0.0, 0.0]])
        traj = FourierTrajectory(base_frequency, a, b, limits.centre)
    elif kind == "one_sign_speeds":
        # q̇ = B1 sin x + B3 sin 3x = sin x (B1 + 3 B3 - 4 B3 sin² x) > 0 for x in (0, π) when
        # -B1/3 <= B3 <= B1; x = ωt + φ runs over [φ, π - φ] during the record.
        duration = float(t[-1] - t[0]) + (float(t[1] - t[0]) if len(t) > 1 else 0.0)
        eps = 0.05
        w = np.pi / (duration * (1 + 2 * eps))
        phi = w * duration * eps
        B = np.array([[1.0, 0.3], [0.8, -0.2]])  # (B1, B3) per joint
        # B sin(l(ωt + φ)) = B cos(lφ) sin(lωt) + B sin(lφ) cos(lωt): Swevers' b and a.
        a = np.zeros((2, 3))
        b = np.zeros((2, 3))
        for col, harmonic in ((0, 1), (1, 3)):
            a[:, harmonic - 1] = B[:, col] * np.sin(harmonic * phi)
            b[:, harmonic - 1] = B[:, col] * np.cos(harmonic * phi)
        traj = FourierTrajectory(w / (2 * np.pi), a, b, limits.centre)
        q, *_ = traj.evaluate(t)
        # Centre the sweep in the range, so that the scaling can use all of it.
        traj = FourierTrajectory(traj.base_frequency, a, b, 2 * limits.centre - (q.max(0) + q.min(0)) / 2)
    else:
        raise ValueError(f"unknown poor trajectory {kind!r}; choose one of {', '.join(POOR_KINDS)}")
    return scale_to_limits(traj, limits, t, torque)
