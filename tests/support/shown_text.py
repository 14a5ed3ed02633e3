"""Which texts a page shows without a translator: the page built in the pseudo-language, its texts read.

Built with ``translator(PSEUDO)``, every text that went through ``tr._`` (or ``p_``, ``n_``, ``text``)
reaches the page as ⟦text⟧. What is left of a shown text once those parts, the markup, the equations
(MathML), the numbers and the symbols are taken out is a text the page shows in English whatever its
language: :func:`untranslated` returns those texts, so a test names each one.
"""

from __future__ import annotations

import html
import re
from collections.abc import Iterable, Mapping
from typing import Any

from lessons.i18n import CLOSE, OPEN

# Words that are the same in every language: symbols, units, names of things (typed by the student).
SAME_EVERYWHERE = {
    # units and their names
    "deg",
    "rad",
    "kg",
    "m",
    "s",
    "N",
    "Hz",
    "kHz",
    "ms",
    "mm",
    "MB",
    "KB",
    "V",
    "A",
    "W",
    # the course's symbols and functions as typed
    "sin",
    "cos",
    "tan",
    "sqrt",
    "abs",
    "sgn",
    "pi",
    "theta",
    "th",
    "thd",  # thd1, thdd1: how a student types θ̇1, θ̈1 (the glossary tables' first column)
    "thdd",
    "qd",
    "qdd",
    "q",
    "zz",
    "mx",
    "Ia",
    "dE",  # dE/dt, dU/dt: the power balance's derivatives
    "dU",
    "dt",
    "Fs",
    "Fv",
    "Ja",
    "MXa",
    "Kp",
    "Kv",
    "PD",
    "IDM",
    "CSV",
    "JSON",
    "URDF",
    "MJCF",
    "NumPy",
    "Octave",
    "MATLAB",
    "C",
    "C99",
    "PDF",
    "QR",
    "SVG",
    "Moodle",
    "viser",
    "Pinocchio",
    "MuJoCo",
    "DFKI",
    "Lagrange",
    "Newton",
    "Euler",
    "Coriolis",
    "Coulomb",
    "Hake",
    "OLS",
    "WLS",
    "IV",
    "IDIM",
    "DIDIM",
    "RMS",
    "SI",
    "ID",
    "id",
    "max",
    "min",
    "cond",
    "rank",
    "det",
    "tr",
    "diag",
    "std",
    "mean",
    "dB",
    "const",
    "exp",
    "log",
    "ln",
    "English",
    "Français",
    "Deutsch",
    "ETH",
    "STIX",
    "numpy",
    "scipy",
    "sympy",
}
WORD = re.compile(r"[A-Za-zÀ-ÿ]{2,}")
_MATH = re.compile(r"<math\b.*?</math>", re.S | re.I)
_TAG = re.compile(r"<[^>]+>")
_STYLE = re.compile(r"<(style|script)\b.*?</\1>", re.S | re.I)
_ATTR_TEXTS = re.compile(r'\b(?:title|aria-label|alt|placeholder)="([^"]*)"')


def _strip_translated(text: str) -> str:
    """``text`` without its ⟦…⟧ parts (innermost first: a translated text may hold another)."""
    inner = re.compile(re.escape(OPEN) + r"[^" + OPEN + CLOSE + r"]*" + re.escape(CLOSE))
    while True:
        out = inner.sub(" ", text)
        if out == text:
            return out
        text = out


def leftover(text: str) -> str:
    """The words of a shown text that no translator produced ('' when there are none)."""
    text = _STYLE.sub(" ", text)
    attrs = " ".join(_ATTR_TEXTS.findall(text))
    text = _MATH.sub(" ", text)
    text = html.unescape(_TAG.sub(" ", text + " " + attrs))
    text = _strip_translated(text)
    words = [w for w in WORD.findall(text) if w not in SAME_EVERYWHERE]
    return " ".join(words)


def texts_of(props: Mapping[str, Any]) -> Iterable[str]:
    """The texts a GUI element's props show: its label, hint, content, options, placeholder."""
    for key in ("label", "hint", "content", "_markdown", "placeholder", "title", "body"):
        value = props.get(key)
        if isinstance(value, str):
            yield value
    for key in ("options", "_tab_labels", "tab_labels"):
        value = props.get(key)
        if isinstance(value, (list, tuple)):
            yield from (v for v in value if isinstance(v, str))


def untranslated(elements: Iterable[Mapping[str, Any]]) -> list[str]:
    """Each shown text (of the elements' props) with words no translator produced, as 'text -> words'."""
    found = []
    for props in elements:
        for text in texts_of(props):
            rest = leftover(text)
            if rest:
                found.append(f"{text[:160]!r} -> {rest[:80]!r}")
    return sorted(set(found))
