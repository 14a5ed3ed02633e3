"""The checker and the lessons' renderer speak the page's language: French, German, or English.

Every expected text is read from the catalogues with babel's own reader (``checker.po``), not through
``lessons.i18n``: the test compares what the checker says with what the translator wrote. The verdict's
kind, the mistake's id and the names a student types are the same in every language.
"""

from __future__ import annotations

from functools import cache

import pytest
from babel.messages.pofile import read_po

import lessons
from dynamics.model.glossary import GLOSSARY
from dynamics.model.note_forms import TEXT_SLIPS
from lessons.build import plain
from lessons.content import mistake_hints
from lessons.i18n import PSEUDO
from lessons.i18n.catalogues import domain
from lessons.judge import answer_key
from lessons.mistakes import variants
from tests.support.shown_text import leftover


@cache
def po(language: str) -> dict[tuple[str | None, str], str]:
    """The checker's catalogue of ``language``: (context, English) -> translation."""
    with domain("checker").po(language).open("rb") as f:
        catalog = read_po(f, locale=language)
    return {(m.context, str(m.id)): str(m.string) for m in catalog if m.id and not m.fuzzy}


def said(language: str, english: str, **fields: object) -> str:
    text = po(language)[(None, english)] if language != "en" else english
    return text.format(**fields) if fields else text


def _variant(exercise_id: str, mistake: str) -> str:
    """The answer that makes ``mistake`` on that exercise, as a student would type it."""
    return plain(variants(mistake, answer_key(exercise_id).reference)[0].expr)


@pytest.mark.parametrize("language", ["fr", "de"])
def test_a_typical_mistake_gets_its_hint_from_the_catalogue(language):
    hint = mistake_hints()["dH_dt_missing"]
    typed = _variant("lagrangian.ddt1", "dH_dt_missing")
    english = lessons.check("lagrangian.ddt1", typed)
    r = lessons.check("lagrangian.ddt1", typed, language=language)
    assert (english.kind, english.mistake, english.message) == ("mistake", "dH_dt_missing", hint)
    assert (r.kind, r.mistake) == (english.kind, english.mistake)
    assert r.message == said(language, hint) != hint
    assert "dH12/dt" in r.message and "θ̇2" in r.message  # the terms the hint names, unchanged


@pytest.mark.parametrize("language", ["fr", "de"])
def test_a_missing_term_is_described_in_the_page_language(language):
    key = answer_key("lagrangian.ddt1")
    v = next(v for v in variants("term_missing", key.reference) if " and " in dict(v.detail)["params"])
    r = lessons.check("lagrangian.ddt1", plain(v.expr), language=language)
    assert r.kind == "mistake" and r.mistake == "term_missing", r.message
    head = said(language, mistake_hints()["term_missing"]).partition("{params}")[0]
    names = dict(v.detail)["params"].split(" and ")
    joined = said(language, "{names} and {last}", names=", ".join(names[:-1]), last=names[-1])
    assert r.message.startswith(head + joined), r.message
    assert " and " not in r.message


@pytest.mark.parametrize(
    ("language", "start"),
    [("en", "Unknown name 'x'"), ("fr", "Nom inconnu 'x'"), ("de", "Unbekannter Name 'x'")],
)
def test_a_refusal_is_said_in_the_page_language_with_the_names_as_typed(language, start):
    r = lessons.check("potential.zG2", "x + theta1", language=language)
    assert r.kind == "name" and not r.counts
    assert r.message.startswith(start), r.message
    assert "theta1 (θ1), theta2 (θ2), l1, c2" in r.message  # symbols are the same in every language
    long = lessons.check("potential.zG2", "l1+" * 200, language=language)
    assert long.kind == "refused"
    expected = said(
        language, "this answer is too long ({length} characters; at most {limit}).", length=600, limit=500
    )
    assert long.message == expected[:1].upper() + expected[1:]


DECIMAL = {
    "en": "Write decimals with a point: {point}, not {comma}.",
    "fr": "Écrivez les nombres décimaux avec un point : {point}, et non {comma}.",
    "de": "Schreiben Sie Dezimalzahlen mit einem Punkt: {point}, nicht {comma}.",
}


@pytest.mark.parametrize("language", ["en", "fr", "de"])
@pytest.mark.parametrize(
    ("typed", "comma"), [("1,5*l1*sin(theta1)", "1,5"), ("0,25 * c2", "0,25"), ("l1*sin(1,5)", "1,5")]
)
def test_a_decimal_comma_is_asked_for_as_a_point(language, typed, comma):
    r = lessons.check("potential.zG2", typed, language=language)
    assert (r.ok, r.kind, r.counts) == (False, "syntax", False)
    assert r.message == DECIMAL[language].format(point=comma.replace(",", "."), comma=comma)
    assert lessons.check("potential.zG2", typed.replace(",", "."), language=language).kind != "syntax"


def test_a_comma_that_is_no_decimal_stays_refused_as_code():
    r = lessons.check("potential.zG2", "l1, c2", language="fr")
    assert r.kind == "refused" and r.message.startswith("',' ne fait pas partie d'une formule"), r.message


@pytest.mark.parametrize("language", ["fr", "de"])
def test_a_right_answer_and_a_count_are_judged_in_the_page_language(language):
    solution = lessons.solution("potential.zG2").pretty
    right = lessons.check("potential.zG2", "l1*sin(theta1) + c2*sin(theta1 + theta2)", language=language)
    assert right.ok and right.message == said(language, "Correct! {solution}.", solution=solution)
    r = lessons.check("rank.rank-standard", "11.5", language=language)
    quantity = said(language, "the rank of W_all")
    expected = said(language, "{quantity} is a count: type it as a whole number.", quantity=quantity)
    assert r.kind == "wrong" and r.message == expected[:1].upper() + expected[1:]


def test_every_message_of_the_checker_goes_through_the_translator():
    """In the pseudo-language every text the checker says is ⟦…⟧: nothing is left in English (a
    sample of exercises and of answers of every kind: right, wrong, a mistake, refused, misnamed)."""
    for exercise_id in ("potential.zG2", "lagrangian.ddt1", "rank.rank-standard", "friction.friction1"):
        ex = lessons.exercise(exercise_id)
        typed = [
            lessons.solution(exercise_id).text,
            "1",
            "x",
            "1,5",
            "l1 +",
            "(((",
            "l1" * 300,
            "a_b",
            "9^99",
        ]
        typed += [
            plain(w.expr)
            for name in ("sign", "term_missing")
            for w in variants(name, answer_key(exercise_id).reference)[:2]
        ]
        for text in typed:
            r = lessons.check(exercise_id, text, language=PSEUDO)
            assert not leftover(r.message), (exercise_id, text, r.message)
        assert not leftover(lessons.editions.exercise_in(exercise_id, PSEUDO).names_help), ex.id


def test_a_rendered_lesson_shows_its_glossary_in_french():
    blocks = lessons.lesson("robot", "fr").blocks
    table = next(b.text for b in blocks if b.kind == "text" and "| `theta1` |" in b.text)
    assert table.splitlines()[0] == said("fr", "| type | in the note | meaning | unit | default |")
    row = next(line for line in table.splitlines() if line.startswith("| `theta1` |"))
    assert said("fr", GLOSSARY["q1"].meaning) in row and "rad" in row
    assert GLOSSARY["q1"].meaning not in table


def test_the_note_remarks_and_slips_are_rendered_in_german():
    remarks = [b for lesson in lessons.catalog("de") for b in lesson.blocks if b.kind == "remark"]
    english = [b for lesson in lessons.catalog() for b in lesson.blocks if b.kind == "remark"]
    assert len(remarks) == len(english) > 0
    slips = {key: text for key, text in TEXT_SLIPS}
    for de, en in zip(remarks, english, strict=True):
        assert de.text != en.text and de.latex == en.latex, en.label
        if en.verdict == "prose":  # labelled by its place in the note: "§4, eq. (42)" is "§4, Gl. (42)"
            assert (de.label, de.text) == (said("de", en.label), said("de", slips[en.label]))
        else:
            assert de.label == en.label  # an equation number


def test_every_text_the_renderer_adds_goes_through_the_translator():
    """The course rendered in the pseudo-language: each text block (the lessons' prose from their
    pseudo-editions, the tables the renderer writes), remark and equation label is ⟦…⟧ but for symbols,
    units and numbers."""
    left = [
        (lesson.id, b.kind, text[:80])
        for lesson in lessons.catalog(PSEUDO)
        for b in lesson.blocks
        for text in ((b.text, b.label) if b.kind != "exercise" else (b.label,))
        if leftover(text)
    ]
    assert not left, left
