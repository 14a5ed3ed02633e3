"""The benchmarks' one results file: an entry per benchmark, replaced by its next run, the others kept."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.benchmarks import results

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    path = tmp_path / "results.json"
    monkeypatch.setattr(results, "RESULTS", path)
    return path


def test_each_benchmark_has_one_entry_replaced_by_its_next_run(file: Path):
    results.record("kernels", {"idm ns/sample": 41.5}, "python -m tests.benchmarks.kernels")
    results.record("routes", {"max relative difference": 1e-15}, "python -m tests.benchmarks.routes")
    results.record("kernels", {"idm ns/sample": 39.0}, "python -m tests.benchmarks.kernels --repeat 9")
    stored = json.loads(file.read_text())
    assert sorted(stored) == ["kernels", "routes"]
    kernels = stored["kernels"]
    assert kernels["figures"] == {"idm ns/sample": 39.0}
    assert kernels["command"] == "python -m tests.benchmarks.kernels --repeat 9"
    assert kernels["machine"]["cpus"] == os.cpu_count() and kernels["date"].endswith("+00:00")
    assert stored["routes"]["figures"] == {"max relative difference": 1e-15}


def test_run_records_what_main_printed_and_nothing_when_it_fails(file: Path, capsys: pytest.CaptureFixture):
    def main() -> int:
        print("  idm   41.5 ns/sample")
        print()
        print("  breakdown   60.2 ns/sample")
        return 0

    assert results.run("kernels", main) == 0
    assert capsys.readouterr().out.count("ns/sample") == 2  # printed as it came, too
    assert json.loads(file.read_text())["kernels"]["figures"] == {
        "printed": ["  idm   41.5 ns/sample", "  breakdown   60.2 ns/sample"]
    }
    assert results.run("failed", lambda: 2) == 2
    assert "failed" not in json.loads(file.read_text())


def test_a_benchmark_run_as_a_module_writes_its_entry(tmp_path: Path):
    """``python -m tests.benchmarks.kernels`` (small), with the results file pointed at a copy."""
    out = tmp_path / "results.json"
    command = [sys.executable, "-m", "tests.benchmarks.kernels", "--samples", "2000", "--repeat", "1"]
    env = {**os.environ, "IDM2R_BENCHMARK_RESULTS": str(out)}
    done = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    entry = json.loads(out.read_text())["kernels"]
    assert entry["command"] == "python -m tests.benchmarks.kernels --samples 2000 --repeat 1"
    assert any("idm" in line and "ns/sample" in line for line in entry["figures"]["printed"])


def test_the_wheel_carries_no_benchmark_and_no_test_support():
    import tomllib

    from setuptools import find_packages

    include = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]["find"]
    shipped = find_packages(str(ROOT), include=include["include"])
    assert {"app", "app.serving", "dynamics", "lessons"} <= set(shipped)
    assert not [p for p in shipped if p.startswith("tests") or "bench" in p], shipped
