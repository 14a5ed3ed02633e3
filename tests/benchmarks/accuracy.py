"""Measure the identification lab's accuracy figures and print them: ``python -m tests.benchmarks.accuracy``.

Over many seeds (each a new hidden robot and new noise) on the default pipeline: the error of each base
parameter, its reported σ%, how often the error lies within 3σ (is σ% honest?), the validation RMS
against the noise floor, and the share of seeds meeting the lab's bounds (inertial 0.5 %, friction
1.5 %). Then the figures of the lessons: exact data, the optimiser against random trajectories, the
poor trajectories, the four pre-processing failures and the constrained fit.

    python -m tests.benchmarks.accuracy               # 200 seeds, about 12 s
    python -m tests.benchmarks.accuracy --seeds 50 --criterion logdet
    python -m tests.benchmarks.accuracy --criterion cond --harmonics 5
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence

import numpy as np

from dynamics.identification import (
    CRITERIA,
    POOR_KINDS,
    FilterConfig,
    FourierTrajectory,
    LabConfig,
    LabResult,
    MeasurementConfig,
    OptimiserConfig,
    excitation_of,
    optimise_trajectory,
    poor_trajectory,
    predicted_sigma_pct,
    random_trajectory,
    run,
    sample_times,
)
from dynamics.model.choices import one_of
from tests.benchmarks import results as recorded

INERTIAL = ("Ja", "zz2", "mx2", "MXa", "Ia2")
FRICTION = ("Fs1", "Fv1", "Fs2", "Fv2")


def _line(label: str, values: Sequence[float] | np.ndarray, fmt: str = "8.3f") -> str:
    return f"{label:<26}" + " ".join(format(v, fmt) for v in values)


def seed_runs(
    seeds: int, criterion: str = OptimiserConfig().criterion, harmonics: int = OptimiserConfig().harmonics
) -> tuple[FourierTrajectory, list[LabResult]]:
    """The optimised trajectory and the default lab run on it for seeds 0 to ``seeds`` - 1 (the figures
    this command prints, and the README's, come from these runs)."""
    t = sample_times(10.0, 1000.0)
    config = OptimiserConfig(criterion=one_of("criterion", criterion, CRITERIA), harmonics=harmonics)
    trajectory = optimise_trajectory(t, config=config).trajectory
    return trajectory, [run(LabConfig(seed=s, optimiser=config), trajectory=trajectory) for s in range(seeds)]


def statistics(seeds: int, criterion: str, harmonics: int = OptimiserConfig().harmonics) -> None:
    t = sample_times(10.0, 1000.0)
    start = time.perf_counter()
    trajectory, results = seed_runs(seeds, criterion, harmonics)
    print(f"{seeds} runs on the optimised trajectory ({criterion}, {harmonics} harmonics) in "
          f"{time.perf_counter() - start:.2f} s")  # fmt: skip
    names = results[0].names
    err = np.array([np.abs(r.error_pct) for r in results])
    sig = np.array([r.estimate.sigma_pct for r in results])
    z = np.array([(r.estimate.K - r.true_K) / r.estimate.sigma for r in results])
    ratio = np.array([r.validation.ratio for r in results], dtype=float)
    print(f"\n{seeds} seeds, default config (WLS, standard noise, perturbed robot per seed)")
    print(f"{'':<26}" + " ".join(f"{n:>8}" for n in names))
    print(_line("max |error| %", err.max(axis=0)))
    print(_line("95th percentile |error| %", np.percentile(err, 95, axis=0)))
    print(_line("median σ %", np.median(sig, axis=0)))
    kept = trajectory.evaluate(t[500:-500])  # the 9 s the default trim keeps
    print(_line("predicted σ %, nominal", predicted_sigma_pct(*kept)))
    print(_line("share |error| <= 3σ", (np.abs(z) <= 3).mean(axis=0)))
    print(_line("RMS of error / σ", np.sqrt(np.mean(z**2, axis=0))))
    i_in = [names.index(n) for n in INERTIAL]
    i_fr = [names.index(n) for n in FRICTION]
    ok_in = (err[:, i_in] < 0.5).all(axis=1)
    ok_fr = (err[:, i_fr] < 1.5).all(axis=1)
    print(f"errors within 3σ, all parameters: {(np.abs(z) <= 3).mean():.3f}")
    print(f"seeds with inertial (Ja zz2 mx2 MXa Ia2) < 0.5 %: {ok_in.mean():.2f}")
    print(f"seeds with friction (Fs1 Fv1 Fs2 Fv2) < 1.5 %:     {ok_fr.mean():.2f}")
    print(f"seeds meeting both:                              {(ok_in & ok_fr).mean():.2f}")
    print(f"validation RMS / noise floor: max {np.nanmax(ratio):.4f}, median {np.nanmedian(ratio):.4f}")
    print(f"physically consistent estimates: {np.mean([r.consistency.physical for r in results]):.2f}")
    lessons(trajectory, t)


def _pct(result, name: str) -> tuple[float, float]:
    i = result.names.index(name)
    return float(result.error_pct[i]), float(result.estimate.sigma_pct[i])


def lessons(trajectory, t) -> None:
    exact = run(
        LabConfig(derivatives="exact", measurement=MeasurementConfig.with_noise("none")),
        trajectory=trajectory,
    )
    print(f"\nnoise-free, exact q̇ and q̈: max relative error {np.abs(exact.error_pct).max() / 100:.2e}")
    rng = np.random.default_rng(2024)
    conds = [excitation_of(*random_trajectory(rng, t).evaluate(t)).cond for _ in range(20)]
    print(
        f"normalised cond: optimised {excitation_of(*trajectory.evaluate(t)).cond:.2f}, 20 random feasible: "
        f"median {np.median(conds):.2f} (min {min(conds):.2f}, max {max(conds):.2f})"
    )
    for kind in POOR_KINDS:
        e = excitation_of(*poor_trajectory(kind, t).evaluate(t))
        print(f"  {kind}: rank {e.rank}/{len(e.names)}, cond {e.cond:.3g}; {e.reasons[0]}")
    print("\nfailures, seed 0 (error % and σ %):")
    base = run(LabConfig(), trajectory=trajectory)
    raw = run(LabConfig(filters=FilterConfig.unfiltered()), trajectory=trajectory)
    print(
        f"  no filter: zz2 {_pct(raw, 'zz2')[0]:+.1f} % (default {_pct(base, 'zz2')[0]:+.2f} %), "
        f"max inertial |error| {max(abs(_pct(raw, n)[0]) for n in INERTIAL):.0f} %"
    )
    high = MeasurementConfig.with_noise("high")
    for fc in (None, 100.0):
        r = run(LabConfig(measurement=high, filters=FilterConfig(cutoff=fc)), trajectory=trajectory)
        e, s = _pct(r, "zz2")
        print(
            f"  high noise, cutoff {r.system.cutoff:g} Hz: zz2 {e:+.2f} % with σ% {s:.2f} ({abs(e) / s:.1f}σ)"
        )
    clean = MeasurementConfig.with_noise("none")
    for parallel in ("both", "torque"):
        r = run(LabConfig(measurement=clean, filters=FilterConfig(parallel=parallel)), trajectory=trajectory)
        print(
            f"  no noise, parallel filter on {parallel}: "
            + ", ".join(f"{n} {_pct(r, n)[0]:+.2f} %" for n in ("Fs1", "Fv1", "Fs2", "Fv2"))
        )
    nodec = run(LabConfig(filters=FilterConfig(decimate=False)), trajectory=trajectory)
    ratio = base.estimate.sigma / nodec.estimate.sigma
    fp = base.system.parallel_cutoff or 0.0
    print(
        f"  no decimation: σ {ratio.mean():.2f}× smaller (√(fs / 2 fp) = {np.sqrt(1000 / (2 * fp)):.2f}); "
        "run several seeds to see that the errors do not shrink"
    )
    poor = run(LabConfig(trajectory="single_sine", constrained=True))
    assert poor.constrained_validation is not None
    print(
        f"\nsingle sine, standard noise: physical {poor.consistency.physical}; validation RMS "
        f"{poor.validation.rms[0]:.3g} / {poor.validation.rms[1]:.3g} N·m, constrained "
        f"{poor.constrained_validation.rms[0]:.3g} / {poor.constrained_validation.rms[1]:.3g} N·m"
    )


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.accuracy", description=__doc__)
    ap.add_argument("--seeds", type=int, default=200, help="number of seeds (default 200)")
    ap.add_argument(
        "--criterion",
        default=OptimiserConfig().criterion,
        choices=list(CRITERIA),
        help="optimiser criterion: precision (σ%% against the bounds), cond or logdet (default %(default)s)",
    )
    ap.add_argument(
        "--harmonics",
        type=int,
        default=OptimiserConfig().harmonics,
        help="harmonics of the optimised trajectory (default %(default)s)",
    )
    a = ap.parse_args(argv)
    if a.seeds < 2:
        ap.error(f"--seeds must be at least 2, got {a.seeds}")
    if not 1 <= a.harmonics <= 20:
        ap.error(f"--harmonics must be from 1 to 20, got {a.harmonics}")
    statistics(a.seeds, a.criterion, a.harmonics)
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("accuracy", main))
