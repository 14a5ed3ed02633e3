"""One student's progress through the course: what was tried, solved, or looked up.

The app keeps one :class:`Progress` per browser tab (there is no module-level state: two students never
share one). It can be saved as JSON (``to_dict``) and restored (``from_dict``), e.g. in the browser's
local storage; restoring ignores exercises that no longer exist.

It lies on the way hostile text takes (``Progress.check``), so it loads no maths: it checks with
``lessons.checker`` and records the result.
"""

from __future__ import annotations

import threading
from typing import Any, Literal

from dynamics.model.text import N_, Text

from .checker import check
from .content import exercises, lesson_sources
from .i18n import DEFAULT
from .result import Result

Status = Literal["new", "tried", "revealed", "solved"]


class Progress:
    """Attempts, solved exercises and solutions shown, for one student.

    >>> from lessons import Progress
    >>> p = Progress()
    >>> p.check("potential.zG2", "l1*sin(theta1) + c2*sin(theta1 + theta2)").ok
    True
    >>> p.status("potential.zG2"), p.attempts("potential.zG2")
    ('solved', 1)
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._attempts: dict[str, int] = {}
        self._solved: dict[str, int] = {}  # exercise -> attempts it took
        self._revealed: set[str] = set()

    # -- recording -------------------------------------------------------------------------------------
    def record(self, result: Result) -> None:
        """Count a checked answer; texts that were not read as a formula do not count."""
        if not result.counts:
            return
        with self._lock:
            n = self._attempts.get(result.exercise, 0) + 1
            self._attempts[result.exercise] = n
            if result.ok and result.exercise not in self._solved:
                self._solved[result.exercise] = n

    def check(self, exercise_id: str, text: object, language: str = DEFAULT) -> Result:
        """Check an answer (``lessons.check``, its message in ``language``), then record it."""
        result = check(exercise_id, text, language=language)
        self.record(result)
        return result

    def reveal(self, exercise_id: str) -> None:
        """Note that this student has been shown the solution (``lessons.solution``) of an exercise."""
        if exercise_id not in exercises():
            raise KeyError(f"unknown exercise {exercise_id!r}")
        with self._lock:
            self._revealed.add(exercise_id)

    def reset(self, exercise_id: str | None = None) -> None:
        """Forget one exercise, or everything."""
        with self._lock:
            if exercise_id is None:
                self._attempts.clear()
                self._solved.clear()
                self._revealed.clear()
            else:
                self._attempts.pop(exercise_id, None)
                self._solved.pop(exercise_id, None)
                self._revealed.discard(exercise_id)

    # -- reading ---------------------------------------------------------------------------------------
    @property
    def solved(self) -> frozenset[str]:
        with self._lock:
            return frozenset(self._solved)

    def attempts(self, exercise_id: str) -> int:
        with self._lock:
            return self._attempts.get(exercise_id, 0)

    def revealed(self, exercise_id: str) -> bool:
        with self._lock:
            return exercise_id in self._revealed

    def status(self, exercise_id: str) -> Status:
        """One of: solved (even after looking at the solution), revealed, tried, new."""
        with self._lock:
            if exercise_id in self._solved:
                return "solved"
            if exercise_id in self._revealed:
                return "revealed"
            return "tried" if self._attempts.get(exercise_id) else "new"

    def lesson(self, lesson_id: str) -> tuple[int, int]:
        """(solved, total) for one lesson."""
        for lesson in lesson_sources():
            if lesson.id == lesson_id:
                ids = [e.id for e in lesson.exercises]
                return sum(i in self.solved for i in ids), len(ids)
        raise KeyError(f"unknown lesson {lesson_id!r}")

    def summary(self) -> list[dict[str, Any]]:
        """One row per lesson, in order: id, title, solved, total (for a progress view)."""
        solved = self.solved
        return [
            {
                "lesson": lesson.id,
                "title": lesson.title,
                "solved": sum(e.id in solved for e in lesson.exercises),
                "total": len(lesson.exercises),
            }
            for lesson in lesson_sources()
        ]

    def fraction(self) -> float:
        """Share of the course's exercises solved (0 to 1)."""
        total = len(exercises())
        return len(self.solved & set(exercises())) / total if total else 0.0

    # -- saving ----------------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: {"attempts": {id: n}, "solved": {id: n}, "revealed": [id]}."""
        with self._lock:
            return {
                "attempts": dict(self._attempts),
                "solved": dict(self._solved),
                "revealed": sorted(self._revealed),
            }

    @classmethod
    def from_dict(cls, data: Any, dropped: list[str] | None = None) -> Progress:
        """Restore from ``to_dict`` data, which may come from a browser: untrusted, so checked.

        Whatever does not parse (unknown ids, counts that are not positive integers, tables of the
        wrong type) is left out, and a line saying what is appended to ``dropped`` when it is given
        (English; a ``dynamics.model.text.Text`` that a page shows with ``tr.text``).

        >>> dropped = []
        >>> Progress.from_dict({"solved": {"potential.zG2": 1, "no.such": 2}}, dropped).solved
        frozenset({'potential.zG2'})
        >>> dropped
        ['solved: 1 entry ignored']
        """
        known = set(exercises())
        p = cls()
        notes: list[str] = []
        if not isinstance(data, dict):
            if data is not None:
                notes.append(Text(N_("not a progress record ({type})"), type=type(data).__name__))
            data = {}

        def counts(name: str) -> dict[str, int]:
            table = data.get(name)
            if table is None:
                return {}
            if not isinstance(table, dict):
                notes.append(Text(N_("{name}: not a table ({type})"), name=name, type=type(table).__name__))
                return {}
            kept = {
                k: v
                for k, v in table.items()
                if isinstance(k, str)
                and k in known
                and isinstance(v, int)
                and not isinstance(v, bool)
                and 0 < v < 10**6
            }
            _note(notes, name, len(table) - len(kept))
            return kept

        p._attempts = counts("attempts")
        p._solved = counts("solved")
        revealed = data.get("revealed")
        if isinstance(revealed, list):
            p._revealed = {r for r in revealed if isinstance(r, str) and r in known}
            _note(notes, "revealed", len(revealed) - len(p._revealed))
        elif revealed is not None:
            notes.append(Text(N_("revealed: not a list ({type})"), type=type(revealed).__name__))
        unknown = sorted(str(k)[:40] for k in data if k not in ("attempts", "solved", "revealed"))
        if unknown:
            notes.append(Text(N_("unknown field(s) ignored: {names}"), names=", ".join(unknown[:5])))
        if dropped is not None:
            dropped.extend(notes)
        return p


def _note(notes: list[str], name: str, ignored: int) -> None:
    if ignored == 1:
        notes.append(Text(N_("{name}: {n} entry ignored"), name=name, n=ignored))
    elif ignored > 1:
        notes.append(Text(N_("{name}: {n} entries ignored"), name=name, n=ignored))
