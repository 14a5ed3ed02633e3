"""Every lesson exists in French and German with the same equations, exercises and numbers as in English.

The editions share the English file's front matter (``lessons.editions``): these tests hold each edition
file to it, naming the file and what differs."""

from __future__ import annotations

import pytest

from lessons.content import lesson_sources
from lessons.editions import directives, edition_text, numbers, parse_edition

EDITIONS = [(lang, src) for lang in ("fr", "de") for src in lesson_sources()]
IDS = [f"{lang}/{src.file}" for lang, src in EDITIONS]


def _texts(src):
    """(where, text) of every text of a lesson, in a fixed order."""
    yield "title", src.title
    yield "[scene] caption", src.scene.caption
    for ex in src.exercises:
        yield f"{ex.id} prompt", ex.prompt
        yield f"{ex.id} hint", ex.hint
        for key, text in ex.hints:
            yield f"{ex.id} hints.{key}", text
        for i, wrong in enumerate(ex.wrong):
            yield f"{ex.id} wrong {i + 1}", wrong.hint
    for i, control in enumerate(src.controls):
        yield f"control {i + 1} title", control.title
        yield f"control {i + 1} caption", control.caption


@pytest.mark.parametrize(("language", "english"), EDITIONS, ids=IDS)
def test_the_edition_has_the_english_lessons_equations_exercises_and_numbers(language, english):
    text = edition_text(language, english.file)
    assert text is not None, f"lessons/content/{language}/{english.file} is missing"
    edition = parse_edition(english, text, f"{language}/{english.file}")  # keys and directives checked there
    assert directives(edition.body) == directives(english.body)
    assert numbers(edition.body) == numbers(english.body), (
        f"{language}/{english.file}: the prose's numbers differ "
        f"(only in English: {dict(numbers(english.body) - numbers(edition.body))}, "
        f"only in the edition: {dict(numbers(edition.body) - numbers(english.body))})"
    )
    for (where, ours), (_, theirs) in zip(_texts(english), _texts(edition), strict=True):
        assert numbers(theirs) == numbers(ours), (
            f"{language}/{english.file} {where}: numbers differ: {theirs!r}"
        )
        if ours:
            assert theirs != ours or len(ours) < 25, f"{language}/{english.file} {where} is not translated"
    # what the checker judges is shared, not copied: the same answers, names and settings
    for a, b in zip(english.exercises, edition.exercises, strict=True):
        assert (a.id, a.answer, a.accept, a.settings, a.mistakes, a.equivalent, a.quantity) == (
            b.id, b.answer, b.accept, b.settings, b.mistakes, b.equivalent, b.quantity,
        )  # fmt: skip
    assert edition.scene.to_dict() | {"caption": ""} == english.scene.to_dict() | {"caption": ""}


def test_an_edition_that_drops_a_directive_or_a_text_is_refused_naming_it():
    from lessons.content import ContentError

    english = lesson_sources()[1]  # potential: exercises with hints
    short = [ex.id.split(".", 1)[1] for ex in english.exercises]
    tables = "\n".join(f'[exercise.{s}]\nprompt = "p"\nhint = "h"\n' for s in short)
    body = english.body
    with pytest.raises(ContentError, match="hints: give exactly the keys"):
        parse_edition(english, f'+++\ntitle = "t"\n[scene]\ncaption = "c"\n{tables}+++\n{body}', "fr/x.md")
    whole = "".join(
        f'[exercise.{ex.id.split(".", 1)[1]}]\nprompt = "p"\nhint = "h"\nwrong = {["w"] * len(ex.wrong)}\n'
        + "".join(f'hints.{k} = "x"\n' for k, _ in ex.hints)
        for ex in english.exercises
    )
    front = f'+++\ntitle = "t"\n[scene]\ncaption = "c"\n{whole}+++\n'
    assert parse_edition(english, front + body, "fr/x.md").title == "t"
    first = directives(body)[0]
    with pytest.raises(ContentError, match="directives differ"):
        parse_edition(english, front + body.replace(first, "", 1), "fr/x.md")
