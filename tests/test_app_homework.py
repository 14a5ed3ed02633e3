"""The Homework tab over a real websocket: a student opens their variant (by code and id, or by the
teacher's link), checks answers with follow-through, downloads the submission; bad input is refused in
words and typed text comes back escaped."""

from __future__ import annotations

import html
import json

import pytest

from app.server import start
from lessons.homework import keys, load, make_code, variant
from tests.benchmarks.load import ready_client
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.storage import FakeStorage
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
SECRET = b"the app test's secret"
STUDENT = "s0042"


@pytest.fixture(scope="module")
def served():
    a = start(port=free_port())
    yield a
    a.stop()


@pytest.fixture(scope="module")
def code() -> str:
    return make_code("torques", keys.set_key(SECRET, "torques"))


@pytest.fixture(scope="module")
def mine():
    hs = load("torques")
    return variant(hs, keys.set_key(SECRET, "torques"), STUDENT)


def _url(app, path: str = "") -> str:
    return f"ws://127.0.0.1:{app.server.get_port()}{path}"


def _has(client: ViserClient, kind: str, **which: str) -> bool:
    try:
        client.find(kind, **which)
    except KeyError:
        return False
    return True


def _notice(client: ViserClient) -> str:
    return " ".join(el.text for el in client.elements.values() if 'class="idm-notice"' in el.text)


async def _open(client: ViserClient, code: str, student: str) -> None:
    await client.send(client.find("GuiTextMessage", label="Code"), code)
    await client.send(client.find("GuiTextMessage", label="Student id"), student)
    await client.send(client.find("GuiButtonMessage", label="Open my homework"), True)


async def _check(client: ViserClient, label: str, text: str) -> str:
    """Type ``text`` into the box ``label =`` and press Check; the result's HTML."""
    box = client.find("GuiTextMessage", label=f"{label} =")
    await client.send(box, text)
    group = client.find("GuiButtonGroupMessage", label=label)
    order = list(client.elements).index(group)
    out = list(client.elements)[order + 1]
    before = client.elements[out].content_updates
    await client.send(group, "Check")
    await client.wait_for(lambda: client.elements[out].content_updates > before, 30)
    return client.elements[out].text


def test_a_student_opens_their_variant_checks_answers_and_downloads_the_submission(served, code, mine):
    downloads: list[dict] = []

    async def scenario() -> None:
        client = await ready_client(_url(served))
        client.on_message = lambda m: (
            downloads.append(m) if m.get("type", "").startswith("FileTransfer") else None
        )
        try:
            await _open(client, code, STUDENT)
            await client.wait_for(lambda: _has(client, "GuiTextMessage", label="H11 ="), 30)
            shown = [el.text for el in client.elements.values() if 'data-exercise="torques.H11"' in el.text]
            H11 = mine.get("torques.H11")
            for name, x in H11.values:  # the values the page shows are the student's own variant's
                assert f"= {x:g}" in shown[0], name
            assert "relative 0.001" in " ".join(el.text for el in client.elements.values())
            assert 'data-result="right"' in await _check(client, "H11", f"{H11.answer:.6g}")
            slip = 1.25 * H11.answer
            await _check(client, "H11", f"{slip:.6g}")
            g1 = mine.get("torques.gamma1")
            by_hand = g1.answer + (slip - H11.answer) * dict(mine.get("torques.gamma1").values)["qdd1"]
            result = await _check(client, "gamma1", f"{by_hand:.6g}")
            assert 'data-result="follow-through"' in result and "torques.H11" in result
            hostile = await _check(client, "H12", "<img src=x onerror=alert(1)>")
            assert "<img" not in hostile and 'data-result="unread"' in hostile
            await client.send(client.find("GuiButtonMessage", label="Download my submission"), True)
            await client.wait_for(lambda: any(m["type"] == "FileTransferPart" for m in downloads), 30)
        finally:
            await client.close()

    run_async(scenario())
    start_msg = next(m for m in downloads if m["type"] == "FileTransferStartDownload")
    assert start_msg["filename"] == f"torques-{STUDENT}.json" and start_msg["save_immediately"]
    data = json.loads(b"".join(m["content"] for m in downloads if m["type"] == "FileTransferPart"))
    assert data["set"] == "torques" and data["student"] == STUDENT
    assert data["answers"]["torques.H12"] == "<img src=x onerror=alert(1)>"
    assert set(data) == {"set", "student", "answers"}


@pytest.mark.parametrize(
    ("typed_code", "student", "said"),
    [
        ("nonsense", STUDENT, "not a homework code"),
        ("torques.AAAAAAAAAAAAAAAAAAAAAAAAAAAA", STUDENT, "typo"),
        ("<b>x</b>.AAAAAAAAAAAAAAAAAAAAAAAAAAAA", STUDENT, "not a homework code"),
        (None, "<script>alert(1)</script>", "student id is 1 to 64"),
    ],
)
def test_a_bad_code_or_id_is_refused_in_words_and_shown_escaped(served, code, typed_code, student, said):
    async def scenario() -> None:
        client = await ready_client(_url(served))
        try:
            await _open(client, typed_code or code, student)
            await client.wait_for(lambda: said in _notice(client), 30)
            assert "<script>" not in _notice(client) and not _has(client, "GuiTextMessage", label="H11 =")
        finally:
            await client.close()

    run_async(scenario())


def test_the_teachers_link_opens_the_students_variant(served, code, mine):
    async def scenario() -> None:
        client = await ready_client(_url(served, f"/homework/{code}/{STUDENT}"))
        try:
            await client.wait_for(lambda: _has(client, "GuiTextMessage", label="H22 ="), 30)
            H22 = mine.get("torques.H22")
            assert 'data-result="right"' in await _check(client, "H22", f"{H22.answer:.6g}")
            await eventually(lambda: STUDENT in _notice(client))
        finally:
            await client.close()

    run_async(scenario())


def test_the_homework_kept_in_the_browser_comes_back_and_junk_is_left_out(view, code):
    from app.panels.course.homework import HomeworkPanel

    record = {
        "code": code,
        "student": STUDENT,
        "answers": {"torques.H11": "0.1", "torques.H12": 5, "no.such": "1"},
    }
    storage = FakeStorage(json.dumps(record))
    sent: list[tuple[str, bytes]] = []
    panel = HomeworkPanel(view.lessons.gui, storage, lambda name, data: sent.append((name, data)))
    assert panel.restoring is not None
    panel.restoring.join(30)
    assert panel.variant is not None and panel.variant.student == STUDENT
    assert panel.answers == {"torques.H11": "0.1"} and panel._boxes["torques.H11"].value == "0.1"
    assert panel.check("torques.H22", "1e-3").exercise == "torques.H22"
    assert json.loads(storage.saved)["answers"] == {"torques.H11": "0.1", "torques.H22": "1e-3"}
    panel.download()
    assert sent and json.loads(sent[0][1]) == {"set": "torques", "student": STUDENT, "answers": panel.answers}
    for junk in (
        "not json",
        "x" * 100_000,
        "[1, 2]",
        json.dumps({"code": "nonsense", "student": STUDENT, "answers": {}}),
    ):
        other = HomeworkPanel(view.lessons.gui, FakeStorage(junk))
        assert other.restoring is not None
        other.restoring.join(30)  # raises nothing, whatever the browser sent
        assert other.variant is None and other.notice.text


@pytest.mark.parametrize("language", ["fr", "de"])
def test_the_teachers_link_in_another_language_shows_the_set_in_it_and_marks_as_in_english(
    served, code, mine, language
):
    """The page at /fr/ (or /de/) over a real websocket: the set's prompt and the marking's message are
    the catalogue's (read here from the .po with babel), the numbers and the mark the English page's."""
    from babel.messages.pofile import read_po

    from lessons.i18n.catalogues import domain

    with domain("homework").po(language).open("rb") as f:
        po = {str(m.id): str(m.string) for m in read_po(f, locale=language) if m.id}
    prompt = load("torques").exercise("torques.H22").prompt
    right = "Right (within a relative {tolerance:g})."

    async def scenario() -> None:
        client = ViserClient(_url(served, f"/{language}/homework/{code}/{STUDENT}"))
        await client.connect()
        try:
            await client.wait_for(lambda: _has(client, "GuiTextMessage", label="H22 ="), 60)
            shown = " ".join(el.text for el in client.elements.values() if "torques.H22" in el.text)
            assert html.escape(po[prompt]) in shown and html.escape(prompt) not in shown
            H22 = mine.get("torques.H22")
            for name, x in H22.values:  # the student's own numbers, as on the English page
                assert f"= {x:g}" in shown, name
            box = client.find("GuiTextMessage", label="H22 =")
            group = next(
                u
                for u, el in client.elements.items()
                if el.kind == "GuiButtonGroupMessage" and el.props.get("label") == "H22"
            )
            assert client.elements[group].props["options"][0] == _course_po(language)["Check"]
            await client.send(box, f"{H22.answer:.6g}")
            order = list(client.elements).index(group)
            # the verdict's element is sent right after the buttons: it may still be on its way
            await client.wait_for(lambda: len(client.elements) > order + 1, 30)
            out = list(client.elements)[order + 1]
            await client.send(group, client.elements[group].props["options"][0])
            await client.wait_for(lambda: 'data-result="right"' in client.elements[out].text, 30)
            said = client.elements[out].text
            assert html.escape(po[right].format(tolerance=1e-3)) in said and "Right" not in said
        finally:
            await client.close()

    run_async(scenario())


def _course_po(language: str) -> dict[str, str]:
    from babel.messages.pofile import read_po

    from lessons.i18n.catalogues import domain

    with domain("course").po(language).open("rb") as f:
        return {str(m.id): str(m.string) for m in read_po(f, locale=language) if m.id}
