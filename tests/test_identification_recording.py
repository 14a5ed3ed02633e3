"""Your own data: a data set the lab wrote comes back through --data with the hidden robot's values;
jittered time is resampled and said so; every kind of bad file gets its own message and nothing else
happens; the shipped real-robot recordings are the conversion of the source, with the sign checked on
the data (gravity pulls the links down)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dynamics.identification import LabConfig, csv_text, make_trajectory, measure, sample_times
from dynamics.identification.base_set import true_base_vector
from dynamics.identification.double_pendulum import CONSTANTS, RECORDINGS, convert
from dynamics.identification.recording import (
    MAX_BYTES,
    RecordingConfig,
    RecordingError,
    identify_recording,
    parse_recording,
    read_recording,
)

ROOT = Path(__file__).resolve().parents[1]
# shared/ lies beside the clone (CI) or beside the worktrees' folder (a developer's worktree).
SOURCE = (
    next((d for d in (ROOT.parent / "shared", ROOT.parent.parent / "shared") if d.exists()), ROOT / "missing")
    / "data"
    / "double-pendulum"
)
CONFIG = LabConfig(trajectory="random", seed=4)


@pytest.fixture(scope="module")
def lab_data():
    t = sample_times(10.0, 1000.0)
    truth = CONFIG.robot
    data = measure(make_trajectory(CONFIG, t), truth, CONFIG.measurement, np.random.default_rng(1))
    return data, truth


def test_a_data_set_the_lab_wrote_gives_back_the_hidden_robot(lab_data):
    data, truth = lab_data
    rec = parse_recording(csv_text(data), "lab.csv")
    assert rec.fs == pytest.approx(1000.0) and rec.notes == ()
    result = identify_recording(rec)
    K = true_base_vector(truth, "vertical_friction")
    error = (result.estimate.K - K) / result.estimate.sigma
    assert np.abs(error).max() < 4.5, error  # within the σ it reports
    inertial = slice(0, 5)
    np.testing.assert_allclose(result.estimate.K[inertial], K[inertial], rtol=0.01)
    assert result.estimate.rank == 11 and result.consistency.physical
    v = result.validation
    assert v.t[0] >= result.split  # validated on the held-out part only
    assert max(r for r in v.ratio if r is not None) < 1.3  # the held-out torque is predicted to the noise
    assert result.torque_noise == pytest.approx((0.05, 0.02), rel=0.15)  # estimated from the data alone
    assert result.problems == ()


def test_non_uniform_time_is_resampled_and_said(lab_data):
    data, truth = lab_data
    t = data.t + np.random.default_rng(0).uniform(-2e-4, 2e-4, len(data.t))
    t[0] = 0.0
    text = csv_text(data).splitlines()
    rows = [",".join([f"{ti:.9f}", *line.split(",")[1:]]) for ti, line in zip(t, text[1:], strict=True)]
    rec = parse_recording("\n".join([text[0], *rows]))
    assert len(rec.notes) == 1 and "resampled by linear interpolation to 1000 Hz" in rec.notes[0]
    np.testing.assert_allclose(np.diff(rec.t), 1 / rec.fs, rtol=1e-9)  # uniform
    assert rec.fs == pytest.approx(1000.0, rel=1e-4)
    result = identify_recording(rec)
    K = true_base_vector(truth, "vertical_friction")
    np.testing.assert_allclose(result.estimate.K[:5], K[:5], rtol=0.02)


HEADER = "t_s,q1_rad,q2_rad,Gamma1_Nm,Gamma2_Nm"


def good_rows(n: int = 300) -> list[str]:
    return [f"{k / 100:.2f},{np.sin(k / 10):.6f},{np.cos(k / 7):.6f},0.1,0.2" for k in range(n)]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "the file is empty"),
        ("t_s,q1_rad,q2_rad,Gamma1_Nm\n" + "\n".join(r.rsplit(",", 1)[0] for r in good_rows()),
         "missing column(s) Gamma2_Nm"),
        (HEADER + "\n" + "\n".join([*good_rows()[:5], "0.05,abc,0,0,0", *good_rows()[6:]]),
         "line 7, column q1_rad: 'abc' is not a number"),
        (HEADER + "\n" + "\n".join([*good_rows()[:9], "0.09,0,0,nan,0", *good_rows()[10:]]),
         "line 11, column Gamma1_Nm: 'nan' is not a finite number"),
        (HEADER + "\n" + "\n".join(good_rows(50)), "50 rows of data: at least 200 are needed"),
        (HEADER + "\n" + "\n".join([*good_rows()[:20], "0.1,0,0,0,0", *good_rows()[21:]]),
         "time does not increase at line 22"),
        (HEADER + "\n" + "\n".join([*good_rows()[:3], "0.03,0,0", *good_rows()[4:]]),
         "line 5 has 3 fields, the header 5"),
        # 10^300 Hz: it ended in an OverflowError; a step below 1 µs is refused at its line...
        (HEADER + "\n" + "\n".join(f"{k * 1e-300!r},{k % 7},0,0,0" for k in range(300)),
         "line 3: t = 1e-300 s comes 1e-300 s after the line before; the lab takes time steps of 1 µs to "
         "0.1 s (sampling rates of 10 Hz to 1 MHz): is the time column in seconds?"),
        # ...and so is a gap the filters cannot bridge, its line counted with the blank lines before it
        (HEADER + "\n\n" + "\n".join([*good_rows()[:30], *(f"3{r}" for r in good_rows()[30:])]),
         "line 33: t = 30.3 s comes 30 s after the line before"),
    ],
)  # fmt: skip
def test_each_bad_file_gets_its_own_message(text, message):
    with pytest.raises(RecordingError) as info:
        parse_recording(text)
    assert message in str(info.value)


def test_huge_and_binary_files_are_refused_before_parsing(tmp_path):
    with pytest.raises(RecordingError, match="limit is 20 MB"):
        parse_recording(b"0" * (MAX_BYTES + 1))
    with pytest.raises(RecordingError, match="not UTF-8 text"):
        parse_recording(b"\xff\xfe\x00garbage")
    big = tmp_path / "big.csv"
    with big.open("wb") as f:
        f.truncate(MAX_BYTES + 1)  # sparse: the size is checked before a byte is read
    with pytest.raises(RecordingError, match=r"big\.csv is 20\.0 MB; the limit is 20 MB"):
        read_recording(big)


def test_a_motion_that_does_not_move_or_a_cutoff_above_nyquist_is_explained():
    still = HEADER + "\n" + "\n".join(f"{k / 100:.2f},0,0,0.1,0.2" for k in range(300))
    with pytest.raises(RecordingError, match="the joints do not move"):
        identify_recording(parse_recording(still))
    from dynamics.identification.preprocessing import FilterConfig

    rec = parse_recording(HEADER + "\n" + "\n".join(good_rows(2000)))
    with pytest.raises(ValueError, match="cutoff must be below the Nyquist frequency fs/2 = 50 Hz"):
        identify_recording(rec, RecordingConfig(filters=FilterConfig(cutoff=60.0)))


def test_recording_config_refuses_bad_constants_and_the_closed_loop_estimators():
    with pytest.raises(ValueError, match="l1 must be positive"):
        RecordingConfig(l1=0.0)
    with pytest.raises(ValueError, match="the closed-loop estimators need the lab's own controller"):
        RecordingConfig(estimator="iv")  # type: ignore[arg-type]


# -- the shipped real robot ----------------------------------------------------------------------------


@pytest.mark.skipif(not SOURCE.exists(), reason="the source recordings are not beside the repository")
@pytest.mark.parametrize("name", sorted(RECORDINGS))
def test_the_shipped_recordings_are_the_conversion_of_the_source(name):
    source = SOURCE / f"design_C.0_20220914_{name}.csv"
    assert convert(source.read_text()) == RECORDINGS[name].read_text()
    raw = np.genfromtxt(source, delimiter=",", names=True)
    rec = read_recording(RECORDINGS[name])
    np.testing.assert_allclose(rec.q[0], [raw["pos_meas1"][0] - np.pi / 2, raw["pos_meas2"][0]], atol=1e-9)


@pytest.mark.parametrize("name", sorted(RECORDINGS))
def test_on_the_real_robot_gravity_pulls_the_links_down(name):
    """The sign convention, checked on the data: with θ1 = q1 - π/2 and Γ = τ_meas, MXa and mx2 are
    positive far beyond their σ; with the torque's sign flipped, they would be negative."""
    rec = read_recording(RECORDINGS[name])
    result = identify_recording(rec, RecordingConfig(**CONSTANTS))
    names, K, s = result.names, result.estimate.K, result.estimate.sigma
    for p in ("MXa", "mx2"):
        assert K[names.index(p)] > 5 * s[names.index(p)]
    assert any("condition number" in p for p in result.problems)  # not designed for identification
    assert "resampled" in rec.notes[0]


def test_the_package_declares_its_data():
    text = (ROOT / "pyproject.toml").read_text()
    assert '"dynamics.identification" = ["data/*.csv", "data/LICENSE", "data/README.md"]' in text
    assert (RECORDINGS["trajectory_00"].parent / "LICENSE").read_text().startswith("BSD 3-Clause License")


def identify(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "dynamics.identification", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_cli_data_on_the_real_robot_validated_on_the_other_recording():
    a, b = (str(RECORDINGS[n]) for n in ("trajectory_00", "trajectory_03"))
    out = identify("--data", a, "--l1", "0.2", "--n1", "6", "--n2", "6", "--validate-on", b, "--json")
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert doc["source"] == "recording" and doc["names"][0] == "Ja" and doc["rank"] == 11
    assert doc["constants"] == {"l1": 0.2, "g": 9.81, "n1": 6.0, "n2": 6.0}
    assert doc["notes"] and doc["problems"] and len(doc["validate_on"]["validation_rms"]) == 2


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--data", "nowhere.csv"], "--data nowhere.csv: cannot read"),
        (["--data", "pyproject.toml"], "--data pyproject.toml: missing column(s) t_s"),
        (["--data", "X", "--monte-carlo", "10"], "--monte-carlo needs generated data"),
        (["--data", "X", "--l1", "-1"], "--l1 must be positive"),
        (["--data", "X", "--estimator", "ols", "--g", "nan"], "--g must be zero or positive"),
        (["--validate-on", "X"], "--validate-on goes with --data"),
    ],
)
def test_cli_bad_data_options_exit_2_with_a_message(args, message):
    out = identify(*args)
    assert out.returncode == 2 and message in out.stderr, out.stderr
