"""Every number a lesson states about its arm is the arm's: the scene's captions and the lessons' prose.

A caption such as "n1²·Ia1 = 0.027 kg·m²" or "the same Ja = … = 0.04225 kg·m²" is arithmetic on the
scene's parameters (the defaults of ``dynamics.Params`` with the scene's ``params`` over them). Typed
by hand, it goes stale when a default moves; so each claim ``NAME = number`` found in a caption or in a
lesson's prose is recomputed here from ``dynamics`` and must agree at the precision it is shown with.
"Instead of a and b" after two such claims names the default arm's values. An instruction ("Set o1 =
0") is not a claim. Only the names of ``QUANTITIES`` are read (the parameters, their products the
lessons quote, Ja, MXa): a lesson that quotes another computed quantity adds it there.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable
from dataclasses import fields

import pytest

import dynamics
import lessons
from dynamics import Params, parameter_vector

SUPERSCRIPT = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹", "0123456789")
POWER_OF_TEN = re.compile("10⁻([⁰¹²³⁴⁵⁶⁷⁸⁹]+)")  # 10⁻⁴ as the lessons write it
NUMBER = r"-?\d+(?:\.\d+)?(?:e-?\d+)?"


def base_value(name: str) -> Callable[[Params], float]:
    """The value of base parameter ``name`` (Ja, MXa) for an arm, from the rank test."""

    def value(p: Params) -> float:
        b = dynamics.base_parameters(p, "vertical_friction")
        return float(b.base_vector(parameter_vector(p, "vertical_friction"))[b.base_names.index(name)])

    return value


PARAMETERS = [f.name for f in fields(Params)]
QUANTITIES: dict[str, Callable[[Params], float]] = {
    **{name: (lambda p, name=name: float(getattr(p, name))) for name in PARAMETERS},
    "n1²·Ia1": lambda p: p.n1**2 * p.Ia1,
    "n2²·Ia2": lambda p: p.n2**2 * p.Ia2,
    "n1²": lambda p: p.n1**2,
    "l1²": lambda p: p.l1**2,
    "Ja": base_value("Ja"),
    "MXa": base_value("MXa"),
}
# A name, "=" and a number; the longest names first so that "n1²·Ia1" is not read as "Ia1".
NAMES = "|".join(re.escape(n) for n in sorted(QUANTITIES, key=len, reverse=True))
CLAIM = re.compile(rf"(?<![\w·²])({NAMES})\s*=\s*(?:[^=,:;()\d-][^=,:;()]*?=\s*)?({NUMBER})(?![\w.])")
INSTEAD = re.compile(rf"instead of ({NUMBER}) and ({NUMBER})")
INSTRUCTION = re.compile(r"\b(?:set|Set|type|Type|move|Move)\s+$")


def shown_step(text: str) -> float:
    """Half a unit of the last digit shown: the most a correctly rounded figure can be off by."""
    mantissa, _, exponent = text.lstrip("-").partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 0.5 * 10.0 ** (-decimals + (int(exponent) if exponent else 0))


def texts(lesson) -> list[tuple[str, str]]:
    """(where, text) of what the lesson states about its arm: the scene's caption and the prose."""
    out = [(f"{lesson.id}: caption", lesson.scene.caption)] if lesson.scene is not None else []
    prose = "\n".join(b.text for b in lesson.blocks if b.kind == "text")  # placeholders: the code's
    return [*out, (f"{lesson.id}: prose", prose)]


def plain(text: str) -> str:
    """The text with 10⁻⁴ written as 1e-4 (positions then agree between the claims and "instead of")."""
    return POWER_OF_TEN.sub(lambda m: "1e-" + m.group(1).translate(SUPERSCRIPT), text)


def claims(text: str) -> list[tuple[str, str, int]]:
    """(name, number as shown, position) of each ``NAME = number`` that is not an instruction."""
    text = plain(text)
    found = []
    for m in CLAIM.finditer(text):
        if INSTRUCTION.search(text[max(0, m.start() - 8) : m.start()]):
            continue
        found.append((m.group(1), m.group(2), m.start()))
    return found


def lesson_cases():
    for lesson in lessons.catalog():
        for where, text in texts(lesson):
            if claims(text):
                yield pytest.param(lesson, where, text, id=where.replace(": ", "-"))


@pytest.mark.parametrize(("lesson", "where", "text"), list(lesson_cases()))
def test_each_number_a_lesson_states_is_its_arms(lesson, where, text):
    scene = dict(lesson.scene.params) if lesson.scene is not None else {}
    arm, default = Params(**scene), Params()
    if lesson.scene is not None and not lesson.scene.gravity:
        arm = dataclasses.replace(arm, g=0.0)  # the horizontal plane: the scene's g is 0
    found = claims(text)
    wrong = []
    for name, shown, _ in found:
        computed = QUANTITIES[name](arm)
        if abs(computed - float(shown)) > shown_step(shown) * (1 + 1e-9):
            wrong.append(f"{name} = {shown} where the code computes {computed:.6g}")
    for m in INSTEAD.finditer(plain(text)):
        before = [name for name, _, at in found if at < m.start()][-2:]
        assert len(before) == 2, f"{where}: 'instead of' without the two values it replaces"
        for name, shown in zip(before, m.groups(), strict=True):
            computed = QUANTITIES[name](default)
            if abs(computed - float(shown)) > shown_step(shown) * (1 + 1e-9):
                wrong.append(f"the default {name} shown as {shown} where it is {computed:.6g}")
    assert not wrong, f"{where}: " + "; ".join(wrong)


def test_the_reader_reads_the_lessons_claims_and_catches_a_stale_one():
    """The claims of lessons 3, 9 and 10 are found, and a figure off in its last digit is caught."""
    found = {lesson.id: [c[:2] for _, t in texts(lesson) for c in claims(t)] for lesson in lessons.catalog()}
    assert ("n1²·Ia1", "0.027") in found["kinetic-link1"]
    assert ("Ja", "0.04225") in found["linear-horizontal"]
    assert ("MXa", "0.165") in found["linear-vertical"]
    assert claims("Set o1 = 0 to make it symmetrical.") == []
    assert claims("rotor (n2 = 5, Ia2 = 10⁻⁴ kg·m²)")[1][:2] == ("Ia2", "1e-4")
    assert shown_step("0.027") == pytest.approx(5e-4) and shown_step("1.8e-6") == pytest.approx(5e-8)
    arm = Params(n1=150)
    assert abs(QUANTITIES["n1²·Ia1"](arm) - 0.028) > shown_step("0.028")  # a stale 0.028 would fail
