"""Sections for the teacher (``content/teaching/*.md``): how to run the lecture's concept questions and
read the concept inventory. Markdown with a TOML front matter (``id``, ``title``), like a lesson's but
with no scene and no exercises; ``{{question: ID}}`` names a question of the bank (shown as its prompt,
checked to exist) and ``{{inventory: count}}`` the number of the inventory's items, so that no id or count
in the text goes stale. ``python -m lessons`` checks them with the lessons.

>>> section("peer-instruction").title.startswith("For the teacher")
True
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from importlib import resources

from .content import ContentError, front_matter

_PLACEHOLDER = re.compile(r"\{\{\s*([a-z]+)\s*:\s*([^}]*?)\s*\}\}")


@dataclass(frozen=True)
class TeacherSection:
    """One section for the teacher: ``markdown`` is its text with the placeholders filled in."""

    id: str
    title: str
    markdown: str
    file: str


def _fill(match: re.Match[str], where: str) -> str:
    from . import concepts, inventory  # here: the lessons load without the bank's modules

    kind, value = match.group(1), match.group(2)
    if kind == "question":
        try:
            q = concepts.question(value)
        except KeyError:
            raise ContentError(f"{where}: {{{{question: {value}}}}} names no question of the bank") from None
        return f"“{q.pose(concepts.HallState()).prompt}”"
    if kind == "inventory" and value == "count":
        return str(len(inventory.items()))
    raise ContentError(f"{where}: unknown placeholder {match.group(0)!r} (question: ID, inventory: count)")


def parse_section(text: str, filename: str) -> TeacherSection:
    meta, body = front_matter(text, filename)
    if set(meta) != {"id", "title"} or not all(isinstance(meta[k], str) for k in meta):
        raise ContentError(f"{filename}: the front matter holds exactly id and title, as text")
    body = _PLACEHOLDER.sub(lambda m: _fill(m, filename), body.strip("\n"))
    if "{{" in body:
        raise ContentError(f"{filename}: a placeholder is not closed or not written {{{{kind: value}}}}")
    return TeacherSection(meta["id"], meta["title"], f"## {meta['title']}\n\n{body}", filename)


@cache
def sections() -> tuple[TeacherSection, ...]:
    """Every section for the teacher, in the order of their file names."""
    folder = resources.files("lessons") / "content" / "teaching"
    files = sorted((e for e in folder.iterdir() if e.name.endswith(".md")), key=lambda e: e.name)
    return tuple(parse_section(f.read_text(encoding="utf-8"), f.name) for f in files)


def section(section_id: str) -> TeacherSection:
    """The section of that id (KeyError names it)."""
    for s in sections():
        if s.id == section_id:
            return s
    raise KeyError(f"no section for the teacher {section_id!r}")


def problems() -> list[str]:
    """What is wrong with the sections for the teacher (empty when all is well)."""
    try:
        sections()
    except ContentError as err:
        return [str(err)]
    return []
