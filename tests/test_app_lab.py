"""The identification tab without a browser: its knobs make the LabConfig, its run shows the pipeline's
own numbers, bad knobs are explained and nothing runs."""

from __future__ import annotations

import json
import re
import time

import numpy as np
import pytest

from app.jobs import JobRunner
from app.panels.identification import TRAJECTORY_LABELS, IdentificationPanel
from app.panels.lab_work import lab_job
from dynamics.identification import run


def finish(lab: IdentificationPanel, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while (lab.busy or lab.gui_run.disabled) and time.monotonic() < deadline:
        time.sleep(0.02)
    assert not lab.busy and not lab.gui_run.disabled, "the lab did not finish"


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
    ],
)
def test_bad_knobs_are_explained_and_nothing_runs(lab, knob, text, message):
    before = lab.gui_results.content
    getattr(lab, knob).value = text
    lab._start(design_only=False)
    assert message in lab.notice.text
    assert not lab.busy and lab.gui_results.content == before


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
        (StopIteration(), "the computation failed (StopIteration"),
        (np.linalg.LinAlgError("SVD did not converge"), "SVD did not converge"),
    ],
)
def test_any_failure_of_a_run_ends_with_a_message_and_a_usable_panel(lab, monkeypatch, error, said):
    def fails(*args, **kwargs):
        raise error

    runner = JobRunner(workers=1, processes=False)  # in this process, so that the patch reaches the job
    monkeypatch.setattr(lab, "jobs", runner.owner("test"))
    monkeypatch.setattr("app.panels.lab_work.run", fails)
    try:
        lab._start(design_only=False)
        finish(lab)
        assert said in lab.notice.text and lab.notice.text.startswith("⚠️")
        assert not lab.gui_run.disabled and not lab.gui_design.disabled
    finally:
        runner.close()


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
                lab_job, config, 1.0, None, True,
                on_queued=places[i].append, on_done=lambda outcome, i=i: done.append(i),
            )  # fmt: skip
        deadline = time.monotonic() + 120
        while len(done) < 10 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert sorted(done) == list(range(10)) and done == sorted(done)  # first come, first served
        assert places[0] == [] and places[9] == list(range(9, 0, -1))
    finally:
        runner.close()
