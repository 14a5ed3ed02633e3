"""Where the arm is: the origins O2 and the tip O3 in the base frame R0 (the note's Fig. 1 geometry).

O2 = l1 x1 with x1 = (cos θ1, sin θ1); the tip O3 = O2 + l2 x2 with x2 = (cos(θ1 + θ2), sin(θ1 + θ2)),
in R0's (x0, y0) plane (y0 is "up" when the arm moves in a vertical plane: the heights z_G of §2.2 are
these y0 coordinates, the derivation's ``zG1``, ``zG2``). What the scene draws and what the page says of
it in words (``app.panels.arm.description``) read these, not a copy of them.

>>> import numpy as np
>>> from dynamics import Params
>>> np.round(tip_position(np.deg2rad([90.0, -90.0]), Params()), 3).tolist()
[0.2, 0.25]
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from .arrays import Array
from .params import Params


def elbow_position(q: npt.ArrayLike, p: Params) -> Array:
    """O2, the centre of joint 2, in R0 (m): l1 (cos θ1, sin θ1); shape (..., 2)."""
    q1 = np.asarray(q, dtype=float)[..., 0]
    return np.stack([p.l1 * np.cos(q1), p.l1 * np.sin(q1)], axis=-1)


def tip_position(q: npt.ArrayLike, p: Params) -> Array:
    """O3, the tip of link 2, in R0 (m): O2 + l2 (cos(θ1 + θ2), sin(θ1 + θ2)); shape (..., 2)."""
    q = np.asarray(q, dtype=float)
    q12 = q[..., 0] + q[..., 1]
    return elbow_position(q, p) + np.stack([p.l2 * np.cos(q12), p.l2 * np.sin(q12)], axis=-1)
