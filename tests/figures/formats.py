"""How the documentation writes a number: the shown precision is the one a figure is checked at."""

from __future__ import annotations

import re
import textwrap

WIDTH = 105  # the Markdown files' line length


def sci(x: float, digits: int = 2) -> str:
    """Scientific notation with ``digits`` significant digits and a bare exponent: 3.4e-3, 1.2e-5.

    >>> sci(0.0033871), sci(1.14e-5), sci(-2.5e4, 3)
    ('3.4e-3', '1.1e-5', '-2.50e4')
    """
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def signed(x: float, decimals: int) -> str:
    """A figure with a typographic minus, as the tables print errors: −7.47, 0.05; a value that rounds
    to zero at the shown precision has no sign.

    >>> signed(-7.4712, 2), signed(0.0512, 2), signed(-0.001, 2)
    ('−7.47', '0.05', '0.00')
    """
    text = f"{x:.{decimals}f}"
    if float(text) == 0:
        return text.lstrip("-")
    return text.replace("-", "−")


def wrap(paragraph: str, indent: str = "") -> str:
    """A paragraph filled to the Markdown files' width (a bullet's lines after the first indented); a
    no-break space (\\u00a0) keeps two words on one line."""
    return textwrap.fill(
        re.sub(r"[ \n]+", " ", paragraph.strip()), WIDTH, subsequent_indent=indent, break_long_words=False,
        break_on_hyphens=False,
    )  # fmt: skip


def listed(names: list[str] | tuple[str, ...]) -> str:
    """o1, zz2 and o2."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"


def p_value(p: float) -> str:
    """A p-value as the README writes it: 0 when it underflows, else two significant digits.

    >>> p_value(0.0), p_value(9.42e-4), p_value(0.13)
    ('0', '9.4e-4', '0.13')
    """
    if p == 0:
        return "0"
    return sci(p, 2) if p < 0.01 else f"{p:.2g}"
