"""One hot spot of viser 1.1.1, removed without changing what it does.

Every assignment to a handle's property (an HTML cell's ``content``, a node's ``wxyz``) goes through
``AssignablePropsBase._cast_value_recursive``, which compares the property's type hint with
``npt.NDArray[np.float16]``, ``[np.float32]``, ``[np.float64]`` and ``[np.uint8]``, building those four
typing aliases anew at each call (~25 µs of ``typing`` machinery). A render assigns a few dozen
properties: under a hall's slider traffic this was 12% of the server's time (py-spy, GIL samples).
:func:`install` puts in its place the same function with the four aliases built once: the same
branches in the same order, so the same results (``tests/test_app_viser_speedups.py`` checks it
against viser's own on every property hint viser declares).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from . import viser_private as vp

F16, F32, F64, U8 = (npt.NDArray[t] for t in (np.float16, np.float32, np.float64, np.uint8))
ORIGINAL = vp.VISER_CAST_VALUE


def cast_value_recursive(self: Any, hint: Any, value: Any, prop_name: str) -> Any:
    """viser 1.1.1's ``_cast_value_recursive``, line for line, with the aliases above."""
    if hint == F16:
        return np.asarray(value).astype(np.float16)
    elif hint == F32:
        return np.asarray(value).astype(np.float32)
    elif hint == F64:
        return np.asarray(value).astype(np.float64)
    elif hint == U8 and "color" in prop_name:
        return vp.colors_to_uint8(value)
    if isinstance(value, np.ndarray):
        return value
    if (
        isinstance(value, tuple)
        and hasattr(hint, "__origin__")
        and hint.__origin__ is tuple
        and hasattr(hint, "__args__")
        and len(hint.__args__) == 2
        and hint.__args__[1] is ...
    ):
        element_type = hint.__args__[0]
        return tuple(cast_value_recursive(self, element_type, item, prop_name) for item in value)
    return value


def install() -> None:
    """Use :func:`cast_value_recursive` for every handle of the process (idempotent)."""
    vp.replace_cast_value(cast_value_recursive)
