"""The spoken form of every equation the page shows, in the page's language (issue 26).

A screen reader cannot read MathML's layout aloud by itself with the course's words, so each ``<math>``
element carries its speech (``role="math"``, ``alttext`` and ``aria-label``). The equations are fixed
by the derivation: their speech is generated once, at build time, by the Speech Rule Engine (MathJax's,
MathSpeak rules in English, French and German; ``python -m lessons.speech --write``, which needs node)
and committed as data, ``lessons/speech/{en,fr,de}.json`` (key: :func:`key`, a hash of the MathML's
content). At run time :func:`speak` only looks it up. A formula no build could know (the checker's
reading of what a student typed) is read by its structure (``lessons.speech.reading``); the numbers
shown live beside the equations are said from a small template in the page's language
(``lessons.speech.numbers``).

>>> m = '<math display="inline"><mi>x</mi><mo>+</mo><mn>1</mn></math>'
>>> spoken(m, "fr")
'x plus 1'
>>> speak(m, "de")  # doctest: +ELLIPSIS
'<math display="inline" role="math" alttext="x plus 1" aria-label="x plus 1"><mi>x</mi>...'
>>> spoken_number("−3.1416", "N·m", "fr")
'moins 3.1416 newton mètres'
"""

from __future__ import annotations

import hashlib
import html
import json
import re
from collections.abc import Mapping
from functools import cache, lru_cache
from importlib import resources

from ..i18n import CLOSE, DEFAULT, LANGUAGES, OPEN, PSEUDO
from .numbers import number_label, spoken_number, spoken_value, value_label
from .reading import read_aloud

ENGINE = "speech-rule-engine 4.1.5, mathspeak"  # the generator of the data (package.json pins it)
MATH = re.compile(r"<math\b[^>]*>.*?</math>", re.S)  # MathML elements do not nest
_OPEN_TAG = re.compile(r"^<math\b[^>]*>")
_SPOKEN_ATTRS = re.compile(r'\s(?:role|alttext|aria-label)="[^"]*"')


def key(mathml: str) -> str:
    """The data's key of an equation: a hash of its MathML inside ``<math …>`` (so inline or display,
    and the speech already on it, do not change it)."""
    body = _OPEN_TAG.sub("", mathml.strip(), count=1).removesuffix("</math>")
    return hashlib.sha256(body.encode()).hexdigest()[:16]


@cache
def data(language: str) -> Mapping[str, str]:
    """The committed speech of ``language``: key -> spoken form (empty when no file was written)."""
    path = resources.files("lessons.speech") / f"{language}.json"
    if not path.is_file():
        return {}
    return json.loads(path.read_text(encoding="utf-8"))["speech"]


def spoken(latex_or_mathml: str, language: str) -> str:
    """How a screen reader should say the equation in ``language`` (LaTeX is converted to MathML first):
    the committed speech, or for a formula never seen at build time a plain reading of its symbols."""
    mathml = latex_or_mathml
    if not mathml.lstrip().startswith("<math"):
        from dynamics.model.printing import mathml as to_mathml  # sympy's printer: only when given LaTeX

        mathml = to_mathml(latex_or_mathml)
    if language == PSEUDO:  # tests: the speech went through the page's language
        return OPEN + spoken(mathml, DEFAULT) + CLOSE
    found = data(language if language in LANGUAGES else DEFAULT).get(key(mathml))
    return found if found is not None else read_aloud(mathml, language)


@lru_cache(maxsize=4096)  # a readout re-sends its formulas: their speech is looked up once
def speak(mathml: str, language: str) -> str:
    """``mathml`` with its spoken form on the ``<math>`` element (``role="math"``, ``alttext``,
    ``aria-label``, escaped); speech already there is replaced."""
    m = _OPEN_TAG.match(mathml)
    if m is None:
        return mathml
    said = html.escape(spoken(mathml, language), quote=True)
    tag = _SPOKEN_ATTRS.sub("", m.group(0))[:-1]
    return f'{tag} role="math" alttext="{said}" aria-label="{said}">' + mathml[m.end() :]


def speak_all(fragment: str, language: str) -> str:
    """An HTML fragment with every ``<math>`` element in it spoken (:func:`speak`)."""
    return MATH.sub(lambda m: speak(m.group(0), language), fragment)


def mathml(tex: str, language: str, display: bool = True) -> str:
    """MathML of a LaTeX string (``dynamics.model.printing.mathml``) with its spoken form."""
    from dynamics.model.printing import mathml as to_mathml

    return speak(to_mathml(tex, display=display), language)


__all__ = [
    "ENGINE",
    "MATH",
    "data",
    "key",
    "mathml",
    "number_label",
    "speak",
    "speak_all",
    "spoken",
    "spoken_number",
    "spoken_value",
    "value_label",
]  # fmt: skip
