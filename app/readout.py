"""The numbers every panel shows for one state, computed once per change by ``dynamics``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dynamics import PARTS, breakdown, inertia_matrix

from .state import ArmState

__all__ = ["PARTS", "Readout", "read"]


@dataclass(frozen=True)
class Readout:
    """Torque parts (N·m, per joint), their total and H(q) for one ``ArmState``."""

    state: ArmState
    parts: dict[str, np.ndarray]  # part -> (2,)
    total: np.ndarray  # (2,)
    H: np.ndarray  # (2, 2)

    def finite(self) -> bool:
        """Every number shown is finite (huge parameters can overflow to ∞ or NaN)."""
        arrays = (*self.parts.values(), self.total, self.H)
        return all(bool(np.isfinite(a).all()) for a in arrays)


def read(state: ArmState) -> Readout:
    """Everything the panels display for ``state`` (one call into dynamics each)."""
    q, qd, qdd = state.arrays()
    parts = breakdown(q, qd, qdd, state.params, gravity=state.gravity, friction=state.friction)
    total = sum(parts.values(), start=np.zeros(2))
    return Readout(state, parts, total, inertia_matrix(q, state.params))
