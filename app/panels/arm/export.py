"""The Parameters tab's "Export" folder: the model as files (C, NumPy, Octave, URDF, MJCF, the sheet)
for the page's parameters or the identification lab's estimate, downloaded from the browser (a zip
when a format has several files); and a URDF of a planar 2R arm loaded into the page's parameters.

The files are ``dynamics.export``'s; this folder picks the source and the format (both checked against
the page's options: a client may send anything), sends the download to the client who asked, and
takes an upload through the app's guard (``app.serving.uploads``: the size refused while it arrives).
"""

from __future__ import annotations

import io
import zipfile
from collections.abc import Callable
from dataclasses import replace
from types import SimpleNamespace

import viser

from dynamics import Params
from dynamics.export import Exportable, ExportError
from dynamics.export.formats import files
from dynamics.export.from_urdf import read
from dynamics.export.model import BASE_NAMES
from dynamics.model import _kernels as kernels
from dynamics.model.choices import one_of
from dynamics.model.params import CONSTANT_NAMES, STANDARD_NAMES
from lessons.i18n import ENGLISH, N_, Translator

from ...safe_text import Notice
from ...serving.uploads import limit_upload
from ...session import Session
from .words import error_words

UPLOAD_BYTES = 1_000_000  # a URDF of two links is a few kB; meshes are not read
# The dropdowns' options (English; each page shows them in its language and reads them back by key).
FORMATS = {
    N_("C (idm2r.h, idm2r.c)"): "c",
    N_("NumPy (idm2r_model.py)"): "numpy",
    N_("MATLAB / Octave (.m files)"): "octave",
    N_("URDF, for Pinocchio and ROS (idm2r.urdf)"): "urdf",
    N_("MJCF, for MuJoCo (idm2r.xml)"): "mjcf",
    N_("one-page sheet (PDF and its typst source)"): "sheet",
}
SOURCES = (N_("the page's parameters"), N_("the identification lab's estimate"))


def estimate_exportable(result: object) -> Exportable:
    """The identification lab's estimate (a ``LabResult``: ``names``, ``estimate.K``, ``truth``) as a
    model to export; a standard-parameter estimate is regrouped into the base parameters first."""
    names, K, truth = result.names, result.estimate.K, result.truth  # type: ignore[attr-defined]
    constants = {n: getattr(truth, n) for n in CONSTANT_NAMES}
    if tuple(names) == STANDARD_NAMES:
        values = SimpleNamespace(**constants, **dict(zip(names, (float(k) for k in K), strict=True)))
        names, K = BASE_NAMES, kernels.parameter_vector_vertical_friction(values)
    return Exportable.from_estimate(tuple(names), K, constants, source="the identification lab's estimate")


def archive(name: str, made: dict[str, str | bytes]) -> tuple[str, bytes]:
    """One file as it is, several as a zip named ``name``.zip."""
    if len(made) == 1:
        ((filename, content),) = made.items()
        return filename, content.encode("utf-8") if isinstance(content, str) else content
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as z:
        for filename, content in made.items():
            # A fixed date: the same model gives the same zip, byte for byte.
            z.writestr(zipfile.ZipInfo(f"{name}/{filename}", date_time=(2022, 1, 1, 0, 0, 0)), content)
    return f"{name}.zip", buffer.getvalue()


class ExportFolder:
    """Source and format dropdowns, the download button, the URDF upload and what became of each."""

    def __init__(
        self,
        gui: viser.GuiApi,
        session: Session,
        show_params: Callable[[Params], None],
        lab_result: Callable[[], object | None],
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        """``show_params(p)`` puts loaded parameters in the page's boxes; ``lab_result()`` is the
        identification lab's last result (None before a run)."""
        self.tr = tr
        self.session, self._show_params, self._lab_result = session, show_params, lab_result
        # What each option reads on this page -> its English (the key the code knows it by).
        self._sources = {tr._(s): s for s in SOURCES}
        self._formats = {tr._(label): label for label in FORMATS}
        with gui.add_folder(tr._("Export"), expand_by_default=False):
            gui.add_markdown(
                tr._(
                    "The model as code, robot files or a one-page sheet, with these numbers in "
                    "(`python -m dynamics.export` writes the same files)."
                )
            )
            sources, formats = tuple(self._sources), tuple(self._formats)
            self.gui_source = gui.add_dropdown(tr._("model of"), sources, initial_value=sources[0])
            self.gui_format = gui.add_dropdown(tr._("format"), formats, initial_value=formats[0])
            self.gui_download = gui.add_button(tr._("Download"), icon=viser.Icon.DOWNLOAD)
            self.gui_upload = gui.add_upload_button(
                tr._("Load a planar 2R URDF"), icon=viser.Icon.UPLOAD, mime_type=".urdf,.xml,text/xml",
                hint=tr._(
                    "its links' masses, centres of mass and inertias; at most {most:g} MB",
                    most=UPLOAD_BYTES / 1e6,
                ),
            )  # fmt: skip
            self.notice = Notice(gui)  # quotes file names and the reader's words: plain text
        self.release_upload = limit_upload(gui, self.gui_upload, UPLOAD_BYTES, self._say)
        self.gui_download.on_click(self._download)
        self.gui_upload.on_upload(lambda _: self.uploaded())

    def _say(self, words: str) -> None:
        self.notice.text = words

    def exportable(self) -> Exportable:
        """What the source dropdown names (ValueError in words)."""
        source = self._sources[one_of(self.tr._("model of"), self.gui_source.value, tuple(self._sources))]
        if source == SOURCES[0]:
            return Exportable.from_params(self.session.state.params, source="the page's parameters")
        result = self._lab_result()
        if result is None:
            raise ExportError(self.tr._("run the identification lab first: there is no estimate yet"))
        return estimate_exportable(result)

    def download(self) -> tuple[str, bytes]:
        """The file (or zip) the dropdowns ask for, as (name, bytes)."""
        fmt = FORMATS[self._formats[one_of(self.tr._("format"), self.gui_format.value, tuple(self._formats))]]
        return archive(f"idm2r-{fmt}", files(self.exportable(), fmt))

    def _download(self, event: viser.GuiEvent) -> None:
        try:
            name, content = self.download()
        except ValueError as exc:
            self._say("⚠️ " + self.tr._("Nothing to download: {why}", why=error_words(self.tr, exc)))
            return
        if event.client is not None:
            event.client.send_file_download(name, content, save_immediately=True)  # one click, one file
            self._say(self.tr._("{name} sent ({size:.0f} kB).", name=name, size=len(content) / 1e3))

    def uploaded(self) -> None:
        file = self.gui_upload.value
        name, content = file.name[:80], file.content
        if len(content) > UPLOAD_BYTES:  # the guard drops larger transfers; this is the last check
            size, most = len(content) / 1e6, UPLOAD_BYTES / 1e6
            self._say(
                "⚠️ "
                + self.tr._(
                    "{name} is {size:.1f} MB; this button takes at most {most:g} MB. Nothing loaded.",
                    name=name, size=size, most=most,
                )
            )  # fmt: skip
            return
        try:
            arm = read(content)
            p = Params.from_mapping({**self.session.state.params.as_dict(), **arm.values})
        except ValueError as exc:
            self._say(
                "⚠️ " + self.tr._("{name} was not loaded: {why}", name=name, why=error_words(self.tr, exc))
            )
            return
        self.session.update(lambda state: replace(state, params=p))
        self._show_params(p)
        read_names = ", ".join(arm.values)
        loaded = self.tr._("{name} loaded: {names} (the others kept).", name=name, names=read_names)
        self._say("\n".join([loaded, *(self.tr.text(n) for n in arm.notes)]))
