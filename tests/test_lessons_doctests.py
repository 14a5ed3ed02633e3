"""The examples of the lessons package run: its docstrings (pytest collects doctests in dynamics/ only) and
its guide for teachers."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = [
    "lessons",
    "lessons.build",
    "lessons.parse",
    "lessons.progress",
    "lessons.refs",
]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0


def test_the_teachers_guide_examples_run():
    import re
    from pathlib import Path

    guide = (Path(__file__).resolve().parents[1] / "lessons" / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", guide, flags=re.S)
    assert blocks
    for block in blocks:
        exec(compile(block, "lessons/README.md", "exec"), {})
