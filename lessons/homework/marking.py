"""Marking one submission against its student's own variant: right, follow-through, a mistake, wrong.

A number is read with the checker's parser (``lessons.parse``: no names, so ``2*pi/3`` or ``1.2e-3``
but nothing hostile) and evaluated here on its tree, without sympy: grading a class costs milliseconds.
It is right within the set's relative tolerance of the number dynamics gives for the variant; else
compared with the numbers of the typical mistakes (the calculator in degrees, a gear ratio missing or
not squared, gravity or friction left out, the sign), whose hints are the lessons' own
(``content/mistakes.toml``). A formula goes through the lessons' checker (``lessons.check``).

Follow-through: a later answer that is wrong is judged again with the student's own earlier answers in
place of the right ones. For a number, Γ = H q̈ + C q̇ + G + F (eq. (23), (24)): their H_ij moves Γ_i by
q̈_j per unit, their G_i by one. For a formula, the rule of ``lessons.homework.follow``. Right that way,
the answer is "follow-through", its credit the set's ``follow_through``, and the message names the
earlier answers it used.

The messages are for the student: each is a ``dynamics.model.text.Text`` (English as a ``str``, its
template translated by the page, ``Translator.text``), or a hint of ``content/mistakes.toml`` (a
catalogue's text too). What is graded (status, credit, the numbers) never depends on a language.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from fractions import Fraction
from functools import lru_cache
from typing import Literal

from dynamics.model.text import N_, Text

from ..checker import check
from ..content import exercise as lesson_exercise
from ..content import mistake_hints
from ..parse import InputError, Node, parse
from .sets import QUANTITY, HomeworkSet
from .variants import Arm, Asked, Variant, numbers

_FOLLOWED = N_("Follow-through: right with your own earlier answer ({names}) in place of the right one.")
Status = Literal["right", "follow-through", "mistake", "wrong", "unread", "missing"]
MAX_ANSWER = 500  # characters of one typed answer, as the checker's parser
_FUNCS = {"sin": math.sin, "cos": math.cos, "tan": math.tan, "sqrt": math.sqrt, "abs": abs}
_DEGREES = "calculator_degrees"
_DEGREES_HINT = N_(
    "This is the number your calculator gives in degrees: the angles here are in radians "
    "(switch it to radians, or convert: 1 rad = 180/π degrees)."
)


@dataclass(frozen=True)
class Mark:
    """The mark of one answer: its status, the credit (0 to 1 of the exercise's points), what to say."""

    exercise: str
    status: Status
    credit: float
    message: str  # a Text (or a catalogue's text): the page shows it in its language
    mistake: str = ""
    used: tuple[str, ...] = ()  # follow-through: the earlier exercises whose answers were used
    value: float | None = None  # a number read


@dataclass
class Marks:
    """Every exercise's mark for one student."""

    student: str
    marks: dict[str, Mark] = field(default_factory=dict)

    def points(self, hs: HomeworkSet) -> dict[str, float]:
        return {ex.id: ex.points * self.marks[ex.id].credit for ex in hs.exercises}

    def total(self, hs: HomeworkSet) -> float:
        return sum(self.points(hs).values())


def number(text: object) -> float:
    """A typed number (an arithmetic expression of numbers and π), or InputError."""
    node = parse(text, accept=())
    with_value = _evaluate(node)
    if not math.isfinite(with_value):
        raise InputError("syntax", Text(N_("This does not give a finite number.")))
    return with_value


def _evaluate(n: Node) -> float:
    op, args = n.op, n.args
    try:
        if op == "num":
            return float(args[0])
        if op == "const":
            return math.pi
        if op == "neg":
            return -_evaluate(args[0])
        if op in ("add", "sub", "mul", "div"):
            a, b = _evaluate(args[0]), _evaluate(args[1])
            return {"add": a + b, "sub": a - b, "mul": a * b, "div": a / b if b else math.nan}[op]
        if op == "pow":
            exp: Fraction = args[1]
            base = _evaluate(args[0])
            return base ** float(exp) if base >= 0 or exp.denominator == 1 else math.nan
        if op == "call" and args[0] in _FUNCS:
            return _FUNCS[args[0]](_evaluate(args[1]))
        if op == "call" and args[0] == "sign":
            x = _evaluate(args[1])
            return float((x > 0) - (x < 0))
    except (ValueError, OverflowError, ZeroDivisionError):
        return math.nan
    raise InputError(
        "name", Text(N_("Type a number here (names such as theta1 belong in the formula exercises)."))
    )


def _close(a: float, b: float, rtol: float) -> bool:
    return math.isfinite(a) and abs(a - b) <= rtol * abs(b)


def _mistakes(hs: HomeworkSet, variant: Variant, asked: Asked) -> list[tuple[str, float]]:
    """The numbers of the typical mistakes for this exercise and arm (those that differ from the right),
    computed once for every number of the same arm."""
    assert asked.arm is not None
    same = [a for a in variant.asked if a.exercise.numeric and a.exercise.draw == asked.exercise.draw]
    slot = same.index(asked)
    what = tuple((a.exercise.quantity, a.joint) for a in same)
    right = asked.answer
    found = [(name, x[slot]) for name, x in _mistaken(hs, asked.arm, what)]
    found.append(("sign", -right))
    return [(name, x) for name, x in found if not _close(x, right, 2 * hs.tolerance)]


@lru_cache(maxsize=4096)
def _mistaken(hs: HomeworkSet, arm: Arm, what: tuple[tuple[str, int], ...]) -> list[tuple[str, list[float]]]:
    """The arm's numbers under each typical mistake: one dynamics call per mistake and kind of number."""
    (q, qd, qdd), p = arm.state, arm.params
    cases = [(_DEGREES, (q * math.pi / 180, qd, qdd, p))]
    for n in ("n1", "n2"):
        cases.append((f"{n}_missing", (q, qd, qdd, p.replace(**{n: 1.0}))))
        cases.append((f"{n}_not_squared", (q, qd, qdd, p.replace(**{n: math.sqrt(getattr(p, n))}))))
    if hs.gravity:
        cases.append(("missing_gravity", (q, qd, qdd, p.replace(g=0.0))))
    if hs.friction:
        none = {f"{f}{k}": 0.0 for f in ("Fs", "o", "Fv") for k in "12"}
        cases.append(("missing_friction", (q, qd, qdd, p.replace(**none))))
    return [(name, [float(x) for x in numbers(hs, states, list(what))]) for name, states in cases]


def _shown(x: float) -> str:
    return f"{x:.4g}"


def mark_number(hs: HomeworkSet, variant: Variant, asked: Asked, text: str, earlier: dict[str, Mark]) -> Mark:
    ex = asked.exercise
    try:
        x = number(text)
    except InputError as err:
        return Mark(ex.id, "unread", 0.0, err.message)  # the parser's, or ours: a sentence each
    if _close(x, asked.answer, hs.tolerance):
        said = Text(N_("Right (within a relative {tolerance:g})."), tolerance=hs.tolerance)
        return Mark(ex.id, "right", 1.0, said, value=x)
    assert asked.arm is not None
    # Follow-through: the earlier answers of the same arm that were numbers and not right, in place.
    moved, used = asked.answer, []
    for prior in ex.follows:
        m, before = earlier.get(prior), variant.get(prior)
        if m is None or m.value is None or m.status == "right" or before.exercise.draw != ex.draw:
            continue
        sensitivity = _sensitivity(
            ex.quantity, asked.joint, before.exercise.quantity, before.joint, asked.arm
        )
        if sensitivity:
            moved += sensitivity * (m.value - before.answer)
            used.append(prior)
    if used and _close(x, moved, hs.tolerance):
        names = ", ".join(f"{u} = {_shown(earlier[u].value or 0.0)}" for u in used)
        return Mark(
            ex.id,
            "follow-through",
            hs.follow_through,
            Text(_FOLLOWED, names=names),
            used=tuple(used),
            value=x,
        )
    hints = mistake_hints()
    for name, wrong in _mistakes(hs, variant, asked):
        if _close(x, wrong, hs.tolerance):
            hint = Text(_DEGREES_HINT) if name == _DEGREES else hints.get(name, "")
            return Mark(ex.id, "mistake", 0.0, hint, mistake=name, value=x)
    said = Text(
        N_("Not yet: this is not within a relative {tolerance:g} of the answer."), tolerance=hs.tolerance
    )
    return Mark(ex.id, "wrong", 0.0, said, value=x)


def _sensitivity(later: str, later_joint: int, prior: str, prior_joint: int, arm: Arm) -> float:
    """How much ``later`` moves per unit of ``prior``: Γ_i = Σ_j H_ij q̈_j + C_i + G_i + F_i (eq. (23))."""
    a, b = QUANTITY.match(later), QUANTITY.match(prior)
    if a is None or b is None or a["name"] != "Gamma":
        return 0.0
    i = later_joint if a["index"] == "j" else int(a["index"])
    idx = [prior_joint if c == "j" else int(c) for c in (b["index"] or "").split(",") if c]
    if b["name"] == "H" and i in idx:
        other = idx[1] if idx[0] == i else idx[0]
        return float(arm.state[2][other - 1])
    if b["name"] in ("inertial", "coriolis", "gravity", "friction") and idx == [i]:
        return 1.0
    return 0.0


def mark_formula(
    hs: HomeworkSet, asked: Asked, text: str, earlier_text: dict[str, str], right: set[str]
) -> Mark:
    """A formula, with the lessons' checker; then, if it is wrong, under the exercise's follow-through
    rule with the student's earlier formulas (``earlier_text``: lesson exercise -> typed text) in place
    of the right ones (``right``: the lesson exercises answered right)."""
    ex = asked.exercise
    r = check(asked.lesson, text)
    if r.ok:
        return Mark(ex.id, "right", 1.0, r.message)
    if not r.counts:
        return Mark(ex.id, "unread", 0.0, r.message)
    if ex.follows:
        ft = follow_through(ex.follows[0], text, asked.lesson, earlier_text, right)
        if ft:
            names = ", ".join(ft)
            return Mark(
                ex.id,
                "follow-through",
                hs.follow_through,
                Text(_FOLLOWED, names=names),
                used=tuple(ft),
            )
    return Mark(ex.id, "mistake" if r.kind == "mistake" else "wrong", 0.0, r.message, mistake=r.mistake)


def follow_through(
    rule: str, text: str, lesson_id: str, earlier_text: dict[str, str], right: set[str]
) -> tuple[str, ...]:
    """The earlier lesson exercises whose typed answers make ``text`` right under ``rule``; () if none."""
    from .. import sampling
    from ..build import to_sympy
    from .follow import RULES

    slipped = tuple(n for n in RULES[rule] if n in earlier_text and n not in right)
    if not slipped:
        return ()  # every earlier answer right (or not given): the later one was judged against the right
    expected = _expected(rule, tuple((n, earlier_text[n]) for n in slipped))
    if expected is None:
        return ()
    try:
        mine = to_sympy(parse(text, lesson_exercise(lesson_id).accept))
        values = sampling.evaluate(mine)
    except (InputError, sampling.Unsupported, ValueError, TypeError, ZeroDivisionError, OverflowError):
        return ()
    scale = max(sampling.size(mine), expected[1])
    return slipped if sampling.close(values, expected[0], scale=scale) else ()


@lru_cache(maxsize=1024)
def _expected(rule: str, slipped: tuple[tuple[str, str], ...]):
    """(values at the checker's states, size) of the later step under ``rule`` with the student's
    slipped earlier answers in place; None when they cannot be read or the rule gives nothing. Kept:
    a student who checks again, or the same slip in a class, costs nothing more."""
    from .. import sampling
    from ..build import to_sympy
    from ..judge import answer_key
    from .follow import RULES, apply

    typed = dict(slipped)
    earlier = {}
    try:
        for n in RULES[rule]:
            earlier[n] = (
                to_sympy(parse(typed[n], lesson_exercise(n).accept))
                if n in typed
                else answer_key(n).reference
            )
        expected = apply(rule, earlier)
        values = sampling.evaluate(expected)
    except (InputError, sampling.Unsupported, ValueError, TypeError, ZeroDivisionError, OverflowError):
        return None
    if not all(math.isfinite(v) for v in values):
        return None
    return values, sampling.size(expected)


def mark(hs: HomeworkSet, variant: Variant, answers: dict[str, str]) -> Marks:
    """Every exercise of the set for one student's answers (exercise id -> typed text), in the set's
    order, so that each later answer knows the earlier marks."""
    out = Marks(variant.student)
    typed: dict[str, str] = {}  # lesson exercise -> the text typed for it
    right: set[str] = set()
    asked_as = {a.lesson: a.exercise.id for a in variant.asked if a.lesson}
    for asked in variant.asked:
        ex = asked.exercise
        text = answers.get(ex.id)
        if not isinstance(text, str) or not text.strip():
            out.marks[ex.id] = Mark(ex.id, "missing", 0.0, Text(N_("No answer.")))
            continue
        if len(text) > MAX_ANSWER:
            said = Text(N_("This answer is too long (at most {n} characters)."), n=MAX_ANSWER)
            out.marks[ex.id] = Mark(ex.id, "unread", 0.0, said)
            continue
        if ex.numeric:
            out.marks[ex.id] = mark_number(hs, variant, asked, text, out.marks)
        else:
            m = mark_formula(hs, asked, text, typed, right)
            if m.used:  # named as the set names them, with what the student typed
                used = tuple(asked_as[u] for u in m.used)
                names = "; ".join(f"{u}: {answers[u]}" for u in used)
                m = replace(
                    m,
                    used=used,
                    message=Text(_FOLLOWED, names=names),
                )
            out.marks[ex.id] = m
            typed[asked.lesson] = text
            if m.status == "right":
                right.add(asked.lesson)
    return out
