"""Speed of the closed-loop simulation, printed: ``python -m tests.benchmarks.closed_loop``.

Side by side in one run, on the identification lab's closed-loop settings (10 s sampled at 1 kHz, the
PD + feedforward law updated 4 times per sample, one RK4 step per update: 40 000 steps):

- the baseline: the Python loop that generated those data before the compiled simulator, kept here
  verbatim (``baseline_track``, with its RK4 ``Integrator``: the generated kernel on Python floats);
- ``dynamics.identification.closed_loop.track`` today, on the compiled loop (``dynamics.control``).

Then the control lab's default run (computed torque, 10 s at 1 kHz), a batch of runs on one prepared
loop (what Monte Carlo and closed-loop identification do), and what the compiler costs: the first run
in a fresh process with an empty cache (compiling) and with the cache (loading), and the import of
``dynamics`` (which must not import numba). Figures, not assertions: the machine decides them; best and
median of the repeats, after a warm-up.

    python -m tests.benchmarks.closed_loop
    python -m tests.benchmarks.closed_loop --repeats 3 --no-fresh
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence

import numpy as np

from dynamics.identification.closed_loop import PDGains, _centred_mean
from dynamics.identification.trajectory import FourierTrajectory
from dynamics.model import _kernels as k
from dynamics.model.arrays import Array
from dynamics.model.four_solids import FourSolidArm, Rotor2, four_solids_ddm
from dynamics.model.numeric import ddm as ddm_numeric
from dynamics.model.numeric import effective, idm
from dynamics.model.params import Params
from tests.benchmarks import results as recorded


class BaselineIntegrator:
    """The RK4 integrator of the direct model as it was (Python floats, the generated kernel)."""

    def __init__(
        self, p: Params, gravity: bool = True, friction: bool = True, rotor: Rotor2 | None = None
    ) -> None:
        pe = effective(p, gravity, friction)
        at_rest = {
            (m1, m2): pe.replace(o1=pe.o1 * m1, o2=pe.o2 * m2) for m1 in (0.0, 1.0) for m2 in (0.0, 1.0)
        }
        # The note's arm, or with ``rotor`` the four solids of the appendix (dynamics.model.four_solids).
        self._kernel = k.ddm if rotor is None else k.four_solids_ddm
        self._p = at_rest if rotor is None else {key: FourSolidArm(v, rotor) for key, v in at_rest.items()}

    def accel(self, x: tuple[float, ...], G1: float, G2: float) -> tuple[float, float]:
        p = self._p[float(x[2] != 0.0), float(x[3] != 0.0)]
        a1, a2 = self._kernel(x[0], x[1], x[2], x[3], G1, G2, p)
        return float(a1), float(a2)

    def step(self, x: tuple[float, ...], G1: float, G2: float, dt: float) -> tuple[float, ...]:
        def f(y: tuple[float, ...]) -> tuple[float, ...]:
            return (y[2], y[3], *self.accel(y, G1, G2))

        k1 = f(x)
        k2 = f(tuple(xi + dt / 2 * ki for xi, ki in zip(x, k1, strict=True)))
        k3 = f(tuple(xi + dt / 2 * ki for xi, ki in zip(x, k2, strict=True)))
        k4 = f(tuple(xi + dt * ki for xi, ki in zip(x, k3, strict=True)))
        return tuple(
            xi + dt / 6 * (a + 2 * b + 2 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4, strict=True)
        )


def baseline_track(
    reference: FourierTrajectory,
    p: Params,
    t: Array,
    gains: PDGains | None = None,
    nominal: Params | None = None,
    gravity: bool = True,
    friction: bool = True,
    rotor: Rotor2 | None = None,
) -> tuple[Array, Array, Array, Array]:
    """The identification lab's closed loop as it was: a Python loop over the control updates."""
    gains = gains or PDGains()
    arm = BaselineIntegrator(p, gravity, friction, rotor)
    m = gains.substeps
    dt = (float(t[1] - t[0]) if len(t) > 1 else 0.0) / m
    tc = t[0] + np.arange(len(t) * m) * dt  # the controller's clock
    q_ref, qd_ref, qdd_ref = reference.evaluate(tc)
    ff = idm(q_ref, qd_ref, qdd_ref, nominal or Params(), gravity, friction)
    kp1, kp2 = gains.kp
    kd1, kd2 = gains.kd
    n = len(t)
    q, qd = np.empty((n, 2)), np.empty((n, 2))
    applied = np.empty((n * m, 2))  # the torque held over each control period
    x = (*(float(v) for v in q_ref[0]), *(float(v) for v in qd_ref[0]))
    for i in range(n * m):
        G1 = ff[i, 0] + kp1 * (q_ref[i, 0] - x[0]) + kd1 * (qd_ref[i, 0] - x[2])
        G2 = ff[i, 1] + kp2 * (q_ref[i, 1] - x[1]) + kd2 * (qd_ref[i, 1] - x[3])
        applied[i] = G1, G2
        if i % m == 0:  # a sample: the state the sensors see at this instant
            q[i // m], qd[i // m] = x[:2], x[2:]
        x = arm.step(x, G1, G2, dt)
        if not np.isfinite(x).all():
            raise FloatingPointError(f"the closed-loop simulation diverged at t = {tc[i]:.3f} s")
    Gamma = _centred_mean(applied, m)
    if rotor is not None:
        return q, qd, four_solids_ddm(q, qd, Gamma, p, rotor, gravity, friction), Gamma
    return q, qd, ddm_numeric(q, qd, Gamma, p, gravity, friction), Gamma


def _time(f: Callable[[], object], repeats: int) -> tuple[float, float]:
    f()  # warm-up: compilation or cache load, page faults
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


_FIRST_RUN = (
    "import time; t = time.perf_counter(); "
    "from dynamics import Params; from dynamics.control import Sinusoid, simulate; "
    "simulate(Sinusoid(), Params(), duration=0.1); print(time.perf_counter() - t)"
)
_IMPORT = (
    "import time, sys; t = time.perf_counter(); import dynamics; "
    "print(time.perf_counter() - t, 'numba' in sys.modules)"
)


def _row(name: str, best: float, median: float | None = None, extra: str = "") -> None:
    """One line of figures, in ms."""
    middle = "" if median is None else f"   median {median * 1e3:8.1f} ms"
    print(f"  {name:<44} best {best * 1e3:8.1f} ms{middle}{extra}")


def _fresh(code: str, env: dict[str, str]) -> str:
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    return done.stdout.strip()


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.closed_loop", description=__doc__)
    ap.add_argument("--repeats", type=int, default=5, help="repeats of each measurement (default 5)")
    ap.add_argument("--batch", type=int, default=100, help="runs in the batch (default 100)")
    ap.add_argument("--no-fresh", action="store_true", help="skip the fresh-process measurements")
    a = ap.parse_args(argv)
    if a.repeats < 1 or a.batch < 1:
        ap.error("--repeats and --batch must be at least 1")

    from dynamics.control import ClosedLoop, Controller, LinearArm
    from dynamics.identification import random_trajectory, sample_times, track, true_params

    t = sample_times(10.0, 1000.0)
    reference = random_trajectory(np.random.default_rng(0), t)
    p = true_params(0)
    new = track(reference, p, t)
    old = baseline_track(reference, p, t)
    difference = max(float(np.abs(x - y).max()) for x, y in zip(new, old, strict=True))
    print(
        "identification lab, closed-loop data: 10 s at 1 kHz, 4 control updates per sample (40 000 RK4 steps)"
    )
    base_best, base_median = _time(lambda: baseline_track(reference, p, t), max(1, a.repeats // 2))
    new_best, new_median = _time(lambda: track(reference, p, t), a.repeats)
    _row("baseline: the Python loop", base_best, base_median)
    _row("track() on the compiled loop", new_best, new_median)
    print(
        f"  {'speed-up':<44} {base_best / new_best:8.1f}x (best)   {base_median / new_median:5.1f}x (median);"
        f" largest difference in q, q̇, q̈, Γ: {difference:.1e}"
    )

    from dynamics.lab.control import true_model

    controller, belief = Controller("computed_torque"), true_model(p)
    runs: list = []
    best, median = _time(
        lambda: runs.append(ClosedLoop(reference, controller, 10.0).run(p, belief)), a.repeats
    )
    print("control lab, default run: computed torque, true model, 10 s at 1 kHz (10 000 periods)")
    _row("prepare + run + results", best, median, "   target < 300 ms")
    _row("of which the compiled loop", min(r.seconds for r in runs))
    rng = np.random.default_rng(1)
    arms = [
        LinearArm(belief.names, belief.K * rng.uniform(0.9, 1.1, len(belief.K)), p) for _ in range(a.batch)
    ]
    loop = ClosedLoop(reference, controller, 10.0)
    start = time.perf_counter()
    loop.run_many(arms, [belief] * a.batch)
    _row(f"a batch of {a.batch} arms (K̂ ± 10 %): one run", (time.perf_counter() - start) / a.batch)

    if not a.no_fresh:
        print("the compiler's costs, each in a fresh process")
        with tempfile.TemporaryDirectory() as cache:
            env = {**os.environ, "NUMBA_CACHE_DIR": cache}
            compiling = float(_fresh(_FIRST_RUN, env))
            loading = float(_fresh(_FIRST_RUN, env))
        print(f"  {'import + first run, empty cache':<44} {compiling:8.2f} s (numba compiles the loop)")
        print(f"  {'import + first run, cached':<44} {loading:8.2f} s (numba loads the machine code)")
        seconds, numba_loaded = _fresh(_IMPORT, dict(os.environ)).split()
        print(f"  {'import dynamics':<44} {float(seconds) * 1e3:8.1f} ms (numba imported: {numba_loaded})")
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("closed_loop", main))
