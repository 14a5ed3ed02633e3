"""``python -m dynamics.identification``: JSON and CSV outputs, the table, bad options (exit 2), the alias."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


def identify(*args: str, module: str = "dynamics.identification") -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", module, *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_json_and_csv_with_the_defaults(tmp_path):
    csv = tmp_path / "lab.csv"
    out = identify("--json", "--csv", str(csv), "--seed", "5")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    for key in ("names", "true", "estimate", "sigma_pct", "rank", "cond", "validation_rms"):
        assert key in doc
    assert doc["names"][:5] == ["Ja", "zz2", "mx2", "MXa", "Ia2"] and doc["rank"] == 11
    assert doc["estimator"] == "wls" and doc["model"] == "vertical_friction" and doc["cond"] < 5
    assert doc["true"] != doc["estimate"]
    beyond = [
        abs(k - true) > 3 * s for k, true, s in zip(doc["estimate"], doc["true"], doc["sigma"], strict=True)
    ]
    assert doc["beyond_3sigma"] == beyond  # the verdict travels with the figures it is made of
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert csv.read_text().splitlines()[0] == "t_s,q1_rad,q2_rad,Gamma1_Nm,Gamma2_Nm"
    assert data.shape == (10_000, 5)
    np.testing.assert_allclose(np.diff(data[:, 0]), 1e-3, rtol=1e-6)
    assert np.abs(data[:, 1:3]).max() <= 2.5 + 1e-3  # within the joint limits (plus noise)


def test_the_table_says_what_is_wrong_with_a_poor_trajectory():
    out = identify("--trajectory", "single_sine", "--constrained", "--estimator", "ols")
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert "rank lost" in text and "single sine" in text
    assert "physically consistent: NO" in text and "constrained fit" in text
    assert "OLS" in text and "Ja" in text and "σ %" in text


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--cutoff", "800"], "--cutoff must be below the Nyquist frequency fs/2 = 500 Hz, got 800"),
        (["--fs", "0"], "--fs must be positive"),
        (["--model", "nope"], "invalid choice: 'nope'"),
        (["--torque-noise", "-1", "0.02"], "--torque-noise must be two values from 0 to 100 N·m"),
        (["--torque-noise", "1e300", "0.02"], "--torque-noise must be two values from 0 to 100 N·m"),
        (["--q-noise-deg", "1e300"], "--q-noise-deg must be from 0 to 10 (degrees), got 1e+300"),
        (["--duration", "1e9"], "--duration × --fs must be at most 1,000,000 samples"),
        (["--fs", "1e7"], "--duration × --fs must be at most 1,000,000 samples"),
        (["--seed", "-1"], "--seed must be a whole number from 0 to 2**63 - 1, got -1"),
        (["--robot-seed", "-1"], "--robot-seed must be a whole number from 0 to 2**63 - 1, got -1"),
        (["--restarts", "1000000"], "--restarts must be from 1 to 100"),
        (["--cutoff", "1e-300"], "--cutoff must be at least 0.01 Hz"),
        (["--trajectory", "random", "--duration", "1"], "trim = 0.5 s at each end leaves"),
        (["--seed", "x"], "invalid int value"),
        (
            ["--estimator", "energy", "--energy-interval", "-1"],
            "--energy-interval must be in (0, 1] s, got -1",
        ),
        (["--estimator", "nope"], "invalid choice: 'nope'"),
        (["--true-model", "exact"], "invalid choice: 'exact'"),
    ],
)
def test_bad_options_exit_2_with_a_message_that_names_them(args, message):
    out = identify(*args)
    assert out.returncode == 2
    assert message in out.stderr, out.stderr
    assert "Traceback" not in out.stderr


def test_the_energy_estimator_from_the_command_line():
    out = identify("--estimator", "energy", "--json", "--trajectory", "random", "--seed", "2")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["estimator"] == "energy" and doc["energy_interval"] == 0.03 and doc["rank"] == 11
    inertial = np.abs(doc["error_pct"][:5])
    assert inertial.max() < 3  # a random trajectory, standard noise: within a few % (a real estimate)
    assert max(doc["validation_ratio"]) < 1.2
    text = identify("--estimator", "energy", "--trajectory", "random").stdout
    assert "ENERGY" in text and "energy model on intervals of 0.03 s" in text


def test_an_unwritable_csv_path_fails_cleanly(tmp_path):
    out = identify("--trajectory", "random", "--csv", str(tmp_path / "missing" / "lab.csv"))
    assert out.returncode == 1 and "cannot write --csv" in out.stderr


def test_the_old_name_is_an_alias():
    out = identify("--help", module="dynamics.identify")
    assert out.returncode == 0 and "python -m dynamics.identification" in out.stdout


def test_the_data_can_come_from_the_four_solids_and_every_output_says_so(tmp_path):
    """--true-model appendix: the JSON and the table say which model generated the data, and the true
    values are the primed ones, which the note's regressor recovers."""
    common = ("--true-model", "appendix", "--noise", "none", "--exact-derivatives", "--trajectory", "random")
    out = identify("--json", "--duration", "3", *common)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["true_model"] == "appendix" and "four solids" in doc["data_from"]
    np.testing.assert_allclose(doc["estimate"], doc["true"], rtol=1e-7)
    note = json.loads(identify("--json", "--duration", "3", *common[2:]).stdout)
    assert note["true_model"] == "note" and "note's model" in note["data_from"]
    assert doc["true"][3] - note["true"][3] == pytest.approx(0.02 * 0.25)  # MXa' - MXa = mr2 r1
    table = identify("--duration", "3", *common).stdout
    assert "data from the four solids of the appendix" in table
