"""The checker accepts every form of the right answer and names the typical mistakes.

For each exercise: the reference (its solution, as a student would type it), the teacher's equivalent
forms and a rewriting generated here (terms reversed, trigonometric sums expanded) are accepted; every
mistake the exercise lists, generated from the reference, gets that mistake's hint; every wrong answer
a teacher wrote out gets its own hint.
"""

from __future__ import annotations

import pytest
import sympy as sp

import lessons
from lessons.build import plain
from lessons.content import mistake_hints
from lessons.judge import answer_key
from lessons.mistakes import GENERIC, fill, variants

EXERCISES = [e for lesson in lessons.catalog() for e in lesson.exercises]
ids = [e.id for e in EXERCISES]


def _rewritten(expr: sp.Expr) -> str:
    """The reference typed differently: trigonometric sums expanded, terms in reverse order, grouped."""
    terms = sp.Add.make_args(sp.expand(sp.expand_trig(expr)))
    return " + ".join(f"({plain(t)})" for t in reversed(terms))


@pytest.mark.parametrize("ex", EXERCISES, ids=ids)
def test_the_reference_answer_passes(ex):
    sol = lessons.solution(ex.id)
    r = lessons.check(ex.id, sol.text)
    assert r.ok and r.kind == "correct", (sol.text, r.message)
    assert r.how in ("symbolic", "numeric")
    assert r.message.startswith("Correct")
    assert r.latex and r.read_as


@pytest.mark.parametrize("ex", EXERCISES, ids=ids)
def test_equivalent_rewritings_pass(ex):
    assert ex.equivalent, "each exercise lists at least one typed equivalent form"
    for text in ex.equivalent:
        r = lessons.check(ex.id, text)
        assert r.ok, (text, r.message)
    text = _rewritten(answer_key(ex.id).reference)
    r = lessons.check(ex.id, text)
    assert r.ok, (text, r.message)


@pytest.mark.parametrize("ex", EXERCISES, ids=ids)
def test_each_listed_mistake_gets_its_hint(ex):
    key = answer_key(ex.id)
    assert not key.skipped, f"mistakes that do not change the answer: {key.skipped}"
    defaults = mistake_hints()
    for name in ex.mistakes:
        messages = set()
        for v in variants(name, key.reference):
            r = lessons.check(ex.id, plain(v.expr))
            assert not r.ok
            if r.mistake == name:
                messages.add(r.message)
                assert r.message == fill(ex.hint_for(name, defaults[name]), v.detail)
        assert messages, f"no answer made by the mistake {name!r} gets its hint"
    for w in ex.wrong:
        r = lessons.check(ex.id, w.text)
        assert (r.ok, r.kind, r.message) == (False, "mistake", w.hint), w.text


@pytest.mark.parametrize(
    "ex", [e for e in EXERCISES if not answer_key(e.id).reference.is_Number], ids=lambda e: e.id
)
def test_generic_mistakes_apply_to_every_formula(ex):
    key = answer_key(ex.id)
    for name in GENERIC:
        for v in variants(name, key.reference):
            r = lessons.check(ex.id, plain(v.expr))
            assert not r.ok and r.kind == "mistake", (name, plain(v.expr), r.message)


# The typical mistakes of students, typed as a student would.
NAMED = [
    ("kinetic-link1.E1", "1/2 zz1 thd1^2 + 1/2 Ia1 thd1^2", "n1_missing", "n1²·Ia1"),
    ("idm.coriolis1", "-l1 mx2 sin(th2) thd2^2 - l1 mx2 sin(th2) thd1 thd2", "coriolis_factor_2", "factor"),
    ("lagrangian.ddt1", "zz1 thdd1", None, None),
    ("potential.zG2", "l1 cos(theta1) + c2 cos(theta1 + theta2)", "sin_cos_swapped", "sin"),
    ("potential.zG2", "c2*sin(theta1 + theta2)", "c2_from_wrong_point", "measured from O2"),
    ("lagrangian.dL_dq1", "g (mx1 + l1 m2) cos(th1) + g mx2 cos(th1+th2)", "sign", "L = E − U"),
    ("energy.H12", "2*zz2 + 2*l1*mx2*cos(th2)", "factor", "2 times"),
    ("linear-horizontal.Ja", "zz1 + n1^2 Ia1", "term_missing", "m2"),
    ("linear-vertical.Ia1-column", "n1^2 thd1", "speed_for_acceleration", "slip"),
    ("appendix-rotors.H12-prime", "zz2 + Ia2 + l1 mx2 cos(th2)", "n2_missing", "(43)"),
    ("two-routes.coriolis-power", "0", "coriolis_no_work", "(C − ½Ḣ)q̇, not of C q̇"),
]


def test_the_power_of_c_qd_is_accepted_as_a_student_derives_it_and_zero_is_named():
    """q̇ᵀ C q̇ typed from lesson 7's C q̇ (Γ1 θ̇1 + Γ2 θ̇2 of the horizontal plane at constant speed)."""
    typed = "thd1*(-l1 mx2 sin(th2) (thd2^2 + 2 thd1 thd2)) + thd2*(l1 mx2 sin(th2) thd1^2)"
    assert lessons.check("two-routes.coriolis-power", typed).ok
    r = lessons.check("two-routes.coriolis-power", "0")
    assert (r.kind, r.mistake) == ("mistake", "coriolis_no_work") and "½ q̇ᵀ Ḣ q̇" in r.message


@pytest.mark.parametrize(
    ("exercise", "text", "mistake", "says"), NAMED, ids=[f"{n[0]}:{n[2]}" for n in NAMED]
)
def test_the_typical_mistakes_of_the_issue_get_a_specific_hint(exercise, text, mistake, says):
    r = lessons.check(exercise, text)
    assert not r.ok
    if mistake is None:
        assert r.kind == "wrong" and r.message.startswith("Not yet")
        return
    assert (r.kind, r.mistake) == ("mistake", mistake), r.message
    assert says in r.message


def test_what_a_student_would_type_is_understood():
    same = [
        "l1*sin(theta1) + c2*sin(theta1+theta2)",
        "l1 sin(th1) + c2 sin(th1 + th2)",
        "l1·sin(θ1) + c2·sin(θ1+θ2)",
        "[l1 sin(q1)] + c2 sin(q1+q2)",
        "L1*SIN(Theta1) + C2*sin(theta1+theta2)",
    ]
    for text in same:
        assert lessons.check("potential.zG2", text).ok, text
    assert lessons.check("kinetic-link1.E1", "(zz1 + n1^2 Ia1) thd1^2/2").ok
    assert lessons.check("kinetic-link1.E1", "(zz1 + n1**2*Ia1)*thetad1**2/2").ok
    assert lessons.check("kinetic-link1.E1", "1/2 (zz1 + n1² Ia1) θ̇1²").ok
    assert lessons.check("linear-horizontal.w23", "l1 (cos(th2) thdd1 + sin(th2) thd1^2)").ok
    assert lessons.check("linear-horizontal.w23", "l1 (cos(th2) θ̈1 + sin^2(th2)/sin(th2) θ̇1^2)").ok
    assert lessons.check("potential.U_c", "g (m1 c1 sin(th1) + m2 (l1 sin(th1) + c2 sin(th1+th2)))").ok


def test_definitions_may_replace_each_other_where_the_names_are_accepted():
    # mx2 = m2 c2 and MXa = mx1 + l1 m2 hold at every random state.
    assert lessons.check("robot.mx2", "m2 c2").ok
    assert lessons.check("linear-vertical.G1-MXa", "g MXa cos(th1) + g mx2 cos(th1+th2)").ok


def test_names_not_accepted_here_are_refused_with_the_list():
    r = lessons.check("potential.zG2", "x + l1")
    assert (r.ok, r.kind) == (False, "name")
    assert "Unknown name 'x'" in r.message and "theta1 (θ1)" in r.message
    r = lessons.check("linear-horizontal.Ja", "Ja")
    assert r.kind == "name" and "not used in this exercise" in r.message


@pytest.mark.parametrize(
    ("text", "kind"),
    [("", "syntax"), ("   ", "syntax"), ("l1 +", "syntax"), ("(l1", "syntax"), ("l1)", "syntax"),
     ("sin", "syntax"), ("sin 2", "syntax"), ("sin θ1² + c2", "syntax"), ("2 3", "syntax"),
     ("l1 sin(th1) = 0", "refused")],
)  # fmt: skip
def test_malformed_formulas_get_a_message_not_an_error(text, kind):
    r = lessons.check("potential.zG2", text)
    assert (r.ok, r.kind) == (False, kind)
    assert r.message and r.latex == ""


def test_undefined_formulas_are_wrong_not_errors():
    r = lessons.check("potential.zG2", "l1/0")
    assert r.kind in ("wrong", "refused") and not r.ok
    r = lessons.check("potential.zG2", "sqrt(-l1)")
    assert not r.ok and "evaluated" in r.message


def test_a_wrong_answer_says_what_it_can_for_sure():
    r = lessons.check("energy.H12", "zz2 + l1 mx2 cos(th1)")
    assert r.kind in ("wrong", "mistake") and not r.ok
    r = lessons.check("lagrangian.dL_dq2", "-g mx2 cos(th1+th2) + l1 mx2 thd2")
    assert r.kind == "wrong" and "depends on θ̇1" in r.message


def test_a_zero_answer_and_a_number_answer():
    assert lessons.check("linear-vertical.m1-column", "0").ok
    assert not lessons.check("linear-vertical.m1-column", "g cos(th1)").ok
    assert lessons.check("rank.rank-standard", "11").ok
    r = lessons.check("rank.rank-standard", "14")
    assert r.kind == "mistake" and "number of standard parameters" in r.message
    r = lessons.check("rank.rank-standard", "12")
    assert r.kind == "wrong"


def test_an_unknown_exercise_is_a_key_error():
    with pytest.raises(KeyError, match="unknown exercise"):
        lessons.check("no.such", "1")


def test_the_solution_is_typed_in_the_accepted_syntax():
    sol = lessons.solution("lagrangian.dL_dq2")
    assert (
        sol.text == "-g*mx2*cos(theta1 + theta2) - l1*mx2*sin(theta2)*thd1^2 - l1*mx2*sin(theta2)*thd1*thd2"
    )
    assert sol.latex.startswith(r"\frac{\partial L}{\partial \theta_2} = ")


def test_a_near_miss_of_a_name_gets_a_suggestion():
    r = lessons.check("kinetic-link2.E2", "theta + l1")
    assert r.kind == "name" and "did you mean theta1 or theta2?" in r.message
    assert "did you mean Ia2?" in lessons.check("kinetic-link2.E2", "Ia").message


@pytest.mark.parametrize("ex", EXERCISES, ids=ids)
def test_what_the_page_shows_can_be_typed_back(ex):
    """A student copies what the page shows: the solution's readable line, as the 'Correct!' message
    prints it (θ1, θ̇1², sgn), is accepted as typed."""
    shown = lessons.solution(ex.id).pretty.removeprefix(f"{ex.quantity} = ")
    r = lessons.check(ex.id, shown)
    assert r.ok, (shown, r.message)


@pytest.mark.parametrize(
    ("exercise", "text"),
    [
        ("idm.coriolis1", "−l1 mx2 sin θ2 θ̇2² − 2 l1 mx2 sin θ2 θ̇1 θ̇2"),  # as the hints write it
        ("kinetic-link1.E1", "½ (zz1 + n1² Ia1) θ̇1²"),
        ("kinetic-link1.rotor1", "½ Ia1 (n1 θ̇1)²"),
        ("potential.zG2", "l1 sin θ1 + c2 sin(θ1+θ2)"),
        ("linear-vertical.G1-MXa", "g MXa cos θ1 + g mx2 cos(θ1+θ2)"),
        ("friction.friction1", "Fs1 sgn(θ̇1) + o1 + Fv1 θ̇1"),
        ("energy.H11", "zz1 + n1²·Ia1 + zz2 + 2 l1 mx2 cos θ2 + l1² m2"),
    ],
)
def test_the_notation_the_lessons_print_is_accepted(exercise, text):
    r = lessons.check(exercise, text)
    assert r.ok, r.message


def test_a_power_after_a_function_without_parentheses_is_refused_with_both_readings():
    r = lessons.check("potential.zG2", "sin θ1² + c2")
    assert r.kind == "syntax" and "sin(θ1)^… or sin(θ1^…)" in r.message


@pytest.mark.parametrize(
    "text",
    ["sin(2 th1) - 2 sin(th1) cos(th1)", "cos(th1)^2 + sin(th1)^2 - 1", "(sin(th1)^2 + cos(th1)^2 - 1) l1"],
)
def test_an_answer_of_zero_accepts_identities_equal_to_zero(text):
    """The rounding residue of an identity (1e-16) is judged against the size of its terms, not against
    the reference's 0."""
    r = lessons.check("linear-vertical.m1-column", text)
    assert r.ok, r.message


def test_a_residue_against_large_terms_is_still_zero_and_a_small_term_is_not():
    # zG2 plus an identity with terms of 10^6: still zG2; zG2 plus 10^-6 l1: not.
    assert lessons.check(
        "potential.zG2", "l1 sin(th1) + c2 sin(th1+th2) + 10^6 (sin(th1)^2 + cos(th1)^2 - 1)"
    ).ok
    assert not lessons.check("potential.zG2", "l1 sin(th1) + c2 sin(th1+th2) + 0.000001 l1").ok


@pytest.mark.parametrize("text", ["11.0000000001", "10.9999999999", "11.5", "21/2 + 1/3"])
def test_a_count_must_be_typed_as_a_whole_number(text):
    r = lessons.check("rank.rank-standard", text)
    assert not r.ok


def test_a_count_typed_exactly_is_right_however_it_is_written():
    assert lessons.check("rank.rank-standard", "11").ok
    assert lessons.check("rank.rank-standard", "22/2").ok  # exactly 11
    assert "whole number" in lessons.check("rank.rank-standard", "11.0000000001").message


@pytest.mark.parametrize(
    "text",
    [
        "Fs1 thd1/abs(thd1) + o1 + Fv1 thd1",  # undefined at rest, where eq. (24) gives o1
        "Fs1 sgn(thd1) + o1 sgn(thd1)^2 + Fv1 thd1",  # no offset at rest
        "Fs1 sgn(thd1)^3 + o1 abs(sgn(thd1)) + Fv1 thd1",
    ],
)
def test_answers_that_differ_only_at_rest_are_wrong(text):
    """sgn(0) = 0 in eq. (24): the states of rest tell these from the friction torque."""
    r = lessons.check("friction.friction1", text)
    assert not r.ok and r.kind == "wrong" and "at rest" in r.message, r.message


def test_the_random_states_include_joints_at_rest():
    from lessons import sampling

    env = sampling.base_env()
    rest = slice(sampling.MOVING, None)
    assert (env["qd1"][rest] == 0).any() and (env["qd2"][rest] == 0).any()
    assert (env["qd1"][rest] != 0).any() and (env["qd2"][rest] != 0).any()
    assert (abs(env["qd1"][: sampling.MOVING]) >= 0.3).all()


@pytest.mark.parametrize(
    ("exercise", "text", "mistake", "says", "close"),
    [
        ("control.Kv", "2*zeta*omega*1.000001", "rounded", "1.000001 times", True),
        ("potential.zG2", "3.14/pi (l1 sin(th1) + c2 sin(th1+th2))", "rounded", "0.999493043 times", True),
        ("control.Kv", "2*zeta*omega + 0.0000001", "constant_offset", "by a constant, 1e-7,", True),
        (
            "potential.zG2",
            "l1 sin(th1) + c2 sin(th1+th2) - 1/2",
            "constant_offset",
            "by a constant, -1/2,",
            False,
        ),
    ],
)
def test_a_ratio_within_rounding_of_1_or_a_number_added_is_not_called_a_factor(
    exercise, text, mistake, says, close
):
    """1.000001 times the answer is not "1 times" it, nor is the answer plus 1e-7: the message says
    what differs (a rounded number, a constant), never "check the constant factors"."""
    r = lessons.check(exercise, text)
    assert (r.kind, r.mistake) == ("mistake", mistake), r.message
    assert says in r.message and "constant factors" not in r.message, r.message
    assert r.message.startswith("Close, but not equal") == close, r.message


@pytest.mark.parametrize(
    ("exercise", "text", "mistake", "says"),
    [
        ("control.Kv", "4 zeta omega", "factor", "2 times"),
        ("potential.zG2", "2 (l1 sin(th1) + c2 sin(th1+th2))", "factor", "2 times"),
        ("potential.zG2", "(l1 sin(th1) + c2 sin(th1+th2))/3", "factor", "1/3 times"),
        ("potential.zG2", "-2 (l1 sin(th1) + c2 sin(th1+th2))", "factor", "-2 times"),
        ("potential.zG2", "-(l1 sin(th1) + c2 sin(th1+th2))", "sign", "opposite sign"),  # -1: its own hint
    ],
)
def test_a_true_constant_factor_is_still_named(exercise, text, mistake, says):
    r = lessons.check(exercise, text)
    assert (r.kind, r.mistake) == ("mistake", mistake), r.message
    assert says in r.message
