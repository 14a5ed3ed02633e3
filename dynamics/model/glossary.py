"""The glossary: every symbol of the course note, its meaning, SI unit, display form and place in the note.

One table serves the code, the GUI labels, the lesson text and the rendered equations, so that a symbol
reads the same everywhere. Code names follow the note's spelling (``zz1``, ``mx2``, ``Ia1``, ``Fs1``);
the note's θ1, θ̇1, θ̈1 are ``q1``, ``qd1``, ``qdd1`` in code (vectors ``q``, ``qd``, ``qdd``).

Source: G. Garcia and M. Stein, *Inverse Dynamic Model of the 2R robot with gravity using Lagrange's
method*, ECN/RWU, 2022, and its reference [2] (G. Garcia, M. Stein, *General description and parameters
of the 2R robot*) for the parameters.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ._kernels import REGROUPED_TEXT  # generated from dynamics.model.linear_form.REGROUPED
from .text import N_, Text

# state: the joint variables; constant: known, not identified; parameter: of the robot, to identify;
# regrouped: combinations of parameters (§3, and the appendix's reinterpreted ones); appendix: of the
# four-solid model of §4 only; derived: quantities computed from the others (no symbol of their own);
# newton_euler: quantities of the second route; control: the control lab's tracking errors, commanded
# accelerations and gains.
Kind = Literal[
    "state", "parameter", "constant", "regrouped", "appendix", "newton_euler", "derived", "control"
]

# The physical parts of Γ, in this order everywhere (the derivation's steps, the breakdown, the page):
# inertial H(q) q̈, Coriolis/centrifugal C(q, q̇) q̇, gravity ∂U/∂q, friction Fs sgn(q̇) + o + Fv q̇.
PARTS: tuple[str, ...] = ("inertial", "coriolis", "gravity", "friction")


@dataclass(frozen=True)
class Entry:
    """One symbol: how code spells it, how the note writes it, what it means.

    ``meaning`` and ``note`` are English, marked for the catalogues (``dynamics.model.text``): a page
    shows them with ``tr.text(entry.meaning)``, ``tr.text(entry.note)``."""

    name: str
    latex: str
    meaning: str
    unit: str
    note: str
    kind: Kind


def _e(name: str, latex: str, meaning: str, unit: str, note: str, kind: Kind) -> Entry:
    return Entry(name, latex, meaning, unit, note, kind)


_ENTRIES = (
    # Joint state (the note's θi and their time derivatives).
    _e(
        "q1",
        r"\theta_{1}",
        N_("angle of joint 1, from the horizontal x0 axis"),
        "rad",
        N_("Fig. 1, §2.2"),
        "state",
    ),
    _e(
        "q2",
        r"\theta_{2}",
        N_("angle of joint 2, link 2 relative to link 1"),
        "rad",
        N_("Fig. 1, §2.2"),
        "state",
    ),
    _e("qd1", r"\dot{\theta}_{1}", N_("speed of joint 1"), "rad/s", N_("§2.3"), "state"),
    _e("qd2", r"\dot{\theta}_{2}", N_("speed of joint 2"), "rad/s", N_("§2.3"), "state"),
    _e("qdd1", r"\ddot{\theta}_{1}", N_("acceleration of joint 1"), "rad/s²", N_("§2.5"), "state"),
    _e("qdd2", r"\ddot{\theta}_{2}", N_("acceleration of joint 2"), "rad/s²", N_("§2.5"), "state"),
    _e(
        "Gamma1",
        r"\Gamma_{1}",
        N_("torque of joint 1 (motor torque seen at the joint)"),
        "N·m",
        N_("eq. (23)-(24)"),
        "derived",
    ),
    _e("Gamma2", r"\Gamma_{2}", N_("torque of joint 2"), "N·m", N_("eq. (23)-(24)"), "derived"),
    # Constants of the robot that are not identified.
    _e(
        "l1",
        r"l_{1}",
        N_("length of link 1 (O1 to O2)"),
        "m",
        N_("Fig. 1; §3.1: known, not identified"),
        "constant",
    ),
    _e(
        "l2",
        r"l_{2}",
        N_("length of link 2 (O2 to the tip), for drawing only"),
        "m",
        N_("Fig. 1"),
        "constant",
    ),
    _e("g", r"g", N_("acceleration of gravity"), "m/s²", N_("eq. (5)"), "constant"),
    _e(
        "n1",
        r"n_{1}",
        N_("gear ratio of joint 1 (rotor speed / joint speed)"),
        "1",
        N_("eq. (12)"),
        "constant",
    ),
    _e("n2", r"n_{2}", N_("gear ratio of joint 2"), "1", N_("eq. (14)"), "constant"),
    # Standard inertial parameters, in the order of the note's vector χ, eq. (3).
    _e(
        "zz1",
        r"\mathit{zz}_{1}",
        N_("inertia of link 1 about joint axis z1 (at O1)"),
        "kg·m²",
        N_("eq. (3), (10)"),
        "parameter",
    ),
    _e(
        "mx1",
        r"\mathit{mx}_{1}",
        N_("first moment of link 1 along x1: m1·c1"),
        "kg·m",
        N_("eq. (3), (6)"),
        "parameter",
    ),
    _e(
        "m1",
        r"m_{1}",
        N_("mass of link 1 (with the stator of motor 2)"),
        "kg",
        N_("eq. (3), (5)"),
        "parameter",
    ),
    _e(
        "Ia1",
        r"\mathit{Ia}_{1}",
        N_("inertia of the rotor of motor 1 (with its gearbox)"),
        "kg·m²",
        N_("eq. (3), (12)"),
        "parameter",
    ),
    _e(
        "zz2",
        r"\mathit{zz}_{2}",
        N_("inertia of link 2 about joint axis z2 (at O2)"),
        "kg·m²",
        N_("eq. (3), (13)"),
        "parameter",
    ),
    _e(
        "mx2",
        r"\mathit{mx}_{2}",
        N_("first moment of link 2 along x2: m2·c2"),
        "kg·m",
        N_("eq. (3), (6)"),
        "parameter",
    ),
    _e("m2", r"m_{2}", N_("mass of link 2"), "kg", N_("eq. (3), (5)"), "parameter"),
    _e(
        "Ia2",
        r"\mathit{Ia}_{2}",
        N_("inertia of the rotor of motor 2 (with its gearbox)"),
        "kg·m²",
        N_("eq. (3), (14)"),
        "parameter",
    ),
    # Friction parameters, eq. (24).
    _e("Fs1", r"F_{s1}", N_("Coulomb friction of joint 1"), "N·m", N_("eq. (24)"), "parameter"),
    _e(
        "o1",
        r"o_{1}",
        N_("offset of the Coulomb friction of joint 1 (asymmetry)"),
        "N·m",
        N_("eq. (24), Fig. 3"),
        "parameter",
    ),
    _e("Fv1", r"F_{v1}", N_("viscous friction of joint 1"), "N·m·s/rad", N_("eq. (24)"), "parameter"),
    _e("Fs2", r"F_{s2}", N_("Coulomb friction of joint 2"), "N·m", N_("eq. (24)"), "parameter"),
    _e(
        "o2",
        r"o_{2}",
        N_("offset of the Coulomb friction of joint 2"),
        "N·m",
        N_("eq. (24), Fig. 3"),
        "parameter",
    ),
    _e("Fv2", r"F_{v2}", N_("viscous friction of joint 2"), "N·m·s/rad", N_("eq. (24)"), "parameter"),
    # Regrouped (minimal) parameters, §3.
    _e(
        "Ja",
        r"J_{a}",
        Text(N_("regrouped inertia of joint 1: {formula}"), formula=REGROUPED_TEXT["Ja"]),
        "kg·m²",
        N_("eq. (28)"),
        "regrouped",
    ),
    _e(
        "MXa",
        r"\mathit{MX}_{a}",
        Text(N_("regrouped first moment of link 1: {formula}"), formula=REGROUPED_TEXT["MXa"]),
        "kg·m",
        N_("eq. (34)"),
        "regrouped",
    ),
    # Where the centres of mass are, before the note writes mx_j = m_j c_j.
    _e("c1", r"c_{1}", N_("distance O1G1 along x1 (mx1 = m1·c1)"), "m", N_("§2.2, Fig. 2"), "parameter"),
    _e("c2", r"c_{2}", N_("distance O2G2 along x2 (mx2 = m2·c2)"), "m", N_("§2.2, Fig. 2"), "parameter"),
    # The appendix (§4): rotor 2 as a solid of its own, and the parameters the note's model then holds.
    _e(
        "mr2",
        r"m_{r2}",
        N_("mass of the rotor of motor 2, a solid of its own on link 1"),
        "kg",
        N_("§4, eq. (42)"),
        "appendix",
    ),
    _e(
        "r1",
        r"r_{1}",
        N_("distance from O1 to the axis of rotor 2, along x1 (r1 = l1 on this arm)"),
        "m",
        N_("§4, eq. (42)"),
        "appendix",
    ),
    _e(
        "zz1p",
        r"\mathit{zz}'_{1}",
        N_("zz1 as the note's model sees the four-solid arm (rotor 2 included)"),
        "kg·m²",
        N_("§4, eq. (45)"),
        "regrouped",
    ),
    _e(
        "mx1p",
        r"\mathit{mx}'_{1}",
        N_("mx1 as the note's model sees the four-solid arm (rotor 2's weight included)"),
        "kg·m",
        N_("§4 (missing from eq. (45))"),
        "regrouped",
    ),
    _e(
        "zz2p",
        r"\mathit{zz}'_{2}",
        N_("zz2 as the note's model sees the four-solid arm"),
        "kg·m²",
        N_("§4, eq. (45)"),
        "regrouped",
    ),
    _e(
        "Ia2p",
        r"\mathit{Ia}'_{2}",
        N_("Ia2 as the note's model sees the four-solid arm"),
        "kg·m²",
        N_("§4, eq. (45)"),
        "regrouped",
    ),
    # Derived quantities shown by the lessons and the app.
    _e(
        "U",
        r"U",
        N_("potential energy of the arm (zero when fully extended horizontally)"),
        "J",
        N_("eq. (5)-(6)"),
        "derived",
    ),
    _e("E", r"E", N_("kinetic energy of the arm, rotors included"), "J", N_("eq. (15)-(16)"), "derived"),
    _e("L", r"L", N_("Lagrangian L = E - U"), "J", N_("eq. (18)"), "derived"),
    _e("H11", r"H_{11}", N_("inertia matrix entry (1,1), depends on θ2"), "kg·m²", N_("eq. (17)"), "derived"),
    _e(
        "H12",
        r"H_{12}",
        N_("inertia matrix entry (1,2) = (2,1), depends on θ2"),
        "kg·m²",
        N_("eq. (17)"),
        "derived",
    ),
    _e("H22", r"H_{22}", N_("inertia matrix entry (2,2), constant"), "kg·m²", N_("eq. (17)"), "derived"),
    # The Newton–Euler route (dynamics.model.newton_euler): the joint moments' components along the axes.
    _e(
        "n1z",
        r"n_{1z}",
        N_("moment about z1 that the base exerts on link 1 at O1 (Newton–Euler)"),
        "N·m",
        N_("Newton–Euler, backward recursion"),
        "newton_euler",
    ),
    _e(
        "n2z",
        r"n_{2z}",
        N_("moment about z2 that link 1 exerts on link 2 at O2 (Newton–Euler)"),
        "N·m",
        N_("Newton–Euler, backward recursion"),
        "newton_euler",
    ),
    # The control lab (dynamics.control): tracking errors, the commanded acceleration, gains.
    *(
        _e(f"{name}{j}", latex.format(j=j), Text(meaning, j=j), unit, N_("control lab"), "control")
        for name, latex, meaning, unit in (
            ("e", r"e_{{{j}}}", N_("tracking error θ_r - θ of joint {j}"), "rad"),
            ("ed", r"\dot{{e}}_{{{j}}}", N_("rate of the tracking error of joint {j}"), "rad/s"),
            ("edd", r"\ddot{{e}}_{{{j}}}", N_("acceleration of the tracking error of joint {j}"), "rad/s²"),
            ("qddr", r"\ddot{{\theta}}_{{r{j}}}", N_("reference acceleration of joint {j}"), "rad/s²"),
            ("v", r"v_{{{j}}}", N_("acceleration that computed torque asks of joint {j}"), "rad/s²"),
            ("Kp", r"K_{{p{j}}}", N_("proportional gain of computed torque of joint {j}"), "1/s²"),
            ("Kv", r"K_{{v{j}}}", N_("derivative gain of computed torque of joint {j}"), "1/s"),
        )
        for j in (1, 2)
    ),
    _e(
        "omega",
        r"\omega",
        N_("natural frequency of the tracking error"),
        "rad/s",
        N_("control lab"),
        "control",
    ),
    _e("zeta", r"\zeta", N_("damping ratio of the tracking error"), "1", N_("control lab"), "control"),
)

GLOSSARY: dict[str, Entry] = {entry.name: entry for entry in _ENTRIES}
