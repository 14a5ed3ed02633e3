"""The closed-loop simulation: a controller drives an arm along a reference, integrated with the direct model.

One simulator for everything that closes the loop: the control lab, the identification lab's
closed-loop data (``dynamics.identification.closed_loop``) and the released arm of the motion player
(``dynamics.control.release``). Per control period of 1/``rate`` s: the sensors read the arm, the
law computes Γ (``dynamics.control.controllers``), Γ is held (zero-order hold) while fourth-order
Runge-Kutta integrates q̈ = H⁻¹(Γ - C q̇ - G - F), eq. (2), over ``substeps`` steps. The loop runs
compiled (``dynamics.control._loop``); here the inputs are checked and prepared and the results
assembled.

The arm and the controller's belief are each a ``Params`` or a ``LinearArm`` (base parameters K̂). A
prepared ``ClosedLoop`` runs many arms and beliefs on one reference at the cost of the loop alone: what
Monte Carlo studies and closed-loop identification (simulating with the current estimate) need.

A run that diverges (speeds beyond ``MAX_SPEED``) stops there with a ``SimulationError`` that says when.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import numpy.typing as npt

from ..model.arrays import Array
from ..model.params import Params
from ..model.text import Text
from ..simulation import MAX_SPEED, SimulationError
from .arms import (
    ArmLike,
    LinearArm,
    ParamTuple,
    arm_breakdown,
    arm_ddm,
    arm_idm,
    four_solids,
    note_form,
    param_tuple,
    split_friction,
)
from .arms import standard_vector as _standard_vector
from .controllers import Controller
from .gains import Gains
from .reference import Reference

MAX_PERIODS = 2_000_000  # control periods in one run: 200 s at 10 kHz, ~0.5 s of work
RATE_RANGE = (10.0, 100_000.0)  # Hz


@dataclass(frozen=True)
class Hardware:
    """The controller's computer and the motors: what a real loop adds to the ideal one.

    - ``rate``: control updates per second (Hz); Γ is held between updates (zero-order hold);
    - ``substeps``: RK4 steps of the arm per control period (the integration, not the controller);
    - ``delay``: Γ applied one period late (the time to compute it);
    - ``counts``: encoder counts per motor revolution, seen through the gear (2π/(counts n_j) rad at
      the joint); the speed is then the backward difference of the counted positions. None: the
      controller reads the exact state;
    - ``saturation``: the largest |Γ_j| each motor gives, N·m (None: no limit).

    >>> Hardware(rate=0)
    Traceback (most recent call last):
    ...
    ValueError: rate must be a control rate in [10, 100000] Hz, got 0
    """

    rate: float = 1000.0
    substeps: int = 1
    delay: bool = False
    counts: int | None = None
    saturation: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        lo, hi = RATE_RANGE
        if not (isinstance(self.rate, int | float) and math.isfinite(self.rate) and lo <= self.rate <= hi):
            raise ValueError(
                Text(
                    "rate must be a control rate in [{lo:g}, {hi:g}] Hz, got {rate:g}",
                    lo=lo,
                    hi=hi,
                    rate=self.rate,
                )
            )
        if int(self.substeps) != self.substeps or not 1 <= self.substeps <= 100:
            raise ValueError(Text("substeps must be a whole number from 1 to 100, got {n}", n=self.substeps))
        object.__setattr__(self, "substeps", int(self.substeps))
        if self.counts is not None and (int(self.counts) != self.counts or not 1 <= self.counts <= 10**9):
            raise ValueError(
                Text("counts must be a whole number of counts per revolution, got {n}", n=self.counts)
            )
        if self.saturation is not None:
            try:
                sat = tuple(float(v) for v in self.saturation)
            except (TypeError, ValueError):
                sat = ()
            if len(sat) != 2 or not all(math.isfinite(v) and v > 0 for v in sat):
                raise ValueError(
                    Text(
                        "saturation must be two positive torques (N·m, joint 1 and 2), got {value}",
                        value=self.saturation,
                    )
                )
            object.__setattr__(self, "saturation", sat)

    @property
    def dt(self) -> float:
        """The control period, s."""
        return 1.0 / self.rate


@dataclass(frozen=True, eq=False)
class Run:
    """One closed-loop run, sampled at the control instants t_k (each array (n, 2) unless said).

    ``Gamma[k]`` is the torque applied over [t_k, t_k+1); ``qdd[k]`` the acceleration it gives at t_k,
    so that ``parts`` (the arm's IDM split in four, eq. (24)) add up to ``Gamma``.
    """

    t: Array  # (n,), s
    q: Array
    qd: Array
    Gamma: Array  # N·m, applied
    q_ref: Array
    qd_ref: Array
    qdd_ref: Array
    saturated: npt.NDArray[np.bool_]  # (n, 2): the motor's limit cut the torque
    seconds: float  # wall time of the simulation itself (the compiled loop)
    controller: Controller
    gains: Gains
    hardware: Hardware
    label: str
    arm: ParamTuple = field(repr=False)
    four_solids: bool = False  # the arm is the appendix's four solids (dynamics.model.four_solids)
    note_arm: ParamTuple | None = field(default=None, repr=False)  # its note form, for the parts

    @cached_property
    def qdd(self) -> Array:
        """q̈ at t_k under Γ_k, from the arm's direct model (rad/s²)."""
        return arm_ddm(self.arm, self.q, self.qd, self.Gamma, self.four_solids)

    @property
    def error(self) -> Array:
        """e = q_r - q, rad."""
        return self.q_ref - self.q

    @property
    def rms_error(self) -> Array:
        """RMS of e per joint, rad; shape (2,)."""
        return np.sqrt(np.mean(self.error**2, axis=0))

    @property
    def max_error(self) -> Array:
        """max |e| per joint, rad."""
        return np.abs(self.error).max(axis=0)

    @property
    def rms_torque(self) -> Array:
        """RMS of Γ per joint, N·m."""
        return np.sqrt(np.mean(self.Gamma**2, axis=0))

    @property
    def saturated_s(self) -> Array:
        """Time each motor spent at its limit, s."""
        return self.saturated.sum(axis=0) * self.hardware.dt

    @cached_property
    def parts(self) -> dict[str, Array]:
        """The applied torque split as the arm's IDM splits it: inertial, coriolis, gravity, friction.

        The four solids' torque is the note's IDM with the primed parameters, term by term, so its
        parts are those of that note form."""
        return arm_breakdown(self.note_arm or self.arm, self.q, self.qd, self.qdd)

    def summary(self) -> dict[str, Any]:
        """The run's figures as plain JSON-ready data (per joint lists, SI units)."""
        return {
            "controller": self.controller.kind,
            "model": self.label,
            "rms_error": self.rms_error.tolist(),
            "max_error": self.max_error.tolist(),
            "rms_torque": self.rms_torque.tolist(),
            "saturated_s": self.saturated_s.tolist(),
            "seconds": self.seconds,
            "Kp": list(self.gains.Kp),
            "Kv": list(self.gains.Kv),
            "rate": self.hardware.rate,
            "duration": float(len(self.t) * self.hardware.dt),
        }


_LAW = {"pd": 0, "pd_feedforward": 0, "pd_gravity": 1, "computed_torque": 2}


_loaded: list = []


def _kernel():
    """The compiled loop, imported (numba) on the first run only and loaded by a run of two periods,
    so that the wall time of a run is the simulation's own, not the loading of machine code."""
    if not _loaded:
        from . import _loop

        _loaded.append(_loop)
        arm = param_tuple(Params())
        integrate(arm, np.zeros(4), 2, 1e-3)
    return _loaded[0]


def integrate(
    arm: ParamTuple,
    x0: Array,
    n: int,
    dt: float,
    *,
    substeps: int = 1,
    four: bool = False,
    law: int = 0,
    belief: ParamTuple | None = None,
    K_model: Array | None = None,
    K_friction: Array | None = None,
    friction_compensation: bool = False,
    gains: Gains | None = None,
    saturation: tuple[float, float] | None = None,
    reference: tuple[Array, Array, Array] | None = None,
    ff: Array | None = None,
    delay: bool = False,
    encoder: Array | None = None,
) -> tuple[Array, Array, npt.NDArray[np.bool_], int]:
    """The compiled loop over ``n`` periods of ``dt`` s: states (n + 1, 4), Γ (n, 2), saturated (n, 2),
    and the period at which the speeds ran away (-1 when none did; the arrays hold what came before).
    ``four``: ``arm`` holds the four solids of the appendix (``arms.four_solids``).

    With the defaults the torque is ``ff`` (zero when None): the arm in open loop.
    """
    zeros = np.zeros((n, 2))
    q_ref, qd_ref, qdd_ref = reference if reference is not None else (zeros, zeros, zeros)
    g = gains or Gains((0.0, 0.0), (0.0, 0.0))
    K0 = np.zeros(14)
    xs, Gs = np.zeros((n + 1, 4)), np.zeros((n, 2))
    saturated = np.zeros((n, 2), dtype=np.bool_)
    with np.errstate(all="ignore"):
        diverged = _kernel().run(
            law,
            arm,
            bool(four),
            belief if belief is not None else arm,
            K0 if K_model is None else K_model,
            K0 if K_friction is None else K_friction,
            bool(friction_compensation),
            np.array(g.Kp),
            np.array(g.Kv),
            np.full(2, np.inf) if saturation is None else np.array(saturation, dtype=np.float64),
            np.ascontiguousarray(q_ref, dtype=np.float64),
            np.ascontiguousarray(qd_ref, dtype=np.float64),
            np.ascontiguousarray(qdd_ref, dtype=np.float64),
            np.ascontiguousarray(zeros if ff is None else ff, dtype=np.float64),
            float(dt),
            int(substeps),
            bool(delay),
            np.zeros(2) if encoder is None else np.asarray(encoder, dtype=np.float64),
            np.asarray(x0, dtype=np.float64),
            MAX_SPEED,
            xs,
            Gs,
            saturated,
        )
    return xs, Gs, saturated, int(diverged)


def check_arm(arm: ArmLike) -> None:
    """Refuse an arm that cannot exist (H(q) not positive definite...): it cannot be integrated."""
    if isinstance(arm, LinearArm):
        found = arm.problems()
        if found:
            raise ValueError(Text("this arm cannot be simulated: {problems}", problems="; ".join(found)))
    elif not isinstance(arm, Params) and not four_solids(arm):
        raise TypeError(
            f"an arm is a dynamics.Params, a LinearArm or a FourSolidArm, got {type(arm).__name__}"
        )


class ClosedLoop:
    """A reference, a controller and the hardware, prepared once; ``run`` simulates any arm and belief.

    ``t0`` is the first control instant; ``start`` the arm's initial (q, q̇), by default the reference's
    (the arm starts on it); ``gravity`` off is the horizontal plane, ``friction`` off drops eq. (24)'s
    friction, for the arm and the belief alike. Gains from ω and ζ are set once, on ``tuning`` (by
    default the catalogue arm ``Params()``, what a designer knows before any identification): the gains
    do not change with the model the controller believes, so PD alone is the same whatever that model.
    """

    def __init__(
        self,
        reference: Reference,
        controller: Controller | None = None,
        duration: float = 10.0,
        hardware: Hardware | None = None,
        *,
        t0: float = 0.0,
        start: tuple[Array, Array] | None = None,
        gravity: bool = True,
        friction: bool = True,
        tuning: Params | LinearArm | None = None,
    ) -> None:
        self.tuning: Params | LinearArm = Params() if tuning is None else tuning
        self.controller = controller or Controller()
        self.hardware = hardware or Hardware()
        if not (isinstance(duration, int | float) and math.isfinite(duration) and duration > 0):
            raise ValueError(
                Text("duration must be a positive number of seconds, got {duration}", duration=duration)
            )
        n = round(duration * self.hardware.rate)
        if not 2 <= n <= MAX_PERIODS:
            raise ValueError(
                Text(
                    "duration × rate must give 2 to {most} control periods, got {n} ({duration:g} s at "
                    "{rate:g} Hz)",
                    most=MAX_PERIODS,
                    n=n,
                    duration=duration,
                    rate=self.hardware.rate,
                )
            )
        self.t = np.asarray(t0 + np.arange(n) * self.hardware.dt, dtype=np.float64)
        self._source = reference
        self.reference = self._sampled(self.t)
        q0, qd0 = start if start is not None else (self.reference[0][0], self.reference[1][0])
        self.x0 = np.concatenate([np.asarray(q0, dtype=np.float64), np.asarray(qd0, dtype=np.float64)])
        if self.x0.shape != (4,) or not np.isfinite(self.x0).all():
            raise ValueError(Text("start must be two finite angles and two speeds, got {start}", start=start))
        self.gravity, self.friction = bool(gravity), bool(friction)
        # The reference's mean posture: where a PD is tuned (dynamics.control.gains).
        self.q_mean = self.reference[0].mean(axis=0)

    def _sampled(self, t: Array) -> tuple[Array, Array, Array]:
        out = tuple(np.ascontiguousarray(a, dtype=np.float64) for a in self._source.evaluate(t))
        if len(out) != 3 or not all(a.shape == (len(t), 2) and np.isfinite(a).all() for a in out):
            raise ValueError(Text("the reference must give finite q, q̇, q̈ of shape (n, 2) at every instant"))
        return out  # type: ignore[return-value]

    @cached_property
    def qdd_hold(self) -> Array:
        """The reference's mean acceleration over each control period: what a zero-order hold should
        ask for, (q̇_r(t_k + T) - q̇_r(t_k)) / T."""
        qd_next = self._sampled(self.t + self.hardware.dt)[1]
        return (qd_next - self.reference[1]) / self.hardware.dt

    @cached_property
    def gains(self) -> Gains:
        """The controller's gains: given, or from ω and ζ (the PD laws on the tuning arm's H_jj(q̄))."""
        if isinstance(self.tuning, LinearArm):
            H = self.tuning.inertia_matrix(self.q_mean)
        else:
            from ..model.numeric import inertia_matrix

            H = inertia_matrix(self.q_mean, self.tuning)
        return self.controller.tuned((float(H[0, 0]), float(H[1, 1])))

    def run(self, arm: ArmLike, belief: ArmLike | None = None, label: str = "") -> Run:
        """Simulate ``arm`` under the controller believing ``belief`` (default: the arm itself)."""
        check_arm(arm)
        belief = arm if belief is None else belief
        c, hw = self.controller, self.hardware
        arm_t = param_tuple(arm, self.gravity, self.friction)
        bel_t = param_tuple(belief, self.gravity, self.friction)
        K = _standard_vector(belief, self.gravity, self.friction)
        rigid, fric = split_friction(K)
        gains = self.gains
        q_ref, qd_ref, qdd_ref = self.reference
        qdd_cmd = self.qdd_hold if c.zoh_feedforward else qdd_ref
        ff = None
        if c.kind == "pd_feedforward":  # the IDM of the belief along the reference (= W K̂, faster)
            bel_ff = param_tuple(belief, self.gravity, self.friction and c.friction_compensation)
            ff = arm_idm(bel_ff, q_ref, qd_ref, qdd_cmd)
        encoder = None
        if hw.counts is not None:
            encoder = 2 * np.pi / (hw.counts * np.array([arm_t.n1, arm_t.n2]))
        _kernel()  # loaded before the clock starts
        start = time.perf_counter()
        xs, Gs, saturated, diverged = integrate(
            arm_t,
            self.x0,
            len(self.t),
            hw.dt,
            substeps=hw.substeps,
            four=four_solids(arm),
            law=_LAW[c.kind],
            belief=bel_t,
            K_model=rigid,
            K_friction=fric,
            friction_compensation=c.friction_compensation,
            gains=gains,
            saturation=hw.saturation,
            reference=(q_ref, qd_ref, qdd_cmd),
            ff=ff,
            delay=hw.delay,
            encoder=encoder,
        )
        seconds = time.perf_counter() - start
        if diverged >= 0:
            t, x = self.t[diverged], xs[diverged]
            raise SimulationError(
                Text(
                    "the closed loop diverged at t = {t:.3f} s: the speeds ran past {most:g} rad/s (last "
                    "state θ = ({q1:.3g}, {q2:.3g}) rad, θ̇ = ({qd1:.3g}, {qd2:.3g}) rad/s). Lower the gains, "
                    "remove the delay or raise the control rate.",
                    t=float(t),
                    most=MAX_SPEED,
                    q1=x[0],
                    q2=x[1],
                    qd1=x[2],
                    qd2=x[3],
                )
            )
        q, qd = xs[:-1, :2], xs[:-1, 2:]
        note = (
            param_tuple(note_form(arm, "standard"), self.gravity, self.friction) if four_solids(arm) else None
        )
        return Run(
            self.t, q, qd, Gs, q_ref, qd_ref, qdd_ref, saturated, seconds, c, gains, hw, label, arm_t,
            four_solids(arm), note,
        )  # fmt: skip

    def run_many(self, arms: Sequence[ArmLike], beliefs: Sequence[ArmLike | None]) -> list[Run]:
        """``run`` for each (arm, belief) pair: one prepared reference, the loop's cost only."""
        return [self.run(a, b) for a, b in zip(arms, beliefs, strict=True)]


def simulate(
    reference: Reference,
    arm: ArmLike,
    belief: ArmLike | None = None,
    controller: Controller | None = None,
    duration: float = 10.0,
    hardware: Hardware | None = None,
    label: str = "",
    **options: Any,
) -> Run:
    """One closed-loop run (``ClosedLoop(reference, controller, duration, hardware, **options).run``).

    >>> from dynamics import Params
    >>> from dynamics.control import Controller, Sinusoid, simulate
    >>> ct = simulate(Sinusoid(), Params(), controller=Controller("computed_torque"), duration=2.0)
    >>> pd = simulate(Sinusoid(), Params(), controller=Controller("pd"), duration=2.0)
    >>> bool(ct.rms_error.max() < pd.rms_error.min() / 100)
    True
    """
    return ClosedLoop(reference, controller, duration, hardware, **options).run(arm, belief, label)
