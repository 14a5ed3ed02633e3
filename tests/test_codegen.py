"""The committed numeric kernels are exactly what the derivation generates today (no drift)."""

from __future__ import annotations

import subprocess
import sys

from dynamics.model import codegen


def test_committed_kernels_are_up_to_date():
    assert codegen.TARGET.read_text() == codegen.generate(), "run: python -m dynamics.model.codegen"


def test_import_dynamics_pulls_in_neither_sympy_nor_viser():
    code = (
        "import sys, dynamics; print('sympy' in sys.modules, 'viser' in sys.modules, 'scipy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False", "False"]
