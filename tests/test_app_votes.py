"""Peer instruction over real websockets: the teacher opens, closes, reveals and resets a round, nobody
else can; a tab's vote counts once per round (a revote replaces it), a closed round's vote and a choice
that does not exist are refused by the server; a follower is sent its own vote only, and the histogram
once the teacher reveals it; the switch matrix and the exported CSV hold the votes cast."""

from __future__ import annotations

import asyncio
import csv
import html
import io
import re

import pytest

from app.votes.hall import ASK_SHOWN
from app.votes.inventory_run import PHASE_NAMES, InventoryRun
from app.votes.rounds import LETTERS, Phase
from lessons import inventory
from tests.benchmarks.load import ready_client
from tests.support.aio import run_async
from tests.support.hall import base, lecture
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
TOKEN = "votes-test-token-Qm41zT8"


@pytest.fixture(scope="module")
def served():
    yield from lecture(TOKEN)


def element(client: ViserClient, kind: str, label: str) -> str:
    return client.find(kind, label)


def box_text(client: ViserClient) -> str:
    """What a student's voting box shows (its HTML, inside the folder "Concept question")."""
    return client.elements[client.find("GuiHtmlMessage", contains="data-round")].text


def visible(client: ViserClient, kind: str, label: str) -> bool:
    return client.elements[client.find(kind, label)].props.get("visible") is True


def count_shown(lead: ViserClient) -> int:
    """The number of votes the teacher's panel shows for the vote now."""
    text = lead.elements[lead.find("GuiHtmlMessage", contains="data-vote-phase")].text
    found = re.search(r"data-vote-count='(\d+)'", text)
    return int(found.group(1)) if found else -1


def refusals(app, why: str) -> int:
    return sum(1 for _, _, w in app.gate.recent if w == why)


def test_a_whole_round_over_websockets(served):
    downloads: list[dict] = []

    async def scenario() -> None:
        lead = await ready_client(f"{base(served)}/teach/{TOKEN}")
        students = [await ready_client(base(served)) for _ in range(3)]
        lead.on_message = lambda m: downloads.append(m) if "FileTransfer" in m.get("type", "") else None
        open_ = element(lead, "GuiButtonMessage", "Open the vote")
        close = element(lead, "GuiButtonMessage", "Close the vote")
        everyone: list[list[dict]] = [[] for _ in students]  # what each student was sent from here on
        for s, sent in zip(students, everyone, strict=True):
            s.on_message = sent.append
        # Only the teacher's page holds the round's controls; a student's crafted click on them is
        # dropped: no GUI of that tab holds the button.
        for s in students:
            assert "Open the vote" not in [e.props.get("label") for e in s.elements.values()]
            await s.send(open_, True)
        await asyncio.sleep(0.5)  # pause: time for a wrongly accepted click to take effect
        assert served.votes.rounds.current is None
        # Student 2 explores on its own: it votes all the same.
        await students[2].send(students[2].find("GuiButtonMessage", "Explore on my own"), True)
        await eventually(lambda: len(served.lecture.explorers()) == 1)
        assert lead.elements[lead.find("GuiDropdownMessage", "Question")].value == ASK_SHOWN
        await lead.send(open_, True)
        await eventually(lambda: served.votes.rounds.phase is Phase.VOTING)
        posed = served.votes.rounds.current.posed
        right, wrong = LETTERS[posed.answer], LETTERS[(posed.answer + 1) % len(posed.choices)]
        for s in students:  # each one is shown the question at once, its vote still to come
            await s.wait_for(lambda s=s: visible(s, "GuiButtonGroupMessage", "Your vote"), 10)
            assert html.escape(posed.prompt) in box_text(s) and "data-my-vote=''" in box_text(s)
        for s in students:  # nor can a student close the round
            await s.send(close, True)
        await asyncio.sleep(0.3)  # pause: time for a wrongly accepted click to take effect
        assert served.votes.rounds.phase is Phase.VOTING
        votes = [element(s, "GuiButtonGroupMessage", "Your vote") for s in students]
        # Student 0 votes wrong and changes its mind: counted once, its last choice.
        await students[0].send(votes[0], wrong)
        await students[0].wait_for(lambda: f"data-my-vote='{wrong}'" in box_text(students[0]), 10)
        await students[0].send(votes[0], right)
        await students[1].send(votes[1], right)
        await students[2].send(votes[2], wrong)
        await lead.wait_for(lambda: count_shown(lead) == 3, 10)
        # A choice that does not exist: refused by the gate (not one of the options), not counted.
        before = refusals(served, "not one of the options")
        await students[2].send(votes[2], "Z")
        await eventually(lambda: refusals(served, "not one of the options") == before + 1)
        assert served.votes.rounds.counts() == (3, 0)
        for s, c in zip(students, (right, right, wrong), strict=True):
            await s.wait_for(lambda s=s, c=c: f"data-my-vote='{c}'" in box_text(s), 10)
        # Before the reveal no student was sent the counts, nor another's vote.
        for i, sent in enumerate(everyone):
            text = contents(sent)
            assert "data-histogram" not in text and "data-count" not in text
            mine = {0: {wrong, right}, 1: {right}, 2: {wrong}}[i]
            assert set(re.findall(r"data-my-vote='([A-Z])'", text)) == mine
        # Closed: a vote is refused (its buttons are hidden), the teacher reveals the histogram.
        await lead.send(close, True)
        await eventually(lambda: served.votes.rounds.phase is Phase.CLOSED)
        await students[1].wait_for(lambda: not visible(students[1], "GuiButtonGroupMessage", "Your vote"), 10)
        hidden_before = refusals(served, "hidden")
        await students[1].send(votes[1], wrong)
        await eventually(lambda: refusals(served, "hidden") == hidden_before + 1)
        tabs = _tabs(served, students)
        first = (right, right, wrong)
        cast = {t.id: LETTERS.index(c) for t, c in zip(tabs, first, strict=True)}
        assert served.votes.rounds.current.first == cast
        await lead.send(element(lead, "GuiButtonMessage", "Show the hall the histogram"), True)
        expected = f'data-choice="{right}" data-count="2"'
        for s in students:
            await s.wait_for(lambda s=s: expected in box_text(s), 10)
        # Discuss, then revote: 0 right -> wrong, 1 right -> right, 2 wrong -> right; a tab joining now votes.
        await lead.send(element(lead, "GuiButtonMessage", "Discuss with your neighbour, then revote"), True)
        await eventually(lambda: served.votes.rounds.phase is Phase.REVOTING)
        late = await ready_client(base(served))
        await late.wait_for(lambda: visible(late, "GuiButtonGroupMessage", "Your vote"), 10)
        assert html.escape(posed.prompt) in box_text(late)
        for s, v, c in zip([*students, late], [*votes, None], (wrong, right, right, right), strict=True):
            await s.wait_for(lambda s=s: visible(s, "GuiButtonGroupMessage", "Your vote"), 10)
            await s.send(v or element(s, "GuiButtonGroupMessage", "Your vote"), c)
        await lead.wait_for(lambda: count_shown(lead) == 4, 10)
        await lead.send(close, True)
        switches = lead.find("GuiHtmlMessage", contains="data-vote-phase")
        await lead.wait_for(lambda: "data-switches" in lead.elements[switches].text, 10)
        shown = lead.elements[switches].text
        # Of the three who voted twice: one stayed right, one went wrong -> right, one right -> wrong.
        assert 'data-rr="1" data-wr="1" data-rw="1" data-ww="0"' in shown
        assert "data-share-before='67 %' data-share-after='75 %'" in shown
        await lead.send(element(lead, "GuiButtonMessage", "Show the arm's answer"), True)
        for s in students:
            await s.wait_for(lambda s=s: "data-vote-answer" in box_text(s), 10)
            assert html.escape(posed.evidence) in box_text(s)
        # The CSV: every vote, anonymous (the tabs' random ids, not their connection numbers).
        await lead.send(element(lead, "GuiButtonMessage", "Download the round (CSV)"), True)
        await eventually(lambda: any(m["type"] == "FileTransferPart" for m in downloads))
        content = b"".join(m["content"] for m in downloads if m["type"] == "FileTransferPart").decode()
        rows = list(csv.DictReader(io.StringIO(content)))
        ids = {t.id for t in _tabs(served, [*students, late])}
        assert {r["voter"] for r in rows} == ids and len(rows) == 3 + 4
        third = sorted((r["vote"], r["choice"]) for r in rows if r["voter"] == tabs[2].id)
        assert third == [("first", wrong), ("revote", right)]
        assert all(re.fullmatch("[0-9a-f]{12}", i) for i in ids)
        # Reset: the boxes go away.
        await lead.send(element(lead, "GuiButtonMessage", "End the round"), True)
        for s in students:
            await s.wait_for(lambda s=s: not visible(s, "GuiFolderMessage", "Concept question"), 10)
        await asyncio.gather(*(s.close() for s in [*students, late]), lead.close())

    run_async(scenario())


def contents(messages: list[dict]) -> str:
    """Every HTML content in these messages (created or updated), joined."""
    out = []
    for m in messages:
        for key in ("props", "updates"):
            part = m.get(key)
            if isinstance(part, dict) and "content" in part:
                out.append(str(part["content"]))
    return "\n".join(out)


def _tabs(app, clients: list[ViserClient]):
    """The votes' record of each client, in the clients' order (matched by the vote box's uuid)."""
    by_uuid = {t.ui["vote"]._impl.uuid: t for t in app.votes.tabs(teacher=False)}
    return [by_uuid[c.find("GuiButtonGroupMessage", "Your vote")] for c in clients]


def test_the_inventory_pre_and_post_in_the_hall(served, monkeypatch):
    monkeypatch.setattr(served.votes, "inventory", InventoryRun(inventory.items()[:3]))  # a few: bounded
    items = served.votes.inventory.items
    downloads: list[dict] = []

    async def take(s: ViserClient, phase: str, right: bool) -> None:
        """Answer every item as the page shows it, one after the other."""
        for item in items:
            shows = f"data-inventory-item='{item.id}' data-phase='{phase}'"
            await s.wait_for(lambda shows=shows: shows in _item(s), 10)
            pick = item.answer if right else (item.answer + 1) % len(item.choices)
            await s.send(s.find("GuiButtonGroupMessage", "Your answer"), LETTERS[pick])
        await s.wait_for(lambda: f"data-inventory-done='{phase}'" in _item(s), 10)

    async def scenario() -> None:
        lead = await ready_client(f"{base(served)}/teach/{TOKEN}")
        lead.on_message = lambda m: downloads.append(m) if "FileTransfer" in m.get("type", "") else None
        students = [await ready_client(base(served)) for _ in range(2)]
        port = served.server.get_port()
        # The teacher's own panel may arrive after the hall's page (on a busy machine, well after).
        await lead.wait_for(lambda: any("data-students-qr" in e.text for e in lead.elements.values()), 20)
        qr = lead.elements[lead.find("GuiHtmlMessage", contains="data-students-qr")].text
        assert f"http://127.0.0.1:{port}/" in qr and "<svg" in qr  # the address the teacher's page came from
        for s in students:  # a student cannot open the test
            await s.send(lead.find("GuiButtonMessage", "Open the test"), True)
        await asyncio.sleep(0.3)  # pause: time for a wrongly accepted click to take effect
        assert served.votes.inventory.phase is None
        phase = lead.find("GuiDropdownMessage", "Test")
        (mine,) = [t for t in served.votes.tabs(teacher=True) if t.ui["phase"]._impl.uuid == phase]
        for name, rights in (("pre", (True, False)), ("post", (True, True))):
            await lead.send(phase, PHASE_NAMES[name])  # the teacher's dropdown shows the phase's name
            await eventually(lambda name=name: mine.ui["phase"].value == PHASE_NAMES[name])
            await lead.send(lead.find("GuiButtonMessage", "Open the test"), True)
            await asyncio.gather(*(take(s, name, r) for s, r in zip(students, rights, strict=True)))
            await lead.send(lead.find("GuiButtonMessage", "Close the test"), True)
            await eventually(lambda: served.votes.inventory.phase is None)
        counts = lead.find("GuiHtmlMessage", contains="data-inventory-phase")
        # One right on every item, the other wrong, then both right: 50 % -> 100 %, ⟨g⟩ = 1. Waited for,
        # not read once: the pre-test's result is already shown while the post-test's last answer travels.
        result = "data-pre-mean='50 %' data-post-mean='100 %' data-gain='1.00'"
        await lead.wait_for(lambda: result in lead.elements[counts].text, 10)
        _, pre, post = mine.ui["inv_plot"].data
        assert pre.tolist() == [50.0] * (len(items) + 1) and post.tolist() == [100.0] * (len(items) + 1)
        await lead.send(lead.find("GuiButtonMessage", "Download the answers (CSV)"), True)
        await eventually(lambda: any(m["type"] == "FileTransferPart" for m in downloads))
        text = b"".join(m["content"] for m in downloads if m["type"] == "FileTransferPart").decode()
        assert text.splitlines()[0] == "student,phase,item,choice"
        rows = inventory.read_csv_text(text)  # the inventory's own reader takes it as it is
        assert len(rows) == 4 * len(items) and {r.student for r in rows} == {
            t.id for t in _tabs(served, students)
        }
        assert inventory.score(rows, items)["gain"] == 1.0
        forget = lead.find("GuiButtonMessage", "Forget every answer (a new class)")
        await students[0].send(forget, True)  # not a student's to press
        await asyncio.sleep(0.3)  # pause: time for a wrongly accepted click to take effect
        assert len(served.votes.inventory.rows()) == 4 * len(items)
        await lead.send(forget, True)
        await eventually(lambda: served.votes.inventory.rows() == [])
        await asyncio.gather(*(s.close() for s in students), lead.close())

    run_async(scenario())


def _item(client: ViserClient) -> str:
    try:
        return client.elements[client.find("GuiHtmlMessage", contains="data-inventory")].text
    except KeyError:
        return ""
