"""The course content: every lesson loads and renders, in the note's order, with its scene and exercises.

The lessons are teaching material edited by teachers; these tests are what ``python -m lessons`` runs,
plus what the course requires (order, counts, remarks where the note differs).
"""

from __future__ import annotations

import json

import pytest

import lessons
from dynamics import Params
from dynamics.model.note_forms import PRINTED, TEXT_SLIPS
from lessons.content import WATCH, ContentError, parse_lesson

COURSE = lessons.catalog()
EXERCISES = [e for lesson in COURSE for e in lesson.exercises]


def test_the_content_validates():
    assert lessons.validate() == []


def test_lessons_follow_the_note_in_the_order_of_the_issue():
    assert [lesson.id for lesson in COURSE] == [
        "robot",
        "potential",
        "kinetic-link1",
        "kinetic-link2",
        "energy",
        "lagrangian",
        "idm",
        "friction",
        "linear-horizontal",
        "linear-vertical",
        "rank",
        "identification",
        "newton-euler",
        "two-routes",
        "energy-model",
        "control",
        "appendix-rotors",
    ]
    assert [lesson.number for lesson in COURSE] == list(range(1, len(COURSE) + 1))


def test_at_least_two_exercises_per_lesson_and_twenty_in_all():
    assert all(len(lesson.exercises) >= 2 for lesson in COURSE)
    assert len(EXERCISES) >= 20
    assert len({e.id for e in EXERCISES}) == len(EXERCISES)


@pytest.mark.parametrize("lesson", COURSE, ids=lambda x: x.id)
def test_every_lesson_has_text_equations_and_a_scene_the_app_can_apply(lesson):
    kinds = [b.kind for b in lesson.blocks]
    assert "text" in kinds and "math" in kinds
    for b in lesson.blocks:
        if b.kind == "math":
            assert b.mathml().startswith("<math"), b.latex
        if b.kind == "remark":
            assert b.text and b.verdict in ("slip", "extraction", "agrees", "prose")
            if b.latex:
                assert b.mathml().startswith("<math") and b.derived_mathml().startswith("<math")
        if b.kind == "text":
            assert "{{" not in b.text and "$" not in b.text  # the app's Markdown has no math
    scene = lesson.scene
    assert scene.watch in WATCH
    assert isinstance(scene.parameters(), Params)
    assert json.loads(json.dumps(scene.to_dict())) == scene.to_dict()
    q, qd, qdd = scene.state()
    assert q.shape == qd.shape == qdd.shape == (2,)
    si = scene.as_si()
    assert set(si) == {"q", "qd", "qdd", "params", "gravity", "friction"}
    assert si["q"] == pytest.approx(tuple(q)) and si["params"] == scene.parameters()
    assert "Set the scene" in lesson.markdown()
    assert lesson.markdown().startswith(f"# {lesson.number}. {lesson.title}")


def test_every_slip_of_the_note_is_remarked_in_a_lesson():
    remarks = {b.text for lesson in COURSE for b in lesson.blocks if b.kind == "remark"}
    for entry in PRINTED:
        if entry.verdict == "slip":
            assert entry.remark in remarks, f"no lesson shows the slip of {entry.eq} {entry.quantity}"
    for _, text in TEXT_SLIPS:
        assert text in remarks


def test_equations_come_from_the_derivation_not_from_the_text():
    from dynamics.model.derivation import derive
    from dynamics.model.printing import note_latex

    potential = lessons.lesson("potential")
    maths = [b.latex for b in potential.blocks if b.kind == "math"]
    from lessons.wrap import wrapped

    U = note_latex(derive()["U"])
    assert (wrapped("U", [U]) or f"U = {U}") in maths  # broken into lines when too wide for the column


@pytest.mark.parametrize("exercise", EXERCISES, ids=lambda e: e.id)
def test_every_exercise_says_what_to_type(exercise):
    assert exercise.prompt and exercise.hint and exercise.quantity
    assert exercise.names_help
    for name in exercise.names:
        assert name.typed and name.unicode and name.meaning, name
    sol = lessons.solution(exercise.id)
    assert sol.text and sol.latex and sol.pretty.startswith(exercise.quantity)


def test_a_broken_lesson_file_is_reported_with_its_name():
    good = "+++\nid = 'x'\ntitle = 'X'\n+++\nbody\n"
    assert parse_lesson(good, "99-x.md").title == "X"
    with pytest.raises(ContentError, match=r"99-x\.md"):
        parse_lesson("no front matter", "99-x.md")
    with pytest.raises(ContentError, match="watch"):
        parse_lesson("+++\nid = 'x'\ntitle = 'X'\n[scene]\nwatch = 'nothing'\n+++\n", "99-x.md")
    with pytest.raises(ContentError, match=r"params\.zz9"):
        parse_lesson("+++\nid = 'x'\ntitle = 'X'\n[scene]\nparams = { zz9 = 1 }\n+++\n", "99-x.md")
    with pytest.raises(ContentError, match="m2"):
        parse_lesson("+++\nid = 'x'\ntitle = 'X'\n[scene]\nparams = { m2 = -1 }\n+++\n", "99-x.md")
    with pytest.raises(ContentError, match="NN-slug"):
        parse_lesson(good, "lesson.md")


def test_control_setups_are_settings_of_the_control_lab():
    from dynamics.control import CONTROLLERS

    control = lessons.lesson("control")
    assert {setup.controller for setup in control.controls} == set(CONTROLLERS)
    for setup in control.controls:
        settings = setup.settings()
        assert settings.controller.kind == setup.controller and settings.model == setup.model
        assert setup.title and setup.caption


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("controller = 'pid'", "unknown controller 'pid'"),
        ("gain = 1.0", "unknown control keys"),
        ("omega = 0.0", "ω must be a natural frequency"),
        ("model = 'perturbed'\npercent = 200.0", "within ±90 %"),
        ("saturation = [0, 1]", "saturation must be two positive torques"),
    ],
)
def test_a_bad_control_setup_is_reported_with_its_file(body, message):
    text = f"+++\nid = 'x'\ntitle = 'X'\n[[control]]\ntitle = 'T'\n{body}\n+++\n"
    with pytest.raises(ContentError, match=rf"99-x\.md \[\[control\]\] 1: .*{message}"):
        parse_lesson(text, "99-x.md")


def test_a_placeholder_with_a_typo_is_reported_with_its_line():
    from lessons.render import render

    src = parse_lesson("+++\nid = 'x'\ntitle = 'X'\n+++\ntext\n{{eq: derive:Hx}}\n", "99-x.md")
    with pytest.raises(ContentError, match=r"line 2.*no step 'Hx'"):
        render(src)
    src = parse_lesson("+++\nid = 'x'\ntitle = 'X'\n+++\nsee {{eq: derive:H}} here\n", "99-x.md")
    with pytest.raises(ContentError, match="alone on its line"):
        render(src)


def test_the_teachers_guide_examples_run():
    import re
    from pathlib import Path

    guide = (Path(__file__).resolve().parents[1] / "lessons" / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", guide, flags=re.S)
    assert blocks
    for block in blocks:
        exec(compile(block, "lessons/README.md", "exec"), {})


# The note's figures, by their captions (shared/seed/idm-2r-lagrange.txt).
NOTE_FIGURES = {
    "1": "Robot sketch and parameters",
    "2": "Height of the centers of mass",
    "3": "Symmetrical and non-symmetrical Coulomb friction",
}


def _all_text(lesson) -> list[str]:
    texts = [lesson.source, lesson.scene.caption, *(b.text for b in lesson.blocks)]
    for ex in lesson.exercises:
        texts += [ex.prompt, ex.hint, *(h for _, h in ex.hints), *(w.hint for w in ex.wrong)]
    return texts


def test_figures_are_cited_by_the_notes_numbers_and_figure_2_7_is_said_to_be_figure_3_once():
    """The note's text calls its Figure 3 'figure 2.7' (its section's number): the lessons cite the
    figures that exist, and say once, where lesson 8 cites Figure 3, what 'figure 2.7' is."""
    import re

    from dynamics.model.glossary import GLOSSARY

    cited = [
        (lesson.id, n)
        for lesson in COURSE
        for text in _all_text(lesson)
        for n in re.findall(r"\bFig(?:ure|\.)\s*(\d+(?:\.\d+)?)", text)
    ]
    cited += [("glossary", n) for e in GLOSSARY.values() for n in re.findall(r"Fig\.\s*(\d+)", e.note)]
    assert cited and {n for _, n in cited} <= set(NOTE_FIGURES), cited
    said = [(lesson.id, b.text) for lesson in COURSE for b in lesson.blocks if "figure 2.7" in b.text.lower()]
    assert len(said) == 1, said
    where, text = said[0]
    assert where == "friction" and "Figure 3" in text
