"""The formats by name, and writing one into a folder."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from . import c_code, mjcf, numpy_code, octave_code, sheet, urdf
from .model import Exportable

# Each format: its files' names and texts (or bytes) for a model.
FORMATS: dict[str, Callable[[Exportable], dict[str, str | bytes]]] = {
    "c": c_code.files,  # type: ignore[dict-item]
    "numpy": numpy_code.files,  # type: ignore[dict-item]
    "octave": octave_code.files,  # type: ignore[dict-item]
    "urdf": urdf.files,  # type: ignore[dict-item]
    "mjcf": mjcf.files,  # type: ignore[dict-item]
    "sheet": sheet.files,
}


def files(model: Exportable, fmt: str) -> dict[str, str | bytes]:
    """The files of ``fmt`` for ``model`` (ExportError in words when the model lacks what it needs)."""
    return FORMATS[fmt](model)


def write(model: Exportable, fmt: str, out: Path) -> list[Path]:
    """Write ``fmt``'s files into ``out`` (created); returns their paths."""
    made = files(model, fmt)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, content in made.items():
        path = out / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
        paths.append(path)
    return paths
