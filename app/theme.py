"""Colours and number formats: one look for the scene, the bars and the equations."""

from __future__ import annotations

from dynamics import PARTS

# One colour per torque part, in the order of PARTS (matplotlib's tab10, readable by most colour-blind
# viewers), and the label of each part on the page.
PART_COLORS: dict[str, str] = dict(zip(PARTS, ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"), strict=True))
TOTAL_COLOR = "#222222"
JOINT_COLORS = ("#1f77b4", "#ff7f0e")  # joint 1, joint 2 in charts of angles
TRUE_COLOR, ESTIMATE_COLOR = "#222222", "#d62728"  # a true signal and its estimate
MEASURED_COLOR, PREDICTED_COLOR = "#adb5bd", "#1f77b4"  # measured data and a model's prediction
WARNING_COLOR = "#c92a2a"  # what the student should not trust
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
