"""The single-pointer alternatives in the real page (WCAG 2.5.7): a click on a camera button turns the
page's view (the browser reports the new camera back to the server), and a click on a slider's track
moves the slider there, without a drag."""

from __future__ import annotations

import numpy as np

from app.panels.arm.camera import TURN, turned
from app.server import CAMERA
from tests.support.waiting import until


def test_a_click_turns_the_camera_and_a_click_on_a_track_moves_its_slider(open_page, served):
    page = open_page()
    (client,) = served.server.get_clients().values()
    camera = client.camera
    start, look_at = (np.array(v) for v in CAMERA[True])
    assert until(lambda: np.allclose(camera.position, start, atol=1e-3), timeout=10)
    page.get_by_text("Camera", exact=True).click()  # the folder opens
    page.get_by_role("button", name="right", exact=True).click()
    expected = turned(start, look_at, TURN)
    assert until(lambda: np.allclose(camera.position, expected, atol=1e-3), timeout=10), camera.position
    np.testing.assert_allclose(camera.look_at, look_at, atol=1e-3)

    thumb = page.get_by_role("slider").first  # θ1, -180° to 180°
    track = thumb.locator("xpath=ancestor::div[contains(@class, 'mantine-Slider-root')][1]")
    box = track.bounding_box()
    assert box is not None
    page.mouse.click(box["x"] + 0.75 * box["width"], box["y"] + box["height"] / 2)
    assert until(lambda: abs(float(thumb.get_attribute("aria-valuenow") or "nan") - 90.0) <= 10.0, timeout=10)
