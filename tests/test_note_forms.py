"""The course note's printed equations against the derivation: agreements hold, slips really differ.

The list in ``dynamics.note`` is teaching material shown to students; this test keeps it honest.
"""

from __future__ import annotations

import re

import pytest
import sympy as sp

from dynamics.model import symbols as s
from dynamics.model.glossary import GLOSSARY
from dynamics.model.note_forms import PRINTED, by_equation
from dynamics.model.printing import latex


@pytest.mark.parametrize("entry", PRINTED, ids=lambda e: f"{e.eq} {e.quantity}")
def test_printed_form_against_derivation(entry):
    if entry.verdict == "slip":
        assert entry.differs(), f"{entry.eq} is called a slip but agrees with the derivation"
        assert entry.remark, "a slip must say what differs"
    else:
        assert not entry.differs(), (
            f"{entry.eq} {entry.quantity} differs: {latex(entry.printed() - entry.derived())}"
        )


def test_the_required_equations_are_all_checked():
    checked = set(by_equation())
    assert {"(23)", "(24)", "(26)", "(27)", "(36)", "(37)", "(38)"} <= checked


# Dimensions (kg, m, s) of the units the glossary writes, to check that formulas are homogeneous.
_BASE = {"kg": (1, 0, 0), "m": (0, 1, 0), "s": (0, 0, 1), "N": (1, 1, -2), "J": (1, 2, -2), "rad": (0, 0, 0)}
_POWER = {"": 1, "²": 2, "³": 3}


def _unit_dims(unit: str) -> tuple[int, int, int]:
    """'N·m·s/rad' -> (1, 2, -1): the glossary's unit of a symbol in base dimensions."""
    if unit == "1":
        return (0, 0, 0)
    top, *bottom = unit.split("/")
    out = [0, 0, 0]
    for sign, part in [(1, top), *((-1, b) for b in bottom)]:
        for token in part.split("·"):
            m = re.fullmatch(r"(kg|m|s|N|J|rad)([²³]?)", token)
            assert m, f"unit {unit!r}: cannot read {token!r}"
            for k, d in enumerate(_BASE[m.group(1)]):
                out[k] += sign * d * _POWER[m.group(2)]
    return tuple(out)


def _dims(e: sp.Expr) -> tuple[int, int, int]:
    """The dimension of a product of symbols, numbers and functions of angles (their arguments checked)."""
    if e.is_Number:
        return (0, 0, 0)
    if e.is_Symbol:
        return _unit_dims(GLOSSARY[e.name].unit)
    if e.is_Pow:
        assert e.exp.is_Integer, e
        return tuple(int(e.exp) * d for d in _dims(e.base))
    if e.is_Mul:
        return tuple(sum(ds) for ds in zip(*(_dims(a) for a in e.args), strict=True))
    if isinstance(e, sp.sign):  # of any quantity: a pure number
        return (0, 0, 0)
    if isinstance(e, sp.sin | sp.cos):
        for term in sp.Add.make_args(sp.expand(e.args[0])):
            assert _dims(term) == (0, 0, 0), f"the argument of {e} is not an angle"
        return (0, 0, 0)
    raise AssertionError(f"no dimension for {e!r}")


def _term_dims(e: sp.Expr) -> set[tuple[int, int, int]]:
    return {_dims(term) for term in sp.Add.make_args(sp.expand(e))}


@pytest.mark.parametrize("entry", PRINTED, ids=lambda e: f"{e.eq} {e.quantity}")
def test_every_form_printed_or_restored_is_homogeneous(entry):
    """A formula has every term in one unit: the derivation's, and the note's as we read it (for an
    "extraction", the reading restored must be one the units allow)."""
    assert len(_term_dims(entry.derived())) == 1
    if entry.verdict != "slip":
        assert _term_dims(entry.printed()) == _term_dims(entry.derived())


def test_the_bracket_of_36_and_38_closes_where_the_units_say():
    """The reading with g cos(θ1+θ2) inside l1's bracket mixes m/s² and m²/s²: not a formula."""
    (w13,) = [e for e in PRINTED if e.quantity == "w'_{13}"]
    gravity = s.g * sp.cos(s.q1 + s.q2)
    inside = w13.printed() - gravity + s.l1 * gravity  # l1 [... + g cos(θ1+θ2)]
    assert _term_dims(w13.printed()) == {(0, 1, -2)}
    assert _term_dims(inside) == {(0, 1, -2), (0, 2, -2)}


def test_one_layout_gets_one_verdict_in_36_and_38():
    """The four columns of mx2 print g cos(θ1+θ2) after l1's bracket in the same layout: one verdict,
    for one reason (the units), which says that our copy cannot show where the bracket closes."""
    columns = [e for e in PRINTED if e.eq in ("(36)", "(38)") and e.derived().has(sp.cos(s.q1 + s.q2))]
    assert {e.quantity for e in columns} == {"w'_{13}", "w'_{23}", "w_{16}", "w_{26}"}
    assert {e.verdict for e in columns} == {"extraction"}
    first = columns[0].remark
    assert all(e.remark.startswith(first) for e in columns)
    assert "cannot show where the bracket" in first and "m²/s²" in first


def test_the_slip_in_37_is_a_speed_for_an_acceleration():
    (col,) = [e for e in PRINTED if e.eq == "(37)"]
    assert col.derived() == s.n1**2 * s.qdd1
