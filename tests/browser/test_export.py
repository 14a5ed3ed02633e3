"""The Export folder in the real page: Download gives the browser the zip of the C files for the page's
parameters, byte for byte what dynamics.export writes."""

from __future__ import annotations

import io
import zipfile

from app.panels.arm.export import archive
from dynamics import Params
from dynamics.export import Exportable
from dynamics.export.formats import files


def test_the_download_button_gives_the_browser_the_exported_files(open_page):
    page = open_page()
    page.get_by_role("tab", name="Parameters").click()
    page.get_by_text("Export", exact=True).click()  # the folder, closed at first
    with page.expect_download(timeout=30_000) as info:
        page.get_by_role("button", name="Download").click()
    download = info.value
    assert download.suggested_filename == "idm2r-c.zip"
    content = download.path().read_bytes()
    want = archive("idm2r-c", files(Exportable.from_params(Params(), source="the page's parameters"), "c"))[1]
    assert content == want
    with zipfile.ZipFile(io.BytesIO(content)) as z:
        assert sorted(z.namelist()) == ["idm2r-c/idm2r.c", "idm2r-c/idm2r.h"]
    page.wait_for_selector("text=idm2r-c.zip sent")
