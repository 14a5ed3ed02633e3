"""What one arm on screen is: its joint state, its parameters and its switches (SI units, radians)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from dynamics import Params


@dataclass(frozen=True)
class ArmState:
    """The state a panel reads; replaced whole on every change, so a reader never sees half an update."""

    q: tuple[float, float] = (0.0, 0.0)  # rad
    qd: tuple[float, float] = (0.0, 0.0)  # rad/s
    qdd: tuple[float, float] = (0.0, 0.0)  # rad/s²
    params: Params = field(default_factory=Params)
    gravity: bool = True  # True: vertical plane; False: horizontal plane (g plays no part)
    friction: bool = True

    def with_joint(self, name: str, joint: int, value: float) -> ArmState:
        """A copy with ``name`` ('q', 'qd' or 'qdd') of ``joint`` (0 or 1) set to ``value``."""
        values = list(getattr(self, name))
        values[joint] = float(value)
        return replace(self, **{name: (values[0], values[1])})

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return np.array(self.q), np.array(self.qd), np.array(self.qdd)
