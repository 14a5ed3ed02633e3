"""``python -m tests.benchmarks.concepts [--states N] [--students N] [--json]``: what the teaching content
costs the server when the hall uses it.

- posing: each concept question posed at N random states of the arm (the template's model run at the
  state the hall sees, as when the teacher asks "about what is shown"): the first pose of a question
  (its caches cold: the rank tests, scipy's import), then the median and the 95th percentile of the
  others, in ms; ``--warm`` calls ``lessons.concepts.warm()`` first, as a server would at its start;
- scoring: a class of ``--students`` answering every item before and after, written as the CSV,
  read back (``read_csv_text``) and scored (``score``), in ms.

Figures are wall time on this machine, noisy where other work shares the cores: run it twice.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from lessons import concepts, inventory
from lessons.concepts import HallState
from tests.benchmarks import results as recorded


def _states(n: int, rng: np.random.Generator) -> list[HallState]:
    return [
        HallState(
            tuple(rng.uniform(-np.pi, np.pi, 2)),
            tuple(rng.uniform(-3, 3, 2)),
            tuple(rng.uniform(-8, 8, 2)),
            gravity=bool(rng.integers(2)),
            friction=bool(rng.integers(2)),
        )
        for _ in range(n)
    ]


def posing(n: int, seed: int = 0) -> dict[str, dict[str, float]]:
    """Per question: the first pose (ms) and the median and 95th percentile of the next ``n`` (ms)."""
    states = _states(n + 1, np.random.default_rng(seed))
    out = {}
    for q in concepts.bank():
        t = []
        for s in states:
            start = time.perf_counter()
            q.pose(s)
            t.append((time.perf_counter() - start) * 1e3)
        rest = np.array(t[1:])
        out[q.id] = {
            "first_ms": t[0],
            "median_ms": float(np.median(rest)),
            "p95_ms": float(np.percentile(rest, 95)),
        }
    return out


def scoring(students: int, seed: int = 0) -> dict[str, float]:
    """A class answering at random, its CSV read back and scored: the times (ms) and the CSV's size."""
    rng = np.random.default_rng(seed)
    rows = [
        inventory.Row(f"s{k}", phase, item.id, int(rng.integers(len(item.choices))))
        for k in range(students)
        for phase in ("pre", "post")
        for item in inventory.items()
    ]
    text = inventory.write_csv(rows)
    start = time.perf_counter()
    read = inventory.read_csv_text(text)
    mid = time.perf_counter()
    inventory.score(read)
    end = time.perf_counter()
    return {
        "rows": len(rows),
        "csv_bytes": len(text.encode()),
        "read_ms": (mid - start) * 1e3,
        "score_ms": (end - mid) * 1e3,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m tests.benchmarks.concepts", description=__doc__.splitlines()[0]
    )
    ap.add_argument("--states", type=int, default=50, help="random states per question (default 50)")
    ap.add_argument("--students", type=int, default=200, help="students in the scored class (default 200)")
    ap.add_argument("--warm", action="store_true", help="call lessons.concepts.warm() first (timed)")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    a = ap.parse_args(argv)
    if not (1 <= a.states <= 10_000 and 1 <= a.students <= 100_000):
        ap.error("--states must be in [1, 10000] and --students in [1, 100000]")
    start = time.perf_counter()
    if a.warm:
        concepts.warm()
    warm_ms = (time.perf_counter() - start) * 1e3 if a.warm else None
    poses, scores = posing(a.states), scoring(a.students)
    medians = np.array([p["median_ms"] for p in poses.values()])
    summary = {
        "questions": len(poses),
        "slowest_first_ms": max(p["first_ms"] for p in poses.values()),
        "slowest_p95_ms": max(p["p95_ms"] for p in poses.values()),
        "median_of_medians_ms": float(np.median(medians)),
        "warm_ms": warm_ms,
    }
    if a.json:
        print(json.dumps({"posing": poses, "summary": summary, "scoring": scores}, indent=1))
        return 0
    if warm_ms is not None:
        print(f"lessons.concepts.warm(): {warm_ms:.0f} ms")
    print(f"posing, {a.states} random states per question (ms): first, median, p95")
    for qid, p in poses.items():
        print(f"  {qid:34s} {p['first_ms']:8.2f} {p['median_ms']:7.2f} {p['p95_ms']:7.2f}")
    print(
        f"{summary['questions']} questions; slowest first pose {summary['slowest_first_ms']:.1f} ms, "
        f"slowest p95 {summary['slowest_p95_ms']:.1f} ms, "
        f"median of the medians {summary['median_of_medians_ms']:.2f} ms"
    )
    print(
        f"scoring {a.students} students x 2 tests x {len(inventory.items())} items ({scores['rows']} rows, "
        f"{scores['csv_bytes']} bytes): read {scores['read_ms']:.1f} ms, score {scores['score_ms']:.1f} ms"
    )
    return 0


if __name__ == "__main__":
    sys.exit(recorded.run("concepts", main))
