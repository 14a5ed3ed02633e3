"""The control lab's numbers on its default settings (computed torque at 1 kHz on the optimised
reference), the three models a controller can believe, and the command line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dynamics import Params
from dynamics.control import Controller, LinearArm
from dynamics.lab.cli import main
from dynamics.lab.control import (
    LabSettings,
    check_physical,
    identified_model,
    lab_arm,
    perturbed_model,
    run_lab,
    true_model,
)


@pytest.fixture(scope="module")
def identified():
    """The identification lab's default run for seed 0: its estimate and the arm it was run on."""
    return identified_model(0)


def lab(controller: str = "computed_torque", model: str = "true", identified=None, **changes):
    estimate, arm = identified if identified is not None else (None, lab_arm(0))
    settings = LabSettings(Controller(controller, **changes), model)
    return run_lab(settings, estimate if model == "identified" else None, arm)


def test_computed_torque_with_the_true_model_tracks_to_the_hold(identified):
    """No noise, no delay, 1 kHz, the arm starting on the reference: at most 1e-4 rad RMS per joint, and
    at least 100 times smaller than PD alone with the same ω and ζ (the figures measured are README.md's
    block 'control-table', checked by tests/test_figures.py)."""
    ct, pd = lab("computed_torque"), lab("pd")
    assert (ct.rms_error <= 1e-4).all(), ct.rms_error
    assert (pd.rms_error >= 100 * ct.rms_error).all(), pd.rms_error / ct.rms_error


def test_the_identified_model_tracks_nearly_as_well_as_the_true_one(identified):
    """The lab's estimate (default run, seed 0), base parameters as they are: at most 3 times the true
    model's RMS error; every parameter 20 % off is visibly worse (the ratios measured: README.md's
    block 'control-table')."""
    true = lab("computed_torque", "true", identified)
    est = lab("computed_torque", "identified", identified)
    off = lab("computed_torque", "perturbed", identified)
    assert (est.rms_error <= 3 * true.rms_error).all(), est.rms_error / true.rms_error
    assert (off.rms_error >= 10 * true.rms_error).all(), off.rms_error / true.rms_error
    assert est.label.startswith("identified") and off.label.startswith("every parameter ±20 %")


def test_zoh_feedforward_and_friction_compensation_each_earn_their_place():
    """The mean reference acceleration over a period removes most of the hold's lag; leaving friction to
    the PD costs tens of times the error."""
    plain = lab("computed_torque", zoh_feedforward=False)
    best = lab("computed_torque")
    no_friction = lab("computed_torque", friction_compensation=False)
    assert (plain.rms_error > 2 * best.rms_error).all()
    assert (no_friction.rms_error > 20 * best.rms_error).all()


def test_a_wrong_Ja_alone_spoils_the_tracking_of_joint_1_most():
    arm = lab_arm(0)
    settings = LabSettings(Controller("computed_torque"), "perturbed", percent=20.0, parameter="Ja")
    ja = run_lab(settings, arm=arm)
    true = lab("computed_torque")
    ratio = ja.rms_error / true.rms_error
    assert ratio.min() > 10 and ratio[0] > ratio[1], ratio


def test_perturbed_models_are_off_by_exactly_the_percentage():
    truth = true_model(Params())
    every = perturbed_model(Params(), 20.0, seed=3)
    np.testing.assert_allclose(np.abs(every.K / truth.K - 1), 0.2, rtol=1e-12)
    signs = np.sign(every.K / truth.K - 1)
    assert set(signs) == {-1.0, 1.0}  # both directions, drawn from the seed
    np.testing.assert_array_equal(perturbed_model(Params(), 20.0, seed=3).K, every.K)
    one = perturbed_model(Params(), -10.0, parameter="Fs1")
    np.testing.assert_allclose(one.K / truth.K, [0.9 if n == "Fs1" else 1.0 for n in truth.names])


def test_an_estimate_no_arm_could_have_is_refused_with_its_reason():
    truth = true_model(Params())
    bad = LinearArm(truth.names, truth.K * np.where(np.array(truth.names) == "Fv2", -1.0, 1.0), Params(), "x")
    with pytest.raises(ValueError, match=r"not physically possible: Fv2 = .* friction cannot push"):
        check_physical(bad)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"model": "guessed"}, "unknown model 'guessed'"),
        ({"model": "perturbed", "percent": 150.0}, "within ±90 %"),
        ({"model": "perturbed", "parameter": "zz1"}, "perturb 'all' or one of Ja"),
        ({"seed": -1}, "seed must be a whole number"),
        ({"duration": 0.0}, "duration must be in"),
    ],
)
def test_bad_lab_settings_are_refused_in_words(changes, message):
    with pytest.raises(ValueError, match=message):
        LabSettings(**changes)


def test_the_command_line_prints_json_with_the_lab_figures(capsys):
    assert main(["--reference", "sinusoid", "--duration", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    for key in ("controller", "model", "rms_error", "max_error", "rms_torque", "saturated_s", "seconds"):
        assert key in doc
    assert doc["controller"] == "computed_torque" and doc["model"] == "true"
    assert len(doc["rms_error"]) == 2 and max(doc["rms_error"]) < 1e-4


def test_the_command_line_compares_the_four_controllers(capsys):
    assert main(["--reference", "sinusoid", "--duration", "2", "--compare", "--saturation", "3", "1"]) == 0
    out = capsys.readouterr().out
    for title in ("PD alone", "PD + gravity compensation", "PD + feedforward of the IDM", "computed torque"):
        assert title in out
    assert "limits 3, 1 N·m" in out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--omega", "0"], "--omega must be a natural frequency"),
        (["--kp", "-1", "2", "--kv", "1", "1"], "--kp must be two gains between 0"),
        (["--kp", "1", "2"], "--kp and --kv go together"),
        (["--saturation", "0", "1"], "--saturation must be two positive torques"),
        (["--perturb", "95"], "--perturb must be within ±90 %"),
        (["--rate", "0"], "--rate must be in"),
        (["--model", "learned"], "invalid choice: 'learned'"),
    ],
)
def test_bad_options_are_named_and_exit_with_status_2(args, message, capsys):
    with pytest.raises(SystemExit) as stop:
        main([*args, "--reference", "sinusoid"])
    assert stop.value.code == 2
    assert message in capsys.readouterr().err


def test_a_run_that_diverges_says_when_and_exits_with_status_1(capsys):
    assert main(["--reference", "sinusoid", "--omega", "700", "--delay"]) == 1
    err = capsys.readouterr().err
    assert "diverged at t = " in err and "nan" not in err.lower()
