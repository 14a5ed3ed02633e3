"""The sections for the teacher: they load, their placeholders are the bank's questions and the
inventory's count (not typed ids or numbers), the peer-instruction section says what each cell of the
switch matrix means and that v0 is not validated, and a broken section is reported with its file."""

from __future__ import annotations

import re

import pytest

from lessons import concepts, inventory, teaching
from lessons.content import ContentError, front_matter
from lessons.editions import numbers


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


# The French and German editions of each section (content/<lang>/teaching/NAME.md), held to the English
# file as a lesson's edition is (tests/test_lessons_editions.py): same placeholders, numbers and code.
EDITIONS = [(lang, name, text) for lang in ("fr", "de") for name, text in teaching._files()]
CODE = re.compile(r"`[^`\n]+`|^ {4}\S.*$", re.M)  # inline code and indented code lines: commands, names
KEY = re.compile(r"\*\*([a-z]+_[a-z_]+|gain|discrimination|misconceptions)\*\*")  # the score's JSON keys
HEADING = re.compile(r"^#+ ", re.M)
ITEM = re.compile(r"^(?:- |\d+\. )", re.M)


def _numbers(text: str):
    """The numbers of a section's text, 6,542 read as 6542 (an edition writes it without the English
    thousands comma, which French and German read as a decimal comma)."""
    return numbers(re.sub(r"(?<=\d),(?=\d{3}\b)", "", text))


def _paragraphs(text: str) -> set[str]:
    """The prose paragraphs of a text, whitespace normalised (code blocks left out: they stay as written)."""
    return {" ".join(p.split()) for p in re.split(r"\n\s*\n", text) if p.strip() and not p.startswith("    ")}


@pytest.mark.parametrize(("language", "name", "english"), EDITIONS, ids=[f"{a}/{b}" for a, b, _ in EDITIONS])
def test_each_section_has_an_edition_with_the_english_placeholders_numbers_and_commands(
    language, name, english
):
    text = teaching.edition_text(language, name)
    assert text is not None, f"lessons/content/{language}/teaching/{name} is missing"
    where = f"{language}/teaching/{name}"
    edition = teaching.parse_edition(english, text, where, language)  # front matter and placeholders checked
    _, ours = front_matter(english, name)
    _, theirs = front_matter(text, where)
    assert teaching.placeholders(theirs) == teaching.placeholders(ours)
    assert _numbers(theirs) == _numbers(ours), (
        f"{where}: the numbers differ (only in English: {dict(_numbers(ours) - _numbers(theirs))}, "
        f"only in the edition: {dict(_numbers(theirs) - _numbers(ours))})"
    )
    assert CODE.findall(theirs) == CODE.findall(ours), f"{where}: a command, file or field name changed"
    assert KEY.findall(theirs) == KEY.findall(ours), f"{where}: the score's keys are its JSON's, not words"
    assert len(HEADING.findall(theirs)) == len(HEADING.findall(ours)), f"{where}: the headings differ"
    assert len(ITEM.findall(theirs)) == len(ITEM.findall(ours)), f"{where}: the lists differ"
    left = {p for p in _paragraphs(ours) & _paragraphs(theirs) if len(p) >= 25}
    assert not left, f"{where}: left in English: {sorted(left)}"
    assert edition.title != front_matter(english, name)[0]["title"], f"{where}: the title is not translated"
    assert edition.id == front_matter(english, name)[0]["id"]


@pytest.mark.parametrize(("language", "quotes"), [("fr", ("« ", " »")), ("de", ("„", "“"))])
def test_the_peer_instruction_section_in_french_and_german_fills_the_same_figures(language, quotes):
    from lessons.i18n import translator

    text = teaching.section("peer-instruction", language).markdown
    assert "{{" not in text
    assert text.startswith(
        f"## {front_matter(teaching.edition_text(language, 'peer-instruction.md'), 'x')[0]['title']}"
    )
    assert "{{inventory: count}}" not in text and f"({len(inventory.items())} " in text
    prompt = concepts.question("dominant-part-gamma2").pose(concepts.HallState()).prompt
    # the bank's prompt in the page's language where its catalogue has it, in that language's quotes
    assert quotes[0] + translator(language).text(prompt) + quotes[1] in text
    assert teaching.section("peer-instruction", language).id == teaching.section("peer-instruction").id


def test_a_section_without_an_edition_is_shown_in_english(monkeypatch, caplog):
    monkeypatch.setattr(teaching, "edition_text", lambda language, name: None)
    english = teaching.sections.__wrapped__()
    with caplog.at_level("WARNING", logger="lessons.teaching"):
        french = teaching.sections.__wrapped__("fr")
    assert [s.markdown for s in french] == [s.markdown for s in english]
    assert "no fr edition of teaching/peer-instruction.md" in caplog.text


@pytest.mark.parametrize(
    "change, words",
    [
        (lambda t: t.replace("{{question: coriolis-direction-joint1}}", "", 1), "placeholders"),
        (lambda t: t.replace("{{inventory: count}}", "23", 1), "placeholders"),
        (lambda t: t.replace("+++\ntitle", '+++\nid = "peer-instruction"\ntitle', 1), "only its title"),
    ],
    ids=["dropped question", "count typed", "id repeated"],
)
def test_an_edition_that_drops_a_placeholder_or_repeats_the_front_matter_is_refused(change, words):
    english = dict(teaching._files())["peer-instruction.md"]
    text = change(teaching.edition_text("fr", "peer-instruction.md"))
    with pytest.raises(ContentError, match=f"fr/teaching/peer-instruction.md.*{words}"):
        teaching.parse_edition(english, text, "fr/teaching/peer-instruction.md", "fr")
