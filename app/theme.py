"""Colours and number formats: one look for the scene, the bars and the equations."""

from __future__ import annotations

from dynamics import PARTS

# One colour per torque part, in the order of PARTS, and the label of each part on the page. matplotlib's
# tab10 hues, its orange and green darkened: they are the colour of text on white (the breakdown's labels,
# the equations' values), which needs 4.5:1 (WCAG 1.4.3; tab10's were 2.5:1 and 3.4:1). The labels say
# which part is which: the colour is never the only sign (1.4.1). tests/test_app_theme.py checks them.
PART_COLORS: dict[str, str] = dict(zip(PARTS, ("#1f77b4", "#b35900", "#237a23", "#d62728"), strict=True))
TOTAL_COLOR = "#222222"
JOINT_COLORS = ("#1f77b4", "#b35900")  # joint 1, joint 2 in charts of angles
TRUE_COLOR, ESTIMATE_COLOR = "#222222", "#d62728"  # a true signal and its estimate
MEASURED_COLOR, PREDICTED_COLOR = "#adb5bd", "#1f77b4"  # measured data and a model's prediction
WARNING_COLOR = "#c92a2a"  # what the student should not trust
# The page's primary colour (viser's configure_theme(brand_color=...) makes Mantine's ten shades from it,
# this at shade 8): the filled buttons, sliders and checkboxes are shade 6, white text on it 4.7:1 (viser's
# default blue, #228be6: 3.6:1, below the 4.5:1 of WCAG 1.4.3).
BRAND_COLOR = (20, 80, 140)
PART_LABELS: dict[str, str] = dict(
    zip(PARTS, ("inertial H q̈", "Coriolis, centrif.", "gravity ∂U/∂q", "friction"), strict=True)
)


def rgb(hex_color: str) -> tuple[int, int, int]:
    """'#1f77b4' -> (31, 119, 180), for viser's scene colours."""
    h = hex_color.lstrip("#")
    return (int(h[0:2], 16), int(h[2:4], 16), int(h[4:6], 16))


def torque(value: float) -> str:
    """A torque as shown everywhere on the page (the browser test reads this format); no "-0.0000"."""
    return f"{0.0 if abs(value) < 5e-5 else value:+.4f}"


# Presentation mode: everything in rem (Mantine's sizes) grows with the root font size.
# The torque bars are drawn in px (they do not grow): narrowed so that the breakdown's larger labels and
# numbers still fit the side panel (it scrolled sideways, 570 px in 540). The tabs keep their usual size
# (zoom 1/1.3): larger, the left panel's six wrapped into three rows and pushed its content down.
PRESENTATION_SCALE = 1.3
PRESENTATION_CSS = (
    f"<style>html{{font-size:{100 * PRESENTATION_SCALE:.0f}%!important}}math{{font-size:1.15em}}"
    f".idm-bar{{zoom:0.75}}[role=tab]{{zoom:{1 / PRESENTATION_SCALE:.4f}}}</style>"
)
