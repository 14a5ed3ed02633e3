"""``python -m lessons``: check the course content after editing it, and list the lessons.

Exit status 0 when every lesson renders and every exercise's answer key holds, 1 otherwise.
"""

from __future__ import annotations

import sys

from .course import catalog, validate


def main() -> int:
    problems = validate()
    if problems:
        print(f"{len(problems)} problem(s) in the lessons:")
        for p in problems:
            print(f"  - {p}")
        return 1
    course = catalog()
    total = sum(len(lesson.exercises) for lesson in course)
    for lesson in course:
        print(f"{lesson.number:2d}. {lesson.title}  ({lesson.source}; {len(lesson.exercises)} exercises)")
    from .teaching import sections

    print(f"{len(course)} lessons, {total} exercises: all answer keys check.")
    print(f"{len(sections())} section(s) for the teacher: {', '.join(s.id for s in sections())}.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
