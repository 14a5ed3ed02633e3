"""``python -m dynamics.export --params FILE.json --format F --out DIR``, and ``--from-urdf FILE``.

Bad input (a file that does not read, an unknown name, a model a format cannot hold) is one line on
stderr and exit status 2; nothing is written then.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..model.params import Params
from .formats import FORMATS, write
from .from_urdf import read
from .model import Exportable, ExportError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m dynamics.export",
        description="Write the 2R arm's model as C, NumPy, Octave, URDF, MJCF or a one-page sheet, or read a "
        "planar 2R URDF into the parameters.",
    )
    p.add_argument("--params", type=Path, help="JSON object of parameter values (missing ones: the defaults)")
    p.add_argument("--format", choices=tuple(FORMATS), help="what to write")
    p.add_argument("--out", type=Path, help="the folder to write into (created)")
    p.add_argument(
        "--from-urdf", type=Path, metavar="FILE",
        help="read a planar 2R URDF; prints its parameters as JSON (or writes them to --out FILE.json)",
    )  # fmt: skip
    return p


def _load(path: Path) -> Exportable:
    try:
        values = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ExportError(f"cannot read {path}: {exc.strerror}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ExportError(f"{path} is not JSON: {exc}") from None
    return Exportable.from_mapping(values, source=path.name)


def from_urdf(path: Path) -> tuple[str, tuple[str, ...]]:
    """The parameters of the URDF at ``path`` as JSON text, and the notes on what was read."""
    try:
        text = path.read_bytes()
    except OSError as exc:
        raise ExportError(f"cannot read {path}: {exc.strerror}") from None
    arm = read(text)
    try:
        Params.from_mapping(arm.values)
    except ValueError as exc:
        raise ExportError(f"{path.name}: {exc}") from None
    return json.dumps(arm.values, indent=2) + "\n", arm.notes


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        if args.from_urdf is not None:
            if args.params is not None or args.format is not None:
                parser.error("--from-urdf takes no --params or --format (only --out FILE.json)")
            text, notes = from_urdf(args.from_urdf)
            for note in notes:
                print(f"note: {note}", file=sys.stderr)
            if args.out is None:
                sys.stdout.write(text)
            else:
                args.out.write_text(text, encoding="utf-8")
                print(f"wrote {args.out}")
            return 0
        if args.format is None or args.out is None:
            parser.error("give --format and --out (and --params FILE.json, or the defaults are written)")
        model = (
            _load(args.params)
            if args.params is not None
            else Exportable.from_params(Params(), "the defaults")
        )
        for path in write(model, args.format, args.out):
            print(f"wrote {path}")
    except ExportError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # --out is a file, or a folder that cannot be written
        print(f"error: cannot write {exc.filename}: {exc.strerror}", file=sys.stderr)
        return 2
    return 0
