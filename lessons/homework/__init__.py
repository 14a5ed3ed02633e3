"""Homework: a variant for every student, follow-through marking, a gradebook without accounts.

A set (``sets.py``: a TOML file, built-in ones in ``sets/``) lists exercises. Each student's variant
(``variant.py``) is drawn with an HMAC from the set's key, itself derived from the teacher's secret
(``keys.py``): the class gets a code carrying the set's name and key, so the app draws the variant
offline and the secret never leaves the teacher. A submission is marked against its student's own
variant (``marking.py``), later answers also with the student's own earlier ones in place
(follow-through, ``follow.py``), and a folder of them becomes a CSV for Moodle (``gradebook.py``;
``python -m lessons.homework``).

>>> from lessons.homework import keys, load, mark, variant
>>> hs = load("torques")
>>> v = variant(hs, keys.set_key(b"the teacher's secret", hs.name), "s1234")
>>> v == variant(hs, keys.set_key(b"the teacher's secret", hs.name), "s1234")
True
>>> answers = {a.exercise.id: f"{a.answer:.6g}" for a in v.asked}
>>> {m.status for m in mark(hs, v, answers).marks.values()}
{'right'}

Importing it loads no sympy; a formula exercise's checking does, as the lessons' does.
"""

from __future__ import annotations

from .keys import HomeworkError, make_code, read_code, read_secret, set_key
from .marking import Mark, Marks, mark
from .sets import HomeworkSet, SetExercise, load, parse_set
from .variants import Variant, variant

__all__ = [
    "HomeworkError",
    "HomeworkSet",
    "Mark",
    "Marks",
    "SetExercise",
    "Variant",
    "load",
    "make_code",
    "mark",
    "parse_set",
    "read_code",
    "read_secret",
    "set_key",
    "variant",
]
