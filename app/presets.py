"""Lecture presets: one click puts the arm in a situation that makes one point about the torques.

Data only (each preset is a state and the sentence that says what to look at); the Arm tab shows them as
buttons. Values in SI units, angles in radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dynamics import Params

from .state import ArmState


@dataclass(frozen=True)
class Preset:
    title: str
    point: str  # what the class should look at
    state: ArmState


def _deg(a: float, b: float) -> tuple[float, float]:
    return (float(np.deg2rad(a)), float(np.deg2rad(b)))


PRESETS: tuple[Preset, ...] = (
    Preset(
        "Gravity only",
        "At rest and without friction, Γ is the gravity part alone: g(mx1 + l1 m2) cos θ1 + g mx2 cos(θ1+θ2) "
        "at joint 1. Move θ1: it is largest with the arm horizontal, zero with it vertical.",
        ArmState(q=_deg(30, 45), friction=False),
    ),
    Preset(
        "Motor inertia dominates",
        "Gear ratios of 200: the rotors' n²·Ia is now larger than the links' own inertia, and the "
        "inertial part (blue) dwarfs the rest. Look at H11 and H22 in the equations.",
        ArmState(qdd=(20.0, 20.0), params=Params(n1=200.0, n2=200.0), gravity=False, friction=False),
    ),
    Preset(
        "Fast rotation: centrifugal and Coriolis",
        "In the horizontal plane at constant speeds, only the Coriolis/centrifugal part (orange) remains: "
        "l1 mx2 sin θ2 θ̇1² holds link 2 on its circle. It vanishes with θ2 = 0 and grows with θ̇1².",
        ArmState(q=_deg(0, 90), qd=(6.0, 3.0), gravity=False, friction=False),
    ),
    Preset(
        "Friction at low speed",
        "Barely moving, in the horizontal plane: friction (red) is nearly all of Γ. Reverse a speed: the "
        "Coulomb part Fs sgn(θ̇) jumps, the offset o stays.",
        ArmState(qd=(0.05, -0.05), gravity=False, friction=True),
    ),
)
