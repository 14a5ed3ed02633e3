"""The identification lab's figures in dynamics/identification/README.md, each from the command the
README names (through ``config_from_args``, the CLI's own reading of its options)."""

from __future__ import annotations

from functools import cache, cached_property

import numpy as np

from dynamics.identification import run
from dynamics.identification.cli import _parser, config_from_args
from dynamics.identification.closed_loop_methods import Comparison, compare
from dynamics.identification.double_pendulum import CONSTANTS, RECORDINGS
from dynamics.identification.double_pendulum_model import (
    TheirParameters,
    compare_on,
    standard_parameters,
    their_consistency,
)
from dynamics.identification.essential import essential_of, essential_parameters
from dynamics.identification.recording import RecordingConfig, identify_recording, read_recording

from .formats import listed, p_value, sci, signed, wrap

INERTIAL = ("Ja", "zz2", "mx2", "MXa", "Ia2")
TABLE_ROWS = (*INERTIAL, "Fs1", "Fs2")
BOLD = 5.0  # %: an LS error the table sets in bold (five times the lab's 1 % target)


@cache
def lab(*options: str):
    """``python -m dynamics.identification OPTIONS``'s result, run here (once per process)."""
    return run(config_from_args(_parser().parse_args(list(options))))


class ClosedLoopRuns:
    """``--source closed_loop --dwh`` with the bad filter and with the lab's, on the optimised and the
    random trajectory; each simulated once per process."""

    @cached_property
    def bad(self) -> Comparison:
        return compare(lab("--source", "closed_loop", "--cutoff", "200"))

    @cached_property
    def good(self) -> Comparison:
        return compare(lab("--source", "closed_loop"))

    @cached_property
    def random_bad(self) -> Comparison:
        return compare(lab("--source", "closed_loop", "--cutoff", "200", "--trajectory", "random"))


def _dwh(c: Comparison) -> str:
    d = c.dwh
    F = sci(d.statistic, 2) if d.statistic >= 1000 else f"{d.statistic:.2g}"
    verdict = "**biased**" if d.biased else "not biased"
    where = f" ({d.shift_name})" if d.biased else ""
    return f"F = {F}, p = {p_value(d.p_value)}, LS {d.shift:.2g} σ from IV{where}: {verdict}"


def closed_loop_table(runs: ClosedLoopRuns) -> str:
    """Error % of LS, IV and DIDIM against the hidden truth, bad filter and the lab's, the DWH test, and
    the paragraph that reads them."""
    bad, good = runs.bad, runs.good
    lines = [
        "| | LS, cutoff 200 Hz | IV | DIDIM | LS, the lab's 20 Hz | IV | DIDIM |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for name in TABLE_ROWS:
        cells = []
        for c in (bad, good):
            i = c.names.index(name)
            for key, e in c.estimates().items():
                x = c.error_pct(e)[i]
                text = signed(x, 2)
                cells.append(f"**{text}**" if key == "ls" and abs(x) > BOLD else text)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines.append(f"| DWH | {_dwh(bad)} | | | {_dwh(good)} | | |")
    inertial = [bad.names.index(n) for n in INERTIAL]
    worst_closed = max(
        float(np.abs(bad.error_pct(e)[inertial]).max()) for e in (bad.iv.estimate, bad.didim.estimate)
    )
    ls = bad.error_pct(bad.ls)
    big = sorted(inertial, key=lambda i: -abs(ls[i]))[:2]
    r = runs.random_bad
    ri = [r.names.index(n) for n in INERTIAL]
    friction = [r.names.index(n) for n in ("Fs1", "Fv1", "Fs2", "Fv2")]
    closed = {"IV": r.iv.estimate, "DIDIM": r.didim.estimate}
    worst_random = max(float(np.abs(r.error_pct(e)[ri]).max()) for e in closed.values())
    fr_err, fr_name, fr_sigma = max(
        (abs(r.error_pct(e)[i]), r.names[i], abs(e.K[i] - r.true_K[i]) / r.iv.estimate.sigma[i])
        for e in closed.values()
        for i in friction
    )
    d = r.didim.estimate
    di = max(friction, key=lambda i: abs(d.K[i] - r.true_K[i]) / d.sigma[i])
    ls_ia2 = signed(r.error_pct(r.ls)[r.names.index("Ia2")], 0)
    di_err, di_sigma = signed(r.error_pct(d)[di], 1), abs(d.K[di] - r.true_K[di]) / d.sigma[di]
    agree = "agree within 3σ" if good.agree() else "disagree beyond 3σ"
    first, second = big
    lines += [
        "",
        wrap(
            f"IV and DIDIM are within {worst_closed:.2f} % on every inertial base parameter with the "
            f"bad filter (target 1 %), LS off by {abs(ls[first]):.1f} % ({bad.names[first]}) and "
            f"{abs(ls[second]):.1f} % ({bad.names[second]}); with the lab's filters LS, IV and DIDIM "
            f"{agree}. On the random trajectory (`--trajectory random`) the bad filter gives LS Ia2 "
            f"{ls_ia2} %, IV and DIDIM within {worst_random:.2f} % on the inertial parameters; their "
            f"friction errors reach {fr_err:.1f} % ({fr_name}, {fr_sigma:.1f} σ of IV's). "
            "DIDIM's σ comes from (W_sᵀW_s)⁻¹: it treats W_s as the exact Jacobian, which in closed "
            "loop it is not for the friction parameters, so its σ on Fs, Fv is optimistic "
            f"({r.names[di]}: {di_err} %, {di_sigma:.1f} of its σ)."
        ),
    ]
    return "\n".join(lines)


def essential() -> str:
    """The paragraph on essential parameters: the default lab's χ² of removing its least precise
    parameter, and what stays essential on each real recording."""
    e, _ = essential_of(lab())
    if e.removed:
        lab_text = f"{len(e.kept)} of {len(e.names)} base parameters are essential ({listed(e.removed)} go)"
    else:
        s = e.steps[0]
        lab_text = (
            f"every base parameter is essential (even {s.removed}, the least precise, raises the residual by "
            f"χ² = {s.statistic:.0f} > {s.threshold:.3g} when removed)"
        )
    parts = []
    for key in sorted(RECORDINGS):
        result = identify_recording(read_recording(RECORDINGS[key]), _recording_config())
        r = essential_parameters(result.system, weighted=True)
        gone = f": {listed(r.removed)} go" if r.removed else ""
        parts.append(f"{len(r.kept)} of {len(r.names)} ({key[-2:]}{gone})")
    return wrap(
        f"Essential parameters (`--essential`): on the lab's robots {lab_text}; on a robot without offsets "
        "(`tests/test_identification_monte_carlo.py`) o1 and o2 go and the reduced model predicts the "
        "validation torques within 1 % of the full one's RMS; on the real recordings below, "
        f"{' and '.join(parts)} remain."
    )


def _recording_config() -> RecordingConfig:
    c = CONSTANTS
    return RecordingConfig(l1=c["l1"], g=c["g"], n1=c["n1"], n2=c["n2"])


def dfki() -> str:
    """The bullet on DFKI's own identified values: their set read right, refused, and what it leaves."""
    d = TheirParameters()
    names, K = standard_parameters(d)
    c = their_consistency(d)
    problem = c.problems[0].split(":")[0] if c.problems else "no problem"
    mx2, MXa = d.m2 * d.r2, d.m1 * d.r1 + d.l1 * d.m2
    bar = d.m2 * d.l2**2 / 3  # a uniform bar of their link 2's mass and length, about its end
    comparisons = {k: compare_on(RECORDINGS[k], d) for k in sorted(RECORDINGS)}
    ours = {
        k: identify_recording(read_recording(RECORDINGS[k]), _recording_config()).estimate
        for k in comparisons
    }
    ratios = [v / e.K[e.names.index(n)] for e in ours.values() for n, v in (("mx2", mx2), ("MXa", MXa))]
    a, b = (comparisons[k] for k in sorted(comparisons))
    return wrap(
        "- Their own identified values (`identified_parameters_model_3.0.yml` in the source) are no truth "
        "either. Their plant's mass matrix has no m_j r_j² term: their I1, I2 are inertias about the joint "
        f"axes (the note's zz1, zz2), and their I2 = {d.I2:.4f} kg·m², {d.I2 / bar:.1f} × that of a uniform "
        f"{d.l2:g} m, {d.m2:.2f} kg bar about its end, is below m2 r2² = {d.m2 * d.r2**2:.4f} kg·m²: the "
        f"lab's consistency check refuses their set ({problem}: a negative inertia about G2). Read so, "
        f"mx2 = {mx2:.2f} kg·m and MXa = {MXa:.2f} kg·m, {min(ratios):.1f}-{max(ratios):.1f} × ours. Their "
        f"friction cf·atan(100 q̇) saturates at cf·π/2 = {K[names.index('Fs1')]:.3f} / "
        f"{K[names.index('Fs2')]:.3f} N·m, the Coulomb level to compare with Fs1, Fs2. On the same filtered "
        f"rows (the lab's filters, parallel filtering, decimation) their model with their values leaves "
        f"{a.theirs[0]:.3f} / {a.theirs[1]:.3f} N·m RMS on recording 00 ({b.theirs[0]:.3f} / "
        f"{b.theirs[1]:.3f} on 03), the least-squares fit of the note's model {a.least_squares[0]:.3f} / "
        f"{a.least_squares[1]:.3f} ({b.least_squares[0]:.3f} / {b.least_squares[1]:.3f}): "
        "`dynamics.identification.double_pendulum_model`.",
        indent="  ",
    )


SETTINGS = (
    ("the default lab", ()),
    ("`--no-decimation`", ("--no-decimation",)),
    ("`--cutoff 200`", ("--cutoff", "200")),
)


def _mc_row(label: str, options: tuple[str, ...]) -> str:
    from dynamics.identification.monte_carlo import monte_carlo

    result = lab(*options)
    mc = monte_carlo(result.config, 100, result.trajectory)
    worst = int(np.argmax(np.abs(np.log(mc.ratio))))
    b = int(np.argmax(np.abs(mc.bias_pct)))
    bias_sigma = abs(mc.bias[b]) / mc.mean_sigma[b]
    r1, r2 = mc.residual_lag1
    f = mc.ar1_factor
    return (
        f"| {label} | {mc.ratio.min():.2f}-{mc.ratio.max():.2f} ({mc.names[worst]} {mc.ratio[worst]:.2f}) "
        f"| {100 * mc.within_3sigma.min():.0f}-{100 * mc.within_3sigma.max():.0f} % "
        f"| {mc.names[b]} {signed(mc.bias_pct[b], 1)} % ({bias_sigma:.1f} σ) "
        f"| {signed(r1, 2)}, {signed(r2, 2)} | {f.min():.2f}-{f.max():.2f} "
        f"| honest for {int(mc.honest.sum())} of {len(mc.names)} |"
    )


def monte_carlo_table() -> str:
    """``--monte-carlo 100`` on the default lab, without decimation and with the cutoff at 200 Hz."""
    from dynamics.identification.monte_carlo import RATIO_Z, MonteCarlo

    probe = MonteCarlo(("x",), np.zeros(1), np.zeros((100, 1)), np.ones((100, 1)), "wls")
    lo, hi = probe.ratio_interval
    lines = [
        "| setting | spread / σ (worst) | errors within 3σ | largest bias | residuals' lag-1 autocorr., "
        "joint 1, 2 | σ × under AR(1) | verdict |",
        "| --- | --- | --- | --- | --- | --- | --- |",
        *(_mc_row(label, options) for label, options in SETTINGS),
        "",
        wrap(
            f"The verdict `honest` asks for spread / σ within exp(±{RATIO_Z:g}/√(2(N − 1))), the ratios N "
            f"runs cannot tell from 1 ({lo:.2f}-{hi:.2f} for 100 runs), 95 % of the errors within 3σ and a "
            "bias of at most half the spread. The σ formula assumes white residuals: the lag-1 "
            "autocorrelation after decimation, and σ × under AR(1) (how much larger σ would be if each "
            "joint's residual were an AR(1) process of that coefficient, `residual_correlation`), show "
            "what the parallel filter leaves correlated; without decimation it is nearly 1 and σ far "
            "too small."
        ),
    ]
    return "\n".join(lines)


UNITS = {
    "Ja": "kg·m²", "zz2": "kg·m²", "mx2": "kg·m", "MXa": "kg·m", "Ia2": "kg·m²",
    "Fs1": "N·m", "Fv1": "N·m·s/rad", "Fs2": "N·m", "Fv2": "N·m·s/rad",
}  # fmt: skip


def _g3(x: float) -> str:
    """Three significant digits, a typographic minus, 1e-4 and below in scientific notation."""
    text = sci(x, 3) if 0 < abs(x) < 1e-3 else f"{x:.3g}"
    return "−" + text[1:] if text.startswith("-") else text


def _pct2(x: float) -> str:
    return f"{x:.0f}" if abs(x) >= 100 else f"{x:.2g}"


def recordings_table() -> str:
    """The two real recordings identified with the lab's defaults, side by side, and each predicting the
    other (``--data ... --validate-on ...``)."""
    from dynamics.identification.recording import cross_validate

    keys = sorted(RECORDINGS)
    recs = {k: read_recording(RECORDINGS[k]) for k in keys}
    res = {k: identify_recording(recs[k], _recording_config()) for k in keys}
    a, b = (res[k] for k in keys)
    cross = {keys[0]: cross_validate(a, recs[keys[1]]), keys[1]: cross_validate(b, recs[keys[0]])}
    cutoffs = " / ".join(f"{r.cutoff:.1f}" for r in (a, b))
    decimations = sorted({r.system.decimation for r in (a, b)})
    lines = [
        wrap(
            "`data/` ships two recordings of a real vertical two-link arm (the DFKI double pendulum, "
            "design C.0, BSD-3; `data/README.md`), converted to the note's angles: θ1 = q1 − π/2, θ2 = q2, "
            "Γ their measured torques. The sign was checked on the data: with Γ = τ the fit's MXa and mx2 "
            "are positive by more than 5 σ; with Γ = −τ every inertial parameter is negative. What comes "
            f"out, with the lab's defaults ({a.estimate.method.upper()}, cutoff {cutoffs} Hz, decimation "
            f"{' / '.join(str(d) for d in decimations)}):"
        ),
        "",
        "| | recording 00 | σ % | recording 03 | σ % | apart (in σ) |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    ea, eb = a.estimate, b.estimate
    for name, unit in UNITS.items():
        i, j = ea.names.index(name), eb.names.index(name)
        apart = abs(ea.K[i] - eb.K[j]) / np.hypot(ea.sigma[i], eb.sigma[j])
        lines.append(
            f"| {name}, {unit} | {_g3(ea.K[i])} | {_pct2(ea.sigma_pct[i])} | {_g3(eb.K[j])} | "
            f"{_pct2(eb.sigma_pct[j])} | {apart:.1f} |"
        )

    def pair(x: tuple[float, float]) -> str:
        return f"{x[0]:.3f} / {x[1]:.3f}"

    lines += [
        f"| normalised cond | {ea.cond:.0f} | | {eb.cond:.0f} | | |",
        f"| residual RMS, N·m | {pair(ea.residual_rms)} | | {pair(eb.residual_rms)} | | |",
        f"| held-out RMS / noise, N·m | {pair(a.validation.rms)} vs {pair(a.torque_noise)} | | "
        f"{pair(b.validation.rms)} vs {pair(b.torque_noise)} | | |",
        f"| predicting the other, N·m | {pair(cross[keys[0]].rms)} | | {pair(cross[keys[1]].rms)} | | |",
    ]
    return "\n".join(lines)


def recordings_conclusions() -> str:
    """The first and third conclusions on the recordings: excitation, disagreement, prediction."""
    from dynamics.identification.recording import cross_validate

    keys = sorted(RECORDINGS)
    recs = {k: read_recording(RECORDINGS[k]) for k in keys}
    a, b = (identify_recording(recs[k], _recording_config()) for k in keys)
    ea, eb = a.estimate, b.estimate
    apart = {
        n: abs(ea.K[ea.names.index(n)] - eb.K[eb.names.index(n)])
        / np.hypot(ea.sigma[ea.names.index(n)], eb.sigma[eb.names.index(n)])
        for n in UNITS
    }
    far = [n for n, x in apart.items() if x > 4]
    design = lab().estimate.cond
    held = [x for r in (a, b) for x in r.validation.ratio if x is not None]
    cross = [cross_validate(a, recs[keys[1]]).rms[j] / b.validation.rms[j] for j in (0, 1)] + [
        cross_validate(b, recs[keys[0]]).rms[j] / a.validation.rms[j] for j in (0, 1)
    ]
    conds = sorted((ea.cond, eb.cond))
    first = wrap(
        "- The trajectories were not designed for these parameters: the condition number is "
        f"{conds[0]:.0f}-{conds[1]:.0f} against the lab's {design:.1f} (the same measure: the weighted W of "
        "the estimate), and the least-excited combination "
        "(zz2, Ia2, Ja together) is exactly where the two recordings disagree, by "
        f"{min(apart[n] for n in far):.1f}-{max(apart[n] for n in far):.1f} σ on {listed(far)}. Their σ is "
        "the noise's share only; the rest of the difference is the model's.",
        indent="  ",
    )
    second = wrap(
        "- Neither estimate is a possible robot: 00 has Fs1 < 0 (friction that pushes), 03 an H(q) that is "
        "not positive definite. The fit uses parameters to absorb what the model does not have.",
        indent="  ",
    )
    third = wrap(
        f"- The held-out torques are predicted to {min(held):.0f}-{max(held):.0f} × the estimated noise, and "
        f"each recording's estimate predicts the other {min(cross):.1f}-{max(cross):.1f} × as badly as its "
        "own held-out part: the model misses something real.",
        indent="  ",
    )
    return "\n".join([first, second, third])


def joint1_torque_03() -> str:
    """The range of joint 1's measured torque in recording 03, whose commanded torque is zero (inline): the
    samples as shipped (the lab resamples them, which trims the peaks)."""
    Gamma1 = np.genfromtxt(RECORDINGS["trajectory_03"], delimiter=",", names=True)["Gamma1_Nm"]
    lo, hi = float(Gamma1.min()), float(Gamma1.max())
    return f"from {signed(lo, 2)} to {'+' if hi > 0 else ''}{signed(hi, 2)} N·m"


def _acc(x: float) -> str:
    return f"{x:.3f}" if x < 10 else f"{x:.1f}"


def _shares(results) -> tuple[float, float, float]:
    """The shares of seeds with every inertial parameter within 0.5 %, every Fs_j, Fv_j within 1.5 %, both."""
    from tests.benchmarks.accuracy import FRICTION

    names = results[0].names
    err = np.array([np.abs(r.error_pct) for r in results])
    ok_in = (err[:, [names.index(n) for n in INERTIAL]] < 0.5).all(axis=1)
    ok_fr = (err[:, [names.index(n) for n in FRICTION]] < 1.5).all(axis=1)
    return float(ok_in.mean()), float(ok_fr.mean()), float((ok_in & ok_fr).mean())


def harmonics_shares(sources) -> str:
    """Why 8 harmonics: the share of seeds meeting both bounds with 5 and 8, for 'precision' and 'cond'."""
    both = {k: _shares(sources.seed_runs(*k)[1])[2] for k in (("precision", 5), ("precision", 8),
                                                          ("cond", 5), ("cond", 8))}  # fmt: skip
    return (
        f"5 harmonics meet both bounds on {100 * both['precision', 5]:.0f} % of the seeds, 8 on "
        f"{100 * both['precision', 8]:.0f} % ('cond': {100 * both['cond', 5]:.0f} % and "
        f"{100 * both['cond', 8]:.0f} %)"
    )


def other_criteria(sources) -> str:
    """The other criteria on 8 harmonics, and 'precision' on 5: shares, and the σ% and error they pay."""

    def shares(key) -> str:
        return ", ".join(f"{100 * x:.0f} %" for x in _shares(sources.seed_runs(*key)[1]))

    def worst(key, name: str) -> str:
        results = sources.seed_runs(*key)[1]
        i = results[0].names.index(name)
        sigma = np.median([r.estimate.sigma_pct[i] for r in results])
        error = max(abs(r.error_pct[i]) for r in results)
        return f"{name} σ% {sigma:.2g}, max error {error:.2g} %"

    return wrap(
        f"- Other criteria on the same 8 harmonics (`--criterion`, 200 seeds): 'cond' {shares(('cond', 8))} "
        f"({worst(('cond', 8), 'Ia2')}), 'logdet' {shares(('logdet', 8))} ({worst(('logdet', 8), 'Fs1')}); "
        f"with 5 harmonics 'precision' gives {shares(('precision', 5))}.",
        indent="  ",
    )


def accuracy_table(sources) -> str:
    """``python -m tests.benchmarks.accuracy``'s 200 seeds: the table and the three bullets that read it."""
    from dynamics.identification import predicted_sigma_pct, sample_times
    from tests.benchmarks.accuracy import FRICTION

    trajectory, results = sources.seed_runs()
    names = results[0].names
    err = np.array([np.abs(r.error_pct) for r in results])
    sig = np.array([r.estimate.sigma_pct for r in results])
    z = np.array([(r.estimate.K - r.true_K) / r.estimate.sigma for r in results])
    ratio = np.array([r.validation.ratio for r in results], dtype=float)
    t = sample_times(10.0, 1000.0)
    predicted = predicted_sigma_pct(*trajectory.evaluate(t[500:-500]))  # the 9 s the default trim keeps
    rows = (
        ("max abs error %", err.max(axis=0), _acc),
        ("median σ %", np.median(sig, axis=0), _acc),
        ("predicted σ % (nominal)", predicted, _acc),
        ("share within 3σ", (np.abs(z) <= 3).mean(axis=0), lambda x: f"{x:.3f}"),
    )
    lines = ["| | " + " | ".join(names) + " |", "| --- |" + " --- |" * len(names)]
    lines += [f"| {label} | " + " | ".join(fmt(v) for v in values) + " |" for label, values, fmt in rows]
    bound = np.array([0.5 if n in INERTIAL else 1.5 if n in FRICTION else np.inf for n in names])
    over = err > bound
    i_in = [names.index(n) for n in INERTIAL]
    i_fr = [names.index(n) for n in FRICTION]
    ok_in, ok_fr = ~over[:, i_in].any(axis=1), ~over[:, i_fr].any(axis=1)
    failing = ~(ok_in & ok_fr)
    counts = ", ".join(
        f"{n} on {int(over[failing, i].sum())}" for i, n in enumerate(names) if over[failing, i].any()
    )
    rms_z = np.sqrt(np.mean(z**2, axis=0))
    lines += [
        "",
        wrap(
            f"- Seeds with every inertial parameter within 0.5 %: {100 * ok_in.mean():.3g} %; every Fs_i, "
            f"Fv_i within 1.5 %: {100 * ok_fr.mean():.3g} %; both: "
            f"**{100 * (ok_in & ok_fr).mean():.3g}\u00a0%** ({int(failing.sum())} seeds fail: {counts}).",
            indent="  ",
        ),
        wrap(
            f"- Errors within 3σ: {100 * (np.abs(z) <= 3).mean():.1f} % of all (target: 90 %); RMS of "
            f"error/σ {rms_z.min():.2f}-{rms_z.max():.2f} per parameter.",
            indent="  ",
        ),
        f"- Validation RMS / noise floor: max {np.nanmax(ratio):.3f}, median {np.nanmedian(ratio):.4f} "
        "(target 1.1).",
    ]
    return "\n".join(lines)


def _err(result, name: str) -> float:
    return float(result.error_pct[result.names.index(name)])


def accuracy_lessons() -> str:
    """The bullets of what the lab teaches by failing: exact data, excitation, the four pre-processing
    failures and the single sine (``tests.benchmarks.accuracy``'s second part, seed 0)."""
    import math

    from dynamics.identification import (
        POOR_KINDS,
        FilterConfig,
        LabConfig,
        MeasurementConfig,
        excitation_of,
        poor_trajectory,
        random_trajectory,
        sample_times,
    )

    base = lab()
    trajectory = base.trajectory
    t = sample_times(10.0, 1000.0)

    def on(config: LabConfig):
        return run(config, trajectory=trajectory)

    none = MeasurementConfig.with_noise("none")
    exact = on(LabConfig(derivatives="exact", measurement=none))
    worst_exact = float(np.abs(exact.error_pct).max()) / 100
    rng = np.random.default_rng(2024)
    conds = [excitation_of(*random_trajectory(rng, t).evaluate(t)).cond for _ in range(20)]
    optimised = excitation_of(*trajectory.evaluate(t)).cond
    poor = [excitation_of(*poor_trajectory(kind, t).evaluate(t)) for kind in POOR_KINDS]
    lose = "all lose" if all(e.rank < len(e.names) for e in poor) else "do not all lose"
    estimated = on(LabConfig(measurement=none))
    offsets = [estimated.names.index(n) for n in ("o1", "o2")]
    others = [i for i in range(len(estimated.names)) if i not in offsets]
    raw = on(LabConfig(filters=FilterConfig.unfiltered()))
    high = MeasurementConfig.with_noise("high")
    loose = on(LabConfig(measurement=high, filters=FilterConfig(cutoff=100.0)))
    tight = on(LabConfig(measurement=high))
    torque_only = on(LabConfig(measurement=none, filters=FilterConfig(parallel="torque")))
    both = on(LabConfig(measurement=none, filters=FilterConfig(parallel="both")))
    nodec = on(LabConfig(filters=FilterConfig(decimate=False)))
    shrink = float((base.estimate.sigma / nodec.estimate.sigma).mean())
    fp = base.system.parallel_cutoff or 0.0
    sine = run(LabConfig(trajectory="single_sine", constrained=True))
    assert sine.constrained_validation is not None
    fitted = sine.constrained_validation.rms
    friction = ("Fs1", "Fv1", "Fs2", "Fv2")

    def zz2(r) -> str:
        e = _err(r, "zz2")
        s = float(r.estimate.sigma_pct[r.names.index("zz2")])
        return f"zz2 {signed(e, 1)} % with σ% {s:.2g} ({abs(e) / s:.1f} σ)"

    bullets = [
        f"- Noise-free, exact q̇ and q̈: max relative error below 1e-{math.floor(-math.log10(worst_exact))} "
        "(target 1e-8); every model is tested below 1e-8.",
        f"- Normalised cond: optimised {optimised:.2f}, 20 random feasible trajectories median "
        f"{np.median(conds):.2f} ({min(conds):.2f}-{max(conds):.2f}); the poor trajectories (single sine, "
        f"one joint still, speeds of one sign) {lose} the rank, with the reason.",
        "- Noise-free with estimated q̇ and q̈ (filter, five-point differences, parallel filter): at most "
        f"{np.abs(estimated.error_pct[others]).max():.1g} % on the inertial and friction parameters, "
        f"{np.abs(estimated.error_pct[offsets]).max():.1g} % on the offsets (test: 0.01 % and 0.05 %).",
        f"- Failures (seed 0): no filter, zz2 {signed(_err(raw, 'zz2'), 0)} %; high noise and cutoff 100 "
        f"Hz, {zz2(loose)}: σ% does not reveal it; at the default cutoff ({tight.system.cutoff:g} Hz) "
        f"{zz2(tight)}; Γ filtered but not W, no noise, "
        + ", ".join(f"{n} {signed(_err(torque_only, n), 1)} %" for n in friction)
        + f" (at most {max(abs(_err(both, n)) for n in friction):.2f} % when both are filtered); no "
        f"decimation, σ {shrink:.2f} × smaller (√(fs / 2 fp) = {math.sqrt(1000 / (2 * fp)):.2f}) for the "
        "same errors.",
        f"- Single sine (rank lost, {'a physical' if sine.consistency.physical else 'non-physical'} "
        f"estimate): validation RMS {sine.validation.rms[0]:.2g} / {sine.validation.rms[1]:.2g} N·m, "
        f"constrained fit {fitted[0]:.2g} / {fitted[1]:.2g} N·m.",
    ]
    return "\n".join(wrap(b, indent="  ") for b in bullets)


def _g3t(x: float) -> str:
    """Three significant digits, trailing zeros kept: 0.120, 22.0, 569."""
    return f"{x:#.3g}".rstrip(".")


def energy_block() -> str:
    """``python -m tests.benchmarks.energy``'s 50 seeds: the table, the medians and what they teach."""
    from tests.benchmarks.accuracy import FRICTION
    from tests.benchmarks.energy import scenario_runs

    scenarios = scenario_runs(50)
    titles = list(scenarios)
    short = ("default data", "'high' noise, cutoff 100 Hz", "0.1° on q, default filter")
    names = scenarios[titles[0]]["wls"][0].names
    inertial = [names.index(n) for n in INERTIAL]
    friction = [names.index(n) for n in FRICTION]

    def stats(runs):
        err = np.array([r.error_pct for r in runs])
        z = np.array([(r.estimate.K - r.true_K) / r.estimate.sigma for r in runs])
        sigma_pct = np.array([r.estimate.sigma_pct for r in runs])
        a = np.abs(err)
        ok = (a[:, inertial].max(axis=1) <= 0.5) & (a[:, friction].max(axis=1) <= 1.5)
        return a, err.mean(axis=0), np.sqrt(np.mean(z**2, axis=0)), ok.mean(), sigma_pct.mean(axis=0)

    s = {(t, e): stats(scenarios[t][e]) for t in titles for e in ("wls", "energy")}
    lines = [
        "| max \\|error\\| % over 50 seeds | " + " | ".join(names) + " | all bounds met |",
        "| --- |" + " --- |" * (len(names) + 1),
    ]
    for title, label in zip(titles, short, strict=True):
        for e, route in (("wls", "IDM (WLS)" if label == short[0] else "IDM"),
                         ("energy", "energy model" if label == short[0] else "energy")):  # fmt: skip
            a, *_, ok, _ = s[title, e]
            lines.append(
                f"| {label}, {route} | "
                + " | ".join(_g3t(x) for x in a.max(axis=0))
                + f" | {100 * ok:.0f} % |"
            )
    d_idm, d_en = s[titles[0], "wls"], s[titles[0], "energy"]

    def med(st, n: str) -> str:
        return f"{np.median(st[0][:, names.index(n)]):.2g} %"

    rms_both = np.concatenate([d_idm[2], d_en[2]])
    h_idm, h_en = s[titles[1], "wls"], s[titles[1], "energy"]
    mean = h_idm[1]
    i = names.index
    away = abs(mean[i("zz2")]) / h_idm[4][i("zz2")]
    q_en = s[titles[2], "energy"][1]
    lines += [
        "",
        wrap(
            f"Medians on the default data: IDM Ja {med(d_idm, 'Ja')}, zz2 {med(d_idm, 'zz2')}, Fs1 "
            f"{med(d_idm, 'Fs1')}; energy {med(d_en, 'Ja')}, {med(d_en, 'zz2')}, {med(d_en, 'Fs1')}. The RMS "
            f"of error/σ is {rms_both.min():.1f}-{rms_both.max():.1f} for both routes on the default data."
        ),
        "",
        wrap(
            "**Which is better with noisy positions, and why.** When the position noise reaches q̈ (a cutoff "
            "that lets it through: 'high' noise at 100 Hz), the energy model: the IDM's W is then built from "
            "a q̈ whose noise grows as ω² of its frequency, an errors-in-variables bias (zz2 "
            f"{signed(mean[i('zz2')], 0)} % on average, Ja {signed(mean[i('Ja')], 1)} %, Ia2 "
            f"{signed(mean[i('Ia2')], 1)} %, {away:.0f} σ away: σ% does not show it), while the energy model "
            "needs q̇ only, at the ends of each interval and under an integral (mean errors within "
            f"±{np.abs(h_en[1][inertial]).max():.1f} % on the inertial parameters, RMS error/σ "
            f"{h_en[2][inertial].min():.1f}-{h_en[2][inertial].max():.1f} on them). With the filter set for "
            "the data (the default 20 Hz, even at 0.1° of position noise) the IDM route stays the more "
            "accurate: it has two equations per sample where the energy model has one per interval -- the "
            "power is Γ projected on q̇, so the torque across q̇ is lost -- and the energy model's friction "
            "columns |q̇_j| and q̇_j² rectify the noise of q̇ instead of averaging it (Fs1 "
            f"{signed(q_en[i('Fs1')], 0)} %, o2 {signed(q_en[i('o2')], 0)} % on average at 0.1°)."
        ),
    ]
    return "\n".join(lines)


def torque_limits_block() -> str:
    """The torque-limit paragraph: the holding torque, what the default design asks, and the designs
    under ``--torque-limit 3.5 1.2`` and ``--torque-limit 3 1``."""
    from dynamics import Params
    from dynamics.identification import predicted_sigma_pct, sample_times
    from dynamics.identification.torque_limits import NominalTorque, holding_torque

    torque = NominalTorque.for_model(Params(), "vertical_friction")
    t = sample_times(10.0, 1000.0)
    free = lab()
    hold = holding_torque(free.trajectory.q0, torque)
    asks = np.abs(torque(*free.trajectory.evaluate(t))).max(axis=0)
    mid = lab("--torque-limit", "3.5", "1.2")
    low = lab("--torque-limit", "3", "1")
    mid_asks = np.abs(torque(*mid.trajectory.evaluate(t))).max(axis=0)
    low_asks = np.abs(torque(*low.trajectory.evaluate(t))).max(axis=0)
    o1 = predicted_sigma_pct(*low.trajectory.evaluate(t[500:-500]))[low.names.index("o1")]
    theta1 = float(np.rad2deg(free.trajectory.q0[0]))
    return wrap(
        "The nominal robot's torque (the defaults with the known constants: the true one is hidden) is "
        "checked along the reference with the model's own IDM; after each joint is scaled to its first "
        "kinematic limit, both joints are scaled down by one factor until the torque fits "
        "(`torque_limits`). A limit below the torque of holding the arm still at q0 (gravity and Coulomb "
        f"friction: {hold[0]:.2f} N·m for joint 1 at θ1 = {theta1:.0f}°) is refused with that figure. The "
        f"default optimised trajectory asks {asks[0]:.2f} / {asks[1]:.2f} N·m of the nominal robot. With "
        f"`--torque-limit 3.5 1.2`, |Γ1| reaches {mid_asks[0]:.2f} N·m and the design keeps a normalised "
        f"cond of {mid.excitation.cond:.2f} ({free.excitation.cond:.2f} without the limit). With "
        f"`--torque-limit 3 1`, |Γ1| reaches {low_asks[0]:.2f} N·m, but only {3 - hold[0]:.1f} N·m is left "
        f"above the {hold[0]:.1f} N·m of holding link 1 horizontal at q0: the motion shrinks, cos θ1 stays "
        "nearly constant and gravity can no longer be told from the offset o1 (cond "
        f"{low.excitation.cond:.0f}, predicted σ% of o1 {o1:.0f}): a lesson in itself."
    )
