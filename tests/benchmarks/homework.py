"""How long grading a class takes: ``python -m tests.benchmarks.homework [--students 300] [--json]``.

Generates a class's submissions for the built-in ``torques`` set (right answers, slips followed
through, typical mistakes, copied answers, junk), writes them to a temporary folder, and times
``python -m lessons.homework grade``'s stages in this process: drawing the variants, reading and marking
the files, the CSV and the summary table, and apart, the summary's plot (matplotlib's import included
the first time), as wall time and as this process's CPU time (what the load of a shared machine does
not inflate). The issue's bound: 300 submissions in under 5 s on the project's machine. Each run
prints the best and the median of ``--rounds`` rounds: the machine is shared, the figures move.
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

from lessons.homework import gradebook, keys, load, marking, variant
from tests.benchmarks import results as recorded

SECRET = b"benchmark secret"


def make_class(folder: Path, students: int, seed: int = 0) -> None:
    """``students`` submission files, answers of every kind, drawn with a seeded generator."""
    hs = load("torques")
    key = keys.set_key(SECRET, hs.name)
    rng = random.Random(seed)
    answers_of = {}
    for n in range(students):
        student = f"s{n:05d}"
        v = variant(hs, key, student)
        answers = {}
        for a in v.asked:
            kind = rng.random()
            if kind < 0.6:
                answers[a.exercise.id] = f"{a.answer:.5g}"
            elif kind < 0.75:
                answers[a.exercise.id] = f"{-a.answer:.5g}"
            elif kind < 0.9:
                answers[a.exercise.id] = f"{a.answer * rng.uniform(0.5, 1.5):.5g}"
            else:
                answers[a.exercise.id] = rng.choice(["", "2*pi/3", "sqrt(2)*0.1", "theta1", "9**9**9"])
        if n and rng.random() < 0.05:  # copied from the previous student
            answers = answers_of[f"s{n - 1:05d}"]
        answers_of[student] = answers
        submission = {"set": hs.name, "student": student, "answers": answers}
        (folder / f"{student}.json").write_text(json.dumps(submission))


def run_once(folder: Path, out: Path) -> dict[str, float]:
    """One grading, with the marking's caches emptied first (as in a fresh ``grade`` command)."""
    marking._mistaken.cache_clear()
    marking._expected.cache_clear()
    hs = load("torques")
    key = keys.set_key(SECRET, hs.name)
    warnings: list[str] = []
    tb = time.perf_counter()
    for path in sorted(folder.iterdir()):  # the floor: reading the files, nothing marked
        gradebook.read_submission(path)
    t0, c0 = time.perf_counter(), time.process_time()
    results = gradebook.grade(hs, key, folder, warnings.append)
    t1, c1 = time.perf_counter(), time.process_time()
    gradebook.write_csv(out, hs, results)
    table = gradebook.summary_table(gradebook.summary(hs, results), len(results))
    t2 = time.perf_counter()
    gradebook.summary_plot(gradebook.summary(hs, results), out.with_suffix(".png"), hs.title)
    t3, c3 = time.perf_counter(), time.process_time()
    assert table and not warnings, warnings
    return {
        "read_only_s": t0 - tb,
        "grade_s": t1 - t0,
        "csv_and_table_s": t2 - t1,
        "plot_s": t3 - t2,
        "total_s": t3 - t0,
        "grade_cpu_s": c1 - c0,
        "total_cpu_s": c3 - c0,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--students", type=int, default=300)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "subs"
        folder.mkdir()
        make_class(folder, args.students)
        runs = [run_once(folder, Path(tmp) / "grades.csv") for _ in range(args.rounds)]
    figures = {
        "students": args.students,
        "rounds": args.rounds,
        **{f"{k}_best": min(r[k] for r in runs) for k in runs[0]},
        **{f"{k}_median": statistics.median(r[k] for r in runs) for k in runs[0]},
        "first_total_s": runs[0]["total_s"],
        "bound_s": 5.0,
    }
    if args.json:
        print(json.dumps(figures, indent=1))
        return
    print(f"grading {args.students} submissions of 'torques' ({args.rounds} rounds; best, median):")
    for k, label in (
        ("read_only_s", "baseline: read the files"),
        ("grade_s", "variants, read and mark"),
        ("csv_and_table_s", "CSV and summary table"),
        ("plot_s", "summary plot (matplotlib)"),
        ("total_s", "all of grade"),
        ("grade_cpu_s", "CPU: variants, read and mark"),
        ("total_cpu_s", "CPU: all of grade"),
    ):
        print(f"  {label:28s} {figures[k + '_best']:.3f} s, {figures[k + '_median']:.3f} s")
    print(f"  first round, all of grade    {figures['first_total_s']:.3f} s (bound 5 s)")


if __name__ == "__main__":
    sys.exit(recorded.run("homework", main))
