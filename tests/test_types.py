"""The code base type-checks with pyright (basedpyright's build of it, in pyright's standard mode), as
viser does: the settings are ``[tool.basedpyright]`` in pyproject.toml."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_pyright():
    checker = shutil.which("basedpyright") or str(Path(sys.executable).with_name("basedpyright"))
    assert Path(checker).exists(), "the type checker comes with the test extra: pip install -e '.[test]'"
    # The project named, not found by walking up from cwd (a stray pyrightconfig.json above would win).
    result = subprocess.run(
        [checker, "--project", str(ROOT)], cwd=ROOT, capture_output=True, text=True, timeout=600
    )
    assert result.returncode == 0, result.stdout[-6000:] + result.stderr[-2000:]
