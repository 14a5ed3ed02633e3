"""The sped-up property cast gives what viser's own gives, for every property hint viser declares
and values of every kind a panel assigns (numbers, tuples, arrays of each dtype, colours, text)."""

from __future__ import annotations

import dataclasses
import inspect
from typing import get_type_hints

import numpy as np
import pytest
from viser import _assignable_props_api as props_api
from viser import _messages

from app.serving import viser_speedups

VALUES = [
    None, True, 3, 2.5, "text <b>", (1.0, 2.0, 3.0), (1, 2), ((1.0, 2.0), (3.0, 4.0)),
    (np.zeros(2), np.ones(3, dtype=np.float32)), [1.0, 2.0], np.arange(6, dtype=np.int64).reshape(2, 3),
    np.linspace(0, 1, 4), np.linspace(0, 1, 4).astype(np.float32), np.array([[0.2, 0.5, 1.0]]),
    np.array([[10, 200, 255]], dtype=np.uint8), np.array([[300, -4, 7]]), (200, 10, 30),
]  # fmt: skip


def prop_hints() -> list[tuple[str, str, object]]:
    hints = []
    for name, cls in inspect.getmembers(_messages, inspect.isclass):
        if name.endswith("Props") and dataclasses.is_dataclass(cls):
            hints += [(name, field, hint) for field, hint in get_type_hints(cls).items()]
    return hints


def same(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.dtype == b.dtype
            and a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
        )  # fmt: skip
    if isinstance(a, tuple) or isinstance(b, tuple):
        return type(a) is type(b) and len(a) == len(b) and all(map(same, a, b))
    return type(a) is type(b) and a == b


HINTS = prop_hints()


class Viser:
    _cast_value_recursive = viser_speedups.ORIGINAL  # recursion goes through the instance's method


class Ours:
    _cast_value_recursive = viser_speedups.cast_value_recursive


def test_every_kind_of_hint_is_covered():
    assert len(HINTS) > 200
    kinds = {repr(h) for _, _, h in HINTS}
    assert any("float32" in k for k in kinds) and any("uint8" in k for k in kinds)
    assert any("Tuple[float, ...]" in k or "tuple[float, ...]" in k for k in kinds)


def test_the_cast_is_viser_own_for_every_hint_and_value():
    differ = []
    for props, field, hint in HINTS:
        for value in VALUES:
            try:
                expected = Viser()._cast_value_recursive(hint, value, field)
            except Exception as exc:  # the same refusal, then
                with pytest.raises(type(exc)):
                    Ours()._cast_value_recursive(hint, value, field)
                continue
            if not same(Ours()._cast_value_recursive(hint, value, field), expected):
                differ.append(f"{props}.{field} = {value!r}")
    assert not differ, differ


def test_installed_by_the_app(served):
    assert props_api.AssignablePropsBase._cast_value_recursive is viser_speedups.cast_value_recursive
    assert viser_speedups.ORIGINAL is not viser_speedups.cast_value_recursive
