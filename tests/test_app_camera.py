"""The camera without dragging (WCAG 2.5.7) and reduced motion: the buttons move the page's own camera
over a real websocket, each press one step about the point looked at (no glide); the page's preference
for reduced motion is read from its storage, and the control lab then shows a run still."""

from __future__ import annotations

import asyncio
from typing import Any

import numpy as np
import pytest
import viser

from app.i18n import translator
from app.panels.arm.camera import (
    DISTANCE,
    MAX_ELEVATION,
    REDUCED_MOTION_KEY,
    TILT,
    TURN,
    ZOOM,
    CameraButtons,
    elevation,
    prefers_reduced_motion,
    tilted,
    turned,
    zoomed,
)
from app.server import CAMERA, frame_camera
from tests.support.aio import run_async
from tests.support.chromium import free_port
from tests.support.viser_client import CAMERA as CLIENT_CAMERA
from tests.support.viser_client import ViserClient
from tests.support.waiting import eventually, until

POSITION, LOOK_AT = np.array(CLIENT_CAMERA["position"]), np.array(CLIENT_CAMERA["look_at"])


def test_a_turn_keeps_the_distance_and_the_height_and_goes_round_the_vertical():
    p = turned(POSITION, LOOK_AT, TURN)
    d0, d1 = POSITION - LOOK_AT, p - LOOK_AT
    assert np.linalg.norm(d1) == pytest.approx(np.linalg.norm(d0))
    assert d1[2] == pytest.approx(d0[2])
    cos = d0[:2] @ d1[:2] / (np.linalg.norm(d0[:2]) * np.linalg.norm(d1[:2]))
    assert np.arccos(cos) == pytest.approx(TURN)
    assert d0[0] * d1[1] - d0[1] * d1[0] > 0  # counter-clockwise seen from above
    back = turned(p, LOOK_AT, -TURN)
    np.testing.assert_allclose(back, POSITION, atol=1e-12)


def test_a_tilt_raises_the_camera_on_its_sphere_and_never_over_the_top():
    e0 = elevation(POSITION, LOOK_AT)
    p = tilted(POSITION, LOOK_AT, TILT)
    assert elevation(p, LOOK_AT) == pytest.approx(e0 + TILT)
    assert np.linalg.norm(p - LOOK_AT) == pytest.approx(np.linalg.norm(POSITION - LOOK_AT))
    heading = lambda v: np.arctan2(v[1] - LOOK_AT[1], v[0] - LOOK_AT[0])  # noqa: E731
    assert heading(p) == pytest.approx(heading(POSITION))
    for _ in range(30):
        p = tilted(p, LOOK_AT, TILT)
    assert elevation(p, LOOK_AT) == pytest.approx(MAX_ELEVATION)
    for _ in range(60):
        p = tilted(p, LOOK_AT, -TILT)
    assert elevation(p, LOOK_AT) == pytest.approx(-MAX_ELEVATION)


def test_a_zoom_moves_along_the_line_of_sight_within_its_bounds():
    r0 = np.linalg.norm(POSITION - LOOK_AT)
    p = zoomed(POSITION, LOOK_AT, ZOOM)
    assert np.linalg.norm(p - LOOK_AT) == pytest.approx(ZOOM * r0)
    np.testing.assert_allclose(np.cross(p - LOOK_AT, POSITION - LOOK_AT), 0.0, atol=1e-12)
    for _ in range(50):
        p = zoomed(p, LOOK_AT, ZOOM)
    assert np.linalg.norm(p - LOOK_AT) == pytest.approx(DISTANCE[0])
    for _ in range(50):
        p = zoomed(p, LOOK_AT, 1 / ZOOM)
    assert np.linalg.norm(p - LOOK_AT) == pytest.approx(DISTANCE[1])


class StoringClient(ViserClient):
    """A page whose localStorage holds ``stored`` (the client patch's entries), and that keeps every
    camera message the server sends it."""

    def __init__(self, url: str, stored: dict[str, str] | None = None) -> None:
        super().__init__(url)
        self.stored = stored or {}
        self.camera_messages: list[dict[str, Any]] = []

    async def _handle(self, message: dict[str, Any], now: float) -> None:
        kind = message.get("type", "")
        if kind.startswith("SetCamera"):
            self.camera_messages.append(message)
        if kind == "LocalStorageGetItemRequestMessage":
            await self.send_raw(
                {
                    "type": "LocalStorageGetItemResponseMessage",
                    "value": self.stored.get(message["key"]),
                    "error": None,
                    "request_uuid": message["request_uuid"],
                }
            )
            return
        await super()._handle(message, now)


@pytest.fixture(scope="module")
def server():
    s = viser.ViserServer(port=free_port(), verbose=False)
    built: dict[int, CameraButtons] = {}
    s.on_client_connect(
        lambda c: built.setdefault(c.client_id, CameraButtons(c.gui, frame_camera, tr=translator("de")))
    )
    yield s, built
    s.stop()


def last(messages: list[dict[str, Any]], kind: str) -> np.ndarray:
    found = [m for m in messages if m["type"] == kind]
    assert found, f"no {kind}"
    m = found[-1]
    return np.array(m.get("position", m.get("look_at")))


def test_the_buttons_move_the_pages_own_camera_one_step_each_in_the_pages_language(server):
    s, built = server

    async def pressed() -> None:
        page, other = (
            StoringClient(f"ws://127.0.0.1:{s.get_port()}"),
            StoringClient(f"ws://127.0.0.1:{s.get_port()}"),
        )
        await page.connect()
        await other.connect()
        try:
            await page.wait_for(
                lambda: any(e.props.get("label") == "Drehen" for e in page.elements.values()), 20
            )
            turn = page.find("GuiButtonGroupMessage", label="Drehen")
            assert list(page.elements[turn].props["options"]) == ["nach links", "nach rechts"]
            zoom = page.find("GuiButtonGroupMessage", label="Zoom")
            await eventually(lambda: len(built) == 2, timeout=20)
            await page.send(turn, "nach rechts")
            await page.wait_for(lambda: len(page.camera_messages) >= 2, 10)
            np.testing.assert_allclose(
                last(page.camera_messages, "SetCameraPositionMessage"),
                turned(POSITION, LOOK_AT, TURN),
                atol=1e-9,
            )
            np.testing.assert_allclose(
                last(page.camera_messages, "SetCameraLookAtMessage"), LOOK_AT, atol=1e-9
            )
            n = len(page.camera_messages)
            await page.send(zoom, "näher")
            await page.wait_for(lambda: len(page.camera_messages) > n + 1, 10)
            expected = zoomed(turned(POSITION, LOOK_AT, TURN), LOOK_AT, ZOOM)
            np.testing.assert_allclose(
                last(page.camera_messages, "SetCameraPositionMessage"), expected, atol=1e-9
            )
            positions = [m for m in page.camera_messages if m["type"] == "SetCameraPositionMessage"]
            assert len(positions) == 2  # one position a press: a step, not a glide
            front = page.find("GuiButtonMessage", label="Zurück zur Vorderansicht")
            n = len(page.camera_messages)
            await page.send(front, True)
            await page.wait_for(
                lambda: (
                    any(m["type"] == "SetCameraLookAtMessage" for m in page.camera_messages[n:])
                    and len(page.camera_messages) >= n + 2
                ),
                10,
            )
            np.testing.assert_allclose(
                last(page.camera_messages, "SetCameraPositionMessage"), CAMERA[True][0], atol=1e-9
            )
            assert other.camera_messages == []  # the other page's view is its own
        finally:
            await page.close()
            await other.close()

    run_async(pressed())


@pytest.mark.parametrize(
    ("stored", "expected"),
    [({REDUCED_MOTION_KEY: "1"}, True), ({REDUCED_MOTION_KEY: "0"}, False), ({}, False)],
)
def test_the_pages_preference_for_reduced_motion_is_read_from_its_storage(server, stored, expected):
    s, _ = server

    async def read() -> bool:
        page = StoringClient(f"ws://127.0.0.1:{s.get_port()}", stored)
        await page.connect()
        try:
            await eventually(lambda: len(s.get_clients()) >= 1, timeout=20)
            client = max(s.get_clients().values(), key=lambda c: c.client_id)
            return await asyncio.to_thread(prefers_reduced_motion, client.local_storage)
        finally:
            await page.close()

    assert run_async(read()) is expected
    assert prefers_reduced_motion(None) is False


def test_a_page_that_prefers_reduced_motion_gets_a_run_shown_still_at_its_start(view):
    from app.panels.control.lab import MODEL_LABELS, REFERENCE_LABELS
    from dynamics.control import CONTROLLERS

    control = view.control
    until(lambda: not control.busy, 60)
    control.stop()
    control.gui_reference.value = REFERENCE_LABELS["sinusoid"]
    control.gui_duration.value = 2.0
    control.gui_model.value = MODEL_LABELS["true"]
    control.gui_controller.value = CONTROLLERS["computed_torque"]
    control._reduced_motion = lambda: True
    try:
        control.start()
        assert until(lambda: not control.busy and not control.gui_run.disabled, 60)
        run = control.result
        assert run is not None and not control.player.playing
        assert "reduced motion" in control.message.text and "Play the run again" in control.message.text
        np.testing.assert_allclose(view.session.state.q, run.q[0], atol=1e-12)  # still, at its first instant
        assert control.ghost.root.visible
        control.play()  # asked for: it plays
        assert until(lambda: control.player.playing, 10)
    finally:
        control._reduced_motion = lambda: False
        control.stop()


def test_neither_player_moves_the_camera(served):
    """The motion and the control lab's replay drive the arm, never the page's camera (real websocket)."""

    async def played() -> None:
        page = StoringClient(f"ws://127.0.0.1:{served.server.get_port()}")
        await page.connect()
        try:
            await eventually(lambda: len(served.views) == 1 and served.views.pending() == 0, timeout=120)
            view = served.views[next(iter(served.views))]
            framed = len(page.camera_messages)  # the first framing of the page (none: already framed)
            play = page.find("GuiButtonMessage", label="Play from the current state")
            await page.send(play, True)
            await eventually(lambda: view.motion.player.clock > 0.5, timeout=30)
            view.motion.pause()
            view.control.gui_reference.value = view.control.gui_reference.options[1]  # a sinusoid
            view.control.gui_duration.value = 1.0
            await asyncio.to_thread(view.control.start)
            await eventually(lambda: view.control.player.playing or view.control.result is not None, 60)
            await eventually(lambda: view.control.player.clock > 0.3, timeout=30)
            view.control.stop()
            assert page.camera_messages[framed:] == []
            turn = page.find("GuiButtonGroupMessage", label="Turn")  # this page does see camera moves
            await page.send(turn, "right")
            await page.wait_for(lambda: len(page.camera_messages) > framed, 10)
        finally:
            await page.close()

    run_async(played())
