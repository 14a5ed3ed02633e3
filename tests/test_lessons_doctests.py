"""The examples in the lessons package's docstrings run (pytest collects doctests in dynamics/ only)."""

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
