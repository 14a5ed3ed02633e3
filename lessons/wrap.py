"""Long displayed equations broken into lines between their terms, so that each fits the lesson's column.

A browser does not break a MathML formula: eq. (23) in one piece is twice as wide as the lessons' column
at 1400 x 900, and was cut off. So a formula wider than ``WIDTH`` is written as an array: one row per
entry of a column vector (Γ1 = ..., Γ2 = ...), each entry's sum broken between its top-level terms
(never inside a parenthesis or a brace), continued lines starting with their + or −.

Widths are counted in visible glyphs of the LaTeX (a command such as \\theta is one; accents, braces,
sub- and superscript marks none): close enough to decide where to break.
"""

from __future__ import annotations

import re

WIDTH = 30  # visible glyphs of a line: what the lessons' column holds at 1400 x 900, with a margin

_COMMAND = re.compile(r"\\([a-zA-Z]+)")
_WORDS = {"sin", "cos", "tan", "sgn", "operatorname"}  # drawn as three letters
_SILENT = {"left", "right", "mathit", "dot", "ddot", "quad", "qquad", "tfrac", "frac", "text"}


def visible_width(latex: str) -> int:
    """Roughly how many glyphs ``latex`` draws."""
    text = _COMMAND.sub(lambda m: "" if m[1] in _SILENT else "xxx" if m[1] in _WORDS else "x", latex)
    return len(re.sub(r"[{}^_\s&\\]", "", text))


def terms(latex: str) -> list[str]:
    """The top-level terms of a sum, each with its sign ('+ a', '- b'; the first one as written)."""
    out, depth, start, i = [], 0, 0, 0
    while i < len(latex):
        if latex.startswith(r"\left", i):
            depth, i = depth + 1, i + 5
            continue
        if latex.startswith(r"\right", i):
            depth, i = depth - 1, i + 6
            continue
        c = latex[i]
        depth += (c in "{(") - (c in "})")
        if depth == 0 and latex.startswith((" + ", " - "), i) and i > start:
            out.append(latex[start:i].strip())
            start = i + 1
        i += 1
    out.append(latex[start:].strip())
    return [t for t in out if t]


def lines(latex: str, width: int = WIDTH) -> list[str]:
    """The sum ``latex`` packed greedily into lines of at most ``width`` glyphs (a longer term alone)."""
    out: list[str] = []
    for term in terms(latex):
        if out and visible_width(out[-1]) + visible_width(term) <= width:
            out[-1] += " " + term
        else:
            out.append(term)
    return out


def wrapped(lhs: str, rows: list[str], width: int = WIDTH) -> str | None:
    """``lhs = rows`` (one entry, or a column vector's entries) as an aligned array when wider than
    ``width``; None when it fits as it is."""
    if len(rows) == 1 and visible_width(lhs) + visible_width(rows[0]) <= width:
        return None
    if len(rows) > 1 and visible_width(lhs) + max(map(visible_width, rows)) <= width:
        return None
    names = [lhs] if len(rows) == 1 else [_entry_name(lhs, i + 1) for i in range(len(rows))]
    body = []
    for name, row in zip(names, rows, strict=True):
        first, *rest = lines(row, width - visible_width(name))
        body.append(f"{name} & = {first}")
        body += [rf"& \quad {line}" for line in rest]
    return r"\begin{array}{rl} " + r" \\ ".join(body) + r" \end{array}"


def matrix_rows(lhs: str, entries: list[list[str]], width: int = WIDTH) -> str | None:
    """A matrix too wide for a line, entry by entry (lhs_ij = ...); None when its widest row fits."""
    widest = max(sum(visible_width(e) + 2 for e in row) for row in entries)
    if visible_width(lhs) + widest <= width:
        return None
    body = []
    for i, row in enumerate(entries, start=1):
        for j, entry in enumerate(row, start=1):
            name = _entry_name(lhs, f"{i}{j}")
            first, *rest = lines(entry, width - visible_width(name))
            body.append(f"{name} & = {first}")
            body += [rf"& \quad {line}" for line in rest]
    return r"\begin{array}{rl} " + r" \\ ".join(body) + r" \end{array}"


def table(header: str, rows: list[tuple[str, list[tuple[str, str]]]], width: int = WIDTH) -> str:
    """A table of a model's parameters and, under each, its entries (one per line, each named), long
    entries broken between their terms: narrow enough for the column whatever the model."""
    body = [header]
    for name, entries in rows:
        for k, (label, entry) in enumerate(entries):
            first, *rest = lines(entry, width - 8)
            body.append(f"{name if k == 0 else ''} & {label} & {first}")
            body += [rf"& & \quad {line}" for line in rest]
    return r"\begin{array}{lll} " + body[0] + r" \\ \hline " + r" \\ ".join(body[1:]) + r" \end{array}"


def _entry_name(lhs: str, i: int | str) -> str:
    """Entry i of a vector named ``lhs``: Γ → Γ_i, anything longer → (lhs)_i."""
    if re.fullmatch(r"\\?[A-Za-z]+", lhs.strip()):
        return f"{lhs.strip()}_{{{i}}}"
    return rf"\left({lhs}\right)_{{{i}}}"
