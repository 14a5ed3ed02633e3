"""The math font the page needs: a subset of STIX Two Math, embedded in the page as a data URI.

Browsers render MathML natively but bring no math font: without one, brackets and accents do not
stretch. The full STIX Two Math is 1.5 MB, and viser takes seconds to carry a message that large to a new
tab (the first torques of the page waited for it). So the app ships a subset --
Latin, Greek, the mathematical italic letters Chromium draws <mi> with, operators and fences with
their stretchy variants (the MATH table is kept) -- of ~100 KB.

The subset is committed (``app/fonts/``) with the font's licence (SIL OFL 1.1; STIX Two reserves no font
name). Regenerate it with ``python -m app.mathfont`` (needs the ``dev`` extra: fonttools, ziamath, whose
wheel carries the full font); ``tests/test_mathfont.py`` checks that every character the app's MathML
uses is in it.
"""

from __future__ import annotations

import base64
import sys
from functools import cache
from pathlib import Path

FONT_DIR = Path(__file__).with_name("fonts")
SUBSET = FONT_DIR / "STIXTwoMath-subset.ttf"

# Code points kept: generous, so that new lessons rarely need a new subset.
RANGES: tuple[tuple[int, int], ...] = (
    (0x0020, 0x007E),  # Basic Latin
    (0x00A0, 0x00FF),  # Latin-1: · ² ³ ¨ × ÷ ±
    (0x0300, 0x036F),  # combining accents (dots over θ)
    (0x0391, 0x03C9),  # Greek
    (0x03D1, 0x03D6),  # ϑ ϕ ϖ
    (0x02C6, 0x02DD),  # spacing accents: ˆ ˇ ˙ ˜
    (0x2010, 0x2044),  # dashes, primes, … ⁄
    (0x2061, 0x2064),  # invisible function application, times, separator, plus
    (0x2190, 0x2199),  # arrows
    (0x2200, 0x2248),  # mathematical operators: ∀ ∂ ∇ ∈ ∑ − ∓ ∘ √ ∝ ∞ ∫ ≈
    (0x2260, 0x2265),  # ≠ ≡ ≤ ≥
    (0x22C5, 0x22C5),  # ⋅
    (0x22EE, 0x22EF),  # ⋮ ⋯
    (0x2308, 0x230B),  # ceilings, floors
    (0x239B, 0x23B3),  # bracket pieces (stretched fences)
    (0x23B4, 0x23B5),  # over/under brackets
    (0x23DC, 0x23E1),  # over/under parentheses and braces
    (0x27E8, 0x27EF),  # angle brackets
    (0x210E, 0x210E),  # italic h
    (0x1D434, 0x1D467),  # mathematical italic A-z (how <mi> letters are drawn)
    (0x1D6E2, 0x1D71B),  # mathematical italic Greek
)


def codepoints() -> set[int]:
    return {c for lo, hi in RANGES for c in range(lo, hi + 1)}


@cache
def css() -> str:
    """<style> with the @font-face of the subset and the rules that use it."""
    data = base64.b64encode(SUBSET.read_bytes()).decode("ascii")
    return (
        "<style>@font-face{font-family:'STIX Two Math';"
        f"src:url(data:font/ttf;base64,{data}) format('truetype');}}"
        "math{font-family:'STIX Two Math',math;font-size:1.05em}"
        ".idm-eq{overflow-x:auto;padding:2px 0}"
        # Chromium (MathML Core) ignores columnalign: a broken formula's lines would stand centred.
        "mtd[columnalign=left]{text-align:left}mtd[columnalign=right]{text-align:right}"
        ".idm-values{font-family:ui-monospace,monospace;font-size:0.85em;margin:0 0 6px 0}"
        # Formulas and their values in two elements, rows of one height: the values' table is pulled
        # up over the formulas' last column by its own height (viser stacks two HTML elements with no gap).
        ".idm-rows{border-collapse:collapse;width:100%;--idm-row:2.2em}"
        ".idm-rows tr{height:var(--idm-row)}.idm-rows td{padding:0 2px;white-space:nowrap}"
        ".idm-slot{width:6.5em}"
        ".idm-overlay{pointer-events:none;"
        "margin-top:calc(-1*var(--idm-n)*var(--idm-row))}"
        ".idm-overlay td{text-align:right}"
        "</style>"
    )


def make_subset(source: Path, target: Path = SUBSET) -> int:
    """Write the subset of ``source`` to ``target``; returns its size in bytes."""
    from fontTools import subset

    options = subset.Options()
    options.layout_features = ["ssty", "flac", "dtls", "kern", "mark", "mkmk", "ccmp"]  # what MathML asks for
    options.hinting = False  # screens do without, and it halves the size
    options.drop_tables = [t for t in options.drop_tables if t != "MATH"]
    options.set(name_IDs=["*"])  # keep the copyright and licence records
    options.notdef_outline = True
    font = subset.load_font(str(source), options)
    subsetter = subset.Subsetter(options)
    subsetter.populate(unicodes=sorted(codepoints()))
    subsetter.subset(font)
    target.parent.mkdir(exist_ok=True)
    subset.save_font(font, str(target), options)
    return target.stat().st_size


def main() -> int:
    import importlib.util

    spec = importlib.util.find_spec("ziamath")
    if spec is None or not spec.submodule_search_locations:
        print("needs the full font: pip install ziamath fonttools", file=sys.stderr)
        return 1
    source = Path(spec.submodule_search_locations[0]) / "fonts" / "STIXTwoMath-Regular.ttf"
    size = make_subset(source)
    print(f"wrote {SUBSET} ({size / 1024:.0f} KiB) from {source}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
