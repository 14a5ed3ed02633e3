"""The Manipulator Dynamics Concept Inventory, v0: multiple-choice items on the whole course, taken as a
pre-test and a post-test, and the class's scores (Hake's gain, each item's difficulty and discrimination).

The items are data (``lessons/content/inventory.toml``), checked when they are loaded: every choice is
plain text, exactly one choice is right, and every other one names the misconception it stands for (a
typical mistake of ``lessons/content/mistakes.toml`` or an entry of ``lessons.concepts.MISCONCEPTIONS``),
so that the counts of wrong answers say which misconceptions a class holds. v0 is not yet validated: no
class has taken it, so its items' difficulty and discrimination are still to be measured.

>>> from lessons import inventory
>>> item = inventory.items()[0]
>>> item.choices[item.answer].misconception is None
True
>>> all(c.misconception for i, c in enumerate(item.choices) if i != item.answer)
True
"""

from __future__ import annotations

from .items import VERSION, InventoryError, Item, by_id, in_language, items, letter
from .scoring import PHASES, Row, RowError, by_topic, read_csv, read_csv_text, score, write_csv

__all__ = [
    "PHASES",
    "VERSION",
    "InventoryError",
    "Item",
    "Row",
    "RowError",
    "by_id",
    "by_topic",
    "in_language",
    "items",
    "letter",
    "read_csv",
    "read_csv_text",
    "score",
    "write_csv",
]
