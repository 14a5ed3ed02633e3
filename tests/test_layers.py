"""The layers hold: import-linter's contracts (pyproject.toml) are kept, and each breaks on an old import.

The contracts (``[tool.importlinter]``): app above lessons above dynamics; dynamics imports no app, lesson
or viser; inside dynamics the model below simulation, below control, below identification, below the
labs; the lecture does not import the server; no import circle between the modules of a package. The
tree is checked as it is, then a copy of it is given back, one at a time, an import that the code had
before the layers were drawn (or one of its kind), and the contract that forbids it must break, naming it.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("app", "lessons", "dynamics")
LINT_IMPORTS = str(Path(sys.executable).with_name("lint-imports"))  # import-linter's command


def lint(tree: Path, *contracts: str) -> subprocess.CompletedProcess[str]:
    """``lint-imports`` on ``tree`` (its pyproject.toml, its packages first on the path), for ``contracts``
    (all when none)."""
    env = {**os.environ, "PYTHONPATH": str(tree)}  # before the editable install's finder
    return subprocess.run(
        [sys.executable, LINT_IMPORTS, "--no-cache", "--no-logo", *(f"--contract={c}" for c in contracts)],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
    )


def test_the_tree_keeps_every_contract():
    result = lint(ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "0 broken" in result.stdout, result.stdout


@pytest.fixture(scope="module")
def copy(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The packages' Python files and pyproject.toml, copied once (each test restores what it changes)."""
    tree = tmp_path_factory.mktemp("tree")
    shutil.copy(ROOT / "pyproject.toml", tree)
    for package in PACKAGES:
        shutil.copytree(
            ROOT / package,
            tree / package,
            ignore=lambda folder, names: [
                n
                for n in names
                if not (n.endswith(".py") or (Path(folder) / n).is_dir()) or n == "__pycache__"
            ],
        )
    return tree


# (contract, module changed, the import given back, what the report must say: the import, or the circle)
OLD_IMPORTS = [
    (
        "dynamics",
        "dynamics/control/arms.py",
        "from ..identification.consistency import constrained_fit",
        "dynamics.control.arms -> dynamics.identification.consistency",
    ),
    (
        "dynamics",
        "dynamics/simulation.py",
        "from .control.simulate import integrate",
        "dynamics.simulation -> dynamics.control.simulate",
    ),
    (
        "dynamics",
        "dynamics/control/simulate.py",
        "from ..lab.control import lab_reference",
        "dynamics.control.simulate -> dynamics.lab.control",
    ),
    (
        "dynamics",
        "dynamics/model/numeric.py",
        "from ..simulation import Motion",
        "dynamics.model.numeric -> dynamics.simulation",
    ),
    (
        "lecture",
        "app/lecture/hall.py",
        "if TYPE_CHECKING:\n    from ..server import App, ArmView",
        "app.lecture.hall -> app.server",
    ),
    ("acyclic", "app/lecture/hall.py", "from .. import server", "No cycles are allowed in app."),
    (
        "acyclic",
        "dynamics/control/arms.py",
        "from ..identification import consistency",
        "No cycles are allowed in dynamics.",
    ),
    ("headless", "dynamics/model/numeric.py", "import viser", "dynamics.model.numeric -> viser"),
    (
        "headless",
        "dynamics/model/params.py",
        "from app import safe_text",
        "dynamics.model.params -> app.safe_text",
    ),
    ("packages", "lessons/course.py", "from app import safe_text", "lessons.course -> app.safe_text"),
]


@pytest.mark.parametrize(("contract", "module", "line", "named"), OLD_IMPORTS)
def test_each_contract_breaks_on_an_old_import(copy: Path, contract: str, module: str, line: str, named: str):
    path = copy / module
    source = path.read_text()
    try:
        path.write_text(source + "\n" + line + "\n")
        result = lint(copy, contract)
    finally:
        path.write_text(source)
    report = result.stdout + result.stderr
    assert result.returncode == 1, report
    assert "BROKEN" in report and named in report, report


def test_the_copy_keeps_them_without_the_old_imports(copy: Path):
    """The breaks above are the old imports' own: the copy, as it is restored, keeps every contract."""
    result = lint(copy)
    assert result.returncode == 0, result.stdout + result.stderr
