"""The course note as lessons with self-checked exercises, headless (notebook, tests, the app's panel).

>>> import lessons
>>> course = lessons.catalog()
>>> course[1].title
'Heights of G1 and G2, and the potential energy U'
>>> ex = course[1].exercises[0]
>>> ex.id, ex.quantity
('potential.zG2', 'z_G2')
>>> [n.label() for n in ex.names]
['theta1 (θ1)', 'theta2 (θ2)', 'l1', 'c2']
>>> r = lessons.check("potential.zG2", "l1*sin(theta1) + c2*sin(theta1 + theta2)")
>>> r.ok, r.message
(True, 'Correct! z_G2 = l1 sin(θ1) + c2 sin(θ1 + θ2).')
>>> wrong = lessons.check("potential.zG2", "c2*sin(th1+th2)")
>>> wrong.kind, wrong.mistake
('mistake', 'c2_from_wrong_point')
>>> print(wrong.message[:60])
c2 is measured from O2, the joint of link 2, not from O1: to
>>> lessons.check("potential.zG2", "__import__('os').system('ls')").kind
'refused'
>>> lessons.solution("potential.zG2").text
'l1*sin(theta1) + c2*sin(theta1 + theta2)'

A lesson (``lessons.course``) is a sequence of blocks (``Block``: "text" Markdown, "math" LaTeX,
"remark" where the note differs), a ``Scene`` the app applies with one click, and its exercises.
``check`` judges one typed answer (``lessons.checker``); ``Progress`` checks and records one student's
attempts (one per browser tab). ``validate()`` checks the whole content: run ``python -m lessons`` after
editing a lesson.

Importing the package loads no sympy: text reaches the checker's parser first, and a refused text never
loads the maths. The rendered course (``catalog``, ``lesson``, ``Lesson``, ``solution``, ``validate``,
``warm``) is loaded on first use.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from .checker import check
from .content import Block, ContentError, ControlSetup, Exercise, Scene, WrongAnswer, exercise
from .progress import Progress
from .result import Result

if TYPE_CHECKING:  # for the type checker; at run time ``__getattr__`` imports them when first asked for
    from .course import Lesson, catalog, lesson, validate, warm
    from .judge import Solution, solution
    from .lecture_presets import Preset, presets

# Public names whose modules need the maths (sympy): imported when first asked for.
_LAZY = {
    "Lesson": "course",
    "catalog": "course",
    "lesson": "course",
    "validate": "course",
    "warm": "course",
    "Solution": "judge",
    "solution": "judge",
    "Preset": "lecture_presets",
    "presets": "lecture_presets",
}

__all__ = [
    "Block",
    "ContentError",
    "ControlSetup",
    "Exercise",
    "Lesson",
    "Preset",
    "Progress",
    "Result",
    "Scene",
    "Solution",
    "WrongAnswer",
    "catalog",
    "check",
    "exercise",
    "lesson",
    "presets",
    "solution",
    "validate",
    "warm",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
