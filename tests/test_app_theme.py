"""The page's colours that are text on white meet WCAG 1.4.3's 4.5:1 (issue 26): the torque parts' (the
breakdown's labels, the equations' values), the total's, the warnings'. The contrast ratio is WCAG's own
formula (relative luminance of sRGB), written out here; the browser test checks the rendered page."""

from __future__ import annotations

import pytest

from app import theme


def luminance(hex_color: str) -> float:
    channels = [c / 255 for c in theme.rgb(hex_color)]
    linear = [c / 12.92 if c <= 0.03928 else ((c + 0.055) / 1.055) ** 2.4 for c in channels]
    return 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2]


def contrast(a: str, b: str) -> float:
    high, low = sorted((luminance(a), luminance(b)), reverse=True)
    return (high + 0.05) / (low + 0.05)


def test_the_formula_gives_wcags_figures():
    assert contrast("#000000", "#ffffff") == pytest.approx(21.0)
    assert contrast("#777777", "#ffffff") == pytest.approx(4.48, abs=0.01)  # WCAG's best-known near miss


@pytest.mark.parametrize(
    "name, color",
    [*theme.PART_COLORS.items(), ("total", theme.TOTAL_COLOR), ("warning", theme.WARNING_COLOR)],
)
def test_text_colours_reach_4_5_to_1_on_white(name, color):
    assert contrast(color, "#ffffff") >= 4.5, f"{name} {color}: {contrast(color, '#ffffff'):.2f}:1"
