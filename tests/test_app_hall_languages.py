"""The lecture in each student's own language, over real websockets: the hall's view is one (in the
server's language), but each follower's banner, answers and voting box are in the language its page
asked for (``/fr/``, ``/de/``), the teacher's panel in the teacher's; a vote cast on a French page counts
for the same choice on the teacher's English page. Built in the pseudo-language, no element of the hall
(banner, answers, teacher's panel, voting box, inventory) shows a text that did not go through a
translator."""

from __future__ import annotations

import asyncio
import re

import pytest

import lessons
from app.lecture.banner import FOLLOWING
from app.panels.charts import Chart
from app.safe_text import Notice, text_html
from app.server import App, start
from app.serving import viser_private as vp
from app.votes.rounds import LETTERS, Phase
from lessons import concepts
from lessons.i18n import PSEUDO, translator
from tests.benchmarks.load import TORQUE_TABLE, ready_client
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.shown_text import untranslated
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
TOKEN = "hall-languages-token-Wq7Lp2"
QUESTION = "dominant-part-gamma2"  # its prompt, choices and evidence are all translated sentences


@pytest.fixture(scope="module")
def served():
    """A lecture whose shared view is in the pseudo-language: a page that asks for no language of ours
    is in it too, so one server serves the languages' test and the pseudo-language's."""
    app = start(port=free_port(), lecture=True, token=TOKEN, language=PSEUDO)
    yield app
    app.stop()


def url(app: App, path: str = "/") -> str:
    return f"ws://127.0.0.1:{app.server.get_port()}{path}"


def has(client: ViserClient, kind: str, label: str) -> bool:
    try:
        client.find(kind, label)
    except KeyError:
        return False
    return True


def box(client: ViserClient) -> str:
    """What a student's voting box shows (its HTML; "" before its first round)."""
    try:
        return client.elements[client.find("GuiHtmlMessage", contains="data-round")].text
    except KeyError:
        return ""


def client_id(app: App, language: str, teacher: bool) -> int:
    (cid,) = [
        m.client.client_id
        for m in app.lecture.members.all()
        if m.teacher == teacher and app.language_of(m.client.client_id) == language
    ]
    return cid


def own_uuids(app: App, cid: int) -> set[str]:
    """The uuids of the hall's own elements on one page: its banner, its answers' folder and line (the
    exercises' boxes are the lessons panel's, ``add_exercise``), its teacher's panel, its votes' box or
    panel."""
    member = app.lecture.members.get(cid)
    tab = next(t for t in app.votes.tabs(member.teacher) if t.client.client_id == cid)
    handles = []
    for h in tab.ui.values():  # a Notice is an HTML element, a Chart a chart and its words
        if isinstance(h, Notice):
            handles.append(h.handle)
        elif isinstance(h, Chart):
            handles += [h.handle, h.gui_description]
        else:
            handles.append(h)
    if member.banner is not None:
        handles += [member.banner.gui_banner, member.banner.gui_explore, member.banner.gui_back]
    if member.answers is not None:
        handles += [member.answers.folder, member.answers._handles[0]]
    if member.panel is not None:
        p = member.panel
        handles += [p.folder, p.gui_counts, p.gui_bring, p.gui_exercises, p.gui_tab]
    return {vp.handle_state(h).uuid for h in handles}


def data_out(props: dict) -> dict:
    """An element's props without what is data, the same in every language: the exercises' ids in the
    teacher's counts (each row's first cell; its title, the prompt, stays) and the students' address."""
    content = props.get("content")
    if not isinstance(content, str):
        return props
    content = re.sub(r'(<td title="[^"]*">)[^<]*(</td>)', r"\1\2", content)
    return {**props, "content": re.sub(r"http://[^<\s]*", "", content)}


def test_each_follower_in_their_own_language_and_a_french_vote_counts_on_the_english_page(served):
    question = concepts.question(QUESTION)
    fr, de, en = translator("fr"), translator("de"), translator("en")

    async def scenario() -> None:
        lead = await ready_client(url(served, f"/en/teach/{TOKEN}"))
        french, german = await ready_client(url(served, "/fr/")), await ready_client(url(served, "/de/"))
        await eventually(lambda: served.lecture.counts() == (1, 2, 0))
        open_lesson = served.lecture._open_lesson()
        for page, tr in ((french, fr), (german, de)):
            # The banner and its buttons, in the page's language (and said to be: lang="fr"); a page's
            # own elements may arrive after the hall's.
            await page.wait_for(
                lambda p=page, tr=tr: has(p, "GuiButtonMessage", tr._("Explore on my own")), 20
            )
            banner = page.elements[page.find("GuiHtmlMessage", contains='data-lecture="following"')].text
            assert text_html(tr._(FOLLOWING)) in banner and f'lang="{tr.language}"' in banner
            assert tr._(FOLLOWING) != FOLLOWING and FOLLOWING not in banner
            # "Your answers": the open lesson's exercises of the page's edition (same ids, other words).
            await page.wait_for(lambda p=page, tr=tr: has(p, "GuiFolderMessage", tr._("Your answers")), 20)
            ex = lessons.catalog(tr.language)[open_lesson].exercises[0]
            english = lessons.catalog()[open_lesson].exercises[0]
            assert ex.id == english.id and ex.prompt != english.prompt
            await page.wait_for(
                lambda p=page, ex=ex: any(ex.prompt in e.text for e in p.elements.values()), 20
            )
        # The teacher's panel is in the teacher's language (English), whatever the hall's.
        await lead.wait_for(lambda: has(lead, "GuiButtonMessage", "Bring everyone back"), 20)
        await lead.wait_for(lambda: has(lead, "GuiButtonMessage", "Open the vote"), 20)
        # The shared arm is one: the same element with the same content on every page.
        table = lead.find("GuiHtmlMessage", contains=TORQUE_TABLE)
        assert french.elements[table].text == german.elements[table].text == lead.elements[table].text
        # The teacher opens a vote on one question, picked by its English label.
        await lead.send(lead.find("GuiDropdownMessage", "Question"), f"{question.topic}: {question.id}")
        await eventually(lambda: served.votes.tabs(True)[0].ui["question"].value.endswith(question.id))
        await lead.send(lead.find("GuiButtonMessage", "Open the vote"), True)
        await eventually(lambda: served.votes.rounds.phase is Phase.VOTING)
        posed = served.votes.rounds.current.posed
        assert posed.question_id == question.id
        for page, tr in ((french, fr), (german, de)):
            await page.wait_for(lambda p=page, tr=tr: text_html(tr.text(posed.prompt)) in box(p), 10)
            shown = box(page)
            assert all(text_html(tr.text(c.text)) in shown for c in posed.choices)
            assert text_html(str(posed.prompt)) not in shown  # not the English question
            assert f'lang="{tr.language}"' in shown
        await lead.wait_for(lambda: text_html(en.text(posed.prompt)) in _round(lead), 10)
        # The French page votes the model's right choice, the German one a wrong one: the teacher's
        # English histogram counts each for its letter, the French one's marked right.
        right, wrong = LETTERS[posed.answer], LETTERS[(posed.answer + 1) % len(posed.choices)]
        await french.send(french.find("GuiButtonGroupMessage", fr._("Your vote")), right)
        await german.send(german.find("GuiButtonGroupMessage", de._("Your vote")), wrong)
        await lead.wait_for(lambda: "data-vote-count='2'" in _round(lead), 10)
        shown = _round(lead)
        assert f'data-choice="{right}" data-count="1"' in shown and f"<b>{right}</b> ✓" in shown
        assert f'data-choice="{wrong}" data-count="1"' in shown and f"<b>{wrong}</b> ✓" not in shown
        assert served.votes.rounds.current.share_right(False) == 0.5
        # Each voter is told of their own vote in their own words.
        await french.wait_for(lambda: f"data-my-vote='{right}'" in box(french), 10)
        assert fr._(
            "Your vote: <b>{letter}</b> (you can change it until the vote closes)", letter=right
        ) in box(french)
        await lead.send(lead.find("GuiButtonMessage", "End the round"), True)
        await eventually(lambda: served.votes.rounds.phase is Phase.NONE)
        await asyncio.gather(french.close(), german.close(), lead.close())
        await eventually(lambda: served.lecture.counts() == (0, 0, 0))

    run_async(scenario())


def _round(lead: ViserClient) -> str:
    """The teacher's view of the round (its HTML)."""
    try:
        return lead.elements[lead.find("GuiHtmlMessage", contains="data-vote-phase")].text
    except KeyError:
        return ""


def test_the_hall_shows_no_text_that_did_not_go_through_a_translator(served):
    """In the pseudo-language (the server's, and the pages' that ask for none), with a round open and
    revealed, its answer shown, and the inventory open: the teacher's and a follower's own elements."""

    async def scenario() -> None:
        lead = await ready_client(url(served, f"/teach/{TOKEN}"))
        student = await ready_client(url(served))
        await eventually(lambda: served.lecture.counts() == (1, 1, 0))
        tr = translator(PSEUDO)
        await lead.wait_for(lambda: has(lead, "GuiButtonMessage", tr._("Open the test")), 20)
        await student.wait_for(lambda: has(student, "GuiFolderMessage", tr._("Your answers")), 20)

        async def click(label: str) -> None:
            await lead.send(lead.find("GuiButtonMessage", tr._(label)), True)

        await click("Open the vote")
        await eventually(lambda: served.votes.rounds.phase is Phase.VOTING)
        posed = served.votes.rounds.current.posed
        await student.wait_for(lambda: "data-my-vote=''" in box(student), 10)
        await student.send(student.find("GuiButtonGroupMessage", tr._("Your vote")), LETTERS[posed.answer])
        await student.wait_for(lambda: "data-my-vote='" + LETTERS[posed.answer] in box(student), 10)
        await click("Close the vote")
        await eventually(lambda: served.votes.rounds.phase is Phase.CLOSED)
        for label in ("Show the hall the histogram", "Show the arm's answer"):
            button = lead.find("GuiButtonMessage", tr._(label))
            await lead.wait_for(lambda b=button: lead.elements[b].props.get("disabled") is False, 10)
            await click(label)
        await student.wait_for(lambda: "data-vote-answer" in box(student), 10)
        await click("Open the test")
        await student.wait_for(
            lambda: any("data-inventory-item" in e.text for e in student.elements.values()), 10
        )
        await lead.wait_for(
            lambda: any("data-inventory-phase='pre'" in e.text for e in lead.elements.values()), 10
        )
        for page, teacher in ((lead, True), (student, False)):
            mine = own_uuids(served, client_id(served, PSEUDO, teacher))
            shown = [data_out(page.elements[u].props) for u in mine if u in page.elements]
            assert len(shown) >= (20 if teacher else 8)
            found = untranslated(shown)
            assert not found, f"{len(found)} text(s) of the hall shown untranslated:\n" + "\n".join(found)
        await click("Close the test")
        await click("End the round")
        await asyncio.gather(student.close(), lead.close())
        await eventually(lambda: served.lecture.counts() == (0, 0, 0))

    run_async(scenario())
