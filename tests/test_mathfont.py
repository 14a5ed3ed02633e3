"""Every character the app's MathML draws is in the embedded math font subset.

Chromium draws a one-letter <mi> (and mathvariant="italic") with the Mathematical Alphanumeric Symbols
block, so those italic code points must be in the subset too, or the letter falls back to another font.
"""

from __future__ import annotations

import html
import re

import pytest
from fontTools.ttLib import TTFont

from app import mathfont
from app.panels.readouts.equations import gamma_mathml, inertia_mathml, note_comparison_html, part_mathml
from app.readout import PARTS


def italic(ch: str) -> str:
    """The mathematical italic form of a letter, as MathML Core's auto-italic maps it."""
    if ch == "h":
        return "\u210e"
    if "a" <= ch <= "z":
        return chr(0x1D44E + ord(ch) - ord("a"))
    if "A" <= ch <= "Z":
        return chr(0x1D434 + ord(ch) - ord("A"))
    if "α" <= ch <= "ω":
        return chr(0x1D6FC + ord(ch) - ord("α"))
    if "Α" <= ch <= "Ω":
        return chr(0x1D6E2 + ord(ch) - ord("Α"))
    return ch


def drawn_characters(mathml: str) -> set[str]:
    chars = set()
    for tag, attrs, text in re.findall(r"<(mi|mo|mn|mtext)([^>]*)>([^<]*)</\1>", mathml):
        text = html.unescape(text)
        chars |= set(text)
        if tag == "mi" and ((len(text) == 1 and "normal" not in attrs) or 'mathvariant="italic"' in attrs):
            chars |= {italic(c) for c in text}
    return chars - {" "}


@pytest.fixture(scope="module")
def cmap() -> set[int]:
    return set(TTFont(mathfont.SUBSET).getBestCmap())


def all_app_mathml() -> list[str]:
    out = [part_mathml(part, j)[1] for part in PARTS for j in (0, 1)]
    out += [gamma_mathml(0), gamma_mathml(1), *inertia_mathml().values(), note_comparison_html()]
    return out


def test_every_drawn_character_is_in_the_subset(cmap):
    missing = {c for m in all_app_mathml() for c in drawn_characters(m) if ord(c) not in cmap}
    assert not missing, f"add to app.mathfont.RANGES and rerun python -m app.mathfont: {sorted(missing)}"


def test_the_subset_keeps_the_math_table_and_stays_small():
    font = TTFont(mathfont.SUBSET)
    assert "MATH" in font  # without it nothing stretches
    assert mathfont.SUBSET.stat().st_size < 250_000
    assert "Open Font License" in str(font["name"].getDebugName(13))
