"""What hints and remarks say about signs is what the derivation says.

A hint that names a term gives it with its sign: that term, with that sign, must be what the mistake
removed (or the term it got wrong), in every exercise that shows the hint. An equation a hint or a
remark states (dH12/dt = −l1 mx2 sin θ2 θ̇2, zz1' = ...) must hold. And every sign written in a hint or
a remark (each "−", each explicit "+" before a term) must lie in one of the claims checked here, or in
a quotation of the note's printed forms, which must then differ from the derivation: a new sign in a
hint fails this test until someone checks it.

The named quantities (∂U/∂θ1, dH12/dt, zz2'...) are computed here from the derivation with sympy's
own differentiation; the formulas are read with the lessons' parser, in the notation the lessons print.
"""

from __future__ import annotations

import re
from collections.abc import Callable

import pytest
import sympy as sp

import lessons
from dynamics.control.derivation import closed_loop
from dynamics.model import symbols as s
from dynamics.model.derivation import appendix, ddt, derive, rot_z
from dynamics.model.linear_form import regressor
from dynamics.model.newton_euler import derive as newton_euler
from dynamics.model.note_forms import PRINTED, TEXT_SLIPS
from dynamics.model.properties_form import properties
from lessons.build import to_sympy
from lessons.content import mistake_hints
from lessons.judge import answer_key
from lessons.mistakes import variants
from lessons.parse import parse

D = derive()
U, E, L, H = D["U"], D["E"], D["L"], D["H"]
NE, P = newton_euler(), properties()  # the second route's steps, the properties' (their own derivations)
CT = closed_loop()  # computed torque: v and the error equation
REGROUP = {eq.lhs: eq.rhs for eq in appendix()["regroup"]}
alpha = sp.Symbol("alpha", real=True)
QD = sp.Matrix(s.qd)

# The quantities hints name in words, from the derivation (independently differentiated here).
VOCAB: dict[str, sp.Expr | sp.Matrix] = {
    "∂U/∂θ1": sp.diff(U, s.q1),
    "∂U/∂θ2": sp.diff(U, s.q2),
    "∂L/∂θ1": sp.diff(L, s.q1),
    "∂L/∂θ2": sp.diff(L, s.q2),
    "∂E/∂θ2": sp.diff(E, s.q2),
    "dH11/dt": ddt(H[0, 0]),
    "dH12/dt": ddt(H[0, 1]),
    "dH11/dt θ̇1": ddt(H[0, 0]) * s.qd1,
    "d/dt cos θ2": ddt(sp.cos(s.q2)),
    "d/dθ2 cos θ2": sp.diff(sp.cos(s.q2), s.q2),
    "d/dθ2 sin(θ1+θ2)": sp.diff(sp.sin(s.q1 + s.q2), s.q2),
    "d/dα cos α": sp.diff(sp.cos(alpha), alpha),
    "sin α": sp.sin(alpha),
    "zz1'": REGROUP[s.zz1p],
    "mx1'": REGROUP[s.mx1p],
    "zz2'": REGROUP[s.zz2p],
    "Ia2'": REGROUP[s.Ia2p],
    "n2² Ia2'": s.n2**2 * REGROUP[s.Ia2p],
    "H'12": appendix()["H_prime"][0, 1],
    "Ḣ q̇": H.applyfunc(ddt) * sp.Matrix(s.qd),
    "Fs_i sgn(θ̇i) + o_i + Fv_i θ̇i": D["friction"],
    "Ḣ11": ddt(H[0, 0]),
    "Ḣ12": ddt(H[0, 1]),
    "C12": D["C"][0, 1],
    "C'11": sp.expand(
        ddt(H[0, 0]) - sp.Rational(1, 2) * sum(sp.diff(H[k, 0], s.q1) * s.qd[k] for k in (0, 1))
    ),
    "(Ḣ − 2C)12": ddt(H[0, 1]) - 2 * D["C"][0, 1],
}


def value(text: str) -> sp.Expr | sp.Matrix:
    """A quantity of a hint: a named one (with its sign), or a formula in the lessons' notation."""
    sign, body = (-1, text[1:]) if text[:1] == "−" else (1, text.removeprefix("+"))
    if body in VOCAB:
        return sign * VOCAB[body]
    return sp.expand(to_sympy(parse(text)))


def equal(a: sp.Expr, b: sp.Expr) -> bool:
    return sp.simplify(sp.expand(sp.expand_trig(a - b))) == 0


def _terms(e: sp.Expr) -> set[sp.Expr]:
    return set(sp.Add.make_args(sp.expand(e)))


def part_of(part: sp.Expr, whole: sp.Expr) -> bool:
    """``part`` is some terms of ``whole``, signs included, or, for a column of W, those terms divided by
    the parameter the column multiplies (g cos(θ1+θ2) is mx2's share of g mx2 cos(θ1+θ2))."""
    return any(_terms(part * f) <= _terms(whole) for f in (1, *s.standard, s.Ja, s.MXa))


# -- equations stated in hints and remarks ------------------------------------------------------------

EQUATIONS = [
    ("∂L/∂θ1", "−∂U/∂θ1"),
    ("−∂L/∂θ1", "+∂U/∂θ1"),
    ("∂E/∂θ2", "−l1 mx2 sin θ2 θ̇1 (θ̇1 + θ̇2)"),
    ("dH11/dt", "−2 l1 mx2 sin θ2 θ̇2"),
    ("dH12/dt", "−l1 mx2 sin θ2 θ̇2"),
    ("dH11/dt θ̇1", "−2 l1 mx2 sin θ2 θ̇2 θ̇1"),
    ("d/dt cos θ2", "−sin θ2 θ̇2"),
    ("d/dθ2 cos θ2", "−sin θ2"),
    ("d/dθ2 sin(θ1+θ2)", "cos(θ1+θ2)"),
    ("d/dα cos α", "−sin α"),
    ("zz1'", "zz1 + mr2 r1² + (1 − n2) Ia2"),
    ("mx1'", "mx1 + mr2 r1"),
    ("zz2'", "zz2 + n2 Ia2"),
    ("Ia2'", "(1 − 1/n2) Ia2"),
    ("n2² Ia2'", "(n2² − n2) Ia2"),
    ("H'12", "zz2 + n2 Ia2 + l1 mx2 cos θ2"),
    ("Ḣ12", "−l1 mx2 sin θ2 θ̇2"),
    ("C12", "−l1 mx2 sin θ2 (θ̇1 + θ̇2)"),
    ("(Ḣ − 2C)12", "−l1 mx2 sin θ2 θ̇2 + 2 l1 mx2 sin θ2 (θ̇1 + θ̇2)"),
    ("C'11", "Ḣ11"),
    ("Ḣ11", "−2 l1 mx2 sin θ2 θ̇2"),
]

# Claims that are not "A = B" between two formulas: (the text as written, why it holds).
v_, w_ = sp.Matrix(sp.symbols("a b c", real=True)), sp.Symbol("w", real=True)
a_, b_ = v_[0], v_[1]
SPECIAL: list[tuple[str, Callable[[], bool]]] = [
    ("L = E − U", lambda: sp.expand(L - (E - U)) == 0),
    (
        "Γ = d/dt ∂L/∂θ̇ − ∂L/∂θ",
        lambda: all(
            sp.expand(D["Gamma_rigid"][i] - ddt(sp.diff(L, s.qd[i])) + sp.diff(L, s.q[i])) == 0
            for i in (0, 1)
        ),
    ),
    ("d/dt ∂L/∂θ̇ − ∂L/∂θ", lambda: True),  # the same equation, as the hints quote it
    (
        "Γ2 = d/dt ∂L/∂θ̇2 − ∂L/∂θ2",
        lambda: sp.expand(D["Gamma_rigid"][1] - ddt(sp.diff(L, s.qd2)) + sp.diff(L, s.q2)) == 0,
    ),
    ("only −U contributes", lambda: sp.diff(E, s.q1) == 0),
    ("−∂U/∂θ2 from the potential energy", lambda: part_of(-VOCAB["∂U/∂θ2"], VOCAB["∂L/∂θ2"])),
    ("That is −∂U/∂θ2 only", lambda: equal(value("-g mx2 cos(θ1+θ2)"), -VOCAB["∂U/∂θ2"])),
    ("U = +m g z", lambda: equal(D["U_c"], s.g * (s.m1 * D["zG1"] + s.m2 * D["zG2"]))),
    ("rotation of angle −θ2 about z", lambda: D["R21"] == rot_z(-s.q2)),
    (
        "v × ω = (b w, −a w, 0)",
        lambda: sp.Matrix([a_, b_, 0]).cross(sp.Matrix([0, 0, w_])) == sp.Matrix([b_ * w_, -a_ * w_, 0]),
    ),
    ("sgn(θ̇2) = −1 when θ̇2 < 0", lambda: D["friction"][1].subs(s.qd2, -1).has(-s.Fs2)),
    (
        "it is −2 sin(θ2) θ̇1 θ̇2",
        lambda: part_of(-2 * s.l1 * sp.sin(s.q2) * s.qd1 * s.qd2, regressor("standard")[0, 5]),
    ),
    # e = θr − θ, so ë1 = θ̈r1 − θ̈1; computed torque makes θ̈1 = v1: ë1 = θ̈r1 − v1.
    ("ë1 = θ̈r1 − θ̈1", lambda: sp.expand(CT["error"][0] - (s.qddr1 - CT["v"][0])) == 0),
    ("θ̈r1 − v1", lambda: sp.expand(CT["error"][0] - (s.qddr1 - CT["v"][0])) == 0),
    (
        "the correction v1 − θ̈r1",
        lambda: sp.expand(CT["v"][0] - s.qddr1 - s.Kp1 * s.e1 - s.Kv1 * s.ed1) == 0,
    ),
    (
        "+∂U/∂θ1: the gravity part of the torque",
        lambda: all(equal(D["gravity"][i], sp.diff(U, s.q[i])) for i in (0, 1)),
    ),
    # The Newton–Euler lesson: the acceleration of O2, the rotation into R2, link 2's moment at O2.
    ("along −x1", lambda: equal(NE["vdO2_R1"][0], -s.l1 * s.qd1**2)),
    ("by −θ2 into R2", lambda: NE["R21"] == rot_z(-s.q2)),
    ("−sin θ2 x1 + cos θ2 y1", lambda: list(NE["R21"][1, :]) == [-sp.sin(s.q2), sp.cos(s.q2), 0]),
    ("x1 = −l1 θ̇1²", lambda: equal(NE["vdO2_R1"][0], value("−l1 θ̇1²"))),
    (
        "n2 = N2 − MS2 × g2",
        lambda: all(
            equal(a, b) for a, b in zip(NE["moment2"], NE["N2"] - NE["MS2"].cross(NE["g2"]), strict=True)
        ),
    ),
    (
        "g2 = (−g sin(θ1+θ2), −g cos(θ1+θ2), 0)",
        lambda: list(NE["g2"]) == [-s.g * sp.sin(s.q1 + s.q2), -s.g * sp.cos(s.q1 + s.q2), 0],
    ),
    (
        "−MS2 × g2 along z2 is −mx2 (−g cos(θ1+θ2)) = +g mx2 cos(θ1+θ2)",
        lambda: equal(-NE["MS2"].cross(NE["g2"])[2], s.g * s.mx2 * sp.cos(s.q1 + s.q2)),
    ),
    # The two routes' lesson: Ḣ − 2C, and the second C.
    ("Ḣ − 2C", lambda: (P["N"] + P["N"].T).applyfunc(sp.expand) == sp.zeros(2, 2)),
    (
        "Ḣ − 2C' were skew-symmetric",
        lambda: (P["N_alt"] + P["N_alt"].T).applyfunc(sp.expand) != sp.zeros(2, 2),
    ),
    ("That is Ḣ12 − C12", lambda: equal(value("l1 mx2 sin θ2 θ̇1"), VOCAB["Ḣ12"] - VOCAB["C12"])),
    ("Compute Ḣ12 − 2 C12", lambda: equal(P["N"][0, 1], VOCAB["Ḣ12"] - 2 * VOCAB["C12"])),
    ("Ḣ11 − 2 C'11", lambda: equal(P["N_alt"][0, 0], VOCAB["Ḣ11"] - 2 * VOCAB["C'11"])),
    (  # the power of C q̇ is ½ q̇ᵀḢ q̇, not zero; that of (C − ½Ḣ)q̇ is
        "(C − ½Ḣ)q̇, not of C q̇",
        lambda: (
            sp.expand((QD.T * (D["C"] - H.applyfunc(ddt) / 2) * QD)[0]) == 0
            and sp.expand((QD.T * D["C"] * QD)[0]) != 0
        ),
    ),
]

# The note's printed forms that remarks quote (they must differ from the derivation).
QUOTED = [
    ("'−2 sin(θ2) θ̇1 2'", lambda: True),  # the text extraction's, explained in the same remark
    ("(n2 − 1) Ia2", lambda: not equal(value("(n2 − 1) Ia2"), VOCAB["Ia2'"])),
    ("(n2² − 1) Ia2", lambda: not equal(value("(n2² − 1) Ia2"), VOCAB["Ia2'"])),
]


def _texts() -> list[tuple[str, str]]:
    out = [(f"mistakes.toml [{name}]", hint) for name, hint in mistake_hints().items()]
    for lesson in lessons.catalog():
        for ex in lesson.exercises:
            out.append((f"{ex.id} hint", ex.hint))
            out += [(f"{ex.id} hints.{name}", h) for name, h in ex.hints]
            out += [(f"{ex.id} wrong {w.text!r}", w.hint) for w in ex.wrong]
    out += [(f"note_forms {e.eq} {e.quantity}", e.remark) for e in PRINTED if e.remark]
    out += [(f"TEXT_SLIPS {key}", text) for key, text in TEXT_SLIPS]
    return out


TEXTS = _texts()
ALL = "\n".join(text for _, text in TEXTS)


@pytest.mark.parametrize(("lhs", "rhs"), EQUATIONS, ids=[f"{a} = {b}" for a, b in EQUATIONS])
def test_an_equation_a_hint_states_holds(lhs, rhs):
    assert f"{lhs} = {rhs}" in ALL, "no hint or remark states it any more: drop it from EQUATIONS"
    assert equal(value(lhs), value(rhs))


@pytest.mark.parametrize(("text", "holds"), SPECIAL + QUOTED, ids=[t for t, _ in SPECIAL + QUOTED])
def test_a_claim_of_a_hint_holds(text, holds):
    assert text in ALL, "no hint or remark says it any more"
    assert holds()


# -- terms named as what a mistake removed or changed ---------------------------------------------------


def _removed(exercise_id: str, mistake: str) -> list[sp.Expr]:
    """What each wrong answer the mistake makes of the exercise's reference lacks: reference - wrong."""
    reference = answer_key(exercise_id).reference
    return [sp.expand(reference - v.expr) for v in variants(mistake, reference)]


def _changed(exercise_id: str, mistake: str) -> list[sp.Expr]:
    """The terms of the reference that the mistake's wrong answers change (a factor, a sign)."""
    reference = answer_key(exercise_id).reference
    out = []
    for removed in _removed(exercise_id, mistake):
        out += [t for t in _terms(reference) if sp.simplify(removed / t).is_number]
    return out


def _rows(named: sp.Expr | sp.Matrix) -> list[sp.Expr]:
    return list(named) if isinstance(named, sp.MatrixBase) else [named]


# (mistake, the signed term as a hint writes it, how it relates to the mistake's wrong answers):
# "removed": the mistake drops that term (of Γ, or of the quantity asked); "changed": it gets that
# term wrong; "removed via −∂L/∂θ": the term of ∂L/∂θ it drops, which enters Γ with Lagrange's minus.
NAMED: list[tuple[str, str, str]] = [
    ("missing_gravity", "+∂U/∂θ", "removed"),
    ("missing_friction", "Fs_i sgn(θ̇i) + o_i + Fv_i θ̇i", "removed"),
    ("dH_dt_missing", "Ḣ q̇", "removed"),
    ("dE_dq_missing", "−l1 mx2 sin θ2 θ̇1 (θ̇1 + θ̇2)", "removed via −∂L/∂θ"),
    ("coriolis_factor_2", "−2 l1 mx2 sin θ2 θ̇1 θ̇2", "changed"),
    ("coriolis_factor_2", "−2 l1 mx2 sin θ2 θ̇2 θ̇1", "changed"),
    ("c2_from_wrong_point", "g l1 m2 sin θ1", "removed"),
    ("c2_from_wrong_point", "g l1 m2 cos θ1", "removed"),
]


def _named_value(named: str, mistake: str) -> list[sp.Expr]:
    if named == "+∂U/∂θ":  # either joint's
        return [VOCAB["∂U/∂θ1"], VOCAB["∂U/∂θ2"]]
    return _rows(value(named))


SHOWN = [
    (ex, mistake, named, relation)
    for mistake, named, relation in NAMED
    for lesson in lessons.catalog()
    for ex in lesson.exercises
    if mistake in ex.mistakes and named in ex.hint_for(mistake, mistake_hints()[mistake])
]


def test_every_named_term_is_shown_somewhere():
    for mistake, named, _ in NAMED:
        assert any(m == mistake and n == named for _, m, n, _ in SHOWN), (mistake, named)


@pytest.mark.parametrize(
    ("ex", "mistake", "named", "relation"), SHOWN, ids=[f"{e.id}:{m}:{n}" for e, m, n, _ in SHOWN]
)
def test_a_term_a_hint_names_is_what_the_mistake_removed_with_its_sign(ex, mistake, named, relation):
    candidates = _named_value(named, mistake)
    if relation == "changed":
        found = _changed(ex.id, mistake)
        assert found and all(any(part_of(t, c) for c in candidates) for t in found), (found, candidates)
        return
    removed = _removed(ex.id, mistake)
    assert removed
    sign = -1 if relation == "removed via −∂L/∂θ" else 1
    for r in removed:
        assert any(part_of(r, sign * c) for c in candidates), (r, candidates)


# -- every sign is accounted for ------------------------------------------------------------------------

_COVERING = (
    [f"{a} = {b}" for a, b in EQUATIONS]
    + [t for t, _ in SPECIAL + QUOTED]
    + [n for _, n, _ in NAMED]
    + ["(1 − n2) Ia2", "(1 − 1/n2) Ia2", "(n2² − n2) Ia2"]  # the right-hand sides above, quoted alone
)
_SIGN = re.compile(r"−|(?:^|[\s=(])\+(?=\S)")  # a minus, or a "+" written before a term


@pytest.mark.parametrize(("where", "text"), TEXTS, ids=[w for w, _ in TEXTS])
def test_every_sign_in_a_hint_or_remark_is_in_a_checked_claim(where, text):
    covered = [False] * len(text)
    for fragment in _COVERING:
        for m in re.finditer(re.escape(fragment), text):
            covered[m.start() : m.end()] = [True] * (m.end() - m.start())
    loose = [
        text[max(0, m.start() - 20) : m.end() + 20] for m in _SIGN.finditer(text) if not covered[m.end() - 1]
    ]
    assert loose == [], f"{where}: a sign no claim of this test checks: {loose}"
