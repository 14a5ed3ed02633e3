"""In Chromium: the torques in words reach one persistent polite live region (the client patch copies
the server's words into it), in the page's language; and a page that prefers reduced motion tells the
server so (localStorage, read by the control lab)."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.browser


def test_the_torques_in_words_reach_a_polite_live_region_in_the_pages_language(browser, served):
    context = browser.new_context(viewport={"width": 1400, "height": 900}, reduced_motion="reduce")
    page = context.new_page()
    try:
        page.goto(f"http://127.0.0.1:{served.server.get_port()}/?lang=de")
        page.wait_for_selector('[data-quantity="Gamma1"]', timeout=60_000)
        region = page.locator('[data-live-region][role="status"][aria-live="polite"]')
        assert region.count() == 1 and region.inner_text() == ""  # nothing said until asked
        page.get_by_label("Die Momente in Worten beschreiben (Bildschirmleser)").first.check()
        page.wait_for_function(
            "document.querySelector('[data-live-region]').textContent.length > 0", timeout=30_000
        )
        said = region.text_content() or ""
        assert "Gelenk 1" in said and "Gelenk 2" in said and "N·m" in said, said
        assert page.evaluate("localStorage.getItem('idm2r-reduced-motion')") == "1"
    finally:
        context.close()


# A turn of the camera as the arrow keys make it (rotate with a transition), then one frame's update of
# its controls (1/60 s, camera-controls' own update(delta), so that the machine's frame rate does not
# matter): how far the camera's azimuth still is from where the turn ends (rad).
TURN_LEFT_TO_GO = """() => {
  const c = window.__viserMutable.cameraControl;
  const end = c.azimuthAngle + 0.5;
  c.rotate(0.5, 0, true);
  c.update(1 / 60);
  return Math.abs(end - c.azimuthAngle);
}"""


@pytest.mark.parametrize("motion", ["reduce", "no-preference"])
def test_the_camera_glides_only_if_the_page_accepts_motion(browser, served, motion):
    context = browser.new_context(viewport={"width": 1400, "height": 900}, reduced_motion=motion)
    page = context.new_page()
    try:
        page.goto(f"http://127.0.0.1:{served.server.get_port()}/")
        page.wait_for_selector('[data-quantity="Gamma1"]', timeout=60_000)
        page.wait_for_function("() => window.__viserMutable && window.__viserMutable.cameraControl")
        smooth = 0.0 if motion == "reduce" else 0.05  # s: none, or viser's own
        page.wait_for_function(f"() => window.__viserMutable.cameraControl.smoothTime === {smooth}")
        left = page.evaluate(TURN_LEFT_TO_GO)
        if motion == "reduce":
            assert left < 1e-3, f"the camera still glides ({left:.3g} of 0.5 rad to go after a frame)"
        else:  # viser's smoothing of 0.05 s: a frame of 1/60 s moves a small part of the way
            assert 0.1 < left <= 0.5, left
    finally:
        context.close()
