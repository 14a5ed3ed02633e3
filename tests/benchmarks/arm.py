"""What the translated torque table, equations and live region cost a render, printed:
``python -m tests.benchmarks.arm``.

The torque table and the equations' title are built with the page's translator at every render (a
dictionary look-up per label); the live region's words (``app.panels.readouts.live``) are built from
the same readout when the student turned them on. This times ``TorquePanel.render`` and
``EquationPanel.render`` per state change, on a viser server without clients (viser's sending left
out), in English, French and German and with the words on: this thread's CPU µs per render, the
median of the rounds. Run it on two trees to compare them (a tree without the live region times the
table alone).

    python -m tests.benchmarks.arm --rounds 5 --states 300 [--json]
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import statistics
import sys
import time
import timeit
from collections.abc import Callable

import viser

from app.i18n import translator
from app.panels.readouts.equations import EquationPanel
from app.panels.readouts.torques import TorquePanel
from app.readout import Readout, read
from app.state import ArmState
from tests.support.chromium import free_port


def per_render(render: Callable[[Readout], None], readouts: list[Readout]) -> float:
    """This thread's CPU µs per call of ``render`` over ``readouts``."""
    t = time.thread_time()
    for r in readouts:
        render(r)
    return 1e6 * (time.thread_time() - t) / len(readouts)


def best(f: Callable[[Readout], object], readouts: list[Readout]) -> float:
    """µs per readout of ``f``, the best of 7 passes (the least disturbed by the machine's other work)."""
    return 1e6 * min(timeit.repeat(lambda: [f(r) for r in readouts], number=1, repeat=7)) / len(readouts)


def pure(readouts: list[Readout]) -> dict[str, float]:
    """The table's HTML and the words alone, without viser: what the translator adds is the difference
    between the languages (a tree without them: the English table only)."""
    from app.panels.readouts import torques

    try:
        from app.panels.readouts.live import words
    except ImportError:  # a tree before the live region
        words = None
    code = torques.table_html.__code__
    takes_tr = "tr" in code.co_varnames[: code.co_argcount]
    out: dict[str, float] = {}
    for language in ("en", "fr", "de"):
        tr = translator(language)
        table = functools.partial(torques.table_html, tr=tr) if takes_tr else torques.table_html
        out[f"{language} table_html alone"] = best(table, readouts)
        if words is not None:
            out[f"{language} the words alone"] = best(functools.partial(words, tr), readouts)
    return out


def main(argv: list[str] | None = None) -> int:
    title = (__doc__ or "").split("\n\n")[0]
    ap = argparse.ArgumentParser(prog="python -m tests.benchmarks.arm", description=title)
    ap.add_argument("--rounds", type=int, default=5, help="rounds of the measurement (5)")
    ap.add_argument("--states", type=int, default=300, help="θ1 changes per measurement (300)")
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    a = ap.parse_args(argv)
    if a.rounds < 1 or a.states < 2:
        ap.error("--rounds must be at least 1 and --states at least 2")
    rest = ArmState(qd=(0.5, -0.2))
    readouts = [read(dataclasses.replace(rest, q=(0.1 + 0.01 * i, 0.3))) for i in range(a.states)]
    server = viser.ViserServer(port=free_port(), verbose=False)
    figures: dict[str, float] = {}
    try:
        for language in ("en", "fr", "de"):
            tr = translator(language)
            torques, equations = TorquePanel(server.gui, tr=tr), EquationPanel(server.gui, tr=tr)
            cases: dict[str, Callable[[Readout], None]] = {
                f"{language} torques": torques.render,
                f"{language} equations": equations.render,
            }
            speak = getattr(torques, "gui_speak", None)
            for r in readouts[:20]:  # warm: caches, the MathML, the first sends
                torques.render(r)
                equations.render(r)
            times: dict[str, list[float]] = {name: [] for name in cases}
            spoken: list[float] = []
            for _ in range(a.rounds):
                for name, render in cases.items():
                    times[name].append(per_render(render, readouts))
                if speak is not None:
                    speak.value = True
                    spoken.append(per_render(torques.render, readouts))
                    speak.value = False
            figures |= {name: statistics.median(t) for name, t in times.items()}
            if spoken:
                figures[f"{language} torques, words on"] = statistics.median(spoken)
            close = getattr(torques, "close", None)
            if close is not None:
                close()
    finally:
        server.stop()
    figures |= pure(readouts)
    if a.json:
        print(json.dumps({k: round(v, 1) for k, v in figures.items()}))
        return 0
    print(f"{a.states} θ1 changes, {a.rounds} rounds, medians of this thread's CPU µs per render:")
    for name, value in figures.items():
        print(f"  {name:28s} {value:8.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
