"""The Lessons tab, the concept inventory, the Homework tab and the presets in the page's language.

Built in the pseudo-language on a real viser server and driven through their states (a lesson, its
scene and Control-tab set-up, a hint and a solution; a whole pre-test; both homework sets opened, every
kind of mark, a hint, the submission; every preset), every text a tab received is one that went
through the page's translator. In French and German they show the catalogue's texts (read here from
the ``.po`` files with babel, not through the app's translator), while what is graded, drawn and
downloaded is the same as in English."""

from __future__ import annotations

import html
import tomllib
from pathlib import Path

import pytest
import viser
from babel.messages.pofile import read_po

import lessons
from app.panels.course.homework import HomeworkPanel
from app.panels.course.inventory import TESTS, InventoryPanel
from app.panels.course.lessons import LessonPanel
from app.panels.course.presets import PresetPanel
from app.readout import read
from app.state import ArmState
from lessons import inventory
from lessons.homework import keys, load, make_code
from lessons.i18n import PSEUDO, Translator, translator
from lessons.i18n.catalogues import domain
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.shown_text import WORD, untranslated
from tests.support.storage import FakeStorage
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

SECRET = b"the languages test's secret"
STUDENT = "s0042"
CONTROL_LESSON = next(i for i, lesson in enumerate(lessons.catalog()) if lesson.controls)


def _code(name: str) -> str:
    return make_code(name, keys.set_key(SECRET, name))


def _po(name: str, language: str) -> dict[str, str]:
    """A domain's translations as its ``.po`` file holds them (msgid -> msgstr)."""
    with domain(name).po(language).open("rb") as f:
        return {str(m.id): str(m.string) for m in read_po(f, locale=language) if m.id and m.string}


@pytest.fixture(scope="module")
def server():
    s = viser.ViserServer(host="127.0.0.1", port=free_port(), verbose=False)
    yield s
    s.stop()


def _drive(gui: viser.GuiApi, tr: Translator) -> None:
    """Every state of the four panels a student can reach, in ``tr``'s language."""
    lesson_panel = LessonPanel(gui, lambda _: None, FakeStorage("not json"), lambda _: None, tr=tr)
    lesson_panel.show(CONTROL_LESSON)
    lesson_panel.set_scene()
    lesson_panel.render(read(ArmState()))
    lesson_panel.set_control(lesson_panel.course[CONTROL_LESSON].controls[0])
    panel = InventoryPanel(gui, tr=tr)
    panel.start("no such test")
    panel.start(tr._("pre-test"))
    panel.answer("pre", 5, "A")  # not the item on the page
    panel.answer("pre", 0, "Z")  # not a letter of the item
    for k in range(len(panel.items)):
        panel.answer("pre", k, "A" if k % 2 else panel._value(tr._("Skip")))
    homework = HomeworkPanel(gui, None, lambda name, data: None, tr=tr)
    homework.open("nonsense", STUDENT)
    homework.open(_code("torques"), "<b>")
    assert homework.open(_code("torques"), STUDENT)
    h11 = homework.variant.get("torques.H11") if homework.variant else None
    assert h11 is not None
    for typed in (f"{h11.answer:.6g}", "2*", "theta1", "1e9", "", "x" * 600):
        homework.check_html("torques.H11", typed)
    homework.check_html("torques.H12", "1.5")
    homework.hint("torques.H11")
    homework.download()
    homework._restore()  # the browser kept nothing
    assert homework.open(_code("derivation"), STUDENT)
    homework.hint("derivation.zG2")
    presets = PresetPanel(gui, lambda _: None, tr=tr)
    for preset in presets.presets:
        presets.apply(preset)


def test_every_text_of_the_course_tabs_goes_through_the_translator(server):
    """The texts of every state, as a tab received them (removed ones too), in the pseudo-language;
    what is left is only the names a teacher gave (the sets and their exercises' ids)."""
    seen: list[dict] = []

    async def scenario() -> None:
        client = ViserClient(f"ws://127.0.0.1:{server.get_port()}")
        client.on_message = lambda m: seen.append(dict(m.get("props") or m.get("updates") or {}))
        await client.connect()
        try:
            await eventually(lambda: len(server.get_clients()) == 1, 30)
            _drive(server.gui, translator(PSEUDO))
            server.gui.add_markdown("end of the test")  # after everything else on the websocket
            await client.wait_for(
                lambda: any(e.text == "end of the test" for e in client.elements.values()), 60
            )
        finally:
            await client.close()

    run_async(scenario())
    # Names, not words: the sets' and their exercises' ids, the quantities' notation (d/dt), and the
    # lesson's own blocks (the editions' and lessons.render's texts, held to the same check by their tests).
    sets = [load(name) for name in ("torques", "derivation")]
    named = {w for hs in sets for ex in hs.exercises for w in WORD.findall(ex.id)}
    named |= {w for ex in lessons.content.exercises().values() for w in WORD.findall(ex.quantity)}
    blocks = {b.text for lesson in lessons.catalog(PSEUDO) for b in lesson.blocks}
    found = [
        f
        for f in untranslated(m for m in seen if m.get("_markdown") not in blocks)
        if set(f.rpartition(" -> ")[2].strip("'").split()) - named - {"end", "of", "the", "test"}
    ]
    assert len(seen) > 100
    assert not found, f"{len(found)} text(s) shown in English whatever the page's language:\n" + "\n".join(
        found
    )


@pytest.mark.parametrize("language", ["fr", "de"])
def test_the_homework_shows_the_catalogues_texts_and_grades_as_in_english(server, language):
    po = {**_po("homework", language), **_po("course", language)}
    en = HomeworkPanel(server.gui, None, lambda name, data: None)
    there = HomeworkPanel(server.gui, None, lambda name, data: None, tr=translator(language))
    for panel in (en, there):
        assert panel.open(_code("torques"), STUDENT)
    assert en.variant == there.variant  # the same arm, state and numbers, whatever the language
    prompt = load("torques").exercise("torques.H11").prompt
    shown = [h.content for h in there._handles if hasattr(h, "content") and "torques.H11" in h.content]
    assert po[prompt] != prompt and html.escape(po[prompt]) in shown[0]
    assert po["Download my submission"] in [getattr(h, "label", "") for h in there._handles]
    h11 = en.variant.get("torques.H11") if en.variant else None
    assert h11 is not None
    answers = {"torques.H11": f"{1.25 * h11.answer:.6g}", "torques.G1": "x" * 501, "torques.gamma1": "1.5"}
    for exercise_id, typed in answers.items():
        m_en, m_there = en.check(exercise_id, typed), there.check(exercise_id, typed)
        assert (m_en.status, m_en.credit, m_en.mistake, m_en.value) == (
            m_there.status,
            m_there.credit,
            m_there.mistake,
            m_there.value,
        )
    en.check("torques.H22", "x" * 501)
    said = there.check_html("torques.H22", "x" * 501)
    english = "This answer is too long (at most {n} characters)."
    assert html.escape(po[english].format(n=500)) in said and english.format(n=500) not in said
    assert en.submission() == there.submission()  # the file handed in: the same bytes to grade


@pytest.mark.parametrize("language", ["fr", "de"])
def test_the_inventory_shows_the_items_in_the_pages_language_and_scores_them_the_same(server, language):
    po = {**_po("inventory", language), **_po("course", language)}
    en, there = InventoryPanel(server.gui), InventoryPanel(server.gui, tr=translator(language))
    item = inventory.items()[0]
    for panel in (en, there):
        panel.start(panel.gui_start.options[0])
        assert panel.phase == TESTS["pre-test"]
    shown = there._handles[0].content
    assert html.escape(po[item.prompt]) in shown and html.escape(item.prompt) not in shown
    assert all(html.escape(po[c.text]) in shown for c in item.choices)
    assert there.gui_start.options == (po["pre-test"], po["post-test"])
    clicks = ["A", "B", "Skip", "C"] + ["A"] * (len(inventory.items()) - 4)
    for k, letter in enumerate(clicks):
        en.answer("pre", k, letter)
        there.answer("pre", k, there._value(po["Skip"]) if letter == "Skip" else letter)
    there.answer("post", 0, "Skip")  # the English label is not on this page
    rows = lambda p: [(r.phase, r.item, r.choice) for r in p.rows()]  # noqa: E731
    assert rows(en) == rows(there) and len(rows(en)) == len(clicks) - 1
    assert po["all items"] in there.gui_results.content


@pytest.mark.parametrize("language", ["fr", "de"])
def test_the_presets_in_another_language_set_the_same_scene_with_the_same_equations(language):
    po = _po("presets", language)
    english, there = lessons.presets(), lessons.presets(language)
    assert [p.id for p in english] == [p.id for p in there]
    for a, b in zip(english, there, strict=True):
        assert a.scene == b.scene and b.title == po[a.title] != a.title
        math = lambda p: [blk.latex for blk in p.blocks if blk.kind == "math"]  # noqa: E731
        assert math(a) == math(b) and math(a)
        assert [blk.text for blk in b.blocks if blk.kind == "text"] != [
            blk.text for blk in a.blocks if blk.kind == "text"
        ]


def test_every_content_text_shown_is_a_text_of_the_catalogues():
    """The texts the panels look up are exactly the extracted ones (a changed key, a normalised space or
    a stray newline would leave them English in every language), in both languages."""
    presets = tomllib.loads((Path(lessons.__file__).parent / "content" / "presets.toml").read_text("utf-8"))
    for language in ("fr", "de"):
        inventory_po, homework_po = _po("inventory", language), _po("homework", language)
        for item in inventory.items():
            assert {item.topic, item.prompt, *(c.text for c in item.choices)} <= set(inventory_po), item.id
        for name in ("torques", "derivation"):
            hs = load(name)
            assert hs.title in homework_po
            for ex in hs.exercises:
                assert ex.prompt in homework_po and (not ex.hint or ex.hint in homework_po), ex.id
        presets_po = _po("presets", language)
        for entry in presets["preset"]:
            assert entry["title"] in presets_po and entry["point"] in presets_po, entry["id"]
