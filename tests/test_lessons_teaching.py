"""The sections for the teacher: they load, their placeholders are the bank's questions and the
inventory's count (not typed ids or numbers), the peer-instruction section says what each cell of the
switch matrix means and that v0 is not validated, and a broken section is reported with its file."""

from __future__ import annotations

import pytest

from lessons import concepts, inventory, teaching
from lessons.content import ContentError


def test_the_peer_instruction_section_fills_its_placeholders_from_the_bank_and_the_inventory():
    text = teaching.section("peer-instruction").markdown
    assert "{{" not in text
    assert concepts.question("dominant-part-gamma2").pose(concepts.HallState()).prompt in text
    assert f"({len(inventory.items())} multiple-choice items" in text
    for cell in ("right → right", "wrong → right", "right → wrong", "wrong → wrong"):
        assert f"**{cell}**" in text
    for key in ("pre_mean", "post_mean", "gain", "pre_difficulty", "post_difficulty", "discrimination"):
        assert f"**{key}**" in text
    assert "v0: not yet validated" in text
    assert teaching.problems() == []


@pytest.mark.parametrize(
    "text, words",
    [
        ("no front matter", "front matter"),
        ("+++\nid = 'x'\n+++\nbody", "exactly id and title"),
        ("+++\nid = 'x'\ntitle = 'X'\n+++\nsee {{question: nowhere}}", "names no question"),
        ("+++\nid = 'x'\ntitle = 'X'\n+++\nsee {{inventory: mean}}", "unknown placeholder"),
        ("+++\nid = 'x'\ntitle = 'X'\n+++\nsee {{question: oops", "not closed"),
    ],
)
def test_a_broken_section_is_reported_with_its_file(text, words):
    with pytest.raises(ContentError, match=words):
        teaching.parse_section(text, "broken.md")
