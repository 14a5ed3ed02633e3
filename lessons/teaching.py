"""Sections for the teacher (``content/teaching/*.md``): how to run the lecture's concept questions and
read the concept inventory. Markdown with a TOML front matter (``id``, ``title``), like a lesson's but
with no scene and no exercises; ``{{question: ID}}`` names a question of the bank (shown as its prompt,
checked to exist) and ``{{inventory: count}}`` the number of the inventory's items, so that no id or count
in the text goes stale. ``python -m lessons`` checks them with the lessons.

A section's French or German edition is ``content/<lang>/teaching/<same name>.md``, as a lesson's is
(``lessons.editions``): its front matter holds only the ``title`` (the id is the English file's), its
text the same placeholders in the same order (refused otherwise, naming the file); a section with no
edition is shown in English. A question's prompt is shown in the edition's language where the concept
bank's catalogue has it.

>>> section("peer-instruction").title.startswith("For the teacher")
True
>>> section("peer-instruction", "fr").title.startswith("Pour l'enseignant")
True
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass
from functools import cache
from importlib import resources

from .content import ContentError, front_matter
from .i18n import DEFAULT, LANGUAGES, translator

log = logging.getLogger(__name__)
_PLACEHOLDER = re.compile(r"\{\{\s*([a-z]+)\s*:\s*([^}]*?)\s*\}\}")
QUOTES = {"en": ("“", "”"), "fr": ("« ", " »"), "de": ("„", "“")}  # how each language quotes a prompt


@dataclass(frozen=True)
class TeacherSection:
    """One section for the teacher: ``markdown`` is its text with the placeholders filled in."""

    id: str
    title: str
    markdown: str
    file: str


def placeholders(text: str) -> list[str]:
    """The ``{{kind: value}}`` placeholders of a section's text, in order (whitespace normalised)."""
    return [f"{{{{{m.group(1)}: {m.group(2)}}}}}" for m in _PLACEHOLDER.finditer(text)]


def _fill(match: re.Match[str], where: str, language: str) -> str:
    from . import concepts, inventory  # here: the lessons load without the bank's modules

    kind, value = match.group(1), match.group(2)
    if kind == "question":
        try:
            q = concepts.question(value)
        except KeyError:
            raise ContentError(f"{where}: {{{{question: {value}}}}} names no question of the bank") from None
        opening, closing = QUOTES.get(language, QUOTES[DEFAULT])
        prompt = q.pose(concepts.HallState()).prompt
        return opening + (prompt if language == DEFAULT else translator(language).text(prompt)) + closing
    if kind == "inventory" and value == "count":
        return str(len(inventory.items()))
    raise ContentError(f"{where}: unknown placeholder {match.group(0)!r} (question: ID, inventory: count)")


def _section(section_id: str, title: str, body: str, filename: str, language: str) -> TeacherSection:
    body = _PLACEHOLDER.sub(lambda m: _fill(m, filename, language), body.strip("\n"))
    if "{{" in body:
        raise ContentError(f"{filename}: a placeholder is not closed or not written {{{{kind: value}}}}")
    return TeacherSection(section_id, title, f"## {title}\n\n{body}", filename)


def parse_section(text: str, filename: str) -> TeacherSection:
    meta, body = front_matter(text, filename)
    if set(meta) != {"id", "title"} or not all(isinstance(meta[k], str) for k in meta):
        raise ContentError(f"{filename}: the front matter holds exactly id and title, as text")
    return _section(meta["id"], meta["title"], body, filename, DEFAULT)


def parse_edition(english: str, text: str, filename: str, language: str) -> TeacherSection:
    """The section ``english`` (the English file's text) in its ``language`` edition ``text``."""
    english_meta, english_body = front_matter(english, filename)
    meta, body = front_matter(text, filename)
    if set(meta) != {"title"} or not isinstance(meta["title"], str) or not meta["title"].strip():
        raise ContentError(
            f"{filename}: an edition's front matter holds only its title, as text (the id is English)"
        )
    ours, theirs = placeholders(english_body), placeholders(body)
    if ours != theirs:
        raise ContentError(
            f"{filename}: its placeholders {theirs} differ from the English file's {ours}: keep them"
        )
    return _section(str(english_meta.get("id")), meta["title"], body, filename, language)


def _files() -> list[tuple[str, str]]:
    """(name, text) of each English section file, in the order of their names."""
    folder = resources.files("lessons") / "content" / "teaching"
    files = sorted((e for e in folder.iterdir() if e.name.endswith(".md")), key=lambda e: e.name)
    return [(f.name, f.read_text(encoding="utf-8")) for f in files]


def edition_text(language: str, name: str) -> str | None:
    """The text of the ``language`` edition of the section file ``name``, or None when there is none."""
    entry = resources.files("lessons") / "content" / language / "teaching" / name
    return entry.read_text(encoding="utf-8") if entry.is_file() else None


@cache
def sections(language: str = DEFAULT) -> tuple[TeacherSection, ...]:
    """Every section for the teacher in ``language``, in the order of their file names (a section with
    no edition in that language, or a language the course has no editions in, stays English)."""
    out = []
    for name, english in _files():
        text = edition_text(language, name) if language != DEFAULT and language in LANGUAGES else None
        if text is None:
            if language != DEFAULT:
                log.warning("no %s edition of teaching/%s: shown in English", language, name)
            out.append(parse_section(english, name))
        else:
            out.append(parse_edition(english, text, f"{language}/teaching/{name}", language))
    return tuple(out)


def section(section_id: str, language: str = DEFAULT) -> TeacherSection:
    """The section of that id, in ``language`` (KeyError names it)."""
    for s in sections(language):
        if s.id == section_id:
            return s
    raise KeyError(f"no section for the teacher {section_id!r}")


def problems() -> list[str]:
    """What is wrong with the sections for the teacher, in every language (empty when all is well)."""
    found = []
    for language in LANGUAGES:
        try:
            sections(language)
        except ContentError as err:
            found.append(str(err))
    return found
