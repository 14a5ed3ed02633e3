"""Typical mistakes, generated from the reference answer: each one is a rule that makes the wrong formula.

A mistake is a function of the right answer that returns the wrong answers a student makes that way
(``n1_missing``: the reference with n1 = 1; ``sin_cos_swapped``: every sin a cos and back...). The
checker evaluates them at the random states once per exercise and compares a student's answer with
each: a match gets the mistake's hint (``content/mistakes.toml``, overridable per exercise) instead of
a bare "wrong". A rule applies only where it changes the answer, so a lesson can list it freely.

``GENERIC`` rules are tried on every exercise after its own list: the whole sign, one term's sign, one
term missing. A term is described to the student by its parameters, not given away.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

from dynamics.model import symbols as s
from dynamics.model.derivation import derive
from dynamics.model.glossary import GLOSSARY
from dynamics.model.symbols import Sym
from dynamics.model.text import N_, Text

from .build import pretty
from .names import listed, unicode_of

Detail = dict[str, str]
Rule = Callable[[Sym], list[tuple[Sym, Detail]]]

GENERIC: tuple[str, ...] = ("sign", "term_sign", "term_missing")

# Masses and second moments: what ½ m v² and ½ ω J ω carry (not the first moments mx, of msᵀ(v × ω)).
_MASSES_AND_INERTIAS = frozenset(
    sym for name, sym in s.by_name.items() if GLOSSARY[name].unit in ("kg", "kg·m²")
)


@dataclass(frozen=True)
class Variant:
    """One wrong answer a mistake produces, with what its hint may mention."""

    mistake: str
    expr: Sym
    detail: tuple[tuple[str, str], ...] = ()


def _terms(r: Sym) -> tuple[Sym, ...]:
    return sp.Add.make_args(sp.expand(r))


def _describe(term: Sym) -> Detail:
    state = {*s.q, *s.qd, *s.qdd}
    params = sorted(
        (f for f in term.free_symbols if f not in state),
        key=lambda f: (f.name not in ("l1", "g", "n1", "n2"), f.name),
    )
    return {
        "term": pretty(term),
        "params": listed([unicode_of(p.name) for p in params]) if params else Text(N_("no parameter")),
    }


def _sign(r: Sym) -> list[tuple[Sym, Detail]]:
    return [(-r, {})]


def _term_sign(r: Sym) -> list[tuple[Sym, Detail]]:
    terms = _terms(r)
    return [(r - 2 * t, _describe(t)) for t in terms] if len(terms) > 1 else []


def _term_missing(r: Sym) -> list[tuple[Sym, Detail]]:
    terms = _terms(r)
    return [(r - t, _describe(t)) for t in terms] if len(terms) > 1 else []


def _term_factor_2(r: Sym) -> list[tuple[Sym, Detail]]:
    out = []
    for t in _terms(r):
        out += [(r + t, _describe(t)), (r - t / 2, _describe(t))]
    return out


def _coriolis_factor_2(r: Sym) -> list[tuple[Sym, Detail]]:
    out = []
    for t in _terms(r):
        powers = t.as_powers_dict()
        if powers.get(s.qd1) == 1 and powers.get(s.qd2) == 1:
            out += [(r - t / 2, _describe(t)), (r + t, _describe(t))]
    return out


def _gear_missing(n: Sym) -> Rule:
    return lambda r: [(r.subs(n, 1), {})] if r.has(n) else []


def _unsquared(r: Sym, x: Sym) -> list[tuple[Sym, Detail]]:
    """x² written x: in every term at once, and in each term alone when several hold it. The change is
    structural (only the node x² is replaced): sympy's ``subs(x**2, x)`` would also turn a lone x into
    √x, making a formula no student writes."""
    square = sp.Pow(x, 2)

    def unsquare(e: Sym) -> Sym:
        return e.replace(lambda f: f == square, lambda f: x)

    holding = [t for t in _terms(r) if t.has(square)]
    out = [(unsquare(r), {})] if holding else []
    if len(holding) > 1:
        out += [(r - t + unsquare(t), {}) for t in holding]
    return out


def _gear_not_squared(n: Sym) -> Rule:
    return lambda r: _unsquared(r, n)


def _trig_swap(r: Sym) -> list[tuple[Sym, Detail]]:
    atoms = sorted(r.atoms(sp.sin, sp.cos), key=sp.default_sort_key)
    if not atoms:
        return []
    swap = {a: (sp.cos if a.func == sp.sin else sp.sin)(a.args[0]) for a in atoms}
    whole = r.xreplace(swap)
    out = [(whole, {}), (-whole, {})]
    if len(atoms) > 1:
        out += [(r.xreplace({a: swap[a]}), {}) for a in atoms]
    return out


def _relative_angle(r: Sym) -> list[tuple[Sym, Detail]]:
    a = s.q1 + s.q2
    return [(r.xreplace({sp.sin(a): sp.sin(s.q2), sp.cos(a): sp.cos(s.q2)}), {})]


def _absolute_for_relative(r: Sym) -> list[tuple[Sym, Detail]]:
    a = s.q1 + s.q2
    return [(r.xreplace({sp.sin(s.q2): sp.sin(a), sp.cos(s.q2): sp.cos(a)}), {})]


def _c2_from_wrong_point(r: Sym) -> list[tuple[Sym, Detail]]:
    if not r.has(s.l1) or not (r.has(s.c2) or r.has(s.mx2) or r.has(s.m2)):
        return []
    # G2 placed from O1 along link 2: the way up link 1 (the l1 terms) is forgotten.
    return [(r.subs(s.l1, 0), {})]


def _missing_half(r: Sym) -> list[tuple[Sym, Detail]]:
    """The ½ of ½ m v² and ½ ω J ω forgotten: every term of a mass or a second moment doubled (the
    cross terms of ½ zz2 (θ̇1 + θ̇2)² too), the coupling terms msᵀ(v × ω), which have no ½, kept."""
    doubled = [t for t in _terms(r) if t.free_symbols & _MASSES_AND_INERTIAS]
    return [(r + sum(doubled), {})] if doubled else []


def _missing_gravity(r: Sym) -> list[tuple[Sym, Detail]]:
    return [(r.subs(s.g, 0), {})] if r.has(s.g) else []


def _missing_friction(r: Sym) -> list[tuple[Sym, Detail]]:
    return [(r.subs({f: 0 for f in s.friction}), {})] if any(r.has(f) for f in s.friction) else []


def _coulomb_without_sign(r: Sym) -> list[tuple[Sym, Detail]]:
    return [(r.replace(sp.sign, lambda _: sp.Integer(1)), {})] if r.has(sp.sign) else []


def _dH_dt_missing(r: Sym) -> list[tuple[Sym, Detail]]:
    """d/dt (H q̇) taken as H q̈: the terms Ḣ q̇, quadratic in the speeds, dropped (and nothing else)."""
    if not any(r.has(a) for a in s.qdd):
        return []
    quadratic = [t for t in _terms(r) if sum(t.as_powers_dict().get(v, 0) for v in s.qd) == 2]
    return [(r - sum(quadratic), {})] if quadratic else []


def _dE_dq_missing(r: Sym) -> list[tuple[Sym, Detail]]:
    E = derive()["E"]
    return [(r + sp.diff(E, q), {}) for q in s.q]


def _speed_for_acceleration(r: Sym) -> list[tuple[Sym, Detail]]:
    return [(r.xreplace({s.qdd1: s.qd1, s.qdd2: s.qd2}), {})]


def _gears_swapped(r: Sym) -> list[tuple[Sym, Detail]]:
    return [(r.xreplace({s.n1: s.n2, s.n2: s.n1}), {})]


def _l1_not_squared(r: Sym) -> list[tuple[Sym, Detail]]:
    return _unsquared(r, s.l1)


def _rotor2_relative_speed(r: Sym) -> list[tuple[Sym, Detail]]:
    """Rotor 2 taken to turn at n2 θ̇2 absolutely (it turns at θ̇1 + n2 θ̇2): its Ia2 terms lose θ̇1."""
    out = []
    for t in _terms(r):
        if t.has(s.Ia2) and t.has(s.qd1):
            out.append(t)
    return [(r - sum(out), {})] if out else []


@cache
def rules() -> dict[str, Rule]:
    return {
        "sign": _sign,
        "term_sign": _term_sign,
        "term_missing": _term_missing,
        "term_factor_2": _term_factor_2,
        "coriolis_factor_2": _coriolis_factor_2,
        "n1_missing": _gear_missing(s.n1),
        "n2_missing": _gear_missing(s.n2),
        "n1_not_squared": _gear_not_squared(s.n1),
        "n2_not_squared": _gear_not_squared(s.n2),
        "gears_swapped": _gears_swapped,
        "sin_cos_swapped": _trig_swap,
        "relative_angle": _relative_angle,
        "absolute_for_relative": _absolute_for_relative,
        "c2_from_wrong_point": _c2_from_wrong_point,
        "missing_half": _missing_half,
        "missing_gravity": _missing_gravity,
        "missing_friction": _missing_friction,
        "coulomb_without_sign": _coulomb_without_sign,
        "dH_dt_missing": _dH_dt_missing,
        "dE_dq_missing": _dE_dq_missing,
        "speed_for_acceleration": _speed_for_acceleration,
        "l1_not_squared": _l1_not_squared,
        "rotor2_relative_speed": _rotor2_relative_speed,
    }


def variants(name: str, reference: Sym) -> list[Variant]:
    """The wrong answers mistake ``name`` makes of ``reference`` (possibly none)."""
    rule = rules().get(name)
    if rule is None:
        raise KeyError(f"unknown mistake {name!r}; known: {', '.join(rules())}")
    return [
        Variant(name, expr, tuple(detail.items()))
        for expr, detail in rule(reference)
        if sp.expand(expr - reference) != 0  # a rule applies only where it changes the answer
    ]


def fill(hint: str, detail: tuple[tuple[str, str], ...]) -> str:
    """The hint with ``{term}``, ``{params}``... replaced (plain replacement, no format mini-language)."""
    for key, value in detail:
        hint = hint.replace("{" + key + "}", value)
    return hint
