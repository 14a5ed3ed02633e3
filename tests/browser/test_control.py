"""The Control tab in the real page: the identification lab's estimate carries over, a run completes,
the comparison table shows its RMS errors beside the true model's, and the ghost of the reference shows."""

from __future__ import annotations

import numpy as np

from tests.support.waiting import until

from .conftest import ARTIFACTS

HISTORY = "[data-control-history]"


def pick(page, label: str, option: str) -> None:
    page.get_by_role("combobox", name=label).click()
    page.get_by_role("option", name=option, exact=True).click()
    page.wait_for_function(
        "([l, o]) => [...document.querySelectorAll('input')].some(i => i.value === o)", arg=[label, option]
    )


def rms_of(page, model: str) -> list[float]:
    cell = page.locator(f'{HISTORY} tr:has(td[data-model="{model}"]) td[data-rms-error]').first
    return [float(x) for x in cell.get_attribute("data-rms-error").split(",")]


def test_a_run_with_the_identified_estimate_joins_the_table(open_page, served):
    known = set(served.views)
    page = open_page()
    until(lambda: set(served.views) - known, timeout=10)
    view = served.views[(set(served.views) - known).pop()]

    page.get_by_role("tab", name="Identification lab").click()
    pick(page, "trajectory", "random Fourier series")  # seconds faster than designing one
    page.get_by_role("button", name="Run the identification").click()
    page.wait_for_selector("text=Done. Change a knob", timeout=60_000)
    page.get_by_role("button", name="Use this estimate in the control lab").click()
    page.wait_for_selector("text=Carried over", timeout=10_000)

    page.get_by_role("tab", name="Control").click()
    page.wait_for_selector("text=Estimate carried over")
    assert page.get_by_role("combobox", name="model").input_value().startswith("the identified model")
    pick(page, "reference", "a sinusoid per joint")
    page.get_by_role("button", name="Run", exact=True).click()
    page.wait_for_selector(f'{HISTORY} td[data-model="identified (seed 0)"]', timeout=60_000)
    identified = rms_of(page, "identified (seed 0)")
    np.testing.assert_allclose(identified, view.control.result.rms_error, rtol=1e-5)  # the run's own

    page.wait_for_function(  # the arm plays the run, its ghost beside it
        "() => { const g = window.__viserMutable.nodeRefFromName['/ghost']; return g && g.visible; }",
        timeout=10_000,
    )
    pick(page, "model", "the true model")
    page.get_by_role("button", name="Run", exact=True).click()
    page.wait_for_selector(f'{HISTORY} td[data-model="true"]', timeout=60_000)
    true = rms_of(page, "true")
    assert max(true) < 1e-4 and all(i <= 3 * t for i, t in zip(identified, true, strict=True)), (
        identified,
        true,
    )
    assert page.locator(f"{HISTORY} td[data-run]").count() == 2  # both runs, side by side
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "control.png"))


def test_a_bad_knob_is_explained_on_the_page(open_page):
    page = open_page()
    page.get_by_role("tab", name="Control").click()
    box = (
        page.locator("label", has_text="ω [rad/s]")
        .locator("xpath=ancestor::div[.//input][1]")
        .locator("input")
    )
    box.first.fill("0")
    page.get_by_role("button", name="Run", exact=True).click()
    page.wait_for_selector("text=ω must be a natural frequency in (0, 10000] rad/s, got 0")
