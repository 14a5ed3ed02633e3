"""The checker's judgement of a parsed answer: equal to the reference, a typical mistake, or wrong.

For a formula that ``lessons.parse`` has read (``lessons.checker`` does that first), in order:

1. build the sympy expression node by node (``lessons.build``);
2. evaluate it at the random states of ``lessons.sampling`` and compare with the reference's values:
   equal everywhere is correct (confirmed symbolically when that is cheap, otherwise numerically);
3. compare with each wrong answer the exercise anticipates (written-out ones, then its mistakes, then
   the generic sign and term mistakes): a match gets that mistake's hint;
4. the reference plus a number, or a constant times it, is said to be so: "a constant" (``0.0000001``
   added), "a number rounded" (a ratio within ``NEAR`` of 1: 1.000001, 3.14/π), else "a factor" (½, 2);
5. otherwise a plain "not yet", with what it can say for sure (which joint variables are missing).

The answer key of an exercise (reference and mistakes' values) is built on first use and kept.

The budget (``lessons.checker.BUDGET``) bounds the work a student's text causes, and nothing else:

- what an exercise loads once (the maths' imports, its answer key and solution, the printers' and
  sympy's own first-use caches) is loaded by :func:`prepared` before the clock starts, by judging the
  exercise's own solution once, unmetered, through the same steps as a student's text;
- the clock is this thread's CPU time (``time.thread_time``), not the wall clock: on a busy machine the
  wall clock also counts the time the thread waits for a core (other processes) or for the GIL (the
  server's other threads, other students' checks), which no text caused. Thread CPU time counts only
  the instructions run for this text, so a right answer of a few milliseconds' work stays a few
  milliseconds however loaded the machine, while a heavy formula is charged all it costs.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Collection
from dataclasses import dataclass
from fractions import Fraction
from functools import cache

import numpy as np
import sympy as sp

from dynamics.model import symbols as s
from dynamics.model.printing import latex, note_latex
from dynamics.model.symbols import Sym
from dynamics.model.text import Text

from . import sampling
from .build import plain, pretty, readable, to_sympy
from .content import Exercise, exercise, mistake_hints
from .i18n import DEFAULT, ENGLISH, Translator
from .mistakes import GENERIC, fill, variants
from .names import STATE_NAMES, listed, unicode_of
from .parse import InputError, Node, parse
from .refs import answer_expr, relations
from .result import Kind, Result

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Solution:
    """The answer of an exercise: LaTeX in the note's form, the text to type, and a readable line."""

    exercise: str
    latex: str
    text: str
    pretty: str


@dataclass(frozen=True)
class _Wrong:
    mistake: str
    hint: str  # in English; :func:`_hint` says it in the page's language
    values: np.ndarray
    size: float  # of its terms (``sampling.size``): the scale of its rounding
    written: int = -1  # the index of a written-out wrong answer (``Exercise.wrong``); -1 for a rule's
    detail: tuple[tuple[str, str], ...] = ()  # what a rule's hint names: {term} a formula, {params} a Text


@dataclass(frozen=True)
class AnswerKey:
    """An exercise's reference and the wrong answers it anticipates, evaluated at the random states."""

    reference: Sym
    values: np.ndarray
    size: float
    wrong: tuple[_Wrong, ...]
    depends: frozenset[str]
    skipped: tuple[str, ...]  # listed mistakes that do not change the answer, wrong answers that do not parse


@cache
def answer_key(exercise_id: str) -> AnswerKey:
    """Build (once) the answer key of an exercise."""
    ex = exercise(exercise_id)
    reference = answer_expr(ex.answer, ex.settings, ex.regrouped)
    ref_values, ref_size = sampling.evaluate(reference), sampling.size(reference)
    if not np.all(np.isfinite(ref_values)):
        raise ValueError(f"{exercise_id}: the reference cannot be evaluated at the random states")
    defaults = mistake_hints()
    candidates: list[_Wrong] = []
    skipped: list[str] = []
    for i, w in enumerate(ex.wrong):
        try:
            expr = to_sympy(parse(w.text, ex.accept))
        except InputError:
            skipped.append(f"wrong answer {w.text!r} does not parse")
            continue
        candidates.append(_Wrong(w.name, w.hint, sampling.evaluate(expr), sampling.size(expr), written=i))
    listed = list(ex.mistakes)
    if not reference.is_Number:  # "the opposite sign" or "a term missing" make no sense for a count
        listed += [g for g in GENERIC if g not in ex.mistakes]
    for name in listed:
        found = False
        for v in variants(name, reference):
            w = _Wrong(name, "", sampling.evaluate(v.expr), sampling.size(v.expr))
            if not np.all(np.isfinite(w.values)) or _same(w.values, w.size, ref_values, ref_size):
                continue
            found = True
            hint = fill(ex.hint_for(name, defaults.get(name, "")), v.detail)
            candidates.append(_Wrong(name, hint, w.values, w.size, detail=v.detail))
        if not found and name in ex.mistakes:
            skipped.append(name)
    kept: list[_Wrong] = []
    for w in candidates:
        if _same(w.values, w.size, ref_values, ref_size):
            continue  # a written-out "wrong" answer that is right: reported by validate()
        if any(_same(w.values, w.size, k.values, k.size) for k in kept):
            continue  # the same wrong answer reached by an earlier rule
        kept.append(w)
    depends = frozenset(n for n in STATE_NAMES if sampling.depends_on(reference, n, ref_values))
    return AnswerKey(reference, ref_values, ref_size, tuple(kept), depends, tuple(skipped))


def _same(a: np.ndarray, a_size: float, b: np.ndarray, b_size: float) -> bool:
    """Equal at every state, within rounding of the larger of the two formulas' terms."""
    return sampling.close(a, b, scale=max(a_size, b_size))


@cache
def solution(exercise_id: str) -> Solution:
    """The solution of an exercise, for a student who asks for it."""
    ex = exercise(exercise_id)
    ref = answer_key(exercise_id).reference
    body = note_latex(ref)
    text = f"{ex.quantity_latex} = {body}" if ex.quantity_latex else body
    return Solution(exercise_id, text, plain(ref), f"{ex.quantity} = {pretty(ref)}")


def _expanded_size(e: Sym) -> int:
    """An upper bound on the number of terms of ``e`` once expanded (capped, computed on the tree)."""
    cap = 10**6
    if e.is_Add:
        return min(cap, sum(_expanded_size(a) for a in e.args))
    if e.is_Mul:
        out = 1
        for a in e.args:
            out = min(cap, out * _expanded_size(a))
        return out
    if e.is_Pow and e.args[1].is_Integer and e.args[1] > 0:
        return min(cap, _expanded_size(e.args[0]) ** int(e.args[1]))
    return 1


def _simple_trig(e: Sym) -> bool:
    """Every sin/cos argument is ±θ1, ±θ2 or a sum of them with coefficients of 1 or 2: cheap to expand."""
    for f in e.atoms(sp.sin, sp.cos, sp.tan):
        arg = sp.expand(f.args[0])
        poly = arg.as_coefficients_dict()
        if not set(poly) <= {s.q1, s.q2} or any(abs(c) > 2 or not c.is_Integer for c in poly.values()):
            return False
    return True


def _confirm(student: Sym, reference: Sym) -> bool:
    """A symbolic proof that the two are equal, tried only when it is cheap; False means "not tried"."""
    if _expanded_size(student) > 300 or not _simple_trig(student):
        return False
    diff = (student - reference).subs(relations())
    try:
        return sp.expand(diff, trig=True) == 0
    except (TypeError, ValueError, RecursionError):
        return False


def _names(states: Collection[str], tr: Translator) -> str:
    return tr.text(listed([unicode_of(n) for n in sorted(states)]))


def _hint(ex: Exercise, w: _Wrong, tr: Translator) -> str:
    """A wrong answer's hint in the page's language: the exercise's own wording from the lesson's
    edition (``lessons.editions``), else the catalogue's of ``content/mistakes.toml``."""
    if tr.language == DEFAULT:
        return w.hint
    from .editions import exercise_in

    try:
        edition = exercise_in(ex.id, tr.language)
    except Exception:  # a broken edition file (python -m lessons reports it): its texts in English
        log.exception("the %s edition of %s", tr.language, ex.id)
        edition = ex
    if w.written >= 0:
        return edition.wrong[w.written].hint
    default = mistake_hints().get(w.mistake, "")
    hint = edition.hint_for(w.mistake, tr._(default) if default else "")
    return fill(hint, tuple((k, tr.text(v) if isinstance(v, Text) else v) for k, v in w.detail))


@cache
def prepared(exercise_id: str) -> AnswerKey:
    """The answer key of an exercise, with all that its checks load once already loaded: the
    exercise's solution is judged once, unmetered, so that no student's text pays for a first use."""
    key = answer_key(exercise_id)
    ex = exercise(exercise_id)
    try:
        node = parse(solution(exercise_id).text, ex.accept)
    except InputError:  # a solution that cannot be typed back: python -m lessons reports it
        log.warning("%s: the solution does not parse; its first check loads what it needs", exercise_id)
    else:
        _judge(ex, node, key, time.perf_counter(), math.inf)
    return key


def judge(ex: Exercise, node: Node, t0: float, budget: float, tr: Translator = ENGLISH) -> Result:
    """The result for a parsed answer ``node`` to ``ex``; ``t0`` is when the check started (wall clock,
    for ``Result.seconds``); ``budget`` is in CPU seconds of this thread, from after the loading;
    ``tr``, the page's translator (its message in the page's language)."""
    try:
        key = prepared(ex.id)
    except Exception:  # a broken answer key (python -m lessons reports it): tell the student politely
        log.exception("answer key of %s", ex.id)
        message = tr._("This exercise cannot be checked at the moment; please tell your teacher.")
        return Result(ex.id, False, "refused", message, seconds=time.perf_counter() - t0)
    return _judge(ex, node, key, t0, budget, tr)


def _judge(
    ex: Exercise, node: Node, key: AnswerKey, t0: float, budget: float, tr: Translator = ENGLISH
) -> Result:
    start = time.thread_time()  # the budget's clock: see the module's docstring
    quantity = tr._(ex.quantity)  # as the lesson names it (a symbol, or words: "the rank of W_all")

    def done(kind: Kind, message: str, **more: str) -> Result:
        cpu = time.thread_time() - start
        return Result(
            ex.id, kind == "correct", kind, message, seconds=time.perf_counter() - t0, cpu=cpu, **more
        )

    try:
        expr = to_sympy(node)
        shown = {"latex": latex(expr), "read_as": readable(expr)}
    except (ValueError, TypeError, ZeroDivisionError, RecursionError, OverflowError):
        return done("refused", tr._("This formula could not be read; write it more simply."))
    if time.thread_time() - start > budget:
        return done("refused", tr._("This formula took too long to read; write it more simply."))

    try:
        values = sampling.evaluate(expr)
    except (sampling.Unsupported, ValueError, TypeError, OverflowError):
        return done("refused", tr._("This formula could not be evaluated; write it more simply."), **shown)
    if np.all(np.isfinite(values[: sampling.MOVING])) and not np.all(np.isfinite(values)):
        return done(
            "wrong",
            tr._(
                "Your formula cannot be evaluated when a joint is at rest (θ̇ = 0), where the torque is "
                "defined all the same: eq. (24) writes sgn(θ̇), which is 0 there."
            ),
            **shown,
        )
    if not np.all(np.isfinite(values)):
        return done(
            "wrong",
            tr._(
                "Your formula cannot be evaluated for some positions or speeds of the arm "
                "(a division by zero, or the square root of a negative number?)."
            ),
            **shown,
        )

    size = sampling.size(expr)
    count = key.reference.is_Integer and not ex.accept  # a rank, a number of states: no names to type
    if count:  # right only when typed as that whole number, exactly
        right = bool(expr.is_Number and expr == key.reference)
    else:
        right = _same(values, size, key.values, key.size)
    if right:
        how = "numeric"
        if time.thread_time() - start < budget / 4 and _confirm(expr, key.reference):
            how = "symbolic"
        sol = solution(ex.id)
        same = _expanded_size(expr) <= 300 and plain(expr) == sol.text
        pretty_ = _solution_in(sol, quantity)
        if same:
            return done("correct", tr._("Correct! {solution}.", solution=pretty_), how=how, **shown)
        message = tr._("Correct: your form is equivalent to the note's, {solution}.", solution=pretty_)
        return done("correct", message, how=how, **shown)

    for w in key.wrong:
        if _same(values, size, w.values, w.size):
            return done("mistake", _hint(ex, w, tr), mistake=w.mistake, **shown)

    if count and expr.is_Number and not expr.is_Integer:
        said = tr._("{quantity} is a count: type it as a whole number.", quantity=quantity)
        return done("wrong", said[:1].upper() + said[1:], **shown)

    moving = slice(0, sampling.MOVING)
    if _same(values[moving], size, key.values[moving], key.size):
        return done(
            "wrong",
            tr._(
                "Your answer is right while the joints move, but not when one is at rest (θ̇ = 0): there "
                "sgn(θ̇) = 0, and only the terms that do not follow the direction of motion remain."
            ),
            **shown,
        )

    near = None if key.reference.is_Number else _near_miss(values, size, key, tr)
    if near is not None:
        mistake, message = near
        return done("mistake", message, mistake=mistake, **shown)

    parts = [tr._("Not yet: this is not {quantity}.", quantity=quantity)]
    if not key.reference.is_Number:
        mine = {n for n in key.depends | _state_names(expr) if sampling.depends_on(expr, n, values)}
        missing, extra = key.depends - mine, mine - key.depends
        if missing:
            said = tr._(
                "{quantity} depends on {names}; your answer does not.",
                quantity=quantity,
                names=_names(missing, tr),
            )
            parts.append(said[:1].upper() + said[1:])
        if extra:
            parts.append(
                tr._(
                    "Your answer depends on {names}; {quantity} does not.",
                    quantity=quantity,
                    names=_names(extra, tr),
                )
            )
    parts.append(tr._("Ask for a hint if you are stuck."))
    return done("wrong", " ".join(parts), **shown)


def _solution_in(sol: Solution, quantity: str) -> str:
    """The solution's readable line with the quantity named in the page's language."""
    _, sep, rest = sol.pretty.partition(" = ")
    return f"{quantity}{sep}{rest}" if sep else sol.pretty


def _state_names(expr: Sym) -> set[str]:
    return {sym.name for sym in expr.free_symbols if sym.name in STATE_NAMES}


# How far from 1 a constant ratio must be to be a factor. A number rounded to two significant digits
# is off by at most 5 % (0.33 for 1/3: 1 %; 3.14 for π: 0.05 %); the factors a derivation gets wrong
# (½, 2, −1, 4/3, 3/2) are 25 % away or more.
NEAR = 0.05


def _near_miss(
    values: np.ndarray, size: float, key: AnswerKey, tr: Translator = ENGLISH
) -> tuple[str, str] | None:
    """(mistake, message) when the answer is the reference plus a number, or a constant times it."""
    scale = max(size, key.size)
    offset = sampling.constant_offset(values, key.values, scale)
    if offset is not None:
        close = abs(offset) <= NEAR * float(np.max(np.abs(key.values)))
        c = _nice(offset, sampling.RTOL * scale)
        if close:
            message = tr._(
                "Close, but not equal: your answer differs from the right one by a constant, {c}, at every "
                "state. The terms with names are right: a number is added, missing or rounded.",
                c=c,
            )
        else:
            message = tr._(
                "Your answer differs from the right one by a constant, {c}, at every state. The terms "
                "with names are right: a number is added, missing or rounded.",
                c=c,
            )
        return "constant_offset", message
    ratio = sampling.constant_ratio(values, key.values, size, key.size)
    if ratio is None:
        return None
    k = _nice(ratio, sampling.RTOL * abs(ratio))
    if abs(ratio - 1) <= NEAR:
        return "rounded", tr._(
            "Close, but not equal: your answer is {k} times the right one at every state. Every term is "
            "there: is a number rounded? Type numbers exactly (1/3, not 0.33; pi, not 3.14).",
            k=k,
        )
    return "factor", tr._(
        "Your answer is {k} times the right one: every term is there, check the constant factors "
        "(a ½, a 2, a sign).",
        k=k,
    )


def _nice(x: float, tol: float) -> str:
    """``x``, known to within ``tol``: a simple fraction when it is a small one (-1/2, 2), else the
    fewest digits that stay within ``tol`` (1.000001, never a rounded "1"; 1e-7, not 9.99999998e-8)."""
    f = Fraction(x).limit_denominator(12)
    if abs(float(f) - x) <= tol and abs(f) < 10**4:
        return str(f)
    shortest = (f"{x:.{d}g}" for d in range(1, 17))
    text = next((t for t in shortest if abs(float(t) - x) <= tol), repr(x))
    mantissa, e, exponent = text.partition("e")
    return f"{mantissa}e{int(exponent)}" if e else text
