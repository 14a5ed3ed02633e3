"""Answers given away: an equation of a lesson that shows an exercise's answer before the exercise asks it.

A student who reads the result just above the box copies it instead of deriving it. So an exercise's
answer may appear in its lesson only after the exercise is asked. How each side is found:

- **Where an exercise is asked**: at its ``{{exercise: ID}}`` line of the Markdown body, or, without
  one, after the whole lesson (where the app lists the remaining exercises).
- **What a line shows**: every entry of the expressions its placeholder displays: ``{{eq: REF}}`` (each
  entry of a matrix), ``{{model: M}}`` (each entry of W), ``{{energy: M}}`` (each entry of h and π).
  Prose and ``{{math: ...}}`` (hand-written definitions) are not read.
- **Shown**: an entry equal to the exercise's answer, symbolically (expanded, trigonometric sums
  expanded), after the exercise's own settings (``set``) and regrouping are applied to it too. Answers
  that are plain numbers (a rank, a count) are not compared: a number on a page is no formula given away.

``python -m lessons`` reports every such line (``lessons.course.validate``), and says where to put the
exercise's placeholder.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import sympy as sp

from .build import symbol
from .content import Exercise, LessonSource
from .refs import ReferenceError_, answer_expr, regroup, resolve
from .render import _PLACEHOLDER


@dataclass(frozen=True)
class Spoiler:
    """An equation that shows an exercise's answer before the exercise."""

    exercise: str
    line: int  # of the lesson's body, from 1
    placeholder: str

    def message(self, file: str) -> str:
        short = self.exercise.partition(".")[2]
        return (
            f"{file} line {self.line}: {self.placeholder} shows the answer of exercise {short!r} before it "
            f"is asked; put {{{{exercise: {short}}}}} above that line"
        )


def _entries(value: Any) -> list[Any]:
    if isinstance(value, sp.MatrixBase):
        return [value[i, j] for i in range(value.rows) for j in range(value.cols)]
    if isinstance(value, sp.Tuple):  # the appendix's regrouped parameters: their right-hand sides
        return [item.rhs if isinstance(item, sp.Eq) else item for item in value]
    return [value]


def shown(kind: str, arg: str) -> list[Any]:
    """The expressions a placeholder line displays (empty for those that display no formula)."""
    if kind == "eq":
        try:
            return _entries(resolve(arg.partition("|")[0].strip()))
        except ReferenceError_:
            return []  # render() reports it
    if kind == "model":
        from dynamics.model.linear_form import regressor

        return _entries(regressor(arg))
    if kind == "energy":
        from dynamics.model.energy_form import energy_regressor, friction_power_regressor

        return [*_entries(energy_regressor(arg)), *_entries(friction_power_regressor(arg))]
    return []


def _displays(lesson: LessonSource) -> Iterator[tuple[int, str, list[Any]]]:
    for number, line in enumerate(lesson.body.splitlines(), start=1):
        m = _PLACEHOLDER.match(line)
        if m and m["kind"] in ("eq", "model", "energy"):
            yield number, line.strip(), shown(m["kind"], m["arg"])


def asked_at(lesson: LessonSource) -> dict[str, int]:
    """The body line where each exercise is asked (one past the last line when it is asked after)."""
    lines = lesson.body.splitlines()
    out = {e.id: len(lines) + 1 for e in lesson.exercises}
    for number, line in enumerate(lines, start=1):
        m = _PLACEHOLDER.match(line)
        if m and m["kind"] == "exercise":
            out[f"{lesson.id}.{m['arg']}"] = number
    return out


def _as_asked(expr: sp.Expr, ex: Exercise) -> sp.Expr:
    """A displayed expression under the exercise's settings and regrouping, as its answer is written."""
    if ex.settings:
        expr = expr.subs({symbol(name): sp.nsimplify(value) for name, value in ex.settings})
    if ex.regrouped:
        expr = regroup(expr, ex.regrouped)
    return expr


def _equal(a: sp.Expr, b: sp.Expr) -> bool:
    return sp.expand(sp.expand_trig(sp.expand(a - b))) == 0


def spoilers(lesson: LessonSource) -> list[Spoiler]:
    """Every line that shows an exercise's answer before the exercise is asked, in the lesson's order."""
    at = asked_at(lesson)
    displays = list(_displays(lesson))
    out: list[Spoiler] = []
    for ex in lesson.exercises:
        answer = answer_expr(ex.answer, ex.settings, ex.regrouped)
        if answer.is_Number:
            continue
        for number, placeholder, entries in displays:
            if number >= at[ex.id]:
                break
            if any(_equal(_as_asked(e, ex), answer) for e in entries if isinstance(e, sp.Expr)):
                out.append(Spoiler(ex.id, number, placeholder))
                break  # the first line that gives it away is the one to move the exercise above
    return sorted(out, key=lambda spoiler: spoiler.line)
