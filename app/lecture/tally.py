"""What the teacher learns of the hall's answers: anonymous counts per exercise, in memory only."""

from __future__ import annotations

import threading
from collections import Counter
from dataclasses import dataclass, field

import lessons
from lessons.i18n import ENGLISH, N_, Translator

from ..safe_text import text_html


@dataclass
class Tally:
    """Anonymous counts per exercise: attempts, correct answers, typical mistakes recognised."""

    attempts: Counter[str] = field(default_factory=Counter)
    correct: Counter[str] = field(default_factory=Counter)
    mistakes: dict[str, Counter[str]] = field(default_factory=dict)  # by the mistake's name
    hints: dict[tuple[str, str], str] = field(default_factory=dict)  # (exercise, mistake) -> its hint

    def __post_init__(self) -> None:
        self._lock = threading.Lock()

    def record(self, result: lessons.Result) -> None:
        """Count a verdict; a typical mistake by its name (``result.mistake``), so that students of
        every language who make it count together, its hint kept to show the teacher."""
        if not result.counts:  # a typo of the syntax is not an attempt
            return
        with self._lock:
            self.attempts[result.exercise] += 1
            if result.ok:
                self.correct[result.exercise] += 1
            if result.kind == "mistake":  # told by the hint the checker gave for it
                name = result.mistake or str(result.message)
                self.mistakes.setdefault(result.exercise, Counter())[name] += 1
                self.hints.setdefault((result.exercise, name), result.message)

    def row(self, exercise_id: str) -> tuple[int, float, str, int]:
        """(attempts, share correct in [0, 1] or nan, the commonest typical mistake's hint or "", how
        often it came)."""
        with self._lock:
            n, ok = self.attempts[exercise_id], self.correct[exercise_id]
            common = self.mistakes.get(exercise_id, Counter()).most_common(1)
            name, times = common[0] if common else ("", 0)
            hint = self.hints.get((exercise_id, name), "")
        return n, (ok / n if n else float("nan")), hint, times


def exercise_label(ex: lessons.Exercise) -> str:
    """The exercise's own name in its lesson (its id without the lesson's): two exercises of one lesson
    may ask for the same quantity (lesson 2's U, with c1, c2 and with mx1, mx2), never share a name.

    >>> exercise_label(lessons.catalog()[1].exercises[-1])
    'U'
    """
    return ex.id.partition(".")[2] or ex.id


def exercises_html(tally: Tally, opened: list[int], tr: Translator = ENGLISH) -> str:
    """The counts per exercise of the lessons ``opened`` (their indices in the course), as an HTML table
    in the teacher's language: each exercise named by its id, its prompt (the title) and the headers
    translated; the commonest mistake's hint as the checker wrote it (``tr.text`` translates one that
    remembers its template)."""
    course = lessons.catalog(tr.language)
    rows = []
    for index in opened:
        for ex in course[index].exercises:
            n, share, mistake, times = tally.row(ex.id)
            right = f"{100 * share:.0f} %" if n else "–"
            common = f"{text_html(tr.text(mistake), 160)} ({times}×)" if mistake else "–"
            rows.append(
                f'<tr data-exercise="{text_html(ex.id)}"><td title="{text_html(ex.prompt, 300)}">'
                f"{text_html(exercise_label(ex))}</td><td>{n}</td><td>{right}</td><td>{common}</td></tr>"
            )
    if not rows:
        return ""
    headers = "".join(
        f"<th>{text_html(tr._(h))}</th>"
        for h in (N_("exercise"), N_("attempts"), N_("correct"), N_("commonest mistake"))
    )
    return f'<table style="font-size:0.8em;width:100%"><tr>{headers}</tr>' + "".join(rows) + "</table>"
