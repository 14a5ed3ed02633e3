"""What a chart's words cost beside the chart itself: ``python -m tests.benchmarks.charts [--json]``.

A chart of the Motion tab (250 samples, the four parts, Γ and the run's cursor) on a viser server with
no page open: the server's work per update of the cursor (``with_cursor``, then viser's handle:
serialised and queued) without words (viser's handle alone) and with them (``Chart.data``: the words
deferred to at most one description a DESCRIBE_EVERY, sent only when they change), and the words
alone (``describe``) for data that change each time (the properties' live power chart), with their
share of each update at a run's pace. Alternating rounds, medians: the machine is shared, so compare
within one run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable

import numpy as np
import viser
import viser.uplot

from app.panels.arm.motion import CHART_EVERY, with_cursor
from app.panels.charts import DESCRIBE_EVERY, Chart, describe
from tests.support.chromium import free_port

SAMPLES = 250


def _series() -> tuple[viser.uplot.Series, ...]:
    labels = ("t [s]", "inertial", "Coriolis", "gravity", "friction", "Γ")
    return (
        *(viser.uplot.Series(label=label) for label in labels),
        viser.uplot.Series(label="now", scale="cursor"),
    )


def _per_call(f: Callable[[int], None], n: int) -> float:
    start = time.perf_counter()
    for k in range(n):
        f(k)
    return (time.perf_counter() - start) / n


def measure(rounds: int = 7, n: int = 200) -> dict[str, float]:
    """Median microseconds per update: viser's handle alone, the Chart, and the words alone."""
    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    try:
        t = np.linspace(0.0, 10.0, SAMPLES)
        rng = np.random.default_rng(0)
        data = (t, *(np.sin(t * (j + 1)) + 0.1 * rng.normal(size=SAMPLES) for j in range(5)))
        scales = {
            "x": viser.uplot.Scale(time=False, auto=True),
            "cursor": viser.uplot.Scale(range=(0.0, 1.0)),
        }
        empty = tuple(np.zeros(2) for _ in range(7))
        bare = server.gui.add_uplot(empty, _series(), title="Γ1 and its parts [N·m]", scales=scales)
        chart = Chart(server.gui, empty, _series(), title="Γ1 and its parts [N·m]", scales=scales)
        labels = [str(s.get("label")) for s in _series()]

        def cursor(k: int) -> tuple[np.ndarray, ...]:
            return with_cursor(data, 10.0 * (k % 100) / 100)

        def bare_update(k: int) -> None:
            bare.data = cursor(k)

        def chart_update(k: int) -> None:
            chart.data = cursor(k)

        def words(k: int) -> None:
            describe((t, *(y + 1e-3 * k for y in data[1:])), labels[:-1], unit="N·m")

        out: dict[str, list[float]] = {"viser_handle_us": [], "chart_us": [], "words_us": []}
        for _ in range(rounds):
            for key, f in (("viser_handle_us", bare_update), ("chart_us", chart_update), ("words_us", words)):
                out[key].append(1e6 * _per_call(f, n))
        figures = {key: statistics.median(v) for key, v in out.items()}
        # A run's cursor updates every CHART_EVERY s, its words at most every DESCRIBE_EVERY s.
        figures["words_per_live_update_us"] = figures["words_us"] * min(1.0, CHART_EVERY / DESCRIBE_EVERY)
        return figures | {f"{key}_spread": max(v) - min(v) for key, v in out.items()}
    finally:
        server.stop()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()
    figures = measure(args.rounds)
    if args.json:
        print(json.dumps(figures, indent=2))
        return
    f = figures
    print(
        f"per update of a Motion chart's cursor ({SAMPLES} samples, 7 series), "
        f"median of {args.rounds} rounds:"
    )
    print(f"  viser's handle alone: {f['viser_handle_us']:.0f} µs (spread {f['viser_handle_us_spread']:.0f})")
    print(f"  Chart (with its words): {f['chart_us']:.0f} µs (spread {f['chart_us_spread']:.0f})")
    print(f"  the words alone, data changed: {f['words_us']:.0f} µs (spread {f['words_us_spread']:.0f})")
    print(
        f"  the words per update at a run's pace (cursor every {CHART_EVERY:g} s, words at most every "
        f"{DESCRIBE_EVERY:g} s): {f['words_per_live_update_us']:.0f} µs"
    )


if __name__ == "__main__":
    main()
