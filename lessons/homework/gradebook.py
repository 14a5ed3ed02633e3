"""Grading a class from the submission files alone: the Moodle CSV and the class summary.

A submission is ``{"set", "student", "answers": {exercise id: typed text}}`` (what the app's Homework
tab downloads). Each is graded from its answers against its student's own variant; any other field (a
score, a grade) is ignored, so a grade cannot be claimed. A file that cannot be read is named on stderr
and skipped; the others are graded. A submission for another set is graded as the set asked for (its
answers to other exercises count for nothing), and answers copied from another student are graded
against the submitter's own variant, where the copied numbers are wrong.
"""

from __future__ import annotations

import csv
import json
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .keys import HomeworkError, check_student
from .marking import Marks, mark
from .sets import HomeworkSet
from .variants import variant

MAX_FILE = 1_000_000  # bytes: a submission is a few KB
ID_COLUMN = "ID number"  # the column Moodle's grade import maps to the user's ID number


@dataclass(frozen=True)
class Submission:
    file: str
    set: str
    student: str
    answers: dict[str, str]


def read_submission(path: Path) -> Submission:
    """One submission file, checked; HomeworkError saying what is wrong with it."""
    try:
        if path.stat().st_size > MAX_FILE:
            raise HomeworkError(f"larger than {MAX_FILE // 1000} KB: not a submission")
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as err:
        raise HomeworkError(f"cannot be read ({err})") from None
    except (ValueError, RecursionError):
        raise HomeworkError("is not readable JSON") from None
    if not isinstance(data, dict):
        raise HomeworkError('is not a submission: expected {"set", "student", "answers"}')
    student, answers, set_name = data.get("student"), data.get("answers"), data.get("set")
    try:
        student = check_student(student)
    except HomeworkError as err:
        raise HomeworkError(f"has no valid student id ({err})") from None
    if not isinstance(answers, dict) or not all(isinstance(k, str) for k in answers):
        raise HomeworkError('has no "answers" table of exercise id -> typed text')
    kept = {k: v for k, v in answers.items() if isinstance(v, str)}
    return Submission(path.name, str(set_name) if isinstance(set_name, str) else "", student, kept)


def grade(
    hs: HomeworkSet, key: bytes, folder: Path, warn: Callable[[str], None], roster: set[str] | None = None
) -> dict[str, Marks]:
    """Every submission of ``folder`` graded against its student's own variant, by student id (in the
    order of the files' names; a student's later file replaces an earlier one, said in ``warn``)."""
    if not folder.is_dir():
        raise HomeworkError(f"{folder} is not a folder of submissions")
    out: dict[str, Marks] = {}
    seen: dict[str, str] = {}
    for path in sorted(folder.iterdir()):
        if path.name.startswith(".") or not path.is_file():
            continue
        try:
            sub = read_submission(path)
        except HomeworkError as err:
            warn(f"{path.name}: {err}; skipped")
            continue
        if sub.set != hs.name:
            warn(f"{path.name}: a submission for set {sub.set!r}, graded as set {hs.name!r}")
        if roster is not None and sub.student not in roster:
            warn(f"{path.name}: student {sub.student} is not on the roster; graded against their own variant")
        if sub.student in seen:
            warn(
                f"{path.name}: a second submission of {sub.student} "
                f"(after {seen[sub.student]}): this one counts"
            )
        seen[sub.student] = path.name
        out[sub.student] = mark(hs, variant(hs, key, sub.student), sub.answers)
    return out


def write_csv(path: Path, hs: HomeworkSet, results: dict[str, Marks]) -> None:
    """Moodle's grade import (CSV): ``ID number``, one column per exercise (its points), ``Total``."""
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow([ID_COLUMN, *hs.ids, "Total"])
        for student in sorted(results):
            points = results[student].points(hs)
            w.writerow([student, *(_number(points[i]) for i in hs.ids), _number(results[student].total(hs))])


def _number(x: float) -> str:
    return f"{x:.4g}"


@dataclass(frozen=True)
class Row:
    exercise: str
    right: float  # shares of the submissions
    follow_through: float
    mistake: str  # the commonest typical mistake, "" when none
    mistake_share: float


def summary(hs: HomeworkSet, results: dict[str, Marks]) -> list[Row]:
    """Per exercise: the share right, the share follow-through, the commonest mistake."""
    n = max(len(results), 1)
    rows = []
    for ex_id in hs.ids:
        marks = [m.marks[ex_id] for m in results.values()]
        counts = Counter(m.mistake for m in marks if m.mistake)
        name, count = counts.most_common(1)[0] if counts else ("", 0)
        rows.append(
            Row(
                ex_id,
                sum(m.status == "right" for m in marks) / n,
                sum(m.status == "follow-through" for m in marks) / n,
                name,
                count / n,
            )
        )
    return rows


def summary_table(rows: list[Row], students: int) -> str:
    lines = [
        f"Class summary: {students} submission(s)",
        "",
        "| exercise | right | follow-through | commonest mistake |",
        "| --- | --- | --- | --- |",
    ]
    for r in rows:
        mistake = f"{r.mistake} ({r.mistake_share:.0%})" if r.mistake else "-"
        lines.append(f"| {r.exercise} | {r.right:.0%} | {r.follow_through:.0%} | {mistake} |")
    return "\n".join(lines) + "\n"


def summary_plot(rows: list[Row], path: Path, title: str) -> None:
    """The shares as stacked bars, one per exercise (matplotlib, imported here only)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [r.exercise.partition(".")[2] or r.exercise for r in rows]
    right = [100 * r.right for r in rows]
    ft = [100 * r.follow_through for r in rows]
    fig, ax = plt.subplots(figsize=(1.1 * len(rows) + 2, 3.5))
    ax.bar(names, right, color="#2b8a3e", label="right")
    ax.bar(names, ft, bottom=right, color="#f08c00", label="follow-through")
    for i, r in enumerate(rows):
        if r.mistake:
            ax.text(i, 102, r.mistake.replace("_", " "), rotation=90, ha="center", va="bottom", fontsize=7)
    ax.set_ylim(0, 160)
    ax.set_ylabel("% of the submissions")
    ax.set_title(title, fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
