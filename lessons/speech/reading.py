"""A formula no build could know (the checker's reading of what a student typed), read aloud.

The committed speech covers every equation the page derives; a typed answer is read from its MathML's
structure with a few words per language: names and numbers as written, operators and functions named,
a subscript after its base ("l 1"), a power ("squared", "to the power 3"), a fraction ("over"), a root,
the dots of a derivative ("theta dot 1").

>>> from dynamics.model.printing import mathml
>>> read_aloud(mathml(r"{\\dot{\\theta}_{1}}^{2} - \\frac{l_{1}}{2}"), "de")
'Theta Punkt 1 Quadrat minus Bruch l 1 durch 2 Ende Bruch'
"""

from __future__ import annotations

import html
import re
import xml.etree.ElementTree as ET

from ..i18n import DEFAULT

WORDS: dict[str, dict[str, str]] = {
    "en": {"+": "plus", "−": "minus", "-": "minus", "=": "equals", "⋅": "times", "·": "times", "×": "times",
           "/": "over", "sin": "sine", "cos": "cosine", "tan": "tangent", "sgn": "sign",
           "(": "open parenthesis", ")": "close parenthesis", "θ": "theta", "π": "pi",
           "squared": "squared", "power": "to the power", "fraction": "fraction", "over": "over",
           "end fraction": "end fraction", "root": "square root of", "˙": "dot", "¨": "double dot"},
    "fr": {"+": "plus", "−": "moins", "-": "moins", "=": "égale", "⋅": "fois", "·": "fois", "×": "fois",
           "/": "sur", "sin": "sinus", "cos": "cosinus", "tan": "tangente", "sgn": "signe",
           "(": "parenthèse gauche", ")": "parenthèse droite", "θ": "thêta", "π": "pi",
           "squared": "au carré", "power": "puissance", "fraction": "fraction", "over": "sur",
           "end fraction": "fin fraction", "root": "racine carrée de", "˙": "point", "¨": "deux points"},
    "de": {"+": "plus", "−": "minus", "-": "minus", "=": "ist gleich", "⋅": "mal", "·": "mal", "×": "mal",
           "/": "durch", "sin": "Sinus", "cos": "Kosinus", "tan": "Tangens", "sgn": "Signum",
           "(": "Klammer auf", ")": "Klammer zu", "θ": "Theta", "π": "Pi",
           "squared": "Quadrat", "power": "hoch", "fraction": "Bruch", "over": "durch",
           "end fraction": "Ende Bruch", "root": "Quadratwurzel aus", "˙": "Punkt", "¨": "zwei Punkte"},
}  # fmt: skip
_SILENT = {"\u2061", "\u2062", "\u2063", "\u2064", ""}


def _name(element: ET.Element) -> str:
    return element.tag.rpartition("}")[2]


def _read(element: ET.Element, words: dict[str, str]) -> list[str]:
    tag, kids = _name(element), list(element)
    if tag in ("mi", "mn", "mo", "mtext"):
        token = (element.text or "").strip()
        return [] if token in _SILENT else [words.get(token, token)]
    if tag == "msup" and len(kids) == 2:
        exponent = _read(kids[1], words)
        power = [words["squared"]] if exponent == ["2"] else [words["power"], *exponent]
        return _read(kids[0], words) + power
    if tag == "mfrac" and len(kids) == 2:
        return [words["fraction"], *_read(kids[0], words), words["over"], *_read(kids[1], words),
                words["end fraction"]]  # fmt: skip
    if tag == "msqrt":
        return [words["root"], *(w for k in kids for w in _read(k, words))]
    if tag == "mover" and len(kids) == 2:  # an accent: θ̇ is "theta dot"
        return _read(kids[0], words) + _read(kids[1], words)
    return [w for k in kids for w in _read(k, words)]  # mrow, msub (base then index), math, ...


def read_aloud(mathml: str, language: str) -> str:
    """``mathml`` read by its structure in ``language`` (its token texts if it is not well-formed)."""
    words = WORDS.get(language, WORDS[DEFAULT])
    try:
        root = ET.fromstring(mathml)
    except ET.ParseError:  # not from our printer: its texts as they stand
        return " ".join(html.unescape(t).strip() for t in re.findall(r">([^<]+)<", mathml) if t.strip())
    return " ".join(_read(root, words))
