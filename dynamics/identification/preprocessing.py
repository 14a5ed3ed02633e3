"""Step 3: from measured positions and torques to the linear system Y = W K that is solved.

1. q̇ and q̈ from the quantised positions: a zero-phase low-pass (Butterworth, ``sosfiltfilt``, cutoff in
   Hz with ``fs=`` so that it cannot be mistaken for a fraction of Nyquist) then central differences on
   five points, q̇_k = (q_k-2 - 8 q_k-1 + 8 q_k+1 - q_k+2) fs / 12 and
   q̈_k = (-q_k-2 + 16 q_k-1 - 30 q_k + 16 q_k+1 - q_k+2) fs² / 12. Why filter: a difference multiplies
   the noise at frequency f by 2πf, twice over for q̈, so without the filter q̈ is mostly noise.
   ``filtfilt`` is -6 dB at the cutoff, hence a cutoff 5-10× the trajectory's bandwidth. Why five
   points: the three-point formulas (q_k+1 - q_k-1) fs / 2 and (q_k+1 - 2 q_k + q_k-1) fs² err by
   (ωh)²/6 and (ωh)²/12 of each harmonic (1e-4 and 5e-5 at 4 Hz and 1 kHz), a systematic error that the
   poorly determined offsets o_j amplify to 0.05-0.3 % on exact data; five points err by (ωh)⁴/30 and
   (ωh)⁴/90.
2. W(q, q̇, q̈) for every sample, stacked as eq. (29).
3. Parallel filtering and decimation (Gautier, "Dynamic identification of robots with power model",
   ICRA 1997; Gautier & Poignet, "Extended Kalman filtering and weighted least squares dynamic
   identification of robot", Control Eng. Practice 9, 2001): the same low-pass on the torques Y and on
   every column of W -- then Y = W K still holds exactly, since a linear filter commutes with K -- then
   keep one sample in nd, so that the new Nyquist frequency fs/(2 nd) is the filter's cutoff. Filtering
   Y alone breaks Y = W K wherever W has content above the cutoff (the steps of sgn(q̇) in the Coulomb
   column); filtering without decimating leaves residuals correlated from sample to sample, and the
   σ of least squares, which assumes independent ones, comes out √(fs / (2 cutoff)) times too small.
4. The edges, where the zero-phase filters have no data on one side, are trimmed (``trim`` s each end).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from ..model.arrays import Array
from ..model.params import Params
from ..model.regressor import regressor, stack
from ..model.text import Text
from .base_set import identifiable

Parallel = Literal["both", "torque", "none"]


@dataclass(frozen=True)
class FilterConfig:
    """Every knob of the pre-processing; ``cutoff`` None means ``cutoff_factor`` × the bandwidth.

    The switches exist to produce the failures a student should see: ``filter_positions=False`` and
    ``parallel='none'`` (no filter at all), a ``cutoff`` far too high, ``parallel='torque'`` (Γ filtered,
    W not) and ``decimate=False``.
    """

    cutoff: float | None = None  # Hz, the position low-pass
    cutoff_factor: float = 5.0  # cutoff / trajectory bandwidth when cutoff is None ...
    cutoff_floor: float = 2.0  # ... but not below this (Hz): a lower one only lengthens the trim
    parallel_cutoff: float | None = None  # Hz, the parallel filter on Y and W; None: same as cutoff
    order: int = 4
    filter_positions: bool = True
    parallel: Parallel = "both"
    decimate: bool = True
    trim: float | None = None  # s dropped at each end; None: max(0.5 s, 5 / the lower cutoff)

    def __post_init__(self) -> None:
        for name in ("cutoff", "parallel_cutoff"):
            value = getattr(self, name)
            if value is not None and not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a positive frequency in Hz, got {value}")
        for name in ("cutoff_factor", "cutoff_floor"):
            if not (np.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        if int(self.order) != self.order or not 1 <= self.order <= 10:
            raise ValueError(f"order must be a whole number from 1 to 10, got {self.order}")
        if self.parallel not in ("both", "torque", "none"):
            raise ValueError(f"parallel must be 'both', 'torque' or 'none', got {self.parallel!r}")
        if self.trim is not None and not (np.isfinite(self.trim) and self.trim >= 0):
            raise ValueError(f"trim must be a non-negative number of seconds, got {self.trim}")

    @classmethod
    def unfiltered(cls) -> FilterConfig:
        """Raw central differences and no parallel filter: the first failure of the lesson."""
        return cls(filter_positions=False, parallel="none")

    def cutoffs(self, bandwidth: float, fs: float) -> tuple[float, float]:
        """(position cutoff, parallel cutoff) in Hz for a trajectory of ``bandwidth`` Hz sampled at ``fs``."""
        fc = (
            self.cutoff if self.cutoff is not None else max(self.cutoff_factor * bandwidth, self.cutoff_floor)
        )
        fp = self.parallel_cutoff if self.parallel_cutoff is not None else fc
        for name, value in (("cutoff", fc), ("parallel_cutoff", fp)):
            if not 0 < value < fs / 2:
                raise ValueError(
                    Text(
                        "{name} must be below the Nyquist frequency fs/2 = {nyquist:g} Hz, got {value:g} Hz",
                        name=name,
                        nyquist=fs / 2,
                        value=value,
                    )
                )
        return fc, fp

    def trim_for(self, fc: float, fp: float) -> float:
        """Seconds to drop at each end: ``trim``, or long enough for the filters in use to settle.

        Measured on noise-free data (2.5 Hz bandwidth, cutoff 12.5 Hz): dropping 3/fc leaves 0.04 % of
        error in the parameters, 5/fc 0.008 %.

        >>> FilterConfig().trim_for(12.5, 12.5), FilterConfig().trim_for(2.0, 2.0)
        (0.5, 2.5)
        """
        if self.trim is not None:
            return self.trim
        used = [f for f, on in ((fc, self.filter_positions), (fp, self.parallel != "none")) if on]
        return max(0.5, 5.0 / min(used)) if used else 0.5

    def decimation(self, fs: float, fp: float) -> int:
        """nd: one sample kept in nd, so that the new Nyquist frequency fs / (2 nd) is about ``fp``.

        >>> FilterConfig().decimation(1000.0, 10.0)
        50
        """
        return max(1, int(fs / (2 * fp))) if self.decimate and self.parallel != "none" else 1


@lru_cache(maxsize=32)
def _butter(order: int, cutoff: float, fs: float) -> Array:
    """The filter's second-order sections (designing them costs more than a Monte-Carlo run's filtering
    of a column, so they are kept)."""
    from scipy import signal  # here, so that importing dynamics stays fast

    return np.asarray(signal.butter(order, cutoff, btype="low", fs=fs, output="sos"), dtype=np.float64)


def lowpass(x: Array, cutoff: float, fs: float, order: int = 4) -> Array:
    """Zero-phase Butterworth low-pass along axis 0 (``sosfiltfilt``; -6 dB at ``cutoff`` Hz)."""
    from scipy import signal

    return signal.sosfiltfilt(_butter(int(order), float(cutoff), float(fs)).copy(), x, axis=0)


def central_differences(q: Array, fs: float) -> tuple[Array, Array]:
    """q̇ and q̈ by the five-point central formulas (three points next to the edges, one-sided at the two
    ends: all trimmed later).

    Exact on a quartic:

    >>> t = np.arange(7) / 10.0
    >>> qd, qdd = central_differences(np.column_stack([t**4, t**2]), 10.0)
    >>> qd[3].round(12).tolist(), qdd[3].round(12).tolist()  # 4 t³ and 12 t², 2 t and 2 at t = 0.3
    ([0.108, 0.6], [1.08, 2.0])
    """
    qd = np.gradient(q, 1.0 / fs, axis=0, edge_order=2)
    qdd = np.empty_like(q)
    qdd[1:-1] = (q[2:] - 2 * q[1:-1] + q[:-2]) * fs**2
    qdd[0], qdd[-1] = qdd[1], qdd[-2]
    if len(q) >= 5:
        qd[2:-2] = (q[:-4] - 8 * q[1:-3] + 8 * q[3:-1] - q[4:]) * (fs / 12)
        qdd[2:-2] = (-q[:-4] + 16 * q[1:-3] - 30 * q[2:-2] + 16 * q[3:-1] - q[4:]) * (fs**2 / 12)
    return qd, qdd


def estimate_derivatives(
    q: Array, fs: float, cutoff: float | None, order: int = 4
) -> tuple[Array, Array, Array]:
    """Filtered q, q̇, q̈ from measured positions; ``cutoff`` None differentiates the raw samples."""
    qf = lowpass(q, cutoff, fs, order) if cutoff is not None else q
    return (qf, *central_differences(qf, fs))


@dataclass(frozen=True, eq=False)
class System:
    """The linear system Y = W K of the identification, stacked as eq. (29) (joint-1 rows first)."""

    W: Array  # (2m, b): the identifiable columns only
    Y: Array  # (2m,)
    names: tuple[str, ...]  # the b parameters, in the order of W's columns
    columns: tuple[int, ...]  # which columns of the model's W these are
    t: Array  # (m,), the times of the rows kept, s
    model: str
    decimation: int = 1
    cutoff: float | None = None  # Hz, the position filter (None: none)
    parallel_cutoff: float | None = None  # Hz (None: no parallel filter)

    @property
    def samples(self) -> int:
        """m, the number of instants; W has 2m rows."""
        return len(self.t)

    def joint_rows(self, j: int) -> slice:
        """The rows of joint j (0 or 1) in W and Y."""
        return slice(j * self.samples, (j + 1) * self.samples)


def system_from_states(
    t: Array,
    q: Array,
    qd: Array,
    qdd: Array,
    Gamma: Array,
    p: Params,
    model: str = "vertical_friction",
) -> System:
    """Y = W K directly from states and torques (no filter, nothing trimmed): for exact data."""
    columns, names = identifiable(p, model)
    W = stack(regressor(q, qd, qdd, p, model)[..., list(columns)])
    return System(W, stack(Gamma), names, columns, np.asarray(t), model)


def trim_slice(n: int, fs: float, trim: float) -> slice:
    """The samples left after dropping ``trim`` s at each end of ``n`` samples, or a clear error."""
    k = round(trim * fs)
    if n - 2 * k < 10:
        raise ValueError(
            Text(
                "trim = {trim:g} s at each end leaves {left} of {n} samples ({seconds:g} s): shorten the "
                "trim or "
                "lengthen the record",
                trim=trim,
                left=max(n - 2 * k, 0),
                n=n,
                seconds=n / fs,
            )
        )
    return slice(k, n - k)


def build_system(
    t: Array,
    q_meas: Array,
    Gamma_meas: Array,
    fs: float,
    bandwidth: float,
    p: Params,
    model: str = "vertical_friction",
    config: FilterConfig | None = None,
) -> tuple[System, tuple[Array, Array, Array]]:
    """The identification system from measurements, and the estimated (q, q̇, q̈) at full rate.

    ``bandwidth`` is the trajectory's highest frequency (Hz), which sets the default cutoff; ``p``
    supplies only the known constants l1, g, n1, n2.
    """
    config = config or FilterConfig()
    fc, fp = config.cutoffs(bandwidth, fs)
    states = estimate_derivatives(q_meas, fs, fc if config.filter_positions else None, config.order)
    columns, names = identifiable(p, model)
    W = regressor(*states, p, model)[..., list(columns)]  # (N, 2, b)
    Y = np.asarray(Gamma_meas, dtype=np.float64)
    if config.parallel in ("both", "torque"):
        Y = lowpass(Y, fp, fs, config.order)
    if config.parallel == "both":
        W = lowpass(W, fp, fs, config.order)
    nd = config.decimation(fs, fp)
    keep = trim_slice(len(t), fs, config.trim_for(fc, fp))
    keep = slice(keep.start, keep.stop, nd)
    system = System(
        stack(W[keep]),
        stack(Y[keep]),
        names,
        columns,
        np.asarray(t)[keep],
        model,
        nd,
        fc if config.filter_positions else None,
        fp if config.parallel != "none" else None,
    )
    return system, states
