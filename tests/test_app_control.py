"""The Control tab without a browser: its knobs make the lab's settings, a run shows the lab's own numbers
and joins the comparison table, the identification lab's estimate carries over, bad knobs are explained
and the previous result kept."""

from __future__ import annotations

import re
import time
from dataclasses import replace

import numpy as np
import pytest

import lessons
from app.panels.control.lab import MODEL_LABELS, REFERENCE_LABELS, ControlPanel, _choice
from app.panels.identification.lab import TRAJECTORY_LABELS, IdentificationPanel
from dynamics.control import CONTROLLERS
from dynamics.lab.control import run_lab
from tests.support.waiting import until


def finish(panel, timeout: float = 60.0) -> None:
    until(lambda: not panel.busy and not panel.gui_run.disabled, timeout)
    assert not panel.busy and not panel.gui_run.disabled, "the run did not finish"


@pytest.fixture
def control(view) -> ControlPanel:
    panel = view.control
    finish(panel)
    panel.stop()
    panel.gui_reference.value = REFERENCE_LABELS["sinusoid"]  # no trajectory to design
    panel.gui_duration.value = 2.0
    panel.gui_model.value = MODEL_LABELS["true"]
    panel.gui_controller.value = CONTROLLERS["computed_torque"]
    panel.gui_omega.value, panel.gui_zeta.value = "100", "1"
    panel.gui_saturation.value, panel.gui_counts.value, panel.gui_percent.value = "none", "0", "20"
    panel.gui_own_gains.value = False
    return panel


def rms_in_table(panel: ControlPanel, run: int) -> list[float]:
    row = re.search(rf'data-run="{run}".*?data-rms-error="([^"]+)"', panel.gui_history.content)
    assert row, panel.gui_history.content
    return [float(x) for x in row.group(1).split(",")]


def test_a_run_shows_the_labs_own_numbers_and_joins_the_table(control):
    before = control._count
    control.gui_controller.value = CONTROLLERS["pd"]
    control.start()
    finish(control)
    settings, arm, estimate = control.settings()
    expected = run_lab(settings, estimate, arm)
    np.testing.assert_allclose(rms_in_table(control, before + 1), expected.rms_error, rtol=1e-5)
    control.gui_controller.value = CONTROLLERS["computed_torque"]
    control.start()
    finish(control)
    pd, ct = rms_in_table(control, before + 1), rms_in_table(control, before + 2)  # both rows kept
    assert max(ct) < min(pd) / 100
    assert "Done" in control.message.text and "computed torque" in control.gui_summary.content


def test_the_run_plays_in_the_scene_with_the_ghost_of_the_reference(control, view):
    control.start()
    finish(control)
    time.sleep(0.4)  # pause: the run plays a moment in the scene
    control.pause()
    assert control.ghost.root.visible
    q = np.array(view.session.state.q)
    run = control.result
    i = int(np.argmin(np.abs(run.q - q).sum(axis=1)))
    np.testing.assert_allclose(run.q[i], q, atol=1e-12)  # the arm shows a state of the run
    t, e1, e2, cursor = control.gui_error.data  # mrad, two extra samples and a cursor series at the clock
    keep = cursor < 0
    np.testing.assert_allclose(e1[keep], 1e3 * np.interp(t[keep], run.t, run.error[:, 0]), atol=1e-9)
    np.testing.assert_allclose(e2[keep], 1e3 * np.interp(t[keep], run.t, run.error[:, 1]), atol=1e-9)
    assert (cursor >= 0).sum() == 2
    view.apply(view.session.state)  # taking the arm back hides the ghost
    assert not control.ghost.root.visible


@pytest.mark.parametrize(
    ("knob", "text", "message"),
    [
        ("gui_omega", "0", "ω must be a natural frequency in (0, 10000] rad/s, got 0"),
        ("gui_zeta", "-1", "ζ must be a damping ratio"),
        ("gui_saturation", "0, 1", "saturation must be two positive torques"),
        ("gui_saturation", "3", "torque limits: type two numbers"),
        ("gui_percent", "many", "perturbation: 'many' is not a number"),
        ("gui_counts", "-5", "encoder must be between 0 and 1e+09"),
        ("gui_robot", "<b>1</b>", "robot seed: '<b>1</b>' is not a number"),
    ],
)
def test_bad_knobs_are_explained_and_the_previous_result_kept(control, knob, text, message):
    control.start()
    finish(control)
    table, summary = control.gui_history.content, control.gui_summary.content
    getattr(control, knob).value = text
    control.start()
    assert message in control.message.text
    assert "<b>" not in control.message.handle.content  # shown as text, never as markup
    assert not control._lock.locked()
    assert control.gui_history.content == table and control.gui_summary.content == summary
    getattr(control, knob).value = {"gui_robot": "0", "gui_zeta": "1", "gui_omega": "100"}.get(knob, "0")


def test_negative_gains_are_refused(control):
    control.gui_own_gains.value = True
    control.gui_kp.value, control.gui_kv.value = "-1, 2", "1, 1"
    control.start()
    assert "Kp must be two gains between 0" in control.message.text


def test_the_identified_model_needs_an_estimate_first(control):
    control._estimate = None
    control.gui_model.value = MODEL_LABELS["identified"]
    control.start()
    assert "no estimate yet: run the identification lab" in control.message.text


def test_the_identification_labs_estimate_carries_over(control, view):
    lab: IdentificationPanel = view.identification
    lab.gui_kind.value = TRAJECTORY_LABELS["random"]
    lab.gui_duration.value = 4.0
    lab.gui_seed.value = lab.gui_robot_seed.value = "3"
    lab._start(design_only=False)
    finish(lab)
    assert not lab.gui_to_control.disabled
    lab._hand_over()
    assert "Carried over" in lab.notice.text
    assert control.gui_model.value == MODEL_LABELS["identified"] and control.gui_robot.value == "3"
    assert "identified (seed 3)" in control.estimate_notice.text
    control.start()
    finish(control)
    assert 'data-model="identified (seed 3)"' in control.gui_history.content
    model, truth, _ = control._estimate
    np.testing.assert_array_equal(model.K, lab.result.estimate.K)  # the estimate as it is
    assert truth == lab.result.truth


def test_an_estimate_no_arm_could_have_is_refused_on_the_page(control, view):
    lab = view.identification
    if lab.result is None:
        lab.gui_kind.value = TRAJECTORY_LABELS["random"]
        lab.gui_duration.value = 4.0
        lab._start(design_only=False)
        finish(lab)
    r = lab.result
    K = r.estimate.K.copy()
    K[r.names.index("zz2")] = -0.01
    bad = replace(r, estimate=replace(r.estimate, K=K))
    kept = control._estimate
    message = control.use_estimate(bad)
    assert "not physically possible" in message and "H(q) is not positive definite" in message
    assert control._estimate is kept


def test_a_lessons_setup_sets_the_knobs_and_runs(control, view):
    setup = next(s for s in lessons.lesson("control").controls if s.parameter == "Ja")
    view.lessons.set_control(setup)
    finish(control)
    assert control.gui_controller.value == CONTROLLERS["computed_torque"]
    assert control.gui_model.value == MODEL_LABELS["perturbed"]
    assert 'data-model="Ja +20 %"' in control.gui_history.content


def test_a_value_the_page_does_not_offer_is_refused():
    with pytest.raises(ValueError, match="not one of the options"):
        _choice("controller", "pid", CONTROLLERS)


def test_an_estimate_from_the_appendixs_arm_carries_that_arm_over(control, view):
    from app.panels.identification.lab import TRUE_MODEL_LABELS
    from dynamics.model.four_solids import FourSolidArm

    lab = view.identification
    lab.gui_kind.value = TRAJECTORY_LABELS["random"]
    lab.gui_duration.value = 4.0
    lab.gui_true_model.value = TRUE_MODEL_LABELS["appendix"]
    try:
        lab._start(design_only=False)
        finish(lab)
        lab._hand_over()
    finally:
        lab.gui_true_model.value = TRUE_MODEL_LABELS["note"]
    _, arm, _ = control._estimate
    assert isinstance(arm, FourSolidArm) and "four solids" in control.estimate_notice.text
    control.start()
    finish(control)
    assert control.result.four_solids and "Done" in control.message.text
    true = run_lab(replace(control.settings()[0], model="true"), None, arm)
    assert control.result.rms_error.max() < 3 * true.rms_error.max()  # the primed estimate as it is
