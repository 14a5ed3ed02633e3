"""A class's answers to the inventory, as the CSV ``student,phase,item,choice``, and their scores.

The CSV has that header, then one row per answer: ``student`` an anonymous id, ``phase`` ``pre`` or
``post``, ``item`` an item's id, ``choice`` the letter picked (A, B, C...; a lower-case letter is read as
upper case). A student answers an item at most once per phase: a second answer is an error naming both
lines (a tool that silently kept the first or the last would hide a mistake in the export). An item a
student did not answer counts as wrong.

Scores are over the students who took both tests (at least one answer in each phase):

- ``pre_mean``, ``post_mean``: the mean percentage right (over all the items of the inventory);
- ``gain``: Hake's class gain (post_mean − pre_mean) / (100 − pre_mean); null when pre_mean is 100 or
  no student took both;
- per item, ``pre_difficulty`` and ``post_difficulty``: the share right (0 to 1; null with no student),
  and ``discrimination``: Pearson's correlation of the item's 0/1 post-test score with the total
  post-test score (the uncorrected point-biserial, the item included in the total); null when it is
  undefined, i.e. fewer than two students or either column constant (everyone right, or all totals equal);
- ``misconceptions``: for each misconception a wrong choice names, how many answers chose it, pre and post.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from .items import Item, items, letter

HEADER = ("student", "phase", "item", "choice")
PHASES = ("pre", "post")
_MAX_STUDENT = 64


class RowError(ValueError):
    """A line of the CSV is wrong: ``line`` is its 1-based number in the file (the header is line 1)."""

    def __init__(self, line: int, message: str) -> None:
        super().__init__(f"line {line}: {message}")
        self.line = line


@dataclass(frozen=True)
class Row:
    """One answer: ``choice`` the 0-based index of the letter picked."""

    student: str
    phase: Literal["pre", "post"]
    item: str
    choice: int
    line: int = 0  # where it was read, for the messages (0: not read from a file)


def _row(fields: list[str], line: int, by_id: dict[str, Item]) -> Row:
    if len(fields) != len(HEADER):
        raise RowError(line, f"expected {len(HEADER)} fields ({','.join(HEADER)}), found {len(fields)}")
    student, phase, item_id, choice = (f.strip() for f in fields)
    if not student:
        raise RowError(line, "the student's id is empty")
    if len(student) > _MAX_STUDENT:
        raise RowError(line, f"the student's id is longer than {_MAX_STUDENT} characters")
    if phase not in PHASES:
        raise RowError(line, f"the phase is {phase!r}: it must be 'pre' or 'post'")
    item = by_id.get(item_id)
    if item is None:
        raise RowError(line, f"there is no item {item_id!r} in the inventory")
    letters = [letter(k) for k in range(len(item.choices))]
    if choice.upper() not in letters:
        raise RowError(
            line, f"the choice is {choice!r}: item {item_id!r} has the choices {', '.join(letters)}"
        )
    return Row(student, "pre" if phase == "pre" else "post", item_id, letters.index(choice.upper()), line)


def read_csv_text(text: str) -> list[Row]:
    """The answers of a CSV's text (RowError names the first wrong line)."""
    by_id = {item.id: item for item in items()}
    reader = csv.reader(io.StringIO(text.removeprefix("\ufeff")))
    rows: list[Row] = []
    seen: dict[tuple[str, str, str], int] = {}
    header = None
    try:
        for fields in reader:
            line = reader.line_num
            if not any(f.strip() for f in fields):
                continue  # a blank line
            if header is None:
                header = tuple(f.strip().lower() for f in fields)
                if header != HEADER:
                    raise RowError(line, f"the header must be {','.join(HEADER)}, not {','.join(fields)}")
                continue
            row = _row(fields, line, by_id)
            key = (row.student, row.phase, row.item)
            if key in seen:
                raise RowError(
                    line,
                    f"student {row.student!r} answers item {row.item!r} a second time in the "
                    f"{row.phase}-test (first on line {seen[key]}): keep one answer per item and phase",
                )
            seen[key] = line
            rows.append(row)
    except csv.Error as err:
        raise RowError(reader.line_num, f"not a readable CSV line ({err})") from err
    if header is None:
        raise RowError(1, f"the file is empty: its first line must be the header {','.join(HEADER)}")
    return rows


def read_csv(path: str | Path) -> list[Row]:
    """The answers of a CSV file (RowError names the first wrong line; OSError if it cannot be read;
    a file that is not UTF-8 is a RowError of line 1)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise RowError(1, f"the file is not UTF-8 text ({err.reason})") from err
    return read_csv_text(text)


def write_csv(rows: Iterable[Row]) -> str:
    """The CSV text of those answers, in the format ``read_csv`` reads."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(HEADER)
    for r in rows:
        writer.writerow((r.student, r.phase, r.item, letter(r.choice)))
    return out.getvalue()


def _pearson(x: np.ndarray, y: np.ndarray) -> float | None:
    if len(x) < 2 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None
    dx, dy = x - x.mean(), y - y.mean()
    return float(dx @ dy / math.sqrt(float(dx @ dx) * float(dy @ dy)))


def _share(column: np.ndarray) -> float | None:
    return float(column.mean()) if len(column) else None


def _checked(rows: Iterable[Row], inventory: tuple[Item, ...]) -> list[Row]:
    """The rows, refused (RowError) when one names no item, a choice the item lacks, a phase that is not
    pre or post, or answers an item twice in one phase: ``score`` trusts no caller."""
    by_id = {item.id: item for item in inventory}
    seen: set[tuple[str, str, str]] = set()
    out = list(rows)
    for r in out:
        item = by_id.get(r.item)
        if item is None:
            raise RowError(r.line, f"there is no item {r.item!r} in the inventory")
        if not 0 <= r.choice < len(item.choices):
            raise RowError(r.line, f"item {r.item!r} has no choice {r.choice}")
        if r.phase not in PHASES:
            raise RowError(r.line, f"the phase is {r.phase!r}: it must be 'pre' or 'post'")
        if (r.student, r.phase, r.item) in seen:
            raise RowError(
                r.line, f"student {r.student!r} answers item {r.item!r} twice in the {r.phase}-test"
            )
        seen.add((r.student, r.phase, r.item))
    return out


def score(rows: Iterable[Row], inventory: tuple[Item, ...] | None = None) -> dict[str, Any]:
    """The class's scores, as ``python -m lessons.inventory score FILE.csv --json`` prints them (see the
    module's doc for each key; ``inventory`` defaults to the items of ``items()``)."""
    inventory = items() if inventory is None else inventory
    rows = _checked(rows, inventory)
    took = {phase: {r.student for r in rows if r.phase == phase} for phase in PHASES}
    students = sorted(took["pre"] & took["post"])
    row_of = {s: k for k, s in enumerate(students)}
    column = {item.id: j for j, item in enumerate(inventory)}
    right = {phase: np.zeros((len(students), len(inventory))) for phase in PHASES}
    counts: dict[str, dict[str, int]] = {}
    for r in rows:
        if r.student not in row_of:
            continue
        item = inventory[column[r.item]]
        right[r.phase][row_of[r.student], column[r.item]] = r.choice == item.answer
        mis = item.choices[r.choice].misconception
        if mis is not None:
            counts.setdefault(mis, {"pre": 0, "post": 0})[r.phase] += 1
    n_items = len(inventory)
    percent = {phase: right[phase].sum(axis=1) / n_items * 100 for phase in PHASES}
    pre_mean = float(percent["pre"].mean()) if students else None
    post_mean = float(percent["post"].mean()) if students else None
    gain = None
    if pre_mean is not None and post_mean is not None and pre_mean < 100:
        gain = (post_mean - pre_mean) / (100 - pre_mean)
    total_post = right["post"].sum(axis=1)
    per_item = {
        item.id: {
            "pre_difficulty": _share(right["pre"][:, j]),
            "post_difficulty": _share(right["post"][:, j]),
            "discrimination": _pearson(right["post"][:, j], total_post),
        }
        for j, item in enumerate(inventory)
    }
    return {
        "pre_mean": pre_mean,
        "post_mean": post_mean,
        "gain": gain,
        "items": per_item,
        "misconceptions": dict(sorted(counts.items())),
    }
