"""The closed-loop estimators in the lab: IV and DIDIM as estimators of a session, and the comparison
that the Durbin-Wu-Hausman test reads.

``closed_loop_estimate`` is what ``pipeline.identify`` calls for ``estimator='iv'`` or ``'didim'``: the
session's own experiment (reference, PD gains, nominal feedforward, sampling) is simulated with each new
estimate as the arm (``loop_model.SimulatedLoop``). ``compare`` puts LS, IV and DIDIM side by side on one
session's data, with the test: on closed-loop data with a cutoff far too high, LS is biased and the test
says so; with the lab's filters, all three agree within their σ and the test is quiet.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..model.arrays import Array
from ..model.params import Params
from ..model.text import N_, Text
from .didim import didim
from .estimation import Estimate
from .hausman import DWH, dwh_test
from .instrumental import Iterated, iv
from .loop_model import SimulatedLoop
from .measurement import Measurements
from .preprocessing import System

Progress = Callable[[str, float], None]
CLOSED_LOOP_ESTIMATORS = ("iv", "didim")


def loop_of(data: Measurements, system: System, constants: Params, model: str) -> SimulatedLoop:
    """The experiment of ``data`` as a function of the arm (its reference, gains and time grid)."""
    if data.config.source != "closed_loop":
        raise ValueError(
            Text(
                "IV and DIDIM need closed-loop data (the torques from a PD tracking loop): their instruments "
                "and outputs come from simulating that loop"
            )
        )
    return SimulatedLoop(data.reference, data.t, data.config.gains, constants, model, system.names)


def closed_loop_estimate(
    method: str,
    data: Measurements,
    system: System,
    start: Estimate,
    constants: Params,
    model: str,
    filters: Any,
    progress: Progress | None = None,
) -> Iterated:
    """IV or DIDIM on one session's data, from the LS estimate ``start``."""
    loop = loop_of(data, system, constants, model)
    args = (system, loop, start, data.t, data.fs, data.reference.bandwidth, filters)
    if method == "iv":
        return iv(*args, progress=progress)
    if method == "didim":
        return didim(*args, progress=progress)
    raise ValueError(f"closed-loop estimator must be 'iv' or 'didim', got {method!r}")


@dataclass(frozen=True, eq=False)
class Comparison:
    """LS, IV and DIDIM on one data set, the truth, and the test."""

    names: tuple[str, ...]
    true_K: Array
    ls: Estimate
    iv: Iterated
    didim: Iterated
    dwh: DWH

    def estimates(self) -> dict[str, Estimate]:
        return {"ls": self.ls, "iv": self.iv.estimate, "didim": self.didim.estimate}

    def error_pct(self, e: Estimate) -> Array:
        return 100 * (e.K - self.true_K) / np.abs(self.true_K)

    def agree(self) -> bool:
        """Do LS, IV and DIDIM agree within their σ (every difference below 3 σ of the larger)?"""
        e = self.estimates()
        pairs = (("ls", "iv"), ("ls", "didim"), ("iv", "didim"))
        return all(
            bool(np.all(np.abs(e[a].K - e[b].K) <= 3 * np.maximum(e[a].sigma, e[b].sigma))) for a, b in pairs
        )

    def table(self) -> str:
        e = self.estimates()
        head = f"{'param':<6} " + " ".join(f"{k.upper() + ' err %':>11} {'σ %':>7}" for k in e)
        lines = [head]
        for i, name in enumerate(self.names):
            cells = " ".join(f"{self.error_pct(x)[i]:>11.3f} {x.sigma_pct[i]:>7.3f}" for x in e.values())
            lines.append(f"{name:<6} {cells}")
        lines += [
            f"IV: {self.iv.iterations} simulations ({_state(self.iv)}); "
            f"DIDIM: {self.didim.iterations} ({_state(self.didim)})",
            "LS, IV and DIDIM " + ("agree within 3σ" if self.agree() else "DISAGREE beyond 3σ"),
            self.dwh.summary(),
        ]
        return "\n".join(lines)

    def as_json(self) -> dict[str, Any]:
        def nums(a: Array) -> list[float | None]:
            return [float(x) if np.isfinite(x) else None for x in np.asarray(a, dtype=float)]

        out: dict[str, Any] = {"names": list(self.names), "true": nums(self.true_K)}
        for key, e in self.estimates().items():
            out[key] = {
                "estimator": e.method,
                "estimate": nums(e.K),
                "sigma": nums(e.sigma),
                "sigma_pct": nums(e.sigma_pct),
                "error_pct": nums(self.error_pct(e)),
            }
        for key, it in (("iv", self.iv), ("didim", self.didim)):
            out[key] |= {"iterations": it.iterations, "converged": it.converged}
        out["agree"] = self.agree()
        out["dwh"] = self.dwh.as_json()
        return out


def _state(it: Iterated) -> str:
    return "converged" if it.converged else "NOT converged"


def compare(result: Any, progress: Progress | None = None, alpha: float = 0.01) -> Comparison:
    """LS (the session's chosen LS estimator), IV, DIDIM and the DWH test on a session's data."""
    c = result.config
    ls = result.estimate if result.estimate.method in ("ols", "wls") else result.ols

    def part(lo: float, hi: float) -> Progress | None:
        if progress is None:
            return None
        tell = progress
        return lambda step, f: tell(step, lo + (hi - lo) * f)

    args = (result.data, result.system, ls, result.truth, c.model, c.filters)
    r_iv = closed_loop_estimate("iv", *args, progress=part(0.0, 0.5))
    r_didim = closed_loop_estimate("didim", *args, progress=part(0.5, 1.0))
    test = dwh_test(result.system, r_iv.simulated, ls, r_iv.estimate, alpha)
    if progress is not None:
        progress(N_("done"), 1.0)
    return Comparison(result.names, result.true_K, ls, r_iv, r_didim, test)
