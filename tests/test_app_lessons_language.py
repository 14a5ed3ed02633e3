"""The Lessons tab checks an answer in the page's language, over a real websocket: a French page's
verdict is the checker's French one (a decimal comma, a typical mistake), the names typed the same."""

from __future__ import annotations

import pytest

import lessons
from app.safe_text import text_html
from app.server import start
from tests.conftest import free_port
from tests.support.aio import run_async
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")


def _exercise_controls(client: ViserClient, quantity: str) -> tuple[str, str, str]:
    """The uuids of the exercise's answer box, its button group (Check first) and its verdict."""
    order = list(client.elements)
    box = next(
        u
        for u in order
        if client.elements[u].kind == "GuiTextMessage"
        and str(client.elements[u].props.get("label", "")).replace(" ", "") == f"{quantity}="
    )
    after = order[order.index(box) + 1 :]
    group = next(u for u in after if client.elements[u].kind == "GuiButtonGroupMessage")
    return box, group, order[order.index(group) + 1]


def test_a_french_page_checks_an_answer_in_french():
    ex = lessons.catalog("fr")[0].exercises[0]  # the lesson the page opens first
    app = start(port=free_port(), language="fr", workers=1, job_processes=False)

    async def scenario() -> None:
        client = ViserClient(f"ws://127.0.0.1:{app.server.get_port()}")
        await client.connect()
        try:
            await eventually(lambda: len(app.views) == 1 and app.views.pending() == 0, timeout=120)
            await client.wait_for(lambda: _has_box(client, ex.quantity), 30)
            box, group, out = _exercise_controls(client, ex.quantity)
            check = client.elements[group].props["options"][0]
            for typed in ("0,5*m2*c2", "-" + lessons.solution(ex.id).text):
                french = lessons.check(ex.id, typed, language="fr")
                assert french.message != lessons.check(ex.id, typed).message
                before = client.elements[out].content_updates
                await client.send(box, typed)
                await client.send(group, check)
                await client.wait_for(lambda n=before: client.elements[out].content_updates > n, 30)
                assert text_html(french.message) in client.elements[out].text, client.elements[out].text
        finally:
            await client.close()

    try:
        run_async(scenario())
    finally:
        app.stop()


def _has_box(client: ViserClient, quantity: str) -> bool:
    try:
        _exercise_controls(client, quantity)
    except StopIteration:
        return False
    return True
