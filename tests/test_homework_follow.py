"""Follow-through along five chains of the derivation: generated corpora of right and wrong forms.

For each chain, forms of every step are generated here with sympy (expanded, factored, collected, the
sum formulas of sin and cos, sin² + cos² = 1, terms reordered, the aliases students type), with a fixed
seed: at least 500 equivalent forms per chain must be marked right (no false rejection), and at least
200 wrong ones (a term dropped, its sign or factor changed, sin for cos, θ1 for θ2, a term added; each
checked wrong by sympy itself) must be marked neither right nor follow-through, half of them with the
chain's earlier answer slipped. A slip written out by hand with the later steps worked out by hand from it
is marked follow-through, naming the earlier answer used. About 25 s on the project's machine: ``slow``.
"""

from __future__ import annotations

import random
import re
from collections.abc import Iterator

import pytest
import sympy as sp

import lessons
from dynamics.model import symbols as s
from lessons.homework import keys, load, mark, variant
from lessons.homework.marking import mark_formula
from lessons.judge import answer_key

pytestmark = pytest.mark.slow

# The chains, by the set's exercise ids; each with a slip of an early step (hand-written), and the later
# steps as a student derives them from that slip (worked out by hand, not by the rules under test).
CHAINS = {
    "heights -> U -> G": (
        ("derivation.zG2", "derivation.U", "derivation.G1"),
        {"derivation.zG2": "l1*cos(theta1) + c2*sin(theta1 + theta2)"},
        {
            "derivation.U": "g*(mx1*sin(theta1) + m2*l1*cos(theta1) + mx2*sin(theta1 + theta2))",
            "derivation.G1": "g*(mx1*cos(theta1) - m2*l1*sin(theta1) + mx2*cos(theta1 + theta2))",
        },
    ),
    "E1, E2 -> H": (
        ("derivation.E1", "derivation.E2", "derivation.H11", "derivation.H12", "derivation.H22"),
        {"derivation.E1": "1/2*zz1*thd1^2 + n1^2*Ia1*thd1^2"},  # the rotor's ½ forgotten
        {"derivation.H11": "zz1 + 2*n1^2*Ia1 + zz2 + 2*l1*mx2*cos(theta2) + l1^2*m2"},
    ),
    "H and the Lagrangian -> Gamma": (
        ("derivation.H12", "derivation.H22", "derivation.dL_dqd2", "derivation.ddt2", "derivation.Gamma2"),
        {"derivation.H22": "zz2 + n2*Ia2"},  # n2 not squared
        {
            "derivation.dL_dqd2": "(zz2 + l1*mx2*cos(theta2))*thd1 + (zz2 + n2*Ia2)*thd2",
            "derivation.ddt2": "(zz2 + l1*mx2*cos(theta2))*thdd1 - l1*mx2*sin(theta2)*thd1*thd2"
            " + (zz2 + n2*Ia2)*thdd2",
            "derivation.Gamma2": "(zz2 + l1*mx2*cos(theta2))*thdd1 + (zz2 + n2*Ia2)*thdd2"
            " + l1*mx2*sin(theta2)*thd1^2 + g*mx2*cos(theta1 + theta2)",
        },
    ),
    "Gamma -> W -> base parameters": (
        (
            "derivation.Gamma2",
            "derivation.w23",
            "derivation.Ia1-column",
            "derivation.m2-column",
            "derivation.Ja",
        ),
        {
            "derivation.Gamma2": "(zz2 + l1*mx2*cos(theta2))*thdd1 + (zz2 + n2^2*Ia2)*thdd2"
            " + g*mx2*cos(theta1 + theta2)",  # the centrifugal term forgotten
            "derivation.Ia1-column": "n1*thdd1",
        },
        {"derivation.w23": "l1*cos(theta2)*thdd1", "derivation.Ja": "zz1 + n1*Ia1 + l1^2*m2"},
    ),
    "the control law: error -> gains": (
        ("derivation.error", "derivation.Kp", "derivation.Kv"),
        {"derivation.error": "-Kv1*ed1 - 2*Kp1*e1"},
        {"derivation.Kp": "omega^2/2"},
    ),
}
EQUIVALENT, WRONG = 500, 200

_ALIASES = {
    "q1": ("theta1", "th1", "θ1", "t1", "q1"),
    "q2": ("theta2", "th2", "θ2", "t2", "q2"),
    "qd1": ("thd1", "θ̇1", "dq1", "thetadot1", "qd1"),
    "qd2": ("thd2", "θ̇2", "dq2", "theta2dot", "qd2"),
    "qdd1": ("thdd1", "θ̈1", "ddq1", "qdd1"),
    "qdd2": ("thdd2", "θ̈2", "ddq2", "qdd2"),
}
_NAME = re.compile(r"\b(qdd[12]|qd[12]|q[12])\b")


@pytest.fixture(scope="module")
def derivation():
    hs = load("derivation")
    return hs, variant(hs, keys.set_key(b"follow-through corpus", hs.name), "s0001")


def _lesson(v, exercise_id: str) -> str:
    return v.get(exercise_id).lesson


def _typed(expr: sp.Expr, rng: random.Random) -> str:
    """``expr`` as a student might type it: its terms in any order, the aliases, ^ or **, · or *."""
    terms = list(sp.Add.make_args(expr)) if rng.random() < 0.7 else [expr]
    rng.shuffle(terms)
    text = " + ".join(
        f"({sp.sstr(t, order='none')})" if rng.random() < 0.3 else sp.sstr(t, order="none") for t in terms
    )
    text = _NAME.sub(lambda m: rng.choice(_ALIASES[m.group(1)]), text)
    if rng.random() < 0.3:
        text = re.sub(r" ?([+*]) ?", lambda m: rng.choice(("{}", " {} ", "{} ")).format(m.group(1)), text)
    if rng.random() < 0.2:
        text = f"({text})" if rng.random() < 0.5 else f"1*({text})"
    if rng.random() < 0.5:
        text = text.replace("**", "^")
    if rng.random() < 0.3:
        text = re.sub(r"(?<=[\w)])\*(?=[\w(])", "·", text)
    return text


def _forms(ref: sp.Expr) -> list[sp.Expr]:
    """The same formula rewritten by sympy: expanded, factored, collected, trigonometric identities."""
    e = sp.expand(ref)
    out = [ref, e, sp.factor_terms(e), sp.expand_trig(ref)]
    for sym in sorted(e.free_symbols, key=lambda x: x.name)[:6]:
        out.append(sp.collect(e, sym))
    for t in sp.Add.make_args(e)[:4]:  # one term times sin² + cos² of an angle
        out.append(e - t + sp.Mul(t, sp.sin(s.q1) ** 2 + sp.cos(s.q1) ** 2, evaluate=False))
    trig = {f: sp.expand_trig(f) for f in e.atoms(sp.sin, sp.cos) if f.args[0].is_Add}
    if trig:
        out.append(e.xreplace(trig))
    return out


def _mutations(ref: sp.Expr) -> Iterator[sp.Expr]:
    """Wrong formulas near ``ref``, each checked wrong by sympy (not by the checker's numbers)."""
    e = sp.expand(ref)
    terms = sp.Add.make_args(e)
    out = []
    for t in terms:
        out += [
            e - t + k * t for k in (0, -1, 2, sp.Rational(1, 2), 3, -2, sp.Rational(3, 2), sp.Rational(1, 3))
        ]
        out.append(e - t + t.replace(sp.sin, lambda a: sp.cos(a)).replace(sp.cos, lambda a: sp.sin(a)))
        out.append(e - t + t.xreplace({s.q2: s.q1}) if t.has(s.q2) else e - t + t.xreplace({s.q1: s.q2}))
        names = sorted(t.free_symbols, key=lambda x: x.name)[:3]
        out += [e - t + t * sym for sym in names] + [e - t + t / sym for sym in names]
    syms = sorted(e.free_symbols, key=lambda x: x.name)
    for k in (3, -1, 2, 4, -2, 5, -3, 6, 7, 10):
        out += [k * e, e / k, e + k * syms[0] if syms else e + k]
    out += [e + sym for sym in syms] + [e * sym for sym in syms] + [e + a * b for a in syms for b in syms]
    out += [e + k for k in (1, 2, sp.Rational(1, 2))] + [e**2, e**3, sp.sqrt(sp.Abs(e))]
    for m in out:  # checked as they are taken: the test stops once it has refused enough
        diff = sp.expand(sp.expand_trig(m - ref))
        if diff != 0 and m.free_symbols <= ref.free_symbols | {s.q1, s.q2} & m.free_symbols:
            yield m


def _expr(v, exercise_id: str, text: str) -> sp.Expr:
    from lessons.build import to_sympy
    from lessons.content import exercise
    from lessons.parse import parse

    return to_sympy(parse(text, exercise(_lesson(v, exercise_id)).accept))


def _accepted(v, exercise_id: str, text: str) -> bool:
    from lessons.content import exercise
    from lessons.parse import InputError, parse

    try:
        parse(text, exercise(_lesson(v, exercise_id)).accept)
    except InputError:
        return False
    return True


@pytest.mark.parametrize("chain", list(CHAINS))
def test_equivalent_forms_are_right_and_wrong_forms_are_refused_along_the_chain(derivation, chain):
    hs, v = derivation
    steps, slips, followed = CHAINS[chain]
    rng = random.Random(f"{chain} 2026")  # a fixed seed per chain
    right_texts = {_lesson(v, i): lessons.solution(_lesson(v, i)).text for i in steps}
    right = set(right_texts)
    accepted = refused = 0
    seen: dict[str, set[str]] = {step: set() for step in steps}

    def equivalents(step: str, target: int) -> None:
        """Mark forms of ``step`` until it has ``target`` distinct ones (or its forms run out)."""
        asked, pool = v.get(step), _forms(answer_key(_lesson(v, step)).reference)
        for _ in range(20 * target):
            if len(seen[step]) >= target:
                return
            text = _typed(rng.choice(pool), rng)
            if text in seen[step] or not _accepted(v, step, text):
                continue
            seen[step].add(text)
            m = mark_formula(hs, asked, text, right_texts, right)
            assert m.status == "right", (step, text, m.message)

    for step in steps:
        equivalents(step, -(-EQUIVALENT // len(steps)))
    for step in sorted(steps, key=lambda i: -len(sp.Add.make_args(answer_key(_lesson(v, i)).reference))):
        equivalents(step, len(seen[step]) + max(0, EQUIVALENT - sum(map(len, seen.values()))))
    accepted = sum(map(len, seen.values()))
    for step in steps:
        asked, lesson = v.get(step), _lesson(v, step)
        ref = answer_key(lesson).reference
        # Wrong forms: with every earlier answer right, then with the chain's slip in place.
        earlier_slip = {_lesson(v, i): t for i, t in slips.items() if steps.index(i) < steps.index(step)}
        derived = _expr(v, step, followed[step]) if step in followed else None
        share = refused + -(-WRONG // len(steps)) + 4
        for m_expr in _mutations(ref):
            if refused >= share:
                break
            for typed, ok in (
                (right_texts, right),
                ({**right_texts, **earlier_slip}, right - set(earlier_slip)),
            ):
                text = _typed(m_expr, rng)
                if not _accepted(v, step, text):
                    continue
                if (
                    ok is not right
                    and derived is not None
                    and sp.expand(sp.expand_trig(m_expr - derived)) == 0
                ):
                    continue  # that mutation is the slip followed through: right, tested below
                m = mark_formula(hs, asked, text, typed, ok)
                assert m.status not in ("right", "follow-through"), (step, text, m.message)
                refused += 1
    assert accepted >= EQUIVALENT and refused >= WRONG, (accepted, refused)


@pytest.mark.parametrize("chain", list(CHAINS))
def test_a_slip_followed_through_is_marked_so_and_names_the_earlier_answer(derivation, chain):
    hs, v = derivation
    steps, slips, followed = CHAINS[chain]
    answers = {a.exercise.id: lessons.solution(a.lesson).text for a in v.asked}
    answers |= slips | followed
    marks = mark(hs, v, answers).marks
    for step in slips:
        assert marks[step].status != "right", step
    for step in followed:
        m = marks[step]
        assert m.status == "follow-through" and m.credit == hs.follow_through, (step, m.message)
        assert m.used and all(u in steps for u in m.used) and m.used[0] in m.message
    # The first later answer with the earlier ones right is wrong: follow-through needs the slip (the
    # steps after it then follow through from it, rightly).
    fixed = {**answers, **{i: lessons.solution(v.get(i).lesson).text for i in slips}}
    first = min(followed, key=steps.index)
    assert mark(hs, v, fixed).marks[first].status not in ("right", "follow-through")
