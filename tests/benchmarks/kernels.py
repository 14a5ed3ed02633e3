"""Speed of the numeric model, printed: ``python -m tests.benchmarks.kernels [--samples N] [--repeat R]``.

Figures are ns per sample (best of R runs) on N random states, next to two baselines over the same
formulas: a plain per-sample Python loop (math module) and a plain vectorised numpy version of eq. (24)
written the obvious way. Also the time to import ``dynamics`` and compute the first torque, in a fresh
interpreter. Run it on a quiet machine: other processes on the same cores change every figure.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable

import numpy as np

from dynamics import Params, breakdown, idm, regressor
from tests.benchmarks import results as recorded


def numpy_baseline(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, p: Params) -> np.ndarray:
    """Eq. (24) in plain vectorised numpy, as one would first write it (the baseline to beat)."""
    q1, q2, qd1, qd2, qdd1, qdd2 = q[..., 0], q[..., 1], qd[..., 0], qd[..., 1], qdd[..., 0], qdd[..., 1]
    H11 = p.zz1 + p.n1**2 * p.Ia1 + p.zz2 + 2 * p.l1 * p.mx2 * np.cos(q2) + p.l1**2 * p.m2
    H12 = p.zz2 + p.l1 * p.mx2 * np.cos(q2)
    H22 = p.zz2 + p.n2**2 * p.Ia2
    Gamma1 = (
        H11 * qdd1 + H12 * qdd2
        - p.l1 * p.mx2 * np.sin(q2) * qd2**2 - 2 * p.l1 * p.mx2 * np.sin(q2) * qd1 * qd2
        + p.g * (p.mx1 + p.l1 * p.m2) * np.cos(q1) + p.g * p.mx2 * np.cos(q1 + q2)
        + p.Fs1 * np.sign(qd1) + p.o1 + p.Fv1 * qd1
    )  # fmt: skip
    Gamma2 = (
        H22 * qdd2 + H12 * qdd1 + p.l1 * p.mx2 * np.sin(q2) * qd1**2 + p.g * p.mx2 * np.cos(q1 + q2)
        + p.Fs2 * np.sign(qd2) + p.o2 + p.Fv2 * qd2
    )  # fmt: skip
    return np.stack([Gamma1, Gamma2], axis=-1)


def loop_baseline(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, p: Params) -> list[tuple[float, float]]:
    """Eq. (24) one sample at a time with the math module: what a per-sample Python loop costs."""
    out = []
    sgn = lambda x: (x > 0) - (x < 0)  # noqa: E731
    for (q1, q2), (qd1, qd2), (qdd1, qdd2) in zip(q.tolist(), qd.tolist(), qdd.tolist(), strict=True):
        c2, s2 = math.cos(q2), math.sin(q2)
        H11 = p.zz1 + p.n1**2 * p.Ia1 + p.zz2 + 2 * p.l1 * p.mx2 * c2 + p.l1**2 * p.m2
        H12 = p.zz2 + p.l1 * p.mx2 * c2
        H22 = p.zz2 + p.n2**2 * p.Ia2
        G = p.g * p.mx2 * math.cos(q1 + q2)
        Gamma1 = (
            H11 * qdd1 + H12 * qdd2 - p.l1 * p.mx2 * s2 * (qd2 * qd2 + 2 * qd1 * qd2)
            + p.g * (p.mx1 + p.l1 * p.m2) * math.cos(q1) + G + p.Fs1 * sgn(qd1) + p.o1 + p.Fv1 * qd1
        )  # fmt: skip
        Gamma2 = (
            H22 * qdd2
            + H12 * qdd1
            + p.l1 * p.mx2 * s2 * qd1 * qd1
            + G
            + p.Fs2 * sgn(qd2)
            + p.o2
            + p.Fv2 * qd2
        )
        out.append((Gamma1, Gamma2))
    return out


def best_ns_per_sample(f: Callable[[], object], n: int, repeat: int) -> float:
    f()  # warm-up: page faults, thread pool start
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best / n * 1e9


def import_and_first_torque() -> float:
    code = (
        "import time; t = time.perf_counter(); import dynamics; "
        "dynamics.idm([0.1, 0.2], [0.0, 0.0], [0.0, 0.0], dynamics.Params()); print(time.perf_counter() - t)"
    )
    runs = [
        float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
    ]
    runs += [
        float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
    ]
    return min(runs)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Speed of dynamics' numeric model (ns per sample).")
    parser.add_argument("--samples", type=int, default=1_000_000, help="random states (default 10^6)")
    parser.add_argument("--repeat", type=int, default=5, help="runs, best taken (default 5)")
    args = parser.parse_args(argv)
    if args.samples < 1 or args.repeat < 1:
        parser.error("--samples and --repeat must be positive")
    n = args.samples
    rng = np.random.default_rng(0)
    q, qd, qdd = (rng.uniform(-3, 3, (n, 2)) for _ in range(3))
    p = Params()
    assert np.allclose(
        idm(q[:1000], qd[:1000], qdd[:1000], p), numpy_baseline(q[:1000], qd[:1000], qdd[:1000], p)
    )
    threads = os.environ.get("DYNAMICS_THREADS", f"default ({min(os.cpu_count() or 1, 4)})")
    print(f"{n} random states, best of {args.repeat}, DYNAMICS_THREADS={threads}, {os.cpu_count()} CPUs")
    rows = [
        ("idm", lambda: idm(q, qd, qdd, p), n, "target <= 60"),
        ("breakdown", lambda: breakdown(q, qd, qdd, p), n, ""),
        (
            "regressor vertical_friction",
            lambda: regressor(q, qd, qdd, p, "vertical_friction"),
            n,
            "target <= 120",
        ),
        ("baseline: plain numpy eq. (24)", lambda: numpy_baseline(q, qd, qdd, p), n, ""),
    ]
    m = min(n, 20_000)
    rows.append(("baseline: Python loop eq. (24)", lambda: loop_baseline(q[:m], qd[:m], qdd[:m], p), m, ""))
    for name, f, size, target in rows:
        print(f"  {name:34s} {best_ns_per_sample(f, size, args.repeat):9.1f} ns/sample  {target}")
    print(f"  import dynamics + first torque     {import_and_first_torque() * 1e3:9.1f} ms  target < 1000")
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("kernels", main))
