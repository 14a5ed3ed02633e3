"""The self-study concept inventory, driven with real websocket messages as a page sends them: a
student takes the pre-test and the post-test, sees their score per topic (computed here from the
answer key independently), downloads their answers as the CSV ``lessons.inventory`` scores; a click
the page could not send (a letter the item lacks, a test that does not exist, an answer for an item
already left) counts nothing and the server keeps serving."""

from __future__ import annotations

import json
import re

import pytest

from app.panels.course.inventory import InventoryPanel, answers_from
from lessons import inventory
from tests.support.aio import run_async
from tests.support.storage import FakeStorage
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually
from tests.test_app_ingress import connect

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")
ITEMS = inventory.items()


def _item_on_page(client: ViserClient) -> str | None:
    for el in client.elements.values():
        found = re.search(r'data-inventory-item="([a-z0-9-]+)"', el.text)
        if found:
            return found.group(1)
    return None


def _buttons(client: ViserClient) -> bool:
    """Whether the page has the item's answer buttons."""
    try:
        client.find("GuiButtonGroupMessage", "Your answer")
    except KeyError:
        return False
    return True


async def take(client: ViserClient, label: str, letters: list[str]) -> None:
    """Start a test and answer every item with the letter given for it, as a page's clicks."""
    await client.send(client.find("GuiButtonGroupMessage", "Take the"), label)
    for item, letter in zip(ITEMS, letters, strict=True):
        # the item's text comes first, its buttons right after (the last item's are removed before it)
        await client.wait_for(lambda item=item: _item_on_page(client) == item.id and _buttons(client), 10)
        await client.send(client.find("GuiButtonGroupMessage", "Your answer"), letter)
    await client.wait_for(lambda: _item_on_page(client) is None, 10)


def _letters(pick: callable) -> list[str]:
    return [pick(k, item) for k, item in enumerate(ITEMS)]


def expected_cells(letters: list[str]) -> dict[str, str]:
    """The page's 'right/total (p %)' per topic, from the answer key, written out here."""
    count: dict[str, list[int]] = {}
    for item, letter in zip(ITEMS, letters, strict=True):
        right = letter != "Skip" and "ABCDEFGH".index(letter) == item.answer
        count.setdefault(item.topic, [0, 0])
        count[item.topic][0] += right
        count[item.topic][1] += 1
    return {t: f"{r}/{n} ({100 * r / n:.0f} %)" for t, (r, n) in count.items()}


def test_a_student_takes_both_tests_sees_the_scores_per_topic_and_downloads_the_csv(served):
    # Pre-test: the right letter on every third item, a wrong one elsewhere, the last item skipped.
    pre = _letters(
        lambda k, i: (
            inventory.letter(i.answer) if k % 3 == 0 else inventory.letter((i.answer + 1) % len(i.choices))
        )
    )
    pre[-1] = "Skip"
    post = _letters(
        lambda k, i: (
            inventory.letter(i.answer) if k % 4 != 1 else inventory.letter((i.answer + 1) % len(i.choices))
        )
    )

    async def main():
        client, view = await connect(served)
        files: list[dict] = []
        client.on_message = lambda m: (
            files.append(m) if m.get("type", "").startswith("FileTransfer") else None
        )
        try:
            await take(client, "pre-test", pre)
            results = client.find("GuiHtmlMessage", contains="data-inventory-results")
            shown = client.elements[results].text
            for topic, cell in expected_cells(pre).items():
                assert re.search(
                    rf"<td>{re.escape(topic)}</td><td>{re.escape(cell)}</td><td>—</td>", shown
                ), topic
            await take(client, "post-test", post)
            shown = client.elements[results].text
            for topic, cell in expected_cells(post).items():
                assert re.search(
                    rf"<td>{re.escape(topic)}</td><td>[^<]+</td><td>{re.escape(cell)}</td>", shown
                )
            assert "not yet validated" in shown
            await client.send(client.find("GuiButtonMessage", "Download my answers (CSV)"), True)
            await eventually(lambda: any(m["type"] == "FileTransferPart" for m in files), 10)
            start = next(m for m in files if m["type"] == "FileTransferStartDownload")
            content = b"".join(m["content"] for m in files if m["type"] == "FileTransferPart").decode()
            assert start["filename"] == f"concept-inventory-{view.inventory.student}.csv"
            rows = inventory.read_csv_text(content)
            sent = {("pre", i.id): x for i, x in zip(ITEMS, pre, strict=True)}
            sent |= {("post", i.id): x for i, x in zip(ITEMS, post, strict=True)}
            assert {(r.phase, r.item): inventory.letter(r.choice) for r in rows} == {
                k: v for k, v in sent.items() if v != "Skip"
            }
            assert {r.student for r in rows} == {view.inventory.student}
            scored = inventory.score(rows)  # the file scores as the CLI does: one student, both tests
            right = sum(inventory.letter(i.answer) == x for i, x in zip(ITEMS, post, strict=True))
            assert scored["post_mean"] == pytest.approx(100 * right / len(ITEMS))
        finally:
            await client.close()

    run_async(main())


def test_clicks_the_page_could_not_send_count_nothing(served):
    async def main():
        client, view = await connect(served)
        try:
            await client.send(client.find("GuiButtonGroupMessage", "Take the"), "pre-test")
            await client.wait_for(lambda: _item_on_page(client) == ITEMS[0].id, 10)
            answer = client.find("GuiButtonGroupMessage", "Your answer")
            for crafted in ("Z", "<b>A</b>", 3, None):  # refused by the gate: not one of the options
                await client.send(answer, crafted)
            await client.send(client.find("GuiButtonGroupMessage", "Take the"), "mid-test")
            await client.send(answer, inventory.letter(ITEMS[0].answer))  # then a real click
            await client.wait_for(lambda: _item_on_page(client) == ITEMS[1].id, 10)
            assert view.inventory.answers["pre"] == {ITEMS[0].id: ITEMS[0].answer}
            assert view.inventory.phase == "pre" and view.inventory.index == 1
            # What the gate lets through, the panel checks again: a stale item, a letter it lacks.
            view.inventory.answer("pre", 0, "A")
            assert "no longer on the page" in view.inventory.notice.text
            view.inventory.answer("pre", 1, "H")
            assert "has the choices" in view.inventory.notice.text
            view.inventory.start("mid-test")
            assert "no such test" in view.inventory.notice.text
            assert (
                view.inventory.answers["pre"] == {ITEMS[0].id: ITEMS[0].answer} and view.inventory.index == 1
            )
            refused = [why for _, kind, why in served.gate.recent if kind == "GuiUpdateMessage"]
            assert sum("not one of the options" in why for why in refused) >= 3  # Z, <b>A</b>, mid-test
            assert sum("expected text" in why for why in refused) >= 2  # 3, None
        finally:
            await client.close()

    run_async(main())


def test_saved_answers_are_checked_when_read_back():
    a, b = ITEMS[0], ITEMS[1]
    dropped: list[str] = []
    data = {
        "student": "s-0123abcd",
        "answers": {
            "pre": {a.id: inventory.letter(a.answer), b.id: "Q", "x": "A"},
            "post": "all right",
            "during": {},
        },
    }
    student, answers = answers_from(data, dropped)
    assert student == "s-0123abcd" and answers == {"pre": {a.id: a.answer}, "post": {}}
    assert dropped == ["an answer of the pre-test", "an answer of the pre-test"]
    dropped = []
    assert answers_from({"student": "<script>", "answers": []}, dropped)[0] is None
    assert dropped == ["the saved id is not one of ours"]


def test_the_answers_saved_in_the_browser_come_back_and_a_test_begun_meanwhile_is_kept(served):
    a, b = ITEMS[0], ITEMS[1]
    saved = {
        "student": "s-00ff00ff",
        "answers": {"pre": {a.id: inventory.letter(a.answer)}, "post": {b.id: inventory.letter(b.answer)}},
    }

    async def main():
        client, view = await connect(served)
        try:
            panel = InventoryPanel(view.inventory.gui)
            panel._storage = FakeStorage(json.dumps(saved))
            panel.start("post-test")  # begun before the browser answered: its answers are not replaced
            panel.answer("post", 0, "Skip")
            panel._restore()
            assert panel.student == "s-00ff00ff"
            assert panel.answers == {"pre": {a.id: a.answer}, "post": {}}
            assert "1/" in panel.gui_results.content  # the restored pre-test is scored on the page
            panel.answer("post", 1, inventory.letter(b.answer))
            assert json.loads(panel._storage.saved)["answers"]["post"] == {b.id: inventory.letter(b.answer)}
            for junk in ("x" * 100_000, "[" * 40_000, 5):
                panel._storage = FakeStorage(junk)
                panel._restore()
                assert "could not be read" in panel.notice.text
        finally:
            await client.close()

    run_async(main())
