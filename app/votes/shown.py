"""What "Ask about what is shown" asks: the concept question closest to what the lecture shows now."""

from __future__ import annotations

import re
from collections.abc import Sequence

from lessons.concepts import ConceptQuestion

_WORD = re.compile(r"[^\W\d_]{4,}")


def _words(text: str) -> set[str]:
    return {w.lower().rstrip("s") for w in _WORD.findall(text)}


def about_shown(shown: str, bank: Sequence[ConceptQuestion]) -> ConceptQuestion:
    """The question whose topic shares the most words with ``shown`` (a lesson's title, a tab's label);
    the bank's first on a tie or when none does.

    >>> from lessons.concepts import ConceptQuestion
    >>> bank = [ConceptQuestion("a", "energies and H", print), ConceptQuestion("b", "torque parts", print)]
    >>> about_shown("3. Torque parts and when each dominates", bank).id, about_shown("Control", bank).id
    ('b', 'a')
    """
    if not bank:
        raise ValueError("the question bank is empty")
    words = _words(shown)
    return max(bank, key=lambda q: (len(words & _words(q.topic)), -bank.index(q)))
