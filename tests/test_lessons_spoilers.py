"""No lesson gives an exercise's answer away: an equation equal to the answer comes only after the
exercise is asked (``lessons.spoilers``), and ``{{exercise: ID}}`` asks it where the teacher wrote it."""

from __future__ import annotations

import pytest

import lessons
from lessons.content import ContentError, lesson_sources, parse_lesson
from lessons.render import render, to_markdown
from lessons.spoilers import asked_at, spoilers

FRONT = """+++
id = "demo"
title = "Demo"

[[exercise]]
id = "zG2"
prompt = "Height of G2."
quantity = "z_G2"
answer = "{derive:zG2}"
accept = ["q", "l1", "c2"]
hint = "Up link 1, then along link 2."

[[exercise]]
id = "G1-horizontal"
prompt = "G1 in the horizontal plane."
quantity = "G1"
answer = "{derive:gravity[1]}"
set = { g = 0 }
accept = ["q", "g", "l1", "mx1", "mx2", "m2"]
hint = "No weight."

[[exercise]]
id = "w13"
prompt = "W13."
quantity = "W13"
answer = "{regressor:horizontal[1,mx2]}"
accept = ["q", "qd", "qdd", "l1"]
hint = "The column of mx2."
+++
"""


def _lesson(body: str):
    return parse_lesson(FRONT + body, "99-demo.md")


@pytest.mark.parametrize("src", lesson_sources(), ids=lambda s: s.file)
def test_no_lesson_shows_an_answer_before_its_exercise(src):
    found = spoilers(src)
    assert found == [], "\n".join(s.message(src.file) for s in found)


def test_an_equation_above_the_exercise_is_found_at_its_line():
    src = _lesson("Go up link 1.\n\n{{eq: derive:zG1}}\n\n{{eq: derive:zG2}}\n\nThe end.\n")
    [found] = spoilers(src)  # asked after the lesson: the equation of line 5 gave it away
    assert (found.exercise, found.line) == ("demo.zG2", 5)
    assert "put {{exercise: zG2}} above that line" in found.message(src.file)


def test_asking_the_exercise_first_clears_it_and_places_it_in_the_blocks():
    src = _lesson("Go up link 1.\n\n{{exercise: zG2}}\n\n{{eq: derive:zG2}}\n")
    assert spoilers(src) == [] and asked_at(src)["demo.zG2"] == 3
    blocks = render(src)
    kinds = [(b.kind, b.text) for b in blocks if b.kind in ("exercise", "math")]
    assert kinds[0] == ("exercise", "demo.zG2") and kinds[1][0] == "math"
    assert "> **Exercise.** Height of G2." in to_markdown("Demo", blocks)


def test_an_entry_of_a_matrix_a_settings_and_a_table_of_w_give_answers_away_too():
    # G = (G1, G2) shown whole; the exercise asks G1 with g = 0, so the shown G1 is compared with g = 0 too
    # (both vanish: a zero answer is a number, never compared). W's table holds W13.
    src = _lesson("{{eq: derive:gravity}}\n\n{{model: horizontal}}\n\n{{exercise: zG2}}\n")
    assert [(s.exercise, s.line) for s in spoilers(src)] == [("demo.w13", 3)]
    src = _lesson("{{eq: derive:coriolis}}\n\n{{eq: derive:U}}\n")  # no entry equals any answer
    assert spoilers(src) == []


@pytest.mark.parametrize(
    ("body", "says"),
    [
        ("{{exercise: nope}}\n", "no exercise 'nope' in this lesson"),
        ("{{exercise: zG2}}\n\n{{exercise: zG2}}\n", "asked twice"),
    ],
)
def test_a_misplaced_exercise_placeholder_is_a_content_error(body, says):
    with pytest.raises(ContentError, match=says):
        render(_lesson(body))


def test_the_page_asks_lesson_2s_exercise_before_the_equation_that_answers_it(view):
    """The lessons panel lays the handles out in the blocks' order: zG2's box comes before its equation."""
    from app.panels.course.lessons import block_html

    panel = view.lessons
    panel.show(1)
    lesson = panel.course[1]
    equation = next(b for b in lesson.blocks if b.kind == "math" and b.latex.startswith("z_{G_2}"))
    contents = [str(getattr(h, "content", "")) for h in panel._handles]
    prompt = next(i for i, c in enumerate(contents) if "Height of G2" in c)
    assert prompt < contents.index(block_html(equation))
    assert not any("#### Exercises" in c for c in contents)  # all three asked in the text
    assert [e.id for e in lesson.asked_after] == []
    assert lessons.lesson("idm").asked_after == ()
