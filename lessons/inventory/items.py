"""The inventory's items, read from ``lessons/content/inventory.toml`` and checked at load.

The file is English; a page shows an item in its language with :func:`in_language` (its topic, prompt
and choices looked up in the ``inventory`` catalogue), the same item otherwise: its id, the order of its
choices and its right answer, so that scores do not depend on the language a student took it in."""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, replace
from functools import cache
from importlib import resources
from typing import Any

from ..concepts import MISCONCEPTIONS, Choice
from ..content import mistake_hints
from ..i18n import N_, Translator

VERSION = N_("v0, not yet validated")

_ID = re.compile(r"^[a-z0-9][a-z0-9-]*$")
_LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
# What would be markup if a page did not escape it (HTML tags and entities, Markdown's code, emphasis and
# links, LaTeX): the app shows every text escaped, and the data holds none, so that no view need render it.
_MARKUP = re.compile(r"<[A-Za-z/!]|&[a-z#]|`|\*|_|\]\(|\$|\\")


class InventoryError(ValueError):
    """The inventory's data file is wrong: the message names the item and what to fix."""


@dataclass(frozen=True)
class Item:
    """One multiple-choice item; ``choices[answer]`` is right, every other choice names its misconception."""

    id: str
    topic: str
    prompt: str
    choices: tuple[Choice, ...]
    answer: int


def letter(index: int) -> str:
    """The letter a student picks for the choice of that 0-based index (A, B, C...)."""
    return _LETTERS[index]


def known_misconceptions() -> frozenset[str]:
    """What a distractor may name: a typical mistake of the checker, or a concept misconception."""
    return frozenset(mistake_hints()) | frozenset(MISCONCEPTIONS)


def _text(table: dict[str, Any], key: str, where: str) -> str:
    value = table.get(key)
    if not isinstance(value, str) or not value.strip():
        raise InventoryError(f"{where}: '{key}' must be a non-empty text")
    if _MARKUP.search(value):
        raise InventoryError(f"{where}: '{key}' must be plain text (no HTML tag, no ` * _ $ or backslash)")
    return " ".join(value.split())


def _item(table: dict[str, Any], n: int, known: frozenset[str]) -> Item:
    where = f"inventory.toml, item {n}"
    item_id = table.get("id")
    if not isinstance(item_id, str) or not _ID.match(item_id):
        raise InventoryError(f"{where}: 'id' must be lower-case letters, digits and '-'")
    where = f"inventory.toml, item {item_id!r}"
    rows = table.get("choice")
    if not isinstance(rows, list) or not 2 <= len(rows) <= len(_LETTERS):
        raise InventoryError(f"{where}: give between 2 and {len(_LETTERS)} [[item.choice]] tables")
    choices = []
    for k, row in enumerate(rows):
        here = f"{where}, choice {letter(k)}"
        if not isinstance(row, dict) or set(row) - {"text", "misconception"}:
            raise InventoryError(f"{here}: a choice holds 'text' and, when it is wrong, 'misconception'")
        mis = row.get("misconception")
        if mis is not None and mis not in known:
            raise InventoryError(
                f"{here}: unknown misconception {mis!r} (a mistake of mistakes.toml or of MISCONCEPTIONS)"
            )
        choices.append(Choice(_text(row, "text", here), mis))
    right = [k for k, c in enumerate(choices) if c.misconception is None]
    if len(right) != 1:
        raise InventoryError(f"{where}: exactly one choice is right (has no misconception), not {len(right)}")
    if len({c.text for c in choices}) != len(choices):
        raise InventoryError(f"{where}: two choices read the same")
    extra = set(table) - {"id", "topic", "prompt", "choice"}
    if extra:
        raise InventoryError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
    return Item(
        item_id, _text(table, "topic", where), _text(table, "prompt", where), tuple(choices), right[0]
    )


def parse(text: str) -> tuple[Item, ...]:
    """The items of an inventory file's text (InventoryError names the first problem)."""
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise InventoryError(f"inventory.toml is not valid TOML: {err}") from err
    rows = table.get("item")
    if not isinstance(rows, list) or not rows:
        raise InventoryError("inventory.toml: no [[item]] table")
    known = known_misconceptions()
    out = tuple(_item(row, n + 1, known) for n, row in enumerate(rows))
    seen: set[str] = set()
    for item in out:
        if item.id in seen:
            raise InventoryError(f"inventory.toml: two items have the id {item.id!r}")
        seen.add(item.id)
    return out


@cache
def items() -> tuple[Item, ...]:
    """Every item of the inventory, in the order the test gives them."""
    return parse((resources.files("lessons") / "content" / "inventory.toml").read_text(encoding="utf-8"))


def in_language(item: Item, tr: Translator) -> Item:
    """``item`` with its texts in ``tr``'s language: its id, choices' order, misconceptions and answer kept.

    >>> from lessons.i18n import ENGLISH
    >>> in_language(items()[0], ENGLISH) == items()[0]
    True
    """
    choices = tuple(replace(c, text=tr._(c.text)) for c in item.choices)
    return replace(item, topic=tr._(item.topic), prompt=tr._(item.prompt), choices=choices)


def by_id() -> dict[str, Item]:
    """The items by id."""
    return {item.id: item for item in items()}
