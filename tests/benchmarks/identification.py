"""Speed of the identification pipeline, printed: ``python -m tests.benchmarks.identification``.

The lab's targets: the whole pipeline on 10 s at 1 kHz (generate, quantise, filter, differentiate, build
W for 2 × 10^4 rows, base parameters, OLS and WLS, validation) under 0.5 s, and the trajectory
optimiser under 5 s. Each step is timed on its own, as a GUI would call it, then ``run`` end to end;
the best and the median of the repeats are printed (the first call, which imports scipy, is not
counted). Figures, not assertions: the machine decides them.

    python -m tests.benchmarks.identification             # 7 pipeline repeats, 3 optimiser runs
    python -m tests.benchmarks.identification --repeats 20 --optimiser-runs 1
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable, Sequence

import numpy as np

from dynamics.identification import (
    CRITERIA,
    FilterConfig,
    JointLimits,
    LabConfig,
    MeasurementConfig,
    OptimiserConfig,
    base_parameters_of_motion,
    build_system,
    excitation_of,
    measure,
    ols,
    optimise_trajectory,
    random_trajectory,
    run,
    sample_times,
    true_params,
    validate,
    wls,
)
from dynamics.model.choices import one_of
from tests.benchmarks import results as recorded


def _time(f: Callable[[], object], repeats: int) -> tuple[float, float]:
    f()  # warm-up: imports, caches
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


def pipeline(repeats: int) -> None:
    t = sample_times(10.0, 1000.0)
    trajectory = random_trajectory(np.random.default_rng(0), t)
    p = true_params(0)
    config, filters = MeasurementConfig(), FilterConfig()
    rng = np.random.default_rng(1)
    data = measure(trajectory, p, config, rng)
    system, _ = build_system(data.t, data.q, data.Gamma, data.fs, trajectory.bandwidth, p)
    K = wls(system).K
    steps: dict[str, Callable[[], object]] = {
        "generate + quantise + noise": lambda: measure(trajectory, p, config, rng),
        "excitation (W of 2e4 rows, cond)": lambda: excitation_of(*trajectory.evaluate(t), p),
        "filter, differentiate, W, parallel": lambda: build_system(
            data.t, data.q, data.Gamma, data.fs, trajectory.bandwidth, p, "vertical_friction", filters
        ),
        "base parameters (standard, QR)": lambda: base_parameters_of_motion(trajectory.evaluate(t), p),
        "OLS + WLS": lambda: wls(system, ols(system)),
        "validation (new data, predict)": lambda: validate(
            K, system.columns, measure(trajectory, p, config, rng), p
        ),
    }
    print(f"pipeline steps, 10 s at 1 kHz ({len(t)} samples, {2 * len(t)} rows of W), {repeats} repeats:")
    total_best = 0.0
    for name, f in steps.items():
        best, median = _time(f, repeats)
        total_best += best
        print(f"  {name:<38} best {best * 1e3:7.1f} ms   median {median * 1e3:7.1f} ms")
    print(f"  {'sum of the steps':<38} best {total_best * 1e3:7.1f} ms")
    best, median = _time(lambda: run(LabConfig(), trajectory=trajectory), repeats)
    print(f"  {'run(LabConfig()), end to end':<38} best {best * 1e3:7.1f} ms   median {median * 1e3:7.1f} ms")
    best, median = _time(
        lambda: run(LabConfig(measurement=MeasurementConfig(source="closed_loop")), trajectory=trajectory), 1
    )
    print(f"  {'  the same with closed-loop data':<38} best {best * 1e3:7.1f} ms")


def monte_carlo_run(runs: int) -> None:
    """100 repetitions of the default lab (its optimised trajectory, designed once beforehand), beside
    one identification of the same data in the same run: the ratio says what the repetition costs."""
    from dynamics.identification import identify, make_trajectory
    from dynamics.identification.monte_carlo import monte_carlo

    config = LabConfig()
    t = sample_times(10.0, 1000.0)
    trajectory = make_trajectory(config, t)
    truth = config.robot
    data = measure(trajectory, truth, config.measurement, np.random.default_rng(0))
    single, _ = _time(lambda: identify(config, data, truth), 5)
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        monte_carlo(config, 100, trajectory)
        times.append(time.perf_counter() - start)
    print(
        f"Monte Carlo, 100 repetitions of the default lab, {runs} runs: best {min(times):.2f} s, "
        f"worst {max(times):.2f} s (target 5 s); one identification {single * 1e3:.1f} ms, "
        f"100 of them {100 * single:.2f} s"
    )
    limited = JointLimits(Gamma_max=(3.0, 1.0))
    start = time.perf_counter()
    o = optimise_trajectory(t, limits=limited)
    print(f"optimiser with torque limits 3 / 1 N·m: {time.perf_counter() - start:.2f} s; {o.binding_text()}")


def optimiser(runs: int) -> None:
    t = sample_times(10.0, 1000.0)
    o = OptimiserConfig()
    print(f"trajectory optimiser ({o.harmonics} harmonics, {o.restarts} restarts, Powell), {runs} runs:")
    for criterion in CRITERIA:
        times, conds, evaluations = [], [], 0
        for _ in range(runs):
            start = time.perf_counter()
            config = OptimiserConfig(criterion=one_of("criterion", criterion, CRITERIA))
            result = optimise_trajectory(t, config=config)
            times.append(time.perf_counter() - start)
            conds.append(excitation_of(*result.trajectory.evaluate(t)).cond)
            evaluations = result.evaluations
        print(
            f"  {criterion:<9} best {min(times):5.2f} s   worst {max(times):5.2f} s   "
            f"normalised cond {conds[0]:.2f} ({evaluations} evaluations)"
        )


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.identification", description=__doc__)
    ap.add_argument("--repeats", type=int, default=7, help="repeats of each pipeline step (default 7)")
    ap.add_argument("--optimiser-runs", type=int, default=3, help="runs of the optimiser (default 3)")
    a = ap.parse_args(argv)
    if a.repeats < 1 or a.optimiser_runs < 1:
        ap.error("--repeats and --optimiser-runs must be at least 1")
    pipeline(a.repeats)
    monte_carlo_run(a.optimiser_runs)
    optimiser(a.optimiser_runs)
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("identification", main))
