"""The benchmarks' one results file (``tests.benchmarks.results``): an entry per name, replaced whole,
the others kept, the file never left half-written."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.benchmarks.results import load, record


def test_record_replaces_its_own_entry_and_keeps_the_others(tmp_path):
    path = tmp_path / "results.json"
    record("startup", {"ratio": 2.5}, "python -m tests.benchmarks.startup", path)
    record("page", {"latency_ms": 60}, "python -m app.bench", path)
    entry = record("startup", {"ratio": 1.5}, "python -m tests.benchmarks.startup --rounds 3", path)
    results = json.loads(path.read_text(encoding="utf-8"))
    assert set(results) == {"startup", "page"} and results == load(path)
    assert results["startup"] == entry and entry["figures"] == {"ratio": 1.5}
    assert (
        entry["command"].endswith("--rounds 3")
        and entry["date"].endswith("Z")
        and "cores" in entry["machine"]
    )
    assert results["page"]["figures"] == {"latency_ms": 60}


def test_figures_that_are_not_json_leave_the_file_as_it_was(tmp_path):
    path = tmp_path / "results.json"
    record("startup", {"ratio": 2.5}, "cmd", path)
    before = path.read_text(encoding="utf-8")
    with pytest.raises(TypeError):
        record("bad", {"value": object()}, "cmd", path)
    assert path.read_text(encoding="utf-8") == before
    assert [p.name for p in tmp_path.iterdir()] == ["results.json"]  # no temporary file left


def test_a_missing_file_is_no_results():
    assert load(Path("/nonexistent/results.json")) == {}
