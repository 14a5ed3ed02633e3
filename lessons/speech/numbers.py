"""The numbers shown live beside the equations, said with their unit in the page's language.

An equation's speech is data (``lessons.speech``); its value changes at every render, so it is said
from a template: "{sign} {digits} {unit}", the sign and the unit named in the page's language, the
digits as shown (with the decimal point the checker reads), ``1.2e-03`` as a power of ten.
:func:`number_label` and :func:`value_label` are what a readout's cells carry (escaped, no regular
expression for the forms the readouts write).
"""

from __future__ import annotations

import html
import re
from functools import cache

from ..i18n import CLOSE, DEFAULT, OPEN, PSEUDO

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
