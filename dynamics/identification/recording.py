"""Your own data: a recorded motion and its torques, identified by the lab's own steps.

A recording is a CSV file in the format the lab's ``--csv`` writes: a header line naming at least the
columns ``t_s, q1_rad, q2_rad, Gamma1_Nm, Gamma2_Nm`` (in any order; other columns are ignored), then
one row per sample -- time in s, the joint angles in the note's convention (θ1 from the horizontal,
θ2 relative to link 1, radians), the joint torques in N·m. The robot's known constants (l1, g, n1, n2)
come from the user: they are in the regressor W, the rest is what is identified.

Reading is strict, because a file from elsewhere can be anything: every bad row or cell is reported by
its line number and column (text in a number column, NaN or infinity, a missing column, too few rows,
time that does not increase, a time step outside ``MIN_STEP``-``MAX_STEP``, a file over ``MAX_BYTES``).
Time need not be uniform (a real logger's is not): the samples are then interpolated linearly onto a
uniform grid at the mean sampling rate, and the result says so.

Then the lab's steps: a held-out final part (``holdout``, 30 %) is kept for validation; the rest is
filtered, differentiated and parallel-filtered as the lab does (the cutoff from the positions' own
bandwidth unless given); OLS or WLS; the held-out torques predicted. There is no truth to compare with,
so ``diagnose`` lists what looks wrong: a lost rank, a poor condition number, a residual far above the
torque noise (estimated from the torques' second differences), estimates that no robot can have,
a sampling rate too low for the cutoff, parameters whose σ% is large.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from ..model.arrays import Array
from ..model.consistency import Consistency, check_consistency
from ..model.params import Params
from ..model.text import Text
from .estimation import Estimate, estimate, ols
from .excitation import POOR_COND, Excitation, excitation_of
from .messages import message_of
from .preprocessing import FilterConfig, System, build_system, estimate_derivatives, trim_slice
from .validation import Validation, predict

COLUMNS = ("t_s", "q1_rad", "q2_rad", "Gamma1_Nm", "Gamma2_Nm")
# A Text: it fills the message of a missing column, which a page shows in its own language.
UNITS = Text(
    "time in s; the joint angles in radians, θ1 from the horizontal, θ2 from link 1; the torques in N·m"
)
MAX_BYTES = 20_000_000  # about 300 000 rows: minutes of data at 1 kHz
MIN_ROWS = 200
# The time steps the lab takes: below 1 µs the differences' fs² (1e12 at 1 MHz) leave double precision
# no room, and an arm's motion changes nothing between samples; above 0.1 s (10 Hz) the filters (a cutoff
# 5 × the motion's bandwidth, below fs/2) and the differences of a second derivative see too little.
MIN_STEP = 1e-6  # s
MAX_STEP = 0.1  # s
UNIFORM = 1e-3  # relative spread of the time steps below which time counts as uniform
BANDWIDTH_SHARE = 0.99  # the bandwidth: below it lies this share of the positions' variance
LARGE_SIGMA_PCT = 10.0  # σ% above which a parameter is called poorly determined
RESIDUAL_ALARM = 3.0  # validation RMS / estimated noise above which the model misses something


class RecordingError(ValueError):
    """A recording that cannot be used, with the reason in words (line and column when it is one)."""


@dataclass(frozen=True, eq=False)
class Recording:
    """A recorded motion on a uniform grid: t (N,) s, q (N, 2) rad, Gamma (N, 2) N·m, at fs Hz."""

    t: Array
    q: Array
    Gamma: Array
    fs: float
    name: str = ""
    notes: tuple[str, ...] = ()  # what was done to the file (resampling), in words
    noise: tuple[float, float] | None = None  # N·m, the torque noise estimated on the samples as read

    @property
    def torque_noise(self) -> tuple[float, float]:
        """The torque noise per joint, N·m: estimated before any resampling (interpolation between
        two samples averages their noise, and would make it look smaller)."""
        return self.noise if self.noise is not None else torque_noise_of(self.Gamma)

    @property
    def duration(self) -> float:
        return len(self.t) / self.fs


def _number(text: str, line: int, column: str) -> float:
    try:
        value = float(text)
    except ValueError:
        shown = text if len(text) <= 20 else text[:20] + "…"
        raise RecordingError(
            Text(
                "line {line}, column {column}: {cell} is not a number",
                line=line,
                column=column,
                cell=repr(shown),
            )
        ) from None
    if "_" in text or not math.isfinite(value):
        raise RecordingError(
            Text(
                "line {line}, column {column}: {cell} is not a finite number",
                line=line, column=column, cell=repr(text.strip()),
            )
        )  # fmt: skip
    return value


def parse_recording(data: str | bytes, name: str = "") -> Recording:
    """A ``Recording`` from the text of a CSV file, or a ``RecordingError`` that says what is wrong."""
    if isinstance(data, bytes):
        if len(data) > MAX_BYTES:
            raise RecordingError(_too_large(len(data)))
        try:
            data = data.decode("utf-8-sig")
        except UnicodeDecodeError:
            raise RecordingError(Text("the file is not UTF-8 text: a CSV file is expected")) from None
    if len(data) > MAX_BYTES:
        raise RecordingError(_too_large(len(data)))
    rows = csv.reader(io.StringIO(data))
    try:
        header = [h.strip() for h in next(rows)]
    except StopIteration:
        raise RecordingError(Text("the file is empty")) from None
    except csv.Error as exc:
        raise RecordingError(Text("line 1 is not CSV: {reason}", reason=str(exc))) from None
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise RecordingError(
            Text(
                "missing column(s) {missing}: the first line must name the columns {columns} ({units}), as "
                "the lab's data download writes them",
                missing=", ".join(missing), columns=", ".join(COLUMNS), units=UNITS,
            )
        )  # fmt: skip
    where = [header.index(c) for c in COLUMNS]
    values: list[list[float]] = []
    lines: list[int] = []  # the file's line of each row kept
    try:
        for line, row in enumerate(rows, start=2):
            if not row or all(not cell.strip() for cell in row):
                continue  # blank lines (a trailing newline) are harmless
            if len(row) != len(header):
                raise RecordingError(
                    Text(
                        "line {line} has {n} fields, the header {header}",
                        line=line,
                        n=len(row),
                        header=len(header),
                    )
                )
            values.append([_number(row[i], line, c) for i, c in zip(where, COLUMNS, strict=True)])
            lines.append(line)
    except csv.Error as exc:
        raise RecordingError(Text("the file is not CSV: {reason}", reason=str(exc))) from None
    if len(values) < MIN_ROWS:
        raise RecordingError(
            Text("{n} rows of data: at least {least} are needed", n=len(values), least=MIN_ROWS)
        )
    a = np.array(values)
    return _uniform(a[:, 0], a[:, 1:3], a[:, 3:5], name, lines)


def _uniform(t: Array, q: Array, Gamma: Array, name: str, lines: list[int]) -> Recording:
    """The samples on a uniform grid; ``lines[i]``: the file's line of sample i (for the messages)."""
    dt = np.diff(t)
    bad = np.flatnonzero(dt <= 0)
    if bad.size:
        k = int(bad[0])
        raise RecordingError(
            Text(
                "time does not increase at line {line}: t = {t:.6g} s after {before:.6g} s (rows must be in "
                "time order, one per instant)",
                line=lines[k + 1], t=t[k + 1], before=t[k],
            )
        )  # fmt: skip
    for bad, why in ((dt < MIN_STEP, Text("is the time column in seconds?")), (dt > MAX_STEP, Text("a pause "
                     "in the recording, or a time column not in seconds?"))):  # fmt: skip
        if bad.any():
            k = int(np.argmax(bad))
            raise RecordingError(
                Text(
                    "line {line}: t = {t:.6g} s comes {dt:.3g} s after the line before; the lab takes time "
                    "steps of {low:g} µs to {high:g} s (sampling rates of {fs_low:g} Hz to {fs_high:g} MHz): "
                    "{why}",
                    line=lines[k + 1], t=t[k + 1], dt=dt[k], low=MIN_STEP * 1e6, high=MAX_STEP,
                    fs_low=1 / MAX_STEP, fs_high=1 / MIN_STEP / 1e6, why=why,
                )
            )  # fmt: skip
    step = float((t[-1] - t[0]) / (len(t) - 1))  # the mean step: as many samples as the file has
    fs = 1.0 / step
    spread = float(np.max(np.abs(dt - step)) / step)
    noise = torque_noise_of(Gamma)
    if spread <= UNIFORM:
        return Recording(t - t[0], q, Gamma, fs, name, (), noise)
    n = len(t)
    grid = t[0] + np.arange(n) * step
    qi = np.column_stack([np.interp(grid, t, q[:, j]) for j in (0, 1)])
    Gi = np.column_stack([np.interp(grid, t, Gamma[:, j]) for j in (0, 1)])
    note = Text(
        "time is not uniform (steps {low:.3g} to {high:.3g} ms, mean {mean:.4g} ms): resampled by linear "
        "interpolation to {fs:.4g} Hz, {n} samples",
        low=dt.min() * 1e3, high=dt.max() * 1e3, mean=step * 1e3, fs=fs, n=n,
    )  # fmt: skip
    return Recording(grid - grid[0], qi, Gi, fs, name, (note,), noise)


def read_recording(path: str | Path) -> Recording:
    """``parse_recording`` of a file, its size checked before it is read."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise RecordingError(_unreadable(path, exc)) from None
    if size > MAX_BYTES:
        raise RecordingError(
            Text("{name} is {size:.1f} MB; the limit is {limit:g} MB", name=path.name, size=size / 1e6,
                 limit=MAX_BYTES / 1e6)
        )  # fmt: skip
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise RecordingError(_unreadable(path, exc)) from None
    return parse_recording(data, path.name)


def _too_large(size: int) -> Text:
    return Text(
        "the file is {size:.1f} MB; the limit is {limit:g} MB", size=size / 1e6, limit=MAX_BYTES / 1e6
    )


def _unreadable(path: Path, exc: OSError) -> Text:
    return Text("cannot read {path}: {reason}", path=str(path), reason=str(exc.strerror or exc))


def recording_csv(rec: Recording) -> str:
    """The recording in the lab's format (what ``--csv`` writes)."""
    buffer = io.StringIO()
    rows = np.column_stack([rec.t, rec.q, rec.Gamma])
    np.savetxt(buffer, rows, delimiter=",", header=",".join(COLUMNS), comments="", fmt="%.10g")
    return buffer.getvalue()


# -- identification ---------------------------------------------------------------------------------


def bandwidth_of(q: Array, fs: float, share: float = BANDWIDTH_SHARE) -> float:
    """The frequency below which ``share`` of the positions' variance lies (both joints), Hz.

    >>> t = np.arange(5000) / 500.0
    >>> q = np.column_stack([np.sin(2 * np.pi * 1.5 * t), 0.3 * np.sin(2 * np.pi * 3.0 * t)])
    >>> float(bandwidth_of(q, 500.0))
    3.0
    """
    x = q - q.mean(axis=0)
    power = (np.abs(np.fft.rfft(x, axis=0)) ** 2).sum(axis=1)
    freq = np.fft.rfftfreq(len(x), 1.0 / fs)
    total = power.sum()
    if total == 0:
        raise RecordingError(Text("the joints do not move: there is nothing to identify"))
    return float(freq[min(int(np.searchsorted(np.cumsum(power) / total, share)), len(freq) - 1)])


@dataclass(frozen=True)
class RecordingConfig:
    """How a recording is identified: the known constants, the model, the filters, the estimator."""

    l1: float = Params().l1
    g: float = Params().g
    n1: float = Params().n1
    n2: float = Params().n2
    model: str = "vertical_friction"
    filters: FilterConfig = field(default_factory=FilterConfig)
    estimator: Literal["ols", "wls"] = "wls"
    holdout: float = 0.3  # the final share kept for validation

    def __post_init__(self) -> None:
        from ..model.linear_models import model_spec

        model_spec(self.model)
        for name in ("l1", "n1", "n2"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(Text("{name} must be positive, got {value:g}", name=name, value=value))
        if not (math.isfinite(self.g) and self.g >= 0):
            raise ValueError(Text("g must be zero or positive (m/s²), got {value:g}", value=self.g))
        if self.estimator not in ("ols", "wls"):
            raise ValueError(
                Text(
                    "estimator must be 'ols' or 'wls' for a recording, got {estimator} (the closed-loop "
                    "estimators need the lab's own controller and reference, which a recording does not "
                    "carry)",
                    estimator=repr(self.estimator),
                )
            )
        if not 0.1 <= self.holdout <= 0.5:
            raise ValueError(
                Text(
                    "holdout must be between 0.1 and 0.5 (a share of the record), got {value}",
                    value=self.holdout,
                )
            )

    @property
    def constants(self) -> Params:
        """A ``Params`` with the known constants (the other fields are the defaults, and unused)."""
        return Params().replace(l1=self.l1, g=self.g, n1=self.n1, n2=self.n2)


@dataclass(frozen=True, eq=False)
class RecordingResult:
    """A recording identified: the system, the estimates, the held-out validation, what looks wrong."""

    recording: Recording
    config: RecordingConfig
    bandwidth: float  # Hz, estimated from the positions
    cutoff: float  # Hz, the position filter used
    system: System
    ols: Estimate
    estimate: Estimate
    excitation: Excitation  # of the estimated motion of the identification part
    consistency: Consistency
    validation: Validation  # on the held-out part; noise_floor: the estimated torque noise
    split: float  # s: identification before, validation after
    torque_noise: tuple[float, float]  # N·m, estimated
    problems: tuple[str, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return self.estimate.names

    def table(self) -> str:
        r, e, v = self.recording, self.estimate, self.validation
        lines = [
            f"Identification of a recording: {r.name or 'data'}, {len(r.t)} samples at {r.fs:.4g} Hz "
            f"({r.duration:.3g} s), model {self.config.model}, {e.method.upper()}",
            *(f"note: {n}" for n in r.notes),
            f"known constants: l1 = {self.config.l1:g} m, g = {self.config.g:g} m/s², "
            f"n1 = {self.config.n1:g}, n2 = {self.config.n2:g}",
            f"bandwidth of the positions {self.bandwidth:.3g} Hz ({100 * BANDWIDTH_SHARE:g} % of their "
            f"variance); cutoff {self.cutoff:.3g} Hz, decimation {self.system.decimation} -> "
            f"{self.system.W.shape[0]} rows; identification on 0-{self.split:.3g} s, validation after",
            "",
            f"{'param':<6} {'estimate':>12} {'σ':>11} {'σ %':>8}",
        ]
        for name, k, s, sp in zip(self.names, e.K, e.sigma, e.sigma_pct, strict=True):
            lines.append(f"{name:<6} {k:>12.6g} {s:>11.3g} {sp:>8.3g}")
        ratio = ", ".join("—" if x is None else f"{x:.2f}" for x in v.ratio)
        lines += [
            "",
            f"rank {e.rank}/{len(self.names)}, normalised cond {e.cond:.3g}; residual RMS "
            f"{e.residual_rms[0]:.3g} / {e.residual_rms[1]:.3g} N·m (filtered data)",
            f"held-out validation RMS {v.rms[0]:.4g} / {v.rms[1]:.4g} N·m against the estimated torque noise "
            f"{self.torque_noise[0]:.3g} / {self.torque_noise[1]:.3g} N·m (× {ratio})",
            "what looks wrong: " + ("nothing" if not self.problems else ""),
            *(f"- {p}" for p in self.problems),
        ]
        return "\n".join(lines)

    def as_json(self) -> dict[str, Any]:
        def nums(xs: Any) -> list[float | None]:
            return [float(x) if np.isfinite(x) else None for x in np.asarray(xs, dtype=float).ravel()]

        e, v = self.estimate, self.validation
        return {
            "source": "recording",
            "file": self.recording.name,
            "samples": len(self.recording.t),
            "fs": self.recording.fs,
            "notes": list(self.recording.notes),
            "constants": {
                "l1": self.config.l1,
                "g": self.config.g,
                "n1": self.config.n1,
                "n2": self.config.n2,
            },
            "model": self.config.model,
            "estimator": e.method,
            "bandwidth": self.bandwidth,
            "cutoff": self.cutoff,
            "decimation": self.system.decimation,
            "names": list(self.names),
            "estimate": nums(e.K),
            "sigma": nums(e.sigma),
            "sigma_pct": nums(e.sigma_pct),
            "rank": e.rank,
            "cond": float(e.cond) if np.isfinite(e.cond) else None,
            "residual_rms": nums(e.residual_rms),
            "validation_rms": nums(v.rms),
            "torque_noise": nums(self.torque_noise),
            "validation_ratio": [None if x is None else float(x) for x in v.ratio],
            "physical": self.consistency.physical,
            "problems": list(self.problems),
        }


def torque_noise_of(Gamma: Array) -> tuple[float, float]:
    """The torque noise per joint, from the data alone: the robust spread of second differences.

    For white noise e of standard deviation σ, e_k+1 - 2 e_k + e_k-1 has standard deviation √6 σ (on any
    spacing of the samples); the motion's own second differences are far smaller at these sampling
    rates, except at the few samples
    where Coulomb friction jumps with the sign of q̇ -- hence the median absolute deviation
    (σ = MAD / 0.6745 for a Gaussian), which those few samples do not move.

    >>> e = np.random.default_rng(0).normal(0.0, [0.05, 0.02], (20000, 2))
    >>> np.round(torque_noise_of(e + np.sign(np.sin(np.arange(20000) / 300.0))[:, None]), 3).tolist()
    [0.05, 0.02]
    """
    d2 = Gamma[2:] - 2 * Gamma[1:-1] + Gamma[:-2]
    mad = np.median(np.abs(d2 - np.median(d2, axis=0)), axis=0)
    sigma = mad / 0.6745 / np.sqrt(6.0)
    return float(sigma[0]), float(sigma[1])


def _part(rec: Recording, keep: slice) -> tuple[Array, Array, Array]:
    return rec.t[keep], rec.q[keep], rec.Gamma[keep]


def validate_recording(
    K: Array,
    system: System,
    rec: Recording,
    config: RecordingConfig,
    cutoff: float,
    keep: slice | None = None,
    noise: tuple[float, float] | None = None,
) -> Validation:
    """Torques of ``rec`` (or its part ``keep``) predicted with K̂, processed as the identification was
    (position filter at ``cutoff`` Hz, the same differences and trim); ``noise_floor`` is the estimated
    torque noise."""
    t, q, Gamma = _part(rec, keep or slice(None))
    f = config.filters
    fc = cutoff
    fp = f.parallel_cutoff if f.parallel_cutoff is not None else fc
    states = estimate_derivatives(q, rec.fs, fc if f.filter_positions else None, f.order)
    inner = trim_slice(len(t), rec.fs, f.trim_for(fc, fp))
    q_, qd_, qdd_ = (s[inner] for s in states)
    predicted = predict(K, system.columns, q_, qd_, qdd_, config.constants, config.model)
    noise = noise or rec.torque_noise
    return Validation(t[inner], Gamma[inner], predicted, noise)


def identify_recording(rec: Recording, config: RecordingConfig | None = None) -> RecordingResult:
    """The lab's steps on a recording: filter, W, estimate, validate on the held-out part, diagnose."""
    config = config or RecordingConfig()
    f = config.filters
    bandwidth = bandwidth_of(rec.q, rec.fs)
    if f.cutoff is None and f.cutoff_factor * max(bandwidth, 1e-9) >= rec.fs / 2:
        raise RecordingError(
            Text(
                "the sampling rate {fs:.4g} Hz is too low for these motions: their bandwidth {bandwidth:.3g} "
                "Hz "
                "times {factor:g} is above the Nyquist frequency {nyquist:.4g} Hz",
                fs=rec.fs, bandwidth=bandwidth, factor=f.cutoff_factor, nyquist=rec.fs / 2,
            )
        )  # fmt: skip
    fc, _ = f.cutoffs(max(bandwidth, 1e-9), rec.fs)  # raises in words when the cutoff is above Nyquist
    n = len(rec.t)
    split_index = round((1 - config.holdout) * n)
    fit = slice(0, split_index)
    held = slice(split_index, n)
    t, q, Gamma = _part(rec, fit)
    p = config.constants
    try:
        system, states = build_system(t, q, Gamma, rec.fs, bandwidth, p, config.model, f)
    except ValueError as exc:
        raise RecordingError(
            Text("the identification part ({seconds:.3g} s) is too short: {reason}", seconds=t[-1] - t[0],
                 reason=message_of(exc))
        ) from None  # fmt: skip
    first = ols(system)
    chosen = first if config.estimator == "ols" else estimate(system, config.estimator)
    excitation = excitation_of(*states, p, config.model)
    consistency = check_consistency(chosen.names, chosen.K, p.l1)
    noise = rec.torque_noise
    try:
        validation = validate_recording(chosen.K, system, rec, config, fc, held, noise)
    except ValueError as exc:
        raise RecordingError(
            Text("the held-out part is too short to validate on: {reason}", reason=message_of(exc))
        ) from None
    problems = diagnose(rec, bandwidth, fc, chosen, excitation, consistency, validation, noise)
    return RecordingResult(
        rec, config, bandwidth, fc, system, first, chosen, excitation, consistency, validation,
        float(rec.t[split_index]), noise, problems,
    )  # fmt: skip


def diagnose(
    rec: Recording,
    bandwidth: float,
    cutoff: float,
    e: Estimate,
    excitation: Excitation,
    consistency: Consistency,
    validation: Validation,
    noise: tuple[float, float],
) -> tuple[str, ...]:
    """What looks wrong with an identification from a recording, each in a sentence."""
    out = []
    b = len(e.names)
    if e.rank < b:
        out.append(Text("rank {rank} of {b}: the motion cannot tell some parameters apart", rank=e.rank, b=b))
        out += list(excitation.reasons)
    elif e.cond > POOR_COND:
        out.append(
            Text(
                "normalised condition number {cond:.3g} > {poor:g}: the motion excites the parameters poorly "
                "(it "
                "was not designed for them)",
                cond=e.cond,
                poor=POOR_COND,
            )
        )
        out += [r for r in excitation.reasons if r.startswith("least information")]
    for j, (rms, floor) in enumerate(zip(validation.rms, noise, strict=True)):
        if floor > 0 and rms > RESIDUAL_ALARM * floor:
            out.append(
                Text(
                    "joint {j}: the held-out torque is predicted to {rms:.3g} N·m RMS, {ratio:.1f} × the "
                    "estimated torque noise {floor:.3g} N·m: the model misses something (friction that is "
                    "not "
                    "Coulomb + viscous, a rotor the model places elsewhere, flexibility, a torque that is "
                    "commanded rather than measured)",
                    j=j + 1,
                    rms=rms,
                    ratio=rms / floor,
                    floor=floor,
                )
            )
    out += list(consistency.problems)
    if cutoff > rec.fs / 5:
        out.append(
            Text(
                "the sampling rate {fs:.4g} Hz is low for the cutoff {cutoff:.3g} Hz: the filters and the "
                "differences want fs at least 5 × the cutoff",
                fs=rec.fs,
                cutoff=cutoff,
            )
        )
    if cutoff < 2 * bandwidth:
        out.append(
            Text(
                "the cutoff {cutoff:.3g} Hz is close to the motion's bandwidth {bandwidth:.3g} Hz: the "
                "filter "
                "distorts the motion itself",
                cutoff=cutoff,
                bandwidth=bandwidth,
            )
        )
    large = [f"{n} ({s:.3g} %)" for n, s in zip(e.names, e.sigma_pct, strict=True) if s > LARGE_SIGMA_PCT]
    if large:
        out.append(
            Text(
                "σ% above {large:g} %: {names}: poorly determined by these data",
                large=LARGE_SIGMA_PCT,
                names=", ".join(large),
            )
        )
    return tuple(out)


def cross_validate(result: RecordingResult, other: Recording) -> Validation:
    """The estimate of one recording predicting the whole of another (same constants and filters)."""
    return validate_recording(result.estimate.K, result.system, other, result.config, result.cutoff)
