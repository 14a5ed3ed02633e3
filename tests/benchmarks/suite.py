"""The whole suite as CI runs it: ``.ci/run`` on a fresh clone of this checkout's HEAD.

``python -m tests.benchmarks.suite [--json]`` clones HEAD (committed work only, as CI sees it) into a
temporary folder, runs ``CI=true bash .ci/run`` there (a new virtualenv, the install, then the README's
test command) and prints the wall time of the whole run, pytest's own time and its counts. The figures go
to ``tests/benchmarks/results.json`` as ``suite`` (the README points there for the suite's time); a run
that fails records nothing and exits with its status. It takes as long as CI does (about ten minutes on
2 cores): nothing else should run on the machine meanwhile.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from .results import command_line, record

ROOT = Path(__file__).resolve().parents[2]
# pytest's last line: "==== 2291 passed, 3 skipped, 1 xfailed, 13 warnings in 710.23s (0:11:50) ===="
SUMMARY = re.compile(r"=+ (?P<counts>.*?) in (?P<seconds>[\d.]+)s\b.*=+\s*$")


def summary(output: str) -> dict[str, Any]:
    """pytest's counts and time from its last summary line.

    >>> summary("...\\n= 2 failed, 2291 passed, 1 xfailed, 13 warnings in 710.23s (0:11:50) =\\n")
    {'failed': 2, 'passed': 2291, 'xfailed': 1, 'warnings': 13, 'pytest_wall_s': 710.23}
    """
    for line in reversed(output.splitlines()):
        if found := SUMMARY.match(line.strip()):
            counts = {kind: int(n) for n, kind in re.findall(r"(\d+) (\w+)", found.group("counts"))}
            return {**counts, "pytest_wall_s": float(found.group("seconds"))}
    raise ValueError("no pytest summary line in the output")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=True)
    with tempfile.TemporaryDirectory(prefix="idm2r-suite-") as folder:
        clone = Path(folder) / "clone"
        subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
        start = time.monotonic()
        run = subprocess.run(
            ["bash", ".ci/run"], cwd=clone, env={**os.environ, "CI": "true"}, capture_output=True, text=True
        )
        wall = time.monotonic() - start
    log = Path(tempfile.gettempdir()) / "idm2r-suite-last.log"  # the whole output, to read a failure in
    log.write_text(run.stdout + run.stderr, "utf-8")
    sys.stdout.write(run.stdout[-3000:])
    print(f"\nthe whole output: {log}")
    if run.returncode != 0:
        print(
            f"\n.ci/run failed (status {run.returncode}) after {wall:.0f} s: nothing recorded",
            file=sys.stderr,
        )
        sys.stderr.write(run.stderr[-3000:])
        return run.returncode
    figures = {"commit": head.stdout.strip(), "ci_run_wall_s": round(wall, 1), **summary(run.stdout)}
    record("suite", figures, command_line(argv))
    print(json.dumps(figures) if args.json else "\n".join(f"{k}: {v}" for k, v in figures.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
