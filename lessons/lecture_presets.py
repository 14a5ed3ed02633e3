"""The lecture presets, as content: ``content/presets.toml`` read, checked and rendered like a lesson.

A preset is what a teacher clicks in a lecture to make one point: a title, the point in words with its
equation (a placeholder into ``dynamics``, rendered by ``lessons.render`` like a lesson's), and the scene
it sets (the lessons' ``Scene``: one type, the sliders' units).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from functools import cache
from importlib import resources

from .content import Block, ContentError, LessonSource, Scene, scene_from_table
from .render import render

FILE = "presets.toml"


@dataclass(frozen=True)
class Preset:
    """One lecture preset: its title, the point as rendered blocks, the scene it sets."""

    id: str
    title: str
    blocks: tuple[Block, ...]
    scene: Scene


def parse_presets(text: str, filename: str = FILE) -> tuple[Preset, ...]:
    """The presets of a presets file (ContentError naming the preset and the field when one is wrong)."""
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
        source = LessonSource(entry["id"], i, entry["title"], "", entry["point"], scene, (), where)
        out.append(Preset(entry["id"], entry["title"].strip(), render(source), scene))
    ids = [p.id for p in out]
    if len(set(ids)) != len(ids):
        raise ContentError(f"{filename}: preset ids used twice")
    return tuple(out)


@cache
def presets() -> tuple[Preset, ...]:
    """The lecture presets, in the file's order, their equations rendered."""
    text = (resources.files("lessons") / "content" / FILE).read_text(encoding="utf-8")
    return parse_presets(text)
