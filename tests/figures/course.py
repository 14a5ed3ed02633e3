"""Figures of the course itself: how many lessons and exercises, and the rank test's words."""

from __future__ import annotations


def course_counts() -> str:
    """``17 lessons, 66 self-checked exercises``, counted from the lessons' files."""
    import lessons

    course = lessons.catalog()
    return f"{len(course)} lessons, {sum(len(lesson.exercises) for lesson in course)} self-checked exercises"


def describe_ja() -> str:
    """The first line of ``base_parameters(p, 'standard').describe(p)`` on the default arm: how Ja forms."""
    from dynamics import Params, base_parameters

    p = Params()
    return f"`{base_parameters(p, 'standard').describe(p)[0]}`"
