"""What each step of the Newton–Euler recursion is: its symbol, frame, unit and meaning (no sympy).

One table for the numeric ``recursion``, the symbolic ``derive`` and every view of them (the app's
table, the lessons' equations), in the order the algorithm computes them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True)
class StepInfo:
    """One quantity of the recursion: ``key`` as in ``recursion()`` and ``derive()``."""

    key: str
    latex: str  # the left-hand side, with its frame as a leading superscript
    title: str
    unit: str
    phase: Literal["forward", "link", "backward", "torque"]


def _s(key: str, latex: str, title: str, unit: str, phase: str) -> StepInfo:
    return StepInfo(key, latex, title, unit, phase)  # type: ignore[arg-type]


STEPS: tuple[StepInfo, ...] = (
    _s("omega1", r"{}^{1}\omega_{1}", "rotation vector of link 1, in R1", "rad/s", "forward"),
    _s("omegad1", r"{}^{1}\dot{\omega}_{1}", "its rate, in R1", "rad/s²", "forward"),
    _s("vdO1", r"{}^{1}\dot{v}_{O_1}", "acceleration of O1 (fixed), in R1", "m/s²", "forward"),
    _s("vdG1", r"{}^{1}\dot{v}_{G_1}", "acceleration of G1, in R1", "m/s²", "forward"),
    _s("g1", r"{}^{1}g", "gravity, in R1", "m/s²", "forward"),
    _s("F1", r"{}^{1}F_{1}", "total force on link 1: m1 v̇_G1 (Newton)", "N", "link"),
    _s("N1", r"{}^{1}N_{1}", "total moment on link 1 about O1 (Euler)", "N·m", "link"),
    _s("omega2", r"{}^{2}\omega_{2}", "rotation vector of link 2, in R2", "rad/s", "forward"),
    _s("omegad2", r"{}^{2}\dot{\omega}_{2}", "its rate, in R2", "rad/s²", "forward"),
    _s("vdO2_R1", r"{}^{1}\dot{v}_{O_2}", "acceleration of O2, in R1", "m/s²", "forward"),
    _s("vdO2", r"{}^{2}\dot{v}_{O_2}", "acceleration of O2, in R2", "m/s²", "forward"),
    _s("vdG2", r"{}^{2}\dot{v}_{G_2}", "acceleration of G2, in R2", "m/s²", "forward"),
    _s("g2", r"{}^{2}g", "gravity, in R2", "m/s²", "forward"),
    _s("F2", r"{}^{2}F_{2}", "total force on link 2: m2 v̇_G2 (Newton)", "N", "link"),
    _s("N2", r"{}^{2}N_{2}", "total moment on link 2 about O2 (Euler)", "N·m", "link"),
    _s("force2", r"{}^{2}f_{2}", "force of link 1 on link 2 at O2", "N", "backward"),
    _s("moment2", r"{}^{2}n_{2}", "moment of link 1 on link 2 about O2", "N·m", "backward"),
    _s("force1", r"{}^{1}f_{1}", "force of the base on link 1 at O1", "N", "backward"),
    _s("moment1", r"{}^{1}n_{1}", "moment of the base on link 1 about O1", "N·m", "backward"),
    _s("Gamma", r"\Gamma", "joint torques: n_j · z_j, the rotor and friction", "N·m", "torque"),
)

BY_KEY: dict[str, StepInfo] = {st.key: st for st in STEPS}
