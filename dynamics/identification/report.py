"""The results of a session as a readable table, a JSON-ready dict and a CSV data set.

One place decides what a session reports, so that the command line, the app's download buttons and the
tests all see the same figures. Non-finite numbers (the σ% of a parameter estimated as 0, the condition
number of a lost rank) become ``None`` in JSON, which has no NaN or infinity.
"""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any

import numpy as np

from ..model.glossary import GLOSSARY
from ..model.text import Text
from .measurement import Measurements, quantisation_step
from .pipeline import LabConfig, LabResult
from .trajectory import binding_limits, sample_times

CSV_HEADER = "t_s,q1_rad,q2_rad,Gamma1_Nm,Gamma2_Nm"


def _num(x: float) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def _nums(xs: Any) -> list[float | None]:
    return [_num(x) for x in np.asarray(xs, dtype=float).ravel()]


def as_json(result: LabResult) -> dict[str, Any]:
    """Every figure of the session, in plain JSON types (the CLI's ``--json``, the app's download)."""
    c, e, v = result.config, result.estimate, result.validation
    m = c.measurement
    s = result.system
    out: dict[str, Any] = {
        "model": c.model,
        "seed": c.seed,
        "robot_seed": c.robot_seed if c.robot_seed is not None else c.seed,
        "true_robot": c.true_robot,
        "true_model": c.true_model,
        "data_from": data_from(c),
        "estimator": e.method,
        "energy_interval": c.energy_interval if c.estimator == "energy" else None,
        "names": list(result.names),
        "units": [GLOSSARY[n].unit if n in GLOSSARY else "" for n in result.names],
        "true": _nums(result.true_K),
        "estimate": _nums(e.K),
        "error_pct": _nums(result.error_pct),
        "sigma": _nums(e.sigma),
        "sigma_pct": _nums(e.sigma_pct),
        "beyond_3sigma": list(result.beyond_3sigma),
        "rank": e.rank,
        "cond": _num(e.cond),
        "residual_rms": _nums(e.residual_rms),
        "joint_sigma": None if e.joint_sigma is None else _nums(e.joint_sigma),
        "validation_rms": _nums(v.rms),
        "noise_floor": _nums(v.noise_floor),
        "validation_ratio": [None if r is None else _num(r) for r in v.ratio],
        "physical": result.consistency.physical,
        "problems": list(result.consistency.problems),
        "excitation": {
            "trajectory": c.trajectory,
            "rank": result.excitation.rank,
            "cond": _num(result.excitation.cond),
            "poor": result.excitation.poor,
            "reasons": list(result.excitation.reasons),
        },
        "base_parameters": {
            "rank": result.base.rank,
            "pivoted": result.base.describe(result.truth),
            "note_order": None if result.base_note is None else result.base_note.describe(result.truth),
        },
        "trajectory": {
            "base_frequency": result.trajectory.base_frequency,
            "a": result.trajectory.a.tolist(),
            "b": result.trajectory.b.tolist(),
            "q0": result.trajectory.q0.tolist(),
            **_limits_json(result),
        },
        "measurement": {
            "fs": m.fs,
            "duration": m.duration,
            "counts": m.counts,
            "q_noise_deg": float(np.rad2deg(m.q_noise)),
            "torque_noise": list(m.torque_noise),
            "source": m.source,
        },
        "processing": {
            "derivatives": c.derivatives,
            "cutoff": s.cutoff,
            "parallel_cutoff": s.parallel_cutoff,
            "decimation": s.decimation,
            "rows": int(s.W.shape[0]),
        },
    }
    if result.constrained is not None:
        k, cv = result.constrained, result.constrained_validation
        assert cv is not None and result.constrained_consistency is not None
        out["constrained"] = {
            "estimate": _nums(k.K),
            "error_pct": _nums(100 * (k.K - result.true_K) / np.abs(result.true_K)),
            "validation_rms": _nums(cv.rms),
            "physical": result.constrained_consistency.physical,
            "problems": list(result.constrained_consistency.problems),
        }
    return out


def _bindings(result: LabResult) -> tuple:
    m = result.config.measurement
    t = sample_times(m.duration, m.fs)
    return binding_limits(result.trajectory, result.config.limits, t, result.config.nominal_torque)


def _limits_json(result: LabResult) -> dict[str, Any]:
    """The torque limits and what binds: which limits the reference reaches."""
    limit = result.config.limits.Gamma_max
    return {
        "torque_limit": None if limit is None else list(limit),
        "binding": [
            {"joint": b.joint, "limit": b.quantity, "bound": b.bound, "unit": b.unit, "text": str(b)}
            for b in _bindings(result)
        ],
    }


def data_from(c: LabConfig) -> str:
    """Which physics generated the data, in words (the table, the JSON and the app's page say it)."""
    if c.true_model == "appendix":
        return Text(
            "the four solids of the appendix (rotor 2 a solid of its own: {mr2:g} kg at r1 = {r1:g} m); the "
            "true "
            "values are those of zz1', mx1', zz2', Ia2'",
            mr2=c.rotor.mr2,
            r1=c.rotor.r1,
        )
    return Text("the note's model (rotor 2 turning at n2 θ̇2, its mass in link 1)")


def _fmt(x: float | None, spec: str) -> str:
    return "—" if x is None or not math.isfinite(x) else format(x, spec)


def table(result: LabResult) -> str:
    """The session as text: the set-up, one line per parameter, residuals, validation, consistency."""
    c, e, v, s = result.config, result.estimate, result.validation, result.system
    m = c.measurement
    robot = c.robot_seed if c.robot_seed is not None else c.seed
    enc = "no quantisation"
    if m.counts:
        enc = f"{m.counts}-count encoders ({quantisation_step(m.counts, result.truth)[0]:.3g} rad at joint 1)"
    lines = [
        f"Identification of the 2R arm: model {c.model}, {e.method.upper()}, seed {c.seed} "
        f"(true robot: {c.true_robot}" + (f", robot seed {robot})" if c.true_robot == "perturbed" else ")"),
        f"data from {data_from(c)}",
        f"trajectory: {c.trajectory}, {result.trajectory.harmonics} harmonics on "
        f"{result.trajectory.base_frequency:g} Hz; {result.excitation.summary()}",
        "limits reached: "
        + ("; ".join(str(b) for b in _bindings(result)) or "none")
        + (
            ""
            if c.limits.Gamma_max is None
            else f" (torque limits {c.limits.Gamma_max[0]:g} / {c.limits.Gamma_max[1]:g} N·m, nominal robot)"
        ),
        f"data: {m.duration:g} s at {m.fs:g} Hz ({m.source}), {enc}, q noise {np.rad2deg(m.q_noise):.3g}°, "
        f"torque noise {m.torque_noise[0]:g} / {m.torque_noise[1]:g} N·m",
        "processing: "
        + (
            "exact q̇, q̈"
            if c.derivatives == "exact"
            else f"cutoff {_fmt(s.cutoff, 'g')} Hz, parallel filter {_fmt(s.parallel_cutoff, 'g')} Hz, "
            f"decimation {s.decimation}"
        )
        + f" -> {s.W.shape[0]} rows"
        + (f"; energy model on intervals of {c.energy_interval:g} s" if c.estimator == "energy" else ""),
        "",
        f"{'param':<6} {'unit':<10} {'true':>12} {'estimate':>12} {'error %':>9} {'σ %':>8}",
    ]
    rows = zip(
        result.names, result.true_K, e.K, result.error_pct, e.sigma_pct, result.beyond_3sigma, strict=True
    )
    for name, true, est, err, sp, beyond in rows:
        unit = GLOSSARY[name].unit if name in GLOSSARY else ""
        lines.append(
            f"{name:<6} {unit:<10} {true:>12.6g} {est:>12.6g} {_fmt(err, '9.3f')} {_fmt(sp, '8.3f')}"
            + ("  > 3σ" if beyond else "")
        )
    ratio = [_fmt(r, ".2f") for r in v.ratio]
    lines += [
        "",
        f"rank {e.rank}/{len(e.names)}, normalised cond {_fmt(e.cond, '.3g')}; residual RMS "
        f"{e.residual_rms[0]:.3g} / {e.residual_rms[1]:.3g} N·m (joints 1 / 2, filtered data)",
        f"validation RMS {v.rms[0]:.4g} / {v.rms[1]:.4g} N·m against the noise floor "
        f"{v.noise_floor[0]:.4g} / {v.noise_floor[1]:.4g} N·m (× {ratio[0]} / {ratio[1]})",
        "> 3σ: an error beyond three standard deviations; σ% does not tell the truth there."
        if any(result.beyond_3sigma)
        else "every error within 3σ",
        "physically consistent: "
        + (
            "yes"
            if result.consistency.physical
            else "NO\n" + "\n".join(f"- {p}" for p in result.consistency.problems)
        ),
    ]
    if result.constrained is not None and result.constrained_validation is not None:
        cv = result.constrained_validation
        lines.append(
            f"constrained fit: validation RMS {cv.rms[0]:.4g} / {cv.rms[1]:.4g} N·m; "
            + " ".join(f"{n}={k:.6g}" for n, k in zip(result.names, result.constrained.K, strict=True))
        )
    lines += ["", f"base parameters of the standard model on this trajectory: rank {result.base.rank}"]
    lines += ["  QR with column pivoting (the largest column first: Ia1 carries Ja / n1²):"]
    lines += [f"    {line}" for line in result.base.describe(result.truth)]
    if result.base_note is not None:
        lines += ["  the note's column order (zz1 carries Ja, mx1 carries MXa, eqs. (28), (34)):"]
        lines += [f"    {line}" for line in result.base_note.describe(result.truth) if "+" in line]
    return "\n".join(lines)


def csv_text(data: Measurements) -> str:
    """The data set as a student would get it from the lab: t (s), measured q (rad), measured Γ (N·m),
    one header line (for a download button; ``write_csv`` writes the same to a file)."""
    buffer = io.StringIO()
    rows = np.column_stack([data.t, data.q, data.Gamma])
    np.savetxt(buffer, rows, delimiter=",", header=CSV_HEADER, comments="", fmt="%.10g")
    return buffer.getvalue()


def write_csv(data: Measurements, path: str | Path) -> None:
    """``csv_text`` to a file."""
    Path(path).write_text(csv_text(data), encoding="utf-8")
