"""The spoken form of every equation the page shows, in the page's language (issue 26).

A screen reader cannot read MathML's layout aloud by itself with the course's words, so each ``<math>``
element carries its speech (``role="math"``, ``alttext`` and ``aria-label``). The equations are fixed
by the derivation: their speech is generated once, at build time, by the Speech Rule Engine (MathJax's,
MathSpeak rules in English, French and German; ``python -m lessons.speech --write``, which needs node)
and committed as data, ``lessons/speech/{en,fr,de}.json`` (key: :func:`key`, a hash of the MathML's
content). At run time :func:`speak` only looks it up. A formula no build could know (the checker's
reading of what a student typed) is read token by token (:func:`spoken`); the numbers shown live beside
the equations are spoken from a small template in the page's language (:func:`spoken_number`).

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

ENGINE = "speech-rule-engine 4.1.5, mathspeak"  # the generator of the data (package.json pins it)
MATH = re.compile(r"<math\b[^>]*>.*?</math>", re.S)  # MathML elements do not nest
_OPEN_TAG = re.compile(r"^<math\b[^>]*>")
_SPOKEN_ATTRS = re.compile(r'\s(?:role|alttext|aria-label)="[^"]*"')
_TOKEN = re.compile(r"<(mi|mn|mo|mtext)\b[^>]*>(.*?)</\1>", re.S)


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


# A plain reading for formulas the data cannot know (typed by a student): each token, operators named.
_WORDS: dict[str, dict[str, str]] = {
    "en": {"+": "plus", "−": "minus", "-": "minus", "=": "equals", "⋅": "times", "·": "times", "×": "times",
           "/": "over", "sin": "sine", "cos": "cosine", "tan": "tangent", "sgn": "sign",
           "(": "open parenthesis", ")": "close parenthesis", "θ": "theta", "π": "pi", "√": "square root of",
           "^": "to the power"},
    "fr": {"+": "plus", "−": "moins", "-": "moins", "=": "égale", "⋅": "fois", "·": "fois", "×": "fois",
           "/": "sur", "sin": "sinus", "cos": "cosinus", "tan": "tangente", "sgn": "signe",
           "(": "parenthèse gauche", ")": "parenthèse droite", "θ": "thêta", "π": "pi",
           "√": "racine carrée de", "^": "puissance"},
    "de": {"+": "plus", "−": "minus", "-": "minus", "=": "ist gleich", "⋅": "mal", "·": "mal", "×": "mal",
           "/": "durch", "sin": "Sinus", "cos": "Kosinus", "tan": "Tangens", "sgn": "Signum",
           "(": "Klammer auf", ")": "Klammer zu", "θ": "Theta", "π": "Pi",
           "√": "Quadratwurzel aus", "^": "hoch"},
}  # fmt: skip
_SILENT = {"\u2061", "\u2062", "\u2063", "\u2064", "˙", "¨", ""}


def _reading(mathml: str, language: str) -> str:
    words = _WORDS.get(language, _WORDS[DEFAULT])
    out = []
    for _, text in _TOKEN.findall(mathml):
        token = html.unescape(text).strip()
        if token not in _SILENT:
            out.append(words.get(token, token))
    return " ".join(out)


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
    return found if found is not None else _reading(mathml, language)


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


# Numbers shown live: "{sign} {digits} {unit}", the sign and the unit named in the page's language;
# the digits as shown (a decimal point, as the checker reads them); 1.2e-03 said as a power of ten.
_NUMBER_WORDS: dict[str, dict[str, str]] = {
    "en": {"=": "equals", "−": "minus", "+": "plus", "e": "times ten to the power", "N·m": "newton metres",
           "kg·m²": "kilogram square metres", "W": "watts"},
    "fr": {"=": "égale", "−": "moins", "+": "plus", "e": "fois dix puissance", "N·m": "newton mètres",
           "kg·m²": "kilogrammes mètres carrés", "W": "watts"},
    "de": {"=": "ist gleich", "−": "minus", "+": "plus", "e": "mal zehn hoch", "N·m": "Newtonmeter",
           "kg·m²": "Kilogrammquadratmeter", "W": "Watt"},
}  # fmt: skip
_NUMBER = re.compile(r"^([−+-]?)(\d+(?:\.\d*)?)(?:e([+-]?)0*(\d+))?$")


def spoken_number(shown: str, unit: str, language: str) -> str:
    """A number as the page shows it (``−3.1416``, ``+1.2e-03``), said with its unit in ``language``.

    >>> spoken_number("+1.2e-03", "W", "de")
    'plus 1.2 mal zehn hoch minus 3 Watt'
    >>> spoken_number("0", "kg·m²", "en")
    '0 kilogram square metres'
    """
    if language == PSEUDO:
        return OPEN + spoken_number(shown, unit, DEFAULT) + CLOSE
    words = _NUMBER_WORDS.get(language, _NUMBER_WORDS[DEFAULT])
    m = _NUMBER.match(shown.strip())
    if m is None:  # not a number the page writes: said as shown
        return f"{shown} {words.get(unit, unit)}".strip()
    sign, digits, exp_sign, exponent = m.groups()
    said = [words["−"] if sign in ("−", "-") else words["+"] if sign == "+" else "", digits]
    if exponent is not None and int(exponent) != 0:
        said += [words["e"], *([words["−"]] if exp_sign == "-" else []), exponent]
    said.append(words.get(unit, unit))
    return " ".join(w for w in said if w)


@cache
def _label_parts(unit: str, language: str) -> tuple[dict[str, str], str]:
    """The escaped words of :func:`number_label`: sign -> "minus ", and " newton metres"."""
    if language == PSEUDO:
        return {}, ""
    words = _NUMBER_WORDS.get(language, _NUMBER_WORDS[DEFAULT])
    signs = {s: html.escape(words[w]) + " " for s, w in (("−", "−"), ("-", "−"), ("+", "+"))}
    return signs, " " + html.escape(words.get(unit, unit), quote=True)


def number_label(shown: str, unit: str, language: str) -> str:
    """:func:`spoken_number`, escaped for an ``aria-label``: what a readout's cell carries at every
    render, so a number as the readouts write it (``+3.1416``) is said without a regular expression.

    >>> number_label("-0.5000", "N·m", "de")
    'minus 0.5000 Newtonmeter'
    """
    signs, unit_words = _label_parts(unit, language)
    prefix = signs.get(shown[:1])
    digits = shown if prefix is None else shown[1:]
    if not (digits.replace(".", "", 1).isdigit() and (prefix is not None or language != PSEUDO)):
        return html.escape(spoken_number(shown, unit, language), quote=True)  # the full reading
    return (prefix or "") + digits + unit_words


def value_label(name: str, shown: str, unit: str, language: str) -> str:
    """:func:`spoken_value`, escaped for an ``aria-label`` (the fast path of :func:`number_label`).

    >>> value_label("H11", "0.12345", "kg·m²", "de")
    'H11 ist gleich 0.12345 Kilogrammquadratmeter'
    """
    if language == PSEUDO:
        return html.escape(spoken_value(name, shown, unit, language), quote=True)
    equals = _NUMBER_WORDS.get(language, _NUMBER_WORDS[DEFAULT])["="]
    return f"{html.escape(name, quote=True)} {equals} {number_label(shown, unit, language)}"


def spoken_value(name: str, shown: str, unit: str, language: str) -> str:
    """``name = number unit`` said in ``language`` (``name``: a symbol such as H11, said as written).

    >>> spoken_value("H12", "0.01250", "kg·m²", "fr")
    'H12 égale 0.01250 kilogrammes mètres carrés'
    """
    if language == PSEUDO:
        return OPEN + spoken_value(name, shown, unit, DEFAULT) + CLOSE
    words = _NUMBER_WORDS.get(language, _NUMBER_WORDS[DEFAULT])
    return f"{name} {words['=']} {spoken_number(shown, unit, language)}"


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
