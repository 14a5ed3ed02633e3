"""The course note's printed equations, as our copy reads, checked against the derivation.

Teaching material: a student comparing the note with the tool sees where they agree, where the text
extraction of the note garbled a formula (superscripts and brackets are lost: "n21" is n1²), and where
the note itself slipped. Each entry keeps the printed form as a sympy expression, so the claim "agrees"
or "differs" is checked by the test suite, not asserted by hand.

verdict:
- "agrees": the printed form equals the derivation.
- "extraction": our copy differs only where the text extraction dropped a superscript or a dot;
  ``printed`` is the form restored, and it agrees.
- "slip": the note is wrong as printed; ``printed`` is the note's form, ``remark`` says what differs.

The remarks and ``TEXT_SLIPS`` are English, marked for the catalogues (``dynamics.model.text``): the
lessons' renderer shows them in the page's language.

Where our copy cannot show what the note printed (a lost superscript, a bracket whose end the layout
hides), the verdict is "extraction" and the reading restored is the one the units allow: a printed form
is a physical formula, every term of it in the same unit (``tests/test_note_forms.py`` checks that).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import Literal

import sympy as sp
from sympy import cos, sign, sin

from . import symbols as s
from .derivation import appendix, derive
from .linear_form import regressor
from .symbols import Sym
from .text import N_, Text

Verdict = Literal["agrees", "extraction", "slip"]

q1, q2, qd1, qd2, qdd1, qdd2 = (*s.q, *s.qd, *s.qdd)
l1, g, n1, n2 = s.l1, s.g, s.n1, s.n2


@dataclass(frozen=True)
class Printed:
    """One equation of the note: what it prints, what the derivation gives, and the verdict."""

    eq: str
    quantity: str  # LaTeX of the left-hand side
    verdict: Verdict
    remark: str
    printed: Callable[[], Sym]  # the note's right-hand side, as printed (restored for "extraction")
    derived: Callable[[], Sym]  # the derivation's

    def differs(self) -> bool:
        """True when the printed form is not the derivation's (checked symbolically)."""
        return sp.simplify(sp.expand(self.printed() - self.derived())) != 0


def _W(model: str, i: int, j: int) -> Callable[[], Sym]:
    return lambda: regressor(model)[i, j]


_w13 = l1 * (2 * cos(q2) * qdd1 + cos(q2) * qdd2 - sin(q2) * qd2**2 - 2 * sin(q2) * qd1 * qd2)
_w23 = l1 * (cos(q2) * qdd1 + sin(q2) * qd1**2)
_c12 = cos(q1 + q2)

_H11 = s.zz1 + n1**2 * s.Ia1 + s.zz2 + 2 * l1 * s.mx2 * cos(q2) + l1**2 * s.m2
_H12 = s.zz2 + l1 * s.mx2 * cos(q2)
_H22 = s.zz2 + n2**2 * s.Ia2
_Gamma1_23 = (
    _H11 * qdd1
    + _H12 * qdd2
    - l1 * s.mx2 * sin(q2) * qd2**2
    - 2 * l1 * s.mx2 * sin(q2) * qd1 * qd2
    + g * (s.mx1 + l1 * s.m2) * cos(q1)
    + g * s.mx2 * _c12
)
_Gamma2_23 = _H22 * qdd2 + _H12 * qdd1 + l1 * s.mx2 * sin(q2) * qd1**2 + g * s.mx2 * _c12


def _d(key: str, *index: int) -> Callable[[], Sym]:
    """The derivation's step ``key`` (an entry of it for a matrix), evaluated when asked."""

    def step() -> Sym:
        value = derive()[key]
        if not index:
            return value
        return value[index[0]] if len(index) == 1 else value[index]

    return step


def _a(key: str, *index: int) -> Callable[[], Sym]:
    return lambda: appendix()[key][index]


_SQUARES = N_("Our copy's text extraction loses superscripts ('n21' is n1²); restored, it agrees.")
# The gravity term of the columns of mx2, (36) and (38): printed in one layout, one verdict.
_BRACKET = N_(
    "Our copy's text extraction cannot show where the bracket after l1 closes. Closed after "
    "g cos(θ1+θ2), the entry would hold l1 g cos(θ1+θ2), in m²/s², where every other term (l1 θ̈1, "
    "l1 θ̇1²) is in m/s²: not a formula. The units leave one reading, the bracket closed before "
    "g cos(θ1+θ2); restored so, it agrees."
)

PRINTED: tuple[Printed, ...] = (
    Printed(
        "(5)",
        "U",
        "agrees",
        "",
        lambda: s.m1 * g * s.c1 * sin(q1) + s.m2 * g * (l1 * sin(q1) + s.c2 * sin(q1 + q2)),
        _d("U_c"),
    ),
    Printed(
        "(6)",
        "U",
        "agrees",
        "",
        lambda: g * s.mx1 * sin(q1) + g * s.mx2 * sin(q1 + q2) + g * l1 * s.m2 * sin(q1),
        _d("U"),
    ),
    Printed("(12)", "E_{1}", "extraction", _SQUARES, lambda: (s.zz1 + n1**2 * s.Ia1) * qd1**2 / 2, _d("E1")),
    Printed(
        "(14)",
        "E_{2}",
        "agrees",
        N_("The note calls this E_c2 in (14) and E2 in (13); it is link 2 with its rotor."),
        lambda: (
            s.zz2 * (qd1 + qd2) ** 2 / 2
            + l1 * cos(q2) * s.mx2 * qd1 * (qd1 + qd2)
            + l1**2 * s.m2 * qd1**2 / 2
            + n2**2 * s.Ia2 * qd2**2 / 2
        ),
        _d("E2"),
    ),
    Printed("(17)", "H_{11}", "extraction", _SQUARES, lambda: _H11, _d("H", 0, 0)),
    Printed("(17)", "H_{12}", "agrees", "", lambda: _H12, _d("H", 0, 1)),
    Printed("(17)", "H_{22}", "extraction", _SQUARES, lambda: _H22, _d("H", 1, 1)),
    Printed(
        "(19)",
        r"\partial L / \partial \theta_{1}",
        "agrees",
        "",
        lambda: -g * (s.mx1 + l1 * s.m2) * cos(q1) - g * s.mx2 * _c12,
        _d("dL_dq1"),
    ),
    Printed(
        "(20)",
        r"\partial L / \partial \theta_{2}",
        "agrees",
        "",
        lambda: -l1 * s.mx2 * sin(q2) * qd1 * (qd1 + qd2) - g * s.mx2 * _c12,
        _d("dL_dq2"),
    ),
    Printed(
        "(21)",
        r"\frac{d}{dt} \partial L / \partial \dot\theta_{1}",
        "agrees",
        "",
        lambda: (
            _H11 * qdd1 - 2 * l1 * s.mx2 * sin(q2) * qd1 * qd2 + _H12 * qdd2 - l1 * s.mx2 * sin(q2) * qd2**2
        ),
        _d("ddt_dL_dqd1"),
    ),
    Printed(
        "(22)",
        r"\frac{d}{dt} \partial L / \partial \dot\theta_{2}",
        "agrees",
        "",
        lambda: _H22 * qdd2 + _H12 * qdd1 - l1 * s.mx2 * sin(q2) * qd1 * qd2,
        _d("ddt_dL_dqd2"),
    ),
    Printed("(23)", r"\Gamma_{1}", "agrees", "", lambda: _Gamma1_23, _d("Gamma_rigid", 0)),
    Printed("(23)", r"\Gamma_{2}", "agrees", "", lambda: _Gamma2_23, _d("Gamma_rigid", 1)),
    Printed(
        "(24)",
        r"\Gamma_{1}",
        "agrees",
        "",
        lambda: _Gamma1_23 + s.Fs1 * sign(qd1) + s.o1 + s.Fv1 * qd1,
        _d("Gamma", 0),
    ),
    Printed(
        "(24)",
        r"\Gamma_{2}",
        "agrees",
        "",
        lambda: _Gamma2_23 + s.Fs2 * sign(qd2) + s.o2 + s.Fv2 * qd2,
        _d("Gamma", 1),
    ),
    Printed("(27)", r"w_{13}", "extraction", _SQUARES, lambda: _w13, _W("horizontal", 0, 2)),
    Printed("(27)", r"w_{23}", "extraction", _SQUARES, lambda: _w23, _W("horizontal", 1, 2)),
    Printed(
        "(26)",
        r"W_{24}",
        "extraction",
        N_(
            "Our copy reads 'n2 θ̈2' for the column of Ia2: the square is lost. It is n2² θ̈2, since the "
            "rotor's "
            "inertia is seen through the square of the gear ratio, eq. (14)."
        ),
        lambda: n2**2 * qdd2,
        _W("horizontal", 1, 3),
    ),
    Printed(
        "(28)",
        r"J_{a}",
        "extraction",
        _SQUARES,
        lambda: s.zz1 + n1**2 * s.Ia1 + l1**2 * s.m2,
        # From H of eq. (17): H11 - H12 = Ja + l1 mx2 cos θ2, so Ja is what is left at θ2 = π/2 -- the
        # part of the inertia of joint 1 that neither zz2 nor mx2 carries.
        lambda: (derive()["H"][0, 0] - derive()["H"][0, 1]).subs(q2, sp.pi / 2),
    ),
    Printed(
        "(36)", r"w'_{13}", "extraction", _BRACKET, lambda: _w13 + g * _c12, _W("vertical_friction", 0, 2)
    ),
    Printed(
        "(36)", r"w'_{23}", "extraction", _BRACKET, lambda: _w23 + g * _c12, _W("vertical_friction", 1, 2)
    ),
    Printed(
        "(37)",
        r"W_{14}",
        "slip",
        N_(
            "The column of Ia1 reads n1² θ̇1 (a speed) in our copy, though the dots of θ̈ survive everywhere "
            "else in the same matrix. Ia1 is an inertia: it multiplies an acceleration, n1² θ̈1, like zz1's "
            "θ̈1 beside it."
        ),
        lambda: n1**2 * qd1,
        _W("standard", 0, 3),
    ),
    Printed(
        "(38)",
        r"w_{16}",
        "extraction",
        Text(
            N_(
                "{bracket} Our copy also reads '−2 sin(θ2) θ̇1 2' at the end of the bracket: it is −2 "
                "sin(θ2) θ̇1 θ̇2."
            ),
            bracket=Text(_BRACKET),
        ),
        lambda: _w13 + g * _c12,
        _W("standard", 0, 5),
    ),
    Printed(
        "(38)",
        r"w_{17}",
        "extraction",
        _SQUARES,
        lambda: l1**2 * qdd1 + l1 * g * cos(q1),
        _W("standard", 0, 6),
    ),
    Printed("(38)", r"w_{26}", "extraction", _BRACKET, lambda: _w23 + g * _c12, _W("standard", 1, 5)),
    Printed(
        "(43)",
        r"H'_{12}",
        "slip",
        N_(
            "Rotor 2 turns at θ̇1 + n2 θ̇2, so ½ Ia2 (θ̇1 + n2 θ̇2)² holds n2 Ia2 θ̇1 θ̇2: H'12 gains n2 "
            "Ia2, "
            "not Ia2. (Eq. (42) also calls this rotor's energy Er1 and its mass mr1: it is rotor 2's.)"
        ),
        lambda: s.zz2 + s.Ia2 + l1 * s.mx2 * cos(q2),
        _a("H_prime", 0, 1),
    ),
    Printed(
        "(45)",
        r"\mathit{Ia}'_{2}",
        "slip",
        N_(
            "With the correct H'12, zz2' = zz2 + n2 Ia2 and n2² Ia2' = (n2² − n2) Ia2, so Ia2' = (1 − "
            "1/n2) Ia2; "
            "and for H'11 to keep the form of (17) it must hold zz2' as H'12 does, so "
            "zz1' = zz1 + mr2 r1² + (1 − n2) Ia2. The note's (44) keeps zz2 in H'11 and its (45) reads "
            "Ia2' = (n2 − 1) Ia2 in our copy (or (n2² − 1) Ia2 if a square was lost), which fits neither. "
            "Its conclusion stands: the form of eqs. (16)-(17) is right, with reinterpreted parameters."
        ),
        lambda: (n2 - 1) * s.Ia2,
        lambda: _regrouped(s.Ia2p),
    ),
)


def _regrouped(primed: sp.Symbol) -> sp.Expr:
    """What the appendix's derivation finds for a reinterpreted parameter (zz1', mx1', zz2', Ia2')."""
    return next(eq.rhs for eq in appendix()["regroup"] if eq.lhs == primed)


# Slips in the prose rather than in an equation: (where, what), both marked for the catalogues.
TEXT_SLIPS: tuple[tuple[str, str], ...] = (
    (
        N_("§2.7"),
        N_(
            "the text refers to 'figure 2.7', case (a) and case (b), after the number of its section: the "
            "figure of symmetrical and non-symmetrical Coulomb friction is the note's Figure 3."
        ),
    ),
    (
        N_("(36), (38)"),
        N_(
            "the columns of mx2 are labelled w'13(θ2), w'23(θ2) in (36) and w16(θ2), w26(θ2) in (38), but "
            "their "
            "gravity term g cos(θ1+θ2) makes them functions of θ1 too."
        ),
    ),
    (
        N_("§3.2"),
        N_("'our four Ki parameters (in this case Ja . . . Jb)': the four are Ja, zz2, mx2 and Ia2."),
    ),
    (
        N_("§4, eq. (42)"),
        N_("the energy of rotor 2 is labelled Er1 and its mass mr1; they are rotor 2's (Er2, mr2)."),
    ),
    (
        N_("§4, eq. (45)"),
        N_(
            "the appendix rewrites the kinetic energy only (eq. (39)): rotor 2's mass, taken out of link 1, "
            "enters E as ½ mr2 r1² θ̇1² but its weight is left out of U. Its centre is at height r1 sin "
            "θ1, so "
            "in the vertical plane U gains g mr2 r1 sin θ1 and Γ1 gains g mr2 r1 cos θ1: the note's IDM "
            "needs "
            "a fourth reinterpreted parameter, mx1' = mx1 + mr2 r1, beside zz1', zz2' and Ia2'. Without it, "
            "the note's IDM misses g mr2 r1 cos θ1 at joint 1."
        ),
    ),
)


@cache
def by_equation() -> dict[str, tuple[Printed, ...]]:
    """The entries grouped by equation number, for lessons that discuss one equation."""
    out: dict[str, list[Printed]] = {}
    for entry in PRINTED:
        out.setdefault(entry.eq, []).append(entry)
    return {eq: tuple(entries) for eq, entries in out.items()}
