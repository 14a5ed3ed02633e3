"""What the checker's languages cost a check, printed: ``python -m tests.benchmarks.checker``.

A check in French or German looks its messages up in the catalogues (a dict lookup per sentence) and an
exercise's own hints in the lesson's edition (cached per exercise). Measured in a warm process, in CPU time
of the checking thread (the clock of the checker's budget, which a loaded machine's waiting does not
inflate), per check: every exercise's solution (a right answer: judged in full), the first variant of each
mistake the exercise lists (a hint), a misnamed answer and a decimal comma (refused by the parser), each in
English and in French. With ``--baseline DIR`` (a checkout of the commit before, e.g. ``git archive``) the
same English checks run first in DIR, in a process of its own, and the rounds alternate between the two
trees, so before and after are taken in one run on the same machine; the load average is printed with them
(the figures are noisy on a shared machine).

    python -m tests.benchmarks.checker --baseline /tmp/before --rounds 3 [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

from tests.benchmarks import results as recorded

REPO = Path(__file__).resolve().parents[2]

# Run in the tree under test (``cwd``): prints {category: [CPU seconds per check]} as JSON. Written for the
# checker's public API only (``lessons.check``, ``lessons.catalog``), which the baseline has too.
MEASURE = r"""
import inspect, json, sys, time
import lessons
from lessons.build import plain
from lessons.judge import answer_key
from lessons.mistakes import variants

language, repeats = sys.argv[1], int(sys.argv[2])
kw = {"language": language} if "language" in inspect.signature(lessons.check).parameters else {}
texts = {"right": [], "mistake": [], "refused": []}
for lesson in lessons.catalog():
    for ex in lesson.exercises:
        texts["right"].append((ex.id, lessons.solution(ex.id).text))
        for name in ex.mistakes[:2]:
            found = variants(name, answer_key(ex.id).reference)
            if found:
                texts["mistake"].append((ex.id, plain(found[0].expr)))
        texts["refused"] += [(ex.id, "x + 1"), (ex.id, "1,5 * 2")]
for items in texts.values():  # warm: answer keys, catalogues, editions
    for ex_id, text in items:
        lessons.check(ex_id, text, **kw)
out = {}
for kind, items in texts.items():
    times = []
    for _ in range(repeats):
        for ex_id, text in items:
            t0 = time.thread_time()
            lessons.check(ex_id, text, **kw)
            times.append(time.thread_time() - t0)
    out[kind] = times
print(json.dumps(out))
"""


def measure(tree: Path, language: str, repeats: int) -> dict[str, list[float]]:
    env = {**os.environ, "PYTHONPATH": str(tree)}
    done = subprocess.run(
        [sys.executable, "-c", MEASURE, language, str(repeats)],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


def _us(seconds: list[float]) -> tuple[float, float]:
    ms = sorted(1e6 * s for s in seconds)
    return statistics.median(ms), ms[int(0.95 * (len(ms) - 1))]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tests.benchmarks.checker", description=__doc__)
    parser.add_argument("--baseline", type=Path, help="a checkout of the commit before (its English checks)")
    parser.add_argument("--rounds", type=int, default=3, help="alternating rounds of each tree")
    parser.add_argument("--repeats", type=int, default=3, help="times each check runs in a round")
    parser.add_argument("--json", action="store_true", help="also print the figures as one JSON line")
    args = parser.parse_args(argv)
    runs: list[tuple[str, Path, str]] = [("this tree, en", REPO, "en"), ("this tree, fr", REPO, "fr")]
    if args.baseline:
        runs.insert(0, ("baseline, en", args.baseline.resolve(), "en"))
    pooled: dict[str, dict[str, list[float]]] = {label: {} for label, _, _ in runs}
    loads = []
    for _ in range(args.rounds):
        for label, tree, language in runs:
            loads.append(os.getloadavg()[0])
            for kind, times in measure(tree, language, args.repeats).items():
                pooled[label].setdefault(kind, []).extend(times)
    print(f"load average (1 min) during the runs: {min(loads):.1f} to {max(loads):.1f}")
    figures: dict[str, dict[str, float]] = {}
    for label, kinds in pooled.items():
        for kind, times in kinds.items():
            median, p95 = _us(times)
            figures[f"{label}: {kind}"] = {"median_us": round(median, 1), "p95_us": round(p95, 1)}
            print(
                f"  {label:<14} {kind:<8} CPU median {median:9.1f} µs   p95 {p95:9.1f} µs"
                f"   ({len(times)} checks)"
            )
    if args.json:
        print(json.dumps(figures, ensure_ascii=False))
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("checker", main))
