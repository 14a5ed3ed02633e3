"""The identification lab in the real page: the shipped real-robot recording is loaded and identified,
and the estimate the page shows is the library's; a bad upload is explained and an oversized one
refused while it arrives."""

from __future__ import annotations

import pytest

from app.panels.identification.recording import UPLOAD_BYTES
from dynamics.identification.double_pendulum import CONSTANTS, RECORDINGS
from dynamics.identification.recording import RecordingConfig, identify_recording, read_recording

from .conftest import ARTIFACTS


def test_the_lab_identifies_the_shipped_real_robot_recording(open_page):
    page = open_page()
    page.get_by_role("tab", name="Identification lab").click()
    page.get_by_text("6. Your own data, and a real robot").click()
    page.get_by_role("button", name="Load the real-robot example").click()
    page.wait_for_selector("[data-recording]", timeout=30_000)
    page.wait_for_selector("text=Recording identified", timeout=30_000)
    expected = identify_recording(read_recording(RECORDINGS["trajectory_00"]), RecordingConfig(**CONSTANTS))
    shown = float(page.locator('[data-recording-estimate="mx2"]').inner_text())
    assert shown == pytest.approx(expected.estimate.K[expected.names.index("mx2")], rel=1e-4)
    assert "condition number" in page.locator("[data-recording]").locator("xpath=..").inner_text()
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "lab-real-robot.png"), full_page=True)


SAW_SUCCESS = """() => {
    for (const style of document.querySelectorAll("style")) {  // the notifications shown again: the toast's
        if (style.textContent.includes("mantine-Notifications-root")) style.remove();
    }
    window.__sawSuccess = false;
    const look = () => {
        if (document.body.innerText.includes("File uploaded successfully")) window.__sawSuccess = true;
    };
    new MutationObserver(look).observe(document.body, {childList: true, subtree: true, characterData: true});
}"""


def test_a_refused_upload_is_said_beside_its_button_and_never_called_a_success(open_page):
    """viser's toast said "File uploaded successfully." for a refused file while the refusal showed 600 px
    above the button, off-screen; and the previous "Recording identified" stayed. Now the outcome is in
    the viewport next to the button, the toast never shows, the last result is gone; an oversized file
    is refused as it starts, in the same place."""
    page = open_page()
    page.get_by_role("tab", name="Identification lab").click()
    page.get_by_text("6. Your own data, and a real robot").click()
    page.get_by_role("button", name="Load the real-robot example").click()
    page.wait_for_selector("[data-recording]", timeout=90_000)
    button = page.get_by_role("button", name="Upload a recording (CSV)")
    button.scroll_into_view_if_needed()  # where a student is when they press it
    page.evaluate(SAW_SUCCESS)
    upload = page.locator("input[type=file]").first
    upload.set_input_files(
        files=[{"name": "mine.csv", "mimeType": "text/csv", "buffer": b"t_s,q1_rad\n0,1\n"}]
    )
    said = page.locator(".idm-notice", has_text="mine.csv was not used: missing column(s) q2_rad")
    said.first.wait_for(timeout=30_000)
    text = near(page, said, button).inner_text()
    assert "θ1 from the horizontal" in text and "radians" in text and "--csv" not in text
    assert page.locator("[data-recording]").count() == 0  # the example's result went with the failure
    assert not page.evaluate("window.__sawSuccess")
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "lab-refused-upload.png"))
    big = b"0" * (UPLOAD_BYTES + 1000)
    upload.set_input_files(files=[{"name": "huge.csv", "mimeType": "text/csv", "buffer": big}])
    said = page.locator(".idm-notice", has_text="huge.csv is 5.0 MB; this button takes at most 5 MB")
    said.first.wait_for(timeout=60_000)
    near(page, said, button)
    assert button.is_enabled()  # the page's upload ended: the student can choose another file
    assert not page.evaluate("window.__sawSuccess")


def near(page, said, button):
    """The one of ``said`` (the lab's status line repeats it, far above) that is just below ``button``
    (within two lines of text), in the viewport."""
    under = button.bounding_box()
    assert under is not None
    boxes = [(i, b) for i in range(said.count()) if (b := said.nth(i).bounding_box()) is not None]
    i, box = min(boxes, key=lambda ib: abs(ib[1]["y"] - under["y"]))
    height = page.viewport_size["height"]
    assert box["y"] >= 0 and box["y"] + box["height"] <= height, (box, height)
    assert 0 <= box["y"] - (under["y"] + under["height"]) <= 60, (box, under)
    return said.nth(i)
