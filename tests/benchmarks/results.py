"""Where the benchmarks write their figures: one results file, one entry per benchmark.

``record(name, figures, command)`` puts the figures of the benchmark ``name`` into ``results.json``
beside this module, with the date, the machine and the command that measured them, in place of that
benchmark's previous entry (the others are kept). ``run(name, main)`` records what a benchmark's
``main`` prints, line by line, as its figures: how every benchmark's ``python -m`` entry point ends.
The file is the one place the measured figures live: the README points here, and quotes no timing.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import platform
import sys
import tempfile
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, TextIO

# IDM2R_BENCHMARK_RESULTS: another file (a trial run that must not replace the checkout's figures).
RESULTS = Path(
    os.environ.get("IDM2R_BENCHMARK_RESULTS") or Path(__file__).resolve().with_name("results.json")
)


def machine() -> dict[str, Any]:
    """What the figures were measured on (timings mean little without it)."""
    try:
        load = os.getloadavg()[0]
    except OSError:  # not on this platform
        load = None
    return {
        "node": platform.node(),
        "cpus": os.cpu_count(),
        "processor": platform.processor() or platform.machine(),
        "python": platform.python_version(),
        "load_average_1min": load,
    }


def command_line(argv: list[str] | None = None) -> str:
    """The command as it was typed: ``python -m tests.benchmarks.NAME`` and its flags."""
    args = sys.argv[1:] if argv is None else argv
    spec = getattr(sys.modules.get("__main__"), "__spec__", None)
    program = f"python -m {spec.name}" if spec is not None else f"python {sys.argv[0]}"
    return " ".join([program, *args])


def record(name: str, figures: dict[str, Any], command: str) -> dict[str, Any]:
    """Write ``figures`` (JSON-able) as benchmark ``name``'s entry of the results file (:data:`RESULTS`,
    read at each call); returns the entry."""
    path = RESULTS
    entry = {
        "figures": figures,
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "machine": machine(),
        "command": command,
    }
    results = json.loads(path.read_text()) if path.exists() else {}
    results[name] = entry
    text = json.dumps(results, indent=2, sort_keys=True, ensure_ascii=False, default=float) + "\n"
    with tempfile.NamedTemporaryFile("w", dir=path.parent, delete=False, suffix=".tmp") as f:
        f.write(text)  # written whole, then renamed: a benchmark killed midway leaves the file as it was
    Path(f.name).replace(path)
    return entry


class _Tee(io.TextIOBase):
    """Writes to the terminal as it comes, and keeps a copy."""

    def __init__(self, out: TextIO) -> None:
        self.out, self.copy = out, io.StringIO()

    def write(self, text: str) -> int:
        self.copy.write(text)
        return self.out.write(text)

    def flush(self) -> None:
        self.out.flush()


def run(name: str, main: Callable[[], int | None]) -> int:
    """Run a benchmark's ``main`` as it prints, then record what it printed (its lines of figures) as
    ``name``'s figures; a run that fails (non-zero) records nothing. The exit code is ``main``'s."""
    tee = _Tee(sys.stdout)
    with contextlib.redirect_stdout(tee):
        code = main() or 0
    if code == 0:
        lines = [line for line in tee.copy.getvalue().splitlines() if line.strip()]
        record(name, {"printed": lines}, command_line())
    return code
