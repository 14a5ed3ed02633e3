"""What "Ask about what is shown" asks: the concept question closest to what the lecture shows now."""

from __future__ import annotations

import re
from collections.abc import Sequence

from lessons.concepts import ConceptQuestion
from lessons.i18n import Translator

_WORD = re.compile(r"[^\W\d_]{4,}")


def _words(text: str) -> set[str]:
    return {w.lower().rstrip("s") for w in _WORD.findall(text)}


def about_shown(
    shown: str, bank: Sequence[ConceptQuestion], translators: Sequence[Translator] = ()
) -> ConceptQuestion:
    """The question whose topic shares the most words with ``shown`` (a lesson's title, a tab's label,
    in the hall's language: the topic is read in English and in each of ``translators``' languages);
    the bank's first on a tie or when none does.

    >>> from lessons.concepts import ConceptQuestion
    >>> bank = [ConceptQuestion("a", "energies and H", print), ConceptQuestion("b", "torque parts", print)]
    >>> about_shown("3. Torque parts and when each dominates", bank).id, about_shown("Control", bank).id
    ('b', 'a')
    """
    if not bank:
        raise ValueError("the question bank is empty")
    words = _words(shown)

    def topic_words(q: ConceptQuestion) -> set[str]:
        return _words(q.topic).union(*(_words(tr._(q.topic)) for tr in translators))

    return max(bank, key=lambda q: (len(words & topic_words(q)), -bank.index(q)))
