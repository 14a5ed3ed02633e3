"""The lecture presets, as content: ``content/presets.toml`` read, checked and rendered like a lesson.

A preset is what a teacher clicks in a lecture to make one point: a title, the point in words with its
equation (a placeholder into ``dynamics``, rendered by ``lessons.render`` like a lesson's), and the scene
it sets (the lessons' ``Scene``: one type, the sliders' units).

The file is English; ``presets("fr")`` reads its titles and points in the ``presets`` catalogue of
that language before rendering, so that the equations (the same ``{{eq: …}}`` lines) and the scenes are
the same in every language.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from functools import cache
from importlib import resources

from .content import Block, ContentError, LessonSource, Scene, scene_from_table
from .i18n import CLOSE, DEFAULT, ENGLISH, OPEN, PSEUDO, Translator, translator
from .render import render

FILE = "presets.toml"


@dataclass(frozen=True)
class Preset:
    """One lecture preset: its title, the point as rendered blocks, the scene it sets."""

    id: str
    title: str
    blocks: tuple[Block, ...]
    scene: Scene


def _point(point: str, tr: Translator) -> str:
    """A preset's point in ``tr``'s language; in the pseudo-language each line of prose is marked alone,
    as a lesson's (``lessons.editions``), so that the equations between them stay lines of their own."""
    if tr.language != PSEUDO:
        return tr._(point)
    return "\n".join(
        line if not line.strip() or line.lstrip().startswith("{{") else f"{OPEN}{line}{CLOSE}"
        for line in point.splitlines()
    )


def parse_presets(text: str, filename: str = FILE, tr: Translator = ENGLISH) -> tuple[Preset, ...]:
    """The presets of a presets file (ContentError naming the preset and the field when one is wrong),
    their titles and points in ``tr``'s language."""
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ContentError(f"{filename}: not valid TOML: {err}") from None
    entries = table.get("preset")
    if not isinstance(entries, list) or not entries:
        raise ContentError(f"{filename}: no [[preset]] entries")
    out = []
    for i, entry in enumerate(entries, start=1):
        where = f"{filename} [[preset]] {i}"
        unknown = set(entry) - {"id", "title", "point", "scene"}
        if unknown:
            raise ContentError(f"{where}: unknown keys {sorted(unknown)}")
        for key in ("id", "title", "point"):
            if not isinstance(entry.get(key), str) or not entry[key].strip():
                raise ContentError(f"{where}: '{key}' must be a non-empty string")
        scene = scene_from_table(entry.get("scene", {}), f"{where} scene")
        title, point = tr._(entry["title"]).strip(), _point(entry["point"], tr)
        source = LessonSource(entry["id"], i, title, "", point, scene, (), where)
        out.append(Preset(entry["id"], title, render(source), scene))
    ids = [p.id for p in out]
    if len(set(ids)) != len(ids):
        raise ContentError(f"{filename}: preset ids used twice")
    return tuple(out)


@cache
def presets(language: str = DEFAULT) -> tuple[Preset, ...]:
    """The lecture presets, in the file's order, their equations rendered, in ``language`` (one of
    ``lessons.i18n.LANGUAGES``, or its pseudo-language)."""
    text = (resources.files("lessons") / "content" / FILE).read_text(encoding="utf-8")
    return parse_presets(text, tr=translator(language))
