"""What the spoken forms cost a render, printed: ``python -m tests.benchmarks.speech [--before REV]``.

The equations' speech is looked up when a panel is built; a render only says its live numbers
(``lessons.speech.spoken_number``). This times, in the same run and alternating round by round, the
renders of the panels that show live numbers beside equations (the torque table, the equations with
their values, the properties) as they are now and as they were at ``--before`` (their modules read
from git, default HEAD~1), on one real viser server without a client; and the build of those panels.

    python -m tests.benchmarks.speech --rounds 7 --states 200 [--json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
import types
from pathlib import Path

import numpy as np
import viser

from app.panels.readouts import equations, properties, torques
from app.readout import read
from app.state import ArmState
from tests.support.chromium import free_port

ROOT = Path(__file__).resolve().parents[2]
PANELS = {"torques": ("TorquePanel", torques), "equations": ("EquationPanel", equations),
          "properties": ("PropertiesPanel", properties)}  # fmt: skip


def module_at(rev: str, module: types.ModuleType) -> types.ModuleType:
    """``module`` as it was at ``rev`` (its source from git, imported beside the current one)."""
    path = Path(module.__file__ or "").relative_to(ROOT)
    source = subprocess.run(
        ["git", "show", f"{rev}:{path}"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    old = types.ModuleType(f"{module.__name__}_at_{rev.replace('~', '_')}")
    old.__package__ = module.__package__
    old.__file__ = str(ROOT / path)
    exec(compile(source, str(path), "exec"), old.__dict__)
    return old


def states(n: int, seed: int = 0) -> list:
    rng = np.random.default_rng(seed)
    return [
        read(ArmState(q=tuple(rng.uniform(-3, 3, 2)), qd=tuple(rng.uniform(-2, 2, 2)),
                      qdd=tuple(rng.uniform(-5, 5, 2))))
        for _ in range(n)
    ]  # fmt: skip


def per_render(panel, readouts) -> float:
    """CPU µs of this thread per render of ``panel``."""
    t = time.thread_time()
    for r in readouts:
        panel.render(r)
    return 1e6 * (time.thread_time() - t) / len(readouts)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tests.benchmarks.speech", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--before", default="HEAD~1", help="the revision to compare with (default HEAD~1)")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--states", type=int, default=200)
    parser.add_argument("--language", default="fr")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    from lessons.i18n import translator

    server = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    readouts = states(args.states)
    figures: dict[str, dict[str, float]] = {}
    try:
        for name, (cls, module) in PANELS.items():
            old_module = module_at(args.before, module)
            t = time.perf_counter()
            old = getattr(old_module, cls)(server.gui)
            built_old = time.perf_counter() - t
            t = time.perf_counter()
            new = getattr(module, cls)(server.gui, tr=translator(args.language))
            built_new = time.perf_counter() - t
            old.render(readouts[0]), new.render(readouts[0])  # the first render lays the formulas out
            before, after = [], []
            for k in range(args.rounds):  # alternating which goes first: neither always runs warm
                pair = (old, new) if k % 2 == 0 else (new, old)
                first, second = per_render(pair[0], readouts), per_render(pair[1], readouts)
                before.append(first if k % 2 == 0 else second)
                after.append(second if k % 2 == 0 else first)
            figures[name] = {
                "before_us": statistics.median(before), "after_us": statistics.median(after),
                "before_spread_us": max(before) - min(before), "after_spread_us": max(after) - min(after),
                "build_before_ms": 1e3 * built_old, "build_after_ms": 1e3 * built_new,
            }  # fmt: skip
    finally:
        server.stop()
    if args.json:
        print(json.dumps(figures, indent=1))
        return 0
    print(f"render per state, CPU µs (median of {args.rounds} rounds of {args.states} states; spread)")
    for name, f in figures.items():
        print(
            f"{name:11} before {f['before_us']:7.1f} ({f['before_spread_us']:.1f})  "
            f"after {f['after_us']:7.1f} ({f['after_spread_us']:.1f})  "
            f"ratio {f['after_us'] / f['before_us']:.3f}   "
            f"build {f['build_before_ms']:.1f} -> {f['build_after_ms']:.1f} ms"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
