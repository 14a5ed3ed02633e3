"""The lab's "your own data" section without a browser: the real-robot example shows the library's own
estimates; an uploaded file is parsed and identified, a bad one explained and the last result cleared;
the server drops an oversized upload while it arrives (viser's real upload messages); what became of an
upload is said beside its button, in the page's words."""

from __future__ import annotations

import asyncio
import math
import re
import threading

import pytest
from viser import _messages
from viser._gui_handles import UploadedFile

from app.panels.identification.recording import UPLOAD_BYTES
from dynamics.identification import csv_text, make_trajectory, measure, sample_times
from dynamics.identification.double_pendulum import CONSTANTS, RECORDINGS
from dynamics.identification.pipeline import LabConfig
from dynamics.identification.recording import RecordingConfig, identify_recording, read_recording
from tests.support.waiting import until


def finish(lab, timeout: float = 60.0) -> None:
    until(lambda: not lab.busy and not lab.gui_run.disabled, timeout)
    assert not lab.busy and not lab.gui_run.disabled, "the lab did not finish"


@pytest.fixture
def section(view):
    lab = view.identification
    finish(lab)
    return lab, lab.recording


def shown_estimates(html: str) -> dict[str, float]:
    return {m[0]: float(m[1]) for m in re.findall(r'data-recording-estimate="(\w+)">([-+0-9.e]+)<', html)}


def test_the_real_robot_example_shows_the_librarys_estimates(section):
    lab, rec = section
    rec.gui_example.value = next(k for k in rec.gui_example.options if "00" in k)
    rec.load_example()
    finish(lab)
    assert rec.gui_l1.value == "0.2" and rec.gui_n2.value == "6"
    expected = identify_recording(read_recording(RECORDINGS["trajectory_00"]), RecordingConfig(**CONSTANTS))
    shown = shown_estimates(rec.gui_results.content)
    assert list(shown) == list(expected.names)
    for name, value in zip(expected.names, expected.estimate.K, strict=True):
        assert shown[name] == pytest.approx(value, rel=1e-4)
    html = rec.gui_results.content
    assert "resampled" in html and "What looks wrong" in html and "condition number" in html
    assert "predicting double_pendulum_C0_trajectory_03.csv" in html  # validated on the other one
    assert "Recording identified" in lab.notice.text
    t, measured, predicted = rec.gui_plots[0].data
    assert len(t) == len(measured) == len(predicted) > 100


def test_an_uploaded_lab_file_is_identified(section):
    lab, rec = section
    config = LabConfig(trajectory="random", seed=1)
    data = measure(make_trajectory(config, sample_times(10.0, 1000.0)), config.robot, config.measurement,
                   __import__("numpy").random.default_rng(0))  # fmt: skip
    rec.gui_l1.value, rec.gui_g.value, rec.gui_n1.value, rec.gui_n2.value = "0.25", "9.81", "50", "50"
    rec.gui_upload._impl.value = UploadedFile("mine.csv", csv_text(data).encode())
    rec.uploaded()
    finish(lab)
    assert 'data-recording="10000"' in rec.gui_results.content and "mine.csv" in rec.gui_results.content


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"t_s,q1_rad\n0,1\n", "missing column(s) q2_rad"),
        (b"t_s,q1_rad,q2_rad,Gamma1_Nm,Gamma2_Nm\n" + b"0,1,2,3,x\n" * 300, "line 2, column Gamma2_Nm"),
        (b"\xff\xfe<script>", "not UTF-8 text"),
    ],
)
def test_a_bad_upload_is_explained_beside_its_button_and_the_last_result_goes(section, content, message):
    lab, rec = section
    rec.load_example()  # a result on the page: another file's, which must not stay as if it were this one's
    finish(lab)
    assert "data-recording=" in rec.gui_results.content and rec.recording is not None
    rec.gui_upload._impl.value = UploadedFile("<b>bad</b>.csv", content)
    rec.uploaded()
    finish(lab)
    said = rec.upload_notice.text
    assert said.startswith("⚠️ <b>bad</b>.csv was not used: ") and message in said
    assert "&lt;b&gt;bad&lt;/b&gt;.csv" in rec.upload_notice.handle.content  # shown as text, not markup
    assert rec.gui_results.content == "" and rec.recording is None and rec.result is None
    assert all(len(handle.data[0]) == 2 for handle in rec.gui_plots)  # the plots emptied too


def test_a_missing_column_is_explained_in_the_words_of_the_page():
    """The columns, their units and θ1's convention; no command-line flag a student never saw."""
    from dynamics.identification.recording import RecordingError, parse_recording

    with pytest.raises(RecordingError) as info:
        parse_recording(b"t_s,q1_rad\n0,1\n")
    said = str(info.value)
    assert "t_s, q1_rad, q2_rad, Gamma1_Nm, Gamma2_Nm" in said and "radians" in said
    assert "θ1 from the horizontal" in said and "--" not in said


def test_a_recording_at_an_absurd_rate_is_refused_in_words_and_no_raw_error_reaches_the_page(section):
    """10^300 Hz (t = k·1e-300 s) ended in "the computation failed (OverflowError ...)"."""
    lab, rec = section
    rows = "".join(
        f"{k * 1e-300!r},{math.sin(k / 30):.6f},{math.cos(k / 20):.6f},0.3,0.4\n" for k in range(3000)
    )
    content = ("t_s,q1_rad,q2_rad,Gamma1_Nm,Gamma2_Nm\n" + rows).encode()
    rec.gui_upload._impl.value = UploadedFile("fast.csv", content)
    rec.uploaded()
    finish(lab)
    said = rec.upload_notice.text
    assert "line 3: t = 1e-300 s comes 1e-300 s after the line before" in said and "1 µs" in said
    assert "Error" not in said and "Error" not in lab.notice.text


def test_a_bad_constant_is_explained_and_nothing_runs(section):
    lab, rec = section
    rec.load_example()
    finish(lab)
    rec.gui_l1.value = "long"
    try:
        rec.identify()
        assert "l1: 'long' is not a number" in lab.notice.text and not lab.busy
    finally:
        rec.gui_l1.value = "0.2"


def test_an_oversized_upload_is_dropped_as_it_arrives(section, app):
    lab, rec = section
    gui = app.server.gui  # the shared view's GUI: its upload state and its handlers
    uuid = rec.gui_upload._impl.uuid
    client_id = 0

    def deliver(message) -> None:
        # In a thread of its own: a browser test earlier in the session may hold an event loop here.
        worker = threading.Thread(
            target=lambda: asyncio.run(gui._websock_interface._handle_incoming_message(client_id, message))
        )
        worker.start()
        worker.join()

    start = _messages.FileTransferStartUpload(uuid, "t1", "huge.csv", "text/csv", 30, UPLOAD_BYTES + 1)
    deliver(start)
    assert "t1" not in gui._current_file_upload_states
    assert "huge.csv is 5.0 MB" in rec.upload_notice.text and "Nothing was loaded" in rec.upload_notice.text
    # A client that declares a small file and sends more: dropped once the bytes pass the limit.
    lab.say("")
    deliver(_messages.FileTransferStartUpload(uuid, "t2", "liar.csv", "text/csv", 3, 10))
    assert "t2" in gui._current_file_upload_states
    chunk = b"x" * (UPLOAD_BYTES // 2 + 1)
    for i in range(2):
        deliver(_messages.FileTransferPart(uuid, "t2", i, chunk))
    assert "t2" not in gui._current_file_upload_states and "liar.csv" in rec.upload_notice.text
