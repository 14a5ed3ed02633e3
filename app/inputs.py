"""Reading what a person types into a number box: strictly, with a message that says what to type.

Never ``eval``: a number is digits, one optional point, an optional exponent. A decimal comma is
accepted when it is the only separator ("0,26"). Bounds, when given, are part of the message.
"""

from __future__ import annotations

import math
import re

from dynamics.model.text import Text

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
MAX_CHARS = 40


def parse_number(
    label: str, text: str, unit: str, low: float | None = None, high: float | None = None
) -> float:
    """A finite float from ``text``, within [low, high] if given, or a ValueError a student can act on.

    >>> parse_number("m2", " 1.2e-3 ", "kg")
    0.0012
    >>> parse_number("m2", "0,5", "kg")
    0.5
    >>> parse_number("m2", "heavy", "kg")
    Traceback (most recent call last):
    ...
    ValueError: m2: 'heavy' is not a number; type e.g. 0.26 or 1.2e-6 (kg)
    """
    t = text.strip()
    if t.count(",") == 1 and "." not in t:
        t = t.replace(",", ".")
    if not t:
        raise ValueError(Text("{label}: empty; type a number in {unit}", label=label, unit=unit))
    if len(t) > MAX_CHARS or not _NUMBER.match(t):
        shown = t if len(t) <= MAX_CHARS else t[:MAX_CHARS] + "…"
        raise ValueError(
            Text(
                "{label}: '{shown}' is not a number; type e.g. 0.26 or 1.2e-6 ({unit})",
                label=label,
                shown=shown,
                unit=unit,
            )
        )
    value = float(t)
    if not math.isfinite(value):
        raise ValueError(Text("{label}: '{text}' is too large", label=label, text=t))
    if (low is not None and value < low) or (high is not None and value > high):
        raise ValueError(
            Text(
                "{label} must be between {low:g} and {high:g} {unit}, got {value:g}",
                label=label, low=low, high=high, unit=unit, value=value,
            )
        )  # fmt: skip
    return value
