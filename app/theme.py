"""Colours and number formats: one look for the scene, the bars and the equations."""

from __future__ import annotations

# One colour per torque part (matplotlib's tab10, readable by most colour-blind viewers).
PART_COLORS: dict[str, str] = {
    "inertial": "#1f77b4",
    "coriolis": "#ff7f0e",
    "gravity": "#2ca02c",
    "friction": "#d62728",
}
TOTAL_COLOR = "#222222"
PART_LABELS: dict[str, str] = {
    "inertial": "inertial H q̈",
    "coriolis": "Coriolis, centrif.",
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


# Presentation mode: everything in rem (Mantine's sizes) grows with the root font size.
PRESENTATION_CSS = "<style>html{font-size:130%!important}math{font-size:1.15em}</style>"
