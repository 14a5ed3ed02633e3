"""The numbers and sliders reach a new tab before a capture request that holds the rest back in the page
until it has painted them (app.serving.first_paint); the page's answer is let in, a crafted big one is not."""

from __future__ import annotations

import pytest

from app.serving.first_paint import MAX_ANSWER_BYTES
from tests.benchmarks.load import HEAVY_BUTTONS, TORQUE_TABLE
from tests.support.aio import run_async
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually

pytestmark = pytest.mark.filterwarnings("ignore:Queued a .* on a closed connection:UserWarning")


def _index(messages: list[dict], match) -> int:
    return next(i for i, m in enumerate(messages) if match(m))


def _content(m: dict) -> str:
    """An HTML element's content, as created or as updated."""
    return str(m.get("props", {}).get("content", "")) + str(m.get("updates", {}).get("content", ""))


def test_the_numbers_and_sliders_come_before_the_capture_and_the_rest_after(served):
    messages: list[dict] = []

    async def main():
        client = ViserClient(f"ws://127.0.0.1:{served.server.get_port()}", on_message=messages.append)
        await client.connect()
        try:
            await client.wait_for(
                lambda: any(m.get("props", {}).get("label") == HEAVY_BUTTONS["run"] for m in messages), 60
            )
        finally:
            await client.close()

    run_async(main())
    captures = [i for i, m in enumerate(messages) if m["type"] == "GetRenderRequestMessage"]
    assert len(captures) == 1, "one capture, between the first batch and the rest"
    (capture,) = captures
    table = _index(messages, lambda m: TORQUE_TABLE in _content(m))
    slider = _index(messages, lambda m: m.get("props", {}).get("label") == "θ1 [deg]")
    arm = _index(messages, lambda m: str(m.get("name", "")).startswith("/arm"))
    lab = _index(messages, lambda m: m.get("props", {}).get("label") == HEAVY_BUTTONS["run"])
    assert table < capture and slider < capture
    assert capture < arm and capture < lab
    request = messages[capture]
    assert request["width"] * request["height"] <= 64  # a few pixels: the page's capture costs nothing


@pytest.mark.parametrize(
    ("payload", "refused"), [(b"\xff\xd8" + b"\0" * 600, False), (b"\0" * (MAX_ANSWER_BYTES + 1), True)]
)
def test_a_capture_answer_is_let_in_when_small_and_refused_when_big(served, payload, refused):
    before = served.gate.refused["GetRenderResponseMessage"]

    async def main():
        client = ViserClient(f"ws://127.0.0.1:{served.server.get_port()}")
        await client.connect()
        try:
            await client.wait_for(lambda: bool(client.elements), 60)
            await client.send_raw(
                {"type": "GetRenderResponseMessage", "payload": payload, "render_uuid": "x"}
            )
            await client.send_raw({"type": "ShareUrlRequest"})  # refused after it: the gate has read both
            await eventually(lambda: served.gate.refused["ShareUrlRequest"] > 0)
        finally:
            await client.close()

    served.gate.refused["ShareUrlRequest"] = 0
    run_async(main())
    assert (served.gate.refused["GetRenderResponseMessage"] > before) == refused
