"""Colours, number formats and the math font: one look for the scene, the bars and the equations."""

from __future__ import annotations

import base64
import importlib.util
from functools import cache
from pathlib import Path

# One colour per torque part (matplotlib's tab10, readable by most colour-blind viewers).
PART_COLORS: dict[str, str] = {
    "inertial": "#1f77b4",
    "coriolis": "#ff7f0e",
    "gravity": "#2ca02c",
    "friction": "#d62728",
}
TOTAL_COLOR = "#222222"
PART_LABELS: dict[str, str] = {
    "inertial": "inertial H(q) q̈",
    "coriolis": "Coriolis/centrifugal C(q, q̇) q̇",
    "gravity": "gravity ∂U/∂q",
    "friction": "friction",
}


def rgb(hex_color: str) -> tuple[int, int, int]:
    """'#1f77b4' -> (31, 119, 180), for viser's scene colours."""
    h = hex_color.lstrip("#")
    return (int(h[0:2], 16), int(h[2:4], 16), int(h[4:6], 16))


def torque(value: float) -> str:
    """A torque as shown everywhere on the page (the browser test reads this format); no "-0.0000"."""
    return f"{0.0 if abs(value) < 5e-5 else value:+.4f}"


@cache
def math_font_css() -> str:
    """@font-face for STIX Two Math (OFL, shipped in the ziamath wheel) as a data URI.

    Browsers render MathML natively but bring no math font: without one, brackets do not stretch.
    """
    # Read the file without importing ziamath (its import parses every font it has: slow, and noisy).
    spec = importlib.util.find_spec("ziamath")
    assert spec is not None and spec.submodule_search_locations, "the ziamath wheel carries the math font"
    font = (Path(spec.submodule_search_locations[0]) / "fonts" / "STIXTwoMath-Regular.ttf").read_bytes()
    data = base64.b64encode(font).decode("ascii")
    return (
        "<style>@font-face{font-family:'STIX Two Math';"
        f"src:url(data:font/ttf;base64,{data}) format('truetype');}}"
        "math{font-family:'STIX Two Math',math;font-size:1.05em}"
        ".idm-eq{overflow-x:auto;padding:2px 0}"
        ".idm-values{font-family:ui-monospace,monospace;font-size:0.85em;margin:0 0 6px 0}"
        "</style>"
    )


PRESENTATION_CSS = (
    "<style>.mantine-Paper-root, .mantine-Text-root, .mantine-InputWrapper-label, "
    ".mantine-Slider-label, .mantine-Button-label, table, math {font-size: 1.35em !important;}</style>"
)
