"""The closed loop, compiled: sensors, control law, saturation and RK4 integration, one control period
at a time, in machine code (numba).

Why compiled: a closed loop is sequential -- each torque depends on the state the previous one produced
-- so numpy cannot vectorise it over time, and a Python loop pays ~50 µs a step in interpreter overhead
(``python -m tests.benchmarks.closed_loop`` prints the figures). The physics is not written here: the
arm's direct model is the generated ``_kernels.ddm`` and the controller's model the generated
``_kernels.regressor_standard``, both compiled as they are, so the loop computes exactly the numbers of
``dynamics.model.numeric`` and ``dynamics.model.regressor``. Compiled functions are cached on disk
(``cache=True``):
the first run on a machine compiles (seconds), later processes load the machine code.

numba checks a cached function against its own source file only, not against the functions it calls:
the cache is therefore dropped whenever ``_kernels.py`` differs from the one it was compiled from
(``drop_stale_cache``), so a regenerated derivation never runs on old machine code.

Importing this module imports numba; ``dynamics.control.simulate`` imports it on the first run only.
"""

from __future__ import annotations

from hashlib import sha256
from pathlib import Path

import numba
import numpy as np
from numba import literal_unroll

from ..model import _kernels as k
from ..model.params import STANDARD_NAMES

# Control laws: what the controller adds to feedforward + PD, or computed torque.
LAW_PD = 0  # Γ = ff + Kp e + Kv ė (ff: zero, or the IDM along the reference, precomputed)
LAW_GRAVITY = 1  # Γ = Ĝ(q) [+ F̂(q̇)] + Kp e + Kv ė
LAW_COMPUTED_TORQUE = 2  # Γ = W(q, q̇, v) K̂, v = q̈_r + Kv ė + Kp e


def drop_stale_cache(folder: Path, kernels: Path) -> bool:
    """Delete this module's cached machine code in ``folder`` unless it was compiled from ``kernels`` as
    it is now (a digest beside it says); True when it was dropped. Best effort: a read-only install
    keeps numba's cache elsewhere, and its files change only with this one."""
    stamp = folder / "_loop.kernels.sha256"
    digest = sha256(kernels.read_bytes()).hexdigest()
    try:
        if stamp.read_text() == digest:
            return False
    except OSError:
        pass
    try:
        for cached in folder.glob("_loop.*.nb[ic]"):
            cached.unlink(missing_ok=True)
        folder.mkdir(exist_ok=True)
        stamp.write_text(digest)
    except OSError:
        pass
    return True


drop_stale_cache(Path(__file__).with_name("__pycache__"), Path(k.__file__))

_SHAPE, _PLACES = k.LAYOUTS["regressor_standard"]  # each output: one entry (row, column) of W
ROWS = np.array([places[0][0] for places in _PLACES], dtype=np.int64)
COLS = np.array([places[0][1] for places in _PLACES], dtype=np.int64)
assert (2, len(STANDARD_NAMES)) == _SHAPE and all(len(places) == 1 for places in _PLACES)

# error_model "numpy": a division by zero gives inf (caught as a runaway), not an exception.
_JIT = {"error_model": "numpy", "nogil": True}  # nogil: sessions simulate in parallel
_ddm = numba.njit(**_JIT)(k.ddm)
_four_solids_ddm = numba.njit(**_JIT)(k.four_solids_ddm)
_regressor = numba.njit(**_JIT)(k.regressor_standard)


@numba.njit(**_JIT)
def _row_sums(w, K):  # pragma: no cover - compiled
    """Σ_j W_ij K_j from the non-zero entries ``w`` of W (a tuple: some entries are integer constants)."""
    G1 = 0.0
    G2 = 0.0
    i = 0
    for x in literal_unroll(w):  # literal_unroll: the tuple mixes floats and ints
        if ROWS[i] == 0:
            G1 += x * K[COLS[i]]
        else:
            G2 += x * K[COLS[i]]
        i += 1  # noqa: SIM113 - literal_unroll takes no enumerate
    return G1, G2


@numba.njit(**_JIT)
def torque_from_regressor(q1, q2, qd1, qd2, a1, a2, p, K):  # pragma: no cover - compiled
    """Γ = W(q, q̇, a) K with the standard model's W (the constants l1, g, n1, n2 read from ``p``)."""
    return _row_sums(_regressor(q1, q2, qd1, qd2, a1, a2, p), K)


@numba.njit(**_JIT)
def accel(q1, q2, qd1, qd2, G1, G2, p, four):  # pragma: no cover - compiled
    """q̈ of the arm ``p`` under Γ (the four solids of the appendix when ``four``); a joint at exactly
    zero speed feels no friction offset o_i (eq. (24) gives the offset even at rest, a constant torque
    that would start a motion by itself)."""
    if qd1 == 0.0:
        G1 += p.o1
    if qd2 == 0.0:
        G2 += p.o2
    if four:
        return _four_solids_ddm(q1, q2, qd1, qd2, G1, G2, p)
    return _ddm(q1, q2, qd1, qd2, G1, G2, p)


@numba.njit(**_JIT)
def rk4(x, G1, G2, h, p, four):  # pragma: no cover - compiled
    """One classical Runge-Kutta step of length ``h`` of the state x = (q1, q2, qd1, qd2), Γ held."""
    a1, a2 = accel(x[0], x[1], x[2], x[3], G1, G2, p, four)
    k1 = (x[2], x[3], a1, a2)
    y = (x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1], x[2] + 0.5 * h * k1[2], x[3] + 0.5 * h * k1[3])
    a1, a2 = accel(y[0], y[1], y[2], y[3], G1, G2, p, four)
    k2 = (y[2], y[3], a1, a2)
    y = (x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1], x[2] + 0.5 * h * k2[2], x[3] + 0.5 * h * k2[3])
    a1, a2 = accel(y[0], y[1], y[2], y[3], G1, G2, p, four)
    k3 = (y[2], y[3], a1, a2)
    y = (x[0] + h * k3[0], x[1] + h * k3[1], x[2] + h * k3[2], x[3] + h * k3[3])
    a1, a2 = accel(y[0], y[1], y[2], y[3], G1, G2, p, four)
    s = h / 6.0
    return (
        x[0] + s * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + y[2]),
        x[1] + s * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + y[3]),
        x[2] + s * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + a1),
        x[3] + s * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + a2),
    )


@numba.njit(cache=True, **_JIT)  # the callees' machine code is cached inside the caller's
def run(
    law, arm, four, belief, K_model, K_friction, friction_compensation, Kp, Kv, saturation,
    q_ref, qd_ref, qdd_ref, ff, dt, substeps, delay, encoder, x0, max_speed, xs, Gs, saturated,
):  # pragma: no cover - compiled  # fmt: skip
    """Simulate len(ff) control periods; returns the index of the period where the state ran away, or -1.

    Per period k: the sensors read the state (positions rounded to ``encoder`` steps when > 0, speeds
    then by backward differences); the law gives Γ; with ``delay`` the Γ of period k - 1 is applied
    instead; each joint's torque is clipped to ±``saturation``; RK4 integrates ``substeps`` steps with Γ
    held (zero-order hold). ``xs[k]`` is the state at the start of period k (``xs[n]`` the last one),
    ``Gs[k]`` the torque applied over it, ``saturated[k]`` whether the clipping changed it.
    """
    n = ff.shape[0]
    h = dt / substeps
    x = (x0[0], x0[1], x0[2], x0[3])
    qm_prev1 = 0.0
    qm_prev2 = 0.0
    P1 = 0.0
    P2 = 0.0
    for kk in range(n):
        xs[kk, 0], xs[kk, 1], xs[kk, 2], xs[kk, 3] = x
        # Sensors.
        qm1, qm2, qdm1, qdm2 = x
        if encoder[0] > 0.0:
            qm1 = encoder[0] * np.rint(x[0] / encoder[0])
            qm2 = encoder[1] * np.rint(x[1] / encoder[1])
            if kk > 0:
                qdm1 = (qm1 - qm_prev1) / dt
                qdm2 = (qm2 - qm_prev2) / dt
        qm_prev1, qm_prev2 = qm1, qm2
        # Control law.
        e1, e2 = q_ref[kk, 0] - qm1, q_ref[kk, 1] - qm2
        ed1, ed2 = qd_ref[kk, 0] - qdm1, qd_ref[kk, 1] - qdm2
        if law == LAW_COMPUTED_TORQUE:
            v1 = qdd_ref[kk, 0] + Kv[0] * ed1 + Kp[0] * e1
            v2 = qdd_ref[kk, 1] + Kv[1] * ed2 + Kp[1] * e2
            G1, G2 = torque_from_regressor(qm1, qm2, qdm1, qdm2, v1, v2, belief, K_model)
            if friction_compensation:
                f1, f2 = torque_from_regressor(qm1, qm2, qdm1, qdm2, 0.0, 0.0, belief, K_friction)
                G1 += f1
                G2 += f2
        else:
            G1 = ff[kk, 0] + Kp[0] * e1 + Kv[0] * ed1
            G2 = ff[kk, 1] + Kp[1] * e2 + Kv[1] * ed2
            if law == LAW_GRAVITY:
                g1, g2 = torque_from_regressor(qm1, qm2, 0.0, 0.0, 0.0, 0.0, belief, K_model)
                G1 += g1
                G2 += g2
                if friction_compensation:
                    f1, f2 = torque_from_regressor(qm1, qm2, qdm1, qdm2, 0.0, 0.0, belief, K_friction)
                    G1 += f1
                    G2 += f2
        # One period late, when asked; then the motors' limits.
        if delay and kk > 0:
            G1, G2, P1, P2 = P1, P2, G1, G2
        else:
            P1, P2 = G1, G2
        A1 = min(max(G1, -saturation[0]), saturation[0])
        A2 = min(max(G2, -saturation[1]), saturation[1])
        saturated[kk, 0] = A1 != G1
        saturated[kk, 1] = A2 != G2
        Gs[kk, 0], Gs[kk, 1] = A1, A2
        # The arm.
        for _ in range(substeps):
            x = rk4(x, A1, A2, h, arm, four)
        finite = np.isfinite(x[0]) and np.isfinite(x[1])
        if not (finite and abs(x[2]) <= max_speed and abs(x[3]) <= max_speed):  # False for a NaN too
            return kk
    xs[n, 0], xs[n, 1], xs[n, 2], xs[n, 3] = x
    return -1
