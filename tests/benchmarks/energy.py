"""The energy model against the IDM route on the same data, printed: ``python -m tests.benchmarks.energy``.

For each seed (a new hidden robot and new noise, the default optimised trajectory), the lab is run twice
on the same measurements -- the IDM route (WLS on Γ = W K, the default) and the energy model
(``--estimator energy``: the power integrated over intervals, no q̈) -- and the errors are compared:
the largest and the median |error| of each base parameter, the share of seeds within the accuracy
bounds (inertial 0.5 %, Fs_j and Fv_j 1.5 %) and the RMS of error/σ (1 when σ% is honest). Then the
same with noisy positions: the 'high' noise (1e-2° on q, 0.2 / 0.1 N·m) under a cutoff of 100 Hz,
where q̈ carries the position noise; and 0.1° of position noise under the default filter.

    python -m tests.benchmarks.energy              # 50 seeds, about 20 s
    python -m tests.benchmarks.energy --seeds 200 --interval 0.05
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from dynamics.identification import (
    FilterConfig,
    LabConfig,
    LabResult,
    MeasurementConfig,
    optimise_trajectory,
    run,
    sample_times,
)
from dynamics.identification.energy import INTERVAL
from tests.benchmarks import results as recorded
from tests.benchmarks.accuracy import FRICTION, INERTIAL

SCENARIOS = {
    "default data (standard noise, default filter)": {},
    "noisy positions: 'high' noise, cutoff 100 Hz": {
        "measurement": MeasurementConfig.with_noise("high"),
        "filters": FilterConfig(cutoff=100.0),
    },
    "noisy positions: 0.1° on q, default filter": {
        "measurement": MeasurementConfig(q_noise=float(np.deg2rad(0.1)))
    },
}


def _row(label: str, values: np.ndarray, fmt: str = "8.3f") -> str:
    return f"   {label:<22}" + " ".join(format(float(v), fmt) for v in values)


def scenario_runs(seeds: int = 50, interval: float = INTERVAL) -> dict[str, dict[str, list[LabResult]]]:
    """Per scenario, the lab's runs for seeds 0 to ``seeds`` - 1 by the IDM route ('wls') and the energy
    model ('energy') on the same measurements (what this command prints, and the README quotes)."""
    trajectory = optimise_trajectory(sample_times(10.0, 1000.0)).trajectory
    return {
        title: {
            estimator: [
                run(
                    LabConfig(seed=s, estimator=estimator, energy_interval=interval, **changes),
                    trajectory=trajectory,
                )
                for s in range(seeds)
            ]
            for estimator in ("wls", "energy")
        }
        for title, changes in SCENARIOS.items()
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--seeds", type=int, default=50, help="seeds per scenario (default 50)")
    ap.add_argument(
        "--interval", type=float, default=INTERVAL, help=f"energy interval, s (default {INTERVAL})"
    )
    a = ap.parse_args(argv)
    if not 1 <= a.seeds <= 2000:
        ap.error(f"--seeds must be from 1 to 2000, got {a.seeds}")
    if not 0 < a.interval <= 1:
        ap.error(f"--interval must be in (0, 1] s, got {a.interval:g}")
    start = time.perf_counter()
    for title, results in scenario_runs(a.seeds, a.interval).items():
        print(f"\n{title}, {a.seeds} seeds, energy interval {a.interval:g} s")
        names = results["wls"][0].names
        print(f"   {'':<22}" + " ".join(f"{n:>8}" for n in names))
        for estimator, label in (("wls", "IDM (WLS)"), ("energy", "energy model")):
            runs = results[estimator]
            err = np.array([np.abs(r.error_pct) for r in runs])
            z = np.array([(r.estimate.K - r.true_K) / r.estimate.sigma for r in runs])
            inertial = [names.index(n) for n in INERTIAL]
            friction = [names.index(n) for n in FRICTION]
            ok = (err[:, inertial].max(axis=1) <= 0.5) & (err[:, friction].max(axis=1) <= 1.5)
            print(f"   {label}: every bound met on {100 * ok.mean():.1f} % of the seeds")
            print(_row("max |error| %", err.max(axis=0)))
            print(_row("median |error| %", np.median(err, axis=0)))
            print(_row("mean error % (bias)", np.mean([r.error_pct for r in runs], axis=0)))
            print(_row("RMS of error/σ", np.sqrt(np.mean(z**2, axis=0)), "8.2f"))
    print(f"\n(total {time.perf_counter() - start:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("energy", main))
