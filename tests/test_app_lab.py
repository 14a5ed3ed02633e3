"""The identification tab without a browser: its knobs make the LabConfig, its run shows the pipeline's
own numbers, bad knobs are explained and nothing runs."""

from __future__ import annotations

import json
import math
import re
import time

import numpy as np
import pytest

from app.panels.identification.lab import TRAJECTORY_LABELS, IdentificationPanel
from app.panels.identification.lab_work import lab_job
from app.serving.jobs import JobRunner
from dynamics.identification import run
from tests.support.waiting import until


def finish(lab: IdentificationPanel, timeout: float = 60.0) -> None:
    """Until the job is over and the panel shows it: every button enabled again (they are set one by
    one after the job ends)."""
    deadline = time.monotonic() + timeout

    def idle() -> bool:
        return not lab.busy and not lab.gui_run.disabled and not lab.gui_design.disabled

    until(idle, max(0.0, deadline - time.monotonic()))
    assert idle(), "the lab did not finish"


@pytest.fixture
def lab(view) -> IdentificationPanel:
    lab = view.identification
    finish(lab)
    lab.gui_kind.value = TRAJECTORY_LABELS["random"]  # seconds faster than the optimiser
    lab.gui_duration.value = 4.0
    lab.gui_seed.value = "3"
    lab.gui_cutoff.value = "auto"
    for knob, text in (("gui_robot_seed", "0"), ("gui_counts", "4096"), ("gui_noise1", "0.05")):
        getattr(lab, knob).value = text  # a test before may have left a bad one
    lab.gui_interval.value = "0.03"
    return lab


def test_a_run_shows_the_pipelines_own_estimates(lab):
    lab._start(design_only=False)
    finish(lab)
    config = lab.config()
    expected = run(config, trajectory=lab.trajectory)
    html = lab.gui_results.content
    for name, value in zip(expected.names, expected.estimate.K, strict=True):
        shown = float(re.search(rf'data-estimate="{name}">([-+0-9.e]+)<', html).group(1))
        assert shown == pytest.approx(value, rel=1e-4)
    assert "Done" in lab.notice.text
    base = lab.gui_base_params.content
    assert "= Ja/n1²" in base and "= Ja`" in base and "= MXa`" in base  # pivoted, and the note's order


def test_the_energy_estimator_runs_in_the_tab_beside_the_idm_route(lab):
    lab.gui_estimator.value = "energy"
    try:
        lab._start(design_only=False)
        finish(lab)
        config = lab.config()
        assert config.estimator == "energy"
        expected = run(config, trajectory=lab.trajectory)
        html = lab.gui_results.content
        assert "ENERGY" in html and "IDM (OLS) error %" in html
        for name, value, idm in zip(expected.names, expected.estimate.K, expected.ols.K, strict=True):
            shown = float(re.search(rf'data-estimate="{name}">([-+0-9.e]+)<', html).group(1))
            assert shown == pytest.approx(value, rel=1e-4)
            idm_err = float(re.search(rf'data-idm-error="{name}">([-+0-9.e]+)<', html).group(1))
            true = expected.true_K[expected.names.index(name)]
            assert idm_err == pytest.approx(100 * (idm - true) / abs(true), abs=1e-3)
    finally:
        lab.gui_estimator.value = "wls"


def test_a_poor_trajectory_is_flagged_with_its_reason(lab):
    lab.gui_kind.value = TRAJECTORY_LABELS["one_joint_still"]
    lab._start(design_only=True)
    finish(lab)
    assert "rank lost" in lab.gui_excitation.content


@pytest.mark.parametrize(
    ("knob", "text", "message"),
    [
        ("gui_seed", "abc", "noise seed: 'abc' is not a number"),
        ("gui_cutoff", "800", "cutoff must be below the Nyquist frequency fs/2 = 500 Hz"),
        ("gui_noise1", "-1", "torque noise σ1 must be between 0 and 100"),
        ("gui_counts", "1e99", "encoder must be between"),
        ("gui_torque1", "strong", "torque limit Γ1: 'strong' is not a number"),
        ("gui_torque2", "2", "torque limits: give both Γ1 and Γ2"),
        ("gui_interval", "0", "energy interval must be between"),
    ],
)
def test_bad_knobs_are_explained_and_nothing_runs(lab, knob, text, message):
    before = lab.gui_results.content
    handle = getattr(lab, knob)
    good, handle.value = handle.value, text
    try:
        lab._start(design_only=False)
        assert message in lab.notice.text
        assert not lab.busy and lab.gui_results.content == before
    finally:
        handle.value = good


def test_torque_limits_shape_the_design_and_the_plot_shows_them(lab):
    lab.gui_torque1.value, lab.gui_torque2.value = "3", "1"
    try:
        lab._start(design_only=True)
        finish(lab)
        assert "|Γ1| of the nominal robot reaches its limit 3 N·m" in lab.gui_excitation.content
        _, G1, G2, up1, down1, up2, down2 = lab.gui_torque_plot.data
        assert np.abs(G1).max() == pytest.approx(3.0, rel=1e-3) and np.abs(G2).max() <= 1.0
        assert set(up1) == {3.0} and set(down1) == {-3.0} and set(up2) == {1.0} and set(down2) == {-1.0}
        assert all(s.get("show") for s in lab.gui_torque_plot.series[3:])
        lab.gui_torque1.value = "1.5"  # below the 2.1 N·m that holding the arm horizontal takes
        lab._start(design_only=True)
        finish(lab)
        assert "torque limit of joint 1, 1.5 N·m, is below" in lab.notice.text
    finally:
        lab.gui_torque1.value = lab.gui_torque2.value = "none"


def test_monte_carlo_in_the_lab_shows_the_table_and_the_histogram(lab):
    lab.monte_carlo.gui_repetitions.value = "12"
    lab._start(job="monte_carlo")
    finish(lab)
    assert "Monte Carlo done: 12 runs" in lab.notice.text
    html = lab.monte_carlo.gui_table.content
    assert 'data-monte-carlo="12"' in html and 'data-ratio="Ja"' in html
    half = 3 / math.sqrt(2 * (12 - 1))  # the window 12 runs give: 3 standard errors of a log std
    assert f"only outside {math.exp(-half):.2f}-{math.exp(half):.2f}" in html
    assert "lag-1 autocorrelation after decimation" in html and "AR(1) ×σ" in html
    centres, density, normal = lab.monte_carlo.gui_histogram.data
    assert len(centres) == len(density) == len(normal) == 48 and density.sum() > 0
    assert lab.gui_progress.value == lab.monte_carlo.gui_progress.value == 100.0
    lab.monte_carlo.gui_repetitions.value = "1"
    lab._start(job="monte_carlo")
    assert "repetitions must be between 2 and" in lab.notice.text and not lab.busy
    lab.monte_carlo.gui_repetitions.value = "100"


def test_a_run_shows_the_essential_parameters_beside_the_full_model(lab):
    lab._start(design_only=False)
    finish(lab)
    assert "Essential parameters" in lab.gui_essential.content
    assert 'data-essential="11"' in lab.gui_essential.content  # every parameter of this robot matters


def test_downloads_carry_the_data_and_the_results(lab):
    lab._start(design_only=False)
    finish(lab)
    sent = {}

    class Client:
        def send_file_download(self, name, content):
            sent[name] = content

    event = type("Event", (), {"client": Client()})()
    lab._download_csv(event)
    lab._download_json(event)
    csv = sent["identification-data.csv"].decode().splitlines()
    assert (
        csv[0] == "t_s,q1_rad,q2_rad,Gamma1_Nm,Gamma2_Nm" and len(csv) == 4000 + 1
    )  # 4 s at 1 kHz, and the header
    results = json.loads(sent["identification-results.json"])
    assert {"names", "true", "estimate", "sigma_pct", "rank", "cond", "validation_rms"} <= set(results)


def test_a_choice_the_page_does_not_offer_is_explained_and_the_panel_stays_usable(lab):
    lab.gui_kind._impl.value = "no such trajectory"  # past the ingress checks, as a bug could let it
    lab._start(design_only=True)
    assert "trajectory must be one of" in lab.notice.text
    assert not lab.busy and not lab.gui_run.disabled
    lab.gui_kind.value = TRAJECTORY_LABELS["random"]
    lab._start(design_only=True)
    finish(lab)
    assert "Trajectory ready" in lab.notice.text


@pytest.mark.parametrize(
    ("error", "said"),
    [
        (MemoryError(), "not enough memory for this run"),
        (StopIteration(), "the computation failed unexpectedly (the server's log has the details)"),
        (np.linalg.LinAlgError("SVD did not converge"), "the least-squares fit could not be solved"),
        (OverflowError("(34, 'Numerical result out of range')"), "grew beyond what the computer can hold"),
        (ValueError("operands could not be broadcast together"), "the computation failed unexpectedly"),
    ],
)
def test_any_failure_of_a_run_ends_with_a_message_and_a_usable_panel(lab, monkeypatch, caplog, error, said):
    """In words; never the exception's own text (a library's, here: raised outside app/ and dynamics/),
    which goes to the server's log."""

    def fails(*args, **kwargs):
        raise error

    runner = JobRunner(workers=1, processes=False)  # in this process, so that the patch reaches the job
    monkeypatch.setattr(lab, "jobs", runner.owner("test"))
    monkeypatch.setattr("app.panels.identification.lab_work.run", fails)
    try:
        lab._start(design_only=False)
        finish(lab)
        assert said in lab.notice.text and lab.notice.text.startswith("⚠️")
        shown = lab.notice.text
        assert type(error).__name__ not in shown and (not str(error) or str(error) not in shown)
        assert not lab.gui_run.disabled and not lab.gui_design.disabled
        if not isinstance(error, MemoryError):
            assert any(type(error).__name__ in r.getMessage() for r in caplog.records)  # the details: logged
    finally:
        runner.close()


def test_a_worker_process_error_is_shown_only_when_this_projects_code_wrote_it():
    """Across the process boundary the raising frame is read from the worker's traceback: a ValueError
    of the project's own checks is shown as written, numpy's is not."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    from app.panels.failures import failure_message
    from dynamics.model.choices import one_of

    with ProcessPoolExecutor(1, mp_context=get_context("spawn")) as pool:
        ours = pool.submit(one_of, "trajectory", "spiral", ("random", "optimised")).exception(60)
        numpys = pool.submit(np.reshape, np.zeros(3), (2,)).exception(60)
    assert isinstance(ours, ValueError) and isinstance(numpys, ValueError)
    assert failure_message(ours) == str(ours) and "spiral" in str(ours)
    assert failure_message(numpys).startswith("the computation failed unexpectedly")


def test_ten_students_queue_and_each_sees_its_place(app):
    """Ten labs share the server's workers: each one is told its place in line, all of them finish."""
    runner = JobRunner(workers=1, processes=False)
    try:
        places: dict[int, list[int]] = {i: [] for i in range(10)}
        done = []
        config = app.views[-1].identification.config()
        config = type(config)(**{**config.__dict__, "trajectory": "random"})
        for i in range(10):
            runner.owner(i).submit(
                lab_job, config, 1.0, None, "design", 0,
                on_queued=places[i].append, on_done=lambda outcome, i=i: done.append(i),
            )  # fmt: skip
        until(lambda: len(done) >= 10, timeout=120)
        assert sorted(done) == list(range(10)) and done == sorted(done)  # first come, first served
        assert places[0] == [] and places[9] == list(range(9, 0, -1))
    finally:
        runner.close()


def test_the_closed_loop_comparison_runs_in_the_worker_and_refuses_open_loop_data(lab):
    lab._start(job="compare")
    finish(lab)
    assert "IV and DIDIM need closed-loop data" in lab.notice.text and not lab.busy
    lab.gui_source.value = "a PD tracking loop"
    lab.gui_cutoff.value = "200"
    try:
        lab._start(job="compare")
        finish(lab, timeout=240)
        html = lab.closed_loop.gui_table.content
        assert 'data-dwh="biased"' in html and 'data-error="iv-Ja"' in html, lab.notice.text
        assert lab.closed_loop.gui_progress.value == 100.0 and "Compared" in lab.notice.text
        lab.gui_estimator.value = "iv"
        lab._start(design_only=False)
        finish(lab, timeout=240)
        assert lab.result is not None and lab.result.estimate.method == "iv"
    finally:
        lab.gui_source.value = "the IDM (open loop)"
        lab.gui_estimator.value = "wls"
        lab.gui_cutoff.value = "auto"


def test_iv_on_open_loop_data_is_explained(lab):
    lab.gui_estimator.value = "didim"
    try:
        lab._start(design_only=False)
        assert "needs closed-loop data" in lab.notice.text and not lab.busy
    finally:
        lab.gui_estimator.value = "wls"


def test_the_data_can_come_from_the_four_solids_and_the_page_says_so(lab):
    from app.panels.identification.lab import TRUE_MODEL_LABELS

    lab.gui_true_model.value = TRUE_MODEL_LABELS["appendix"]
    try:
        assert lab.config().true_model == "appendix"
        lab._start(design_only=False)
        finish(lab)
        assert 'data-true-model="appendix"' in lab.gui_results.content
        assert "four solids of the appendix" in lab.gui_results.content
        assert lab.result is not None and lab.result.config.true_model == "appendix"
    finally:
        lab.gui_true_model.value = TRUE_MODEL_LABELS["note"]
    assert lab.config().true_model == "note"
