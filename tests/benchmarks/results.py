"""The one file where the benchmarks' latest figures live: ``tests/benchmarks/results.json``.

One entry per benchmark name: its figures, when and on what machine they were measured, and the command
that measured them, so a reader (or the README) points here instead of quoting dated timings by hand.
``record`` replaces the entry of its name and keeps the others; the file is rewritten atomically.
"""

from __future__ import annotations

import json
import os
import platform
import tempfile
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

RESULTS = Path(__file__).resolve().parent / "results.json"


def machine() -> str:
    """What the figures were measured on: the processor, its cores, the OS and Python."""
    cpu = platform.processor() or platform.machine()
    system = f"{platform.system()} {platform.release()}"
    return f"{cpu}, {os.cpu_count()} cores, {system}, Python {platform.python_version()}"


def load(path: Path = RESULTS) -> dict[str, Any]:
    """Every recorded entry by benchmark name (empty when the file is missing)."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return {}


def record(name: str, figures: dict[str, Any], command: str, path: Path = RESULTS) -> dict[str, Any]:
    """Write ``figures`` (JSON-able) as the entry ``name`` of the results file; returns the entry."""
    entry = {
        "figures": figures,
        "date": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "machine": machine(),
        "command": command,
    }
    results = load(path)
    results[name] = entry
    text = json.dumps(dict(sorted(results.items())), indent=2, ensure_ascii=False) + "\n"
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".results-", suffix=".json")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as out:
            out.write(text)
        os.replace(tmp, path)  # a reader sees the old file or the new one, never half of one
    except BaseException:
        os.unlink(tmp)
        raise
    return entry
