"""The Parameters tab's Export folder: the files are dynamics.export's for the page's parameters or the
lab's estimate (a zip for several files), a bad choice or a missing estimate is said in words, and a
URDF uploaded with viser's real messages becomes the page's parameters; a bad one changes nothing."""

from __future__ import annotations

import io
import zipfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from viser._gui_handles import UploadedFile

from app.panels.arm.export import FORMATS, SOURCES, estimate_exportable
from dynamics import Params, idm, parameter_names, parameter_vector
from dynamics.export import from_urdf
from dynamics.export.formats import files
from dynamics.export.model import Exportable
from tests.benchmarks.load import ready_client
from tests.benchmarks.uploads import send_part, start_upload
from tests.support.aio import run_async
from tests.support.waiting import eventually

DOUBLE_PENDULUM = (Path(__file__).parent / "data" / "double_pendulum.urdf").read_bytes()
LABEL = {fmt: label for label, fmt in FORMATS.items()}


@pytest.fixture
def folder(view):
    f = view.export
    f.gui_source.value, f.gui_format.value = SOURCES[0], LABEL["c"]
    return f


def test_a_multi_file_format_downloads_as_a_zip_of_the_pages_parameters(folder, view):
    p = Params(m2=0.4, zz2=0.008)
    view.session.set(params=p)
    name, content = folder.download()
    assert name == "idm2r-c.zip"
    with zipfile.ZipFile(io.BytesIO(content)) as z:
        got = {n: z.read(n).decode() for n in z.namelist()}
    want = files(Exportable.from_params(p, source="the page's parameters"), "c")
    assert got == {f"idm2r-c/{n}": c for n, c in want.items()}
    folder.gui_format.value = LABEL["urdf"]
    name, content = folder.download()
    assert name == "idm2r.urdf" and b'<mass value="0.4"/>' in content


def test_a_value_the_page_does_not_offer_is_refused_in_words(folder):
    folder.gui_format._impl.value = "<b>exe</b>"  # what a client could send
    with pytest.raises(ValueError, match="format must be one of"):
        folder.download()


def test_the_estimate_before_any_run_is_explained(folder, view):
    folder.gui_source.value = SOURCES[1]
    if view.identification.result is None:
        with pytest.raises(ValueError, match="run the identification lab first"):
            folder.download()


def test_the_labs_estimate_exports_its_base_parameters_and_no_robot_file():
    """An estimate holds the base parameters only: the code is its model, a URDF is refused in words."""
    p = Params(m2=0.3)
    names = parameter_names("vertical_friction")
    K = parameter_vector(p) * 1.01
    result = SimpleNamespace(names=names, estimate=SimpleNamespace(K=K), truth=p)
    model = estimate_exportable(result)
    scope: dict = {}
    exec(files(model, "numpy")["idm2r_model.py"], scope)  # the exported module itself
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.uniform(-2, 2, (100, 2)) for _ in range(3))
    from dynamics import regressor

    assert np.allclose(scope["idm"](q, qd, qdd), regressor(q, qd, qdd, p) @ K, rtol=1e-12, atol=1e-14)
    assert not np.allclose(scope["idm"](q, qd, qdd), idm(q, qd, qdd, p))  # the estimate's, not the truth's
    with pytest.raises(ValueError, match="URDF needs each link's mass"):
        files(model, "urdf")


def test_a_bad_urdf_upload_changes_nothing_and_says_why(folder, view):
    before = view.session.state.params
    folder.gui_upload._impl.value = UploadedFile("<i>arm</i>.urdf", b"<robot><link name='a'/></robot>")
    folder.uploaded()
    assert view.session.state.params == before
    assert "was not loaded: 0 moving joint(s)" in folder.notice.text


def test_a_urdf_uploaded_by_a_real_client_becomes_the_pages_parameters(served):
    """The double pendulum sent as the page sends a file (viser's FileTransfer messages over the
    websocket): the page's l1 box then shows its 0.1 m, and the download button sends the URDF back."""
    url = f"ws://127.0.0.1:{served.server.get_port()}"

    async def scenario():
        client = await ready_client(url)
        try:
            log: list[dict] = []
            client.on_message = log.append
            button = client.find("GuiUploadButtonMessage", "Load a planar 2R URDF")
            await start_upload(client, button, "dp", len(DOUBLE_PENDULUM), "double_pendulum.urdf")
            await send_part(client, button, "dp", 0, DOUBLE_PENDULUM)
            boxes = {
                n: client.find("GuiTextMessage", f"{n} [{u}]")
                for n, u in (("l1", "m"), ("m1", "kg"), ("m2", "kg"))
            }
            want = {"l1": "0.1", "m1": "0.26703", "m2": "0.33238"}
            await eventually(
                lambda: all(client.elements[boxes[n]].value == v for n, v in want.items()), timeout=30
            )
            fmt = client.find("GuiDropdownMessage", "format")
            await client.send(fmt, LABEL["urdf"])
            await client.send(client.find("GuiButtonMessage", "Download"), True)
            await eventually(
                lambda: any(m.get("type") == "FileTransferStartDownload" for m in log), timeout=30
            )
            start = next(m for m in log if m.get("type") == "FileTransferStartDownload")

            def mine() -> list[dict]:
                uuid = start["transfer_uuid"]
                return [m for m in log if m.get("type") == "FileTransferPart" and m["transfer_uuid"] == uuid]

            await eventually(lambda: len(mine()) == start["part_count"], timeout=30)
            return start, b"".join(m["content"] for m in sorted(mine(), key=lambda m: m["part_index"]))
        finally:
            await client.close()

    start, content = run_async(scenario())
    assert start["filename"] == "idm2r.urdf"  # the page's format, sent to this client
    # The page keeps what its boxes show (6 digits): the file sent back holds the pendulum to that.
    sent, loaded = from_urdf.read(content).values, from_urdf.read(DOUBLE_PENDULUM).values
    for name, value in loaded.items():
        assert sent[name] == pytest.approx(value, rel=1e-5), name
