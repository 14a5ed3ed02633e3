"""The lecture presets are content: each parses, renders its equation from dynamics, and makes the point
it says it makes (the part it watches is the largest part of Γ, by the numeric model)."""

from __future__ import annotations

import numpy as np
import pytest

import lessons
from dynamics import PARTS, breakdown
from lessons.content import ContentError
from lessons.lecture_presets import parse_presets


@pytest.mark.parametrize("preset", lessons.presets(), ids=lambda p: p.id)
def test_the_watched_part_is_the_largest_at_every_moving_joint(preset):
    s = preset.scene
    parts = breakdown(*s.state(), s.parameters(), gravity=s.gravity, friction=s.friction)
    total = sum(parts.values(), start=np.zeros(2))
    for j in (0, 1):
        if abs(total[j]) < 1e-9:
            continue
        largest = max(PARTS, key=lambda name: abs(parts[name][j]))
        assert largest == s.watch, (preset.id, j, {k: float(v[j]) for k, v in parts.items()})


def test_each_preset_shows_an_equation_from_the_derivation():
    for preset in lessons.presets():
        assert any(b.kind == "math" and b.latex for b in preset.blocks), preset.id
        assert any(b.kind == "text" and b.text for b in preset.blocks), preset.id


@pytest.mark.parametrize(
    "text, message",
    [
        ("", r"no \[\[preset\]\] entries"),
        ('[[preset]]\nid = "a"\ntitle = "A"\npoint = "x"\n[preset.scene]\nwatch = "magic"', "watch must be"),
        ('[[preset]]\nid = "a"\ntitle = "A"\npoint = "{{eq: derive:nowhere}}"', "nowhere"),
        ('[[preset]]\nid = "a"\ntitle = "A"\npoint = "x"\ncolour = 1', "unknown keys"),
    ],
)
def test_a_broken_presets_file_names_the_problem(text, message):
    with pytest.raises(ContentError, match=message):
        parse_presets(text)
