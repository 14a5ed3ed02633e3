"""The checker: a typed answer against the exercise's reference, with hints for the typical mistakes.

``check(exercise_id, text)`` takes text and gives a :class:`Result`; it records nothing (a
``lessons.Progress`` checks, then records). It goes through, and stops at the first step that decides:

1. parse the text with the whitelisted grammar of ``lessons.parse`` (refusals cost microseconds and load
   no maths), with the names the exercise accepts;
2. only then hand the parsed tree to ``lessons.judge``: build the sympy expression node by node, evaluate
   it at the random states of ``lessons.sampling``, compare with the reference and with the typical
   mistakes of the exercise's answer key. The budget bounds this step's work on the text: the CPU
   time of the checking thread, counted after the exercise's one-time loading (imports, answer key),
   so neither a cold process nor a busy machine makes a right answer "too long" (``lessons.judge``).

This module is the boundary hostile text crosses: it imports the judge (and so sympy) only for text that
parsed.

>>> check("potential.zG2", "__import__('os')").kind
'refused'
>>> check("potential.zG2", "l1 sin θ1 + c2 sin(θ1 + θ2)").ok
True

Every message is in the page's ``language`` (``lessons.i18n``; English by default); the verdict's kind,
the mistake's id and the names a student types are the same in every language:

>>> check("potential.zG2", "0,5*l1", language="fr").message
'Écrivez les nombres décimaux avec un point : 0.5, et non 0,5.'
"""

from __future__ import annotations

import logging
import time

from .content import exercise
from .i18n import DEFAULT, translator
from .parse import InputError, parse
from .result import Result

log = logging.getLogger(__name__)
BUDGET = 1.0  # CPU seconds the judging of one text may cost (loading excluded); typically about 1 ms


def check(exercise_id: str, text: object, *, budget: float = BUDGET, language: str = DEFAULT) -> Result:
    """Check a typed answer, its message in ``language`` (one of ``lessons.i18n.LANGUAGES``). Never
    raises for any ``text``; raises KeyError for an unknown exercise, ValueError for an unknown language."""
    t0 = time.perf_counter()
    ex = exercise(exercise_id)
    tr = translator(language)
    try:
        node = parse(text, ex.accept)
    except InputError as err:
        said = err.message if tr.language == DEFAULT else tr.text(err.message)  # English: already said
        message = said[:1].upper() + said[1:]  # the parser's messages start lower-case
        return Result(ex.id, False, err.kind, message, seconds=time.perf_counter() - t0)
    except RecursionError:  # cannot happen within the depth limit; refused all the same
        return Result(ex.id, False, "refused", tr._("This formula is nested too deeply."))
    if tr.language != DEFAULT:  # the exercise's own texts in that language, read before the clock starts
        from .editions import exercise_in

        try:
            exercise_in(ex.id, tr.language)
        except Exception:  # a broken edition: the judge says its hints in English, and logs why
            log.debug("no %s edition of %s", tr.language, ex.id)
    from .judge import judge  # the maths, for text that parsed: see the module's docstring

    return judge(ex, node, t0, budget, tr)
