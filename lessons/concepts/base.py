"""The concept questions' types, their misconceptions, and the few ways a template turns the model's
numbers into one right choice (a sign, a change, the largest of several)."""

from __future__ import annotations

import tomllib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

import dynamics
from dynamics import Params
from dynamics.model.arrays import Array
from dynamics.model.text import N_


@dataclass(frozen=True)
class HallState:
    """The arm as the hall sees it (SI units, radians): what a question is posed about."""

    q: tuple[float, float] = (0.0, 0.0)  # rad
    qd: tuple[float, float] = (0.0, 0.0)  # rad/s
    qdd: tuple[float, float] = (0.0, 0.0)  # rad/s²
    params: Params = field(default_factory=Params)
    gravity: bool = True  # vertical plane
    friction: bool = True

    def parts(self) -> dict[str, Array]:
        """The torque's parts at this state (``dynamics.breakdown``), N·m."""
        return dynamics.breakdown(
            np.array(self.q), np.array(self.qd), np.array(self.qdd), self.params, self.gravity, self.friction
        )


@dataclass(frozen=True)
class Choice:
    """One choice, as plain text (never markup); ``misconception`` is None for the right one.

    ``text`` is English (a :class:`dynamics.model.text.Text` or an ``N_``-marked string): a page shows it
    in its own language (``tr.text(choice.text)``), so the right choice never depends on a language."""

    text: str
    misconception: str | None = None


@dataclass(frozen=True)
class Posed:
    """A question asked at one state: the right choice is ``choices[answer]``.

    ``evidence`` is the arm's answer: the model's numbers that decide it, in plain text, for the teacher
    to show after the vote. The prompt, the choices and the evidence are English texts that remember
    their templates (``Text``): each voter's page translates them (``tr.text``), the round is one.
    """

    question_id: str
    prompt: str
    choices: tuple[Choice, ...]
    answer: int
    evidence: str
    # False where the state leaves the question degenerate (the part asked about is zero, two parts tie,
    # nothing changes): still one right choice, but not one to ask "about what is shown".
    telling: bool = True


@dataclass(frozen=True)
class ConceptQuestion:
    """A template: ``pose`` computes the prompt, the choices and the right one from the model."""

    id: str
    topic: str
    pose: Callable[[HallState], Posed]
    # False for a question whose answer the arm's state does not change (the model's structure: H22,
    # the rank tests, Γ = W K): asked at any time, not "about what is shown".
    about_state: bool = True


def _misconceptions() -> tuple[dict[str, str], dict[str, str]]:
    text = (resources.files("lessons") / "content" / "misconceptions.toml").read_text(encoding="utf-8")
    data = tomllib.loads(text)
    mistakes = data.pop("typical_mistakes", {})
    return (
        {name: entry["holds"].strip() for name, entry in data.items()},
        {name: entry["holds"].strip() for name, entry in mistakes.items()},
    )


# Misconceptions that are not a typed-formula mistake of lessons.mistakes: id -> what the student holds
# (lessons/content/misconceptions.toml); and, for the typical mistakes a concept question's choice stands
# for, what a student who makes it holds (its [typical_mistakes] table), for the teacher's histogram.
MISCONCEPTIONS, MISTAKES_HELD = _misconceptions()


def misconception_text(key: str | None) -> str:
    """What a wrong choice's misconception says, in English ('' for the right choice); the page
    translates it (the texts of misconceptions.toml are in the concepts catalogue)."""
    if not key:
        return ""
    return MISCONCEPTIONS.get(key) or MISTAKES_HELD.get(key) or key


# Below this a torque counts as zero (N·m): far under what the panels show (three significant digits of
# torques of tenths of N·m), so "zero" is right only where the model gives zero, not a rounding.
ZERO_TORQUE = 1e-9
# Two sizes within this relative margin count as equal where a choice says "equal within 1 %" (the
# largest part, the largest term); a change ("doubles", "stays the same") is judged to rounding only
# (EXACT), so a right choice is always true of the numbers the evidence shows.
SAME = 0.01
EXACT = 1e-9


def posed(
    question_id: str, prompt: str, options: Sequence[tuple[str, str]], right: str, evidence: str
) -> Posed:
    """A Posed from ``(key, misconception)`` pairs whose key is also the text: the right key's
    misconception is dropped (it is the right choice)."""
    keys = [k for k, _ in options]
    choices = tuple(Choice(k, None if k == right else m) for k, m in options)
    telling = not any(right.startswith(d) for d in DEGENERATE)
    return Posed(question_id, prompt, choices, keys.index(right), evidence, telling)


# The right choices that say the state decides nothing telling: a zero, a tie, no change.
DEGENERATE = (
    "zero",
    "it is zero",
    "stays the same",
    "its magnitude stays the same",
    "it stays the same",
    "the same",
    "neither",
    "no single part",
    "two of them are equal",
    "equal within",
)


def sign_word(value: float, zero: float = ZERO_TORQUE) -> str:
    """'positive', 'negative' or 'zero' (within ``zero``)."""
    return N_("zero") if abs(value) <= zero else (N_("positive") if value > 0 else N_("negative"))


CHANGES = (
    "stays the same",
    "doubles",
    "is multiplied by 4",
    "shrinks",
    "grows, but less than double",
    "more than doubles",
)
# A change as a whole choice, about a torque's magnitude or about Γ1 ("it ..."): one sentence each, so
# that a translation is one sentence too (word order differs in French and German).
MAGNITUDE = {
    "stays the same": N_("its magnitude stays the same"),
    "doubles": N_("its magnitude doubles"),
    "is multiplied by 4": N_("its magnitude is multiplied by 4"),
    "shrinks": N_("its magnitude shrinks"),
    "grows, but less than double": N_("its magnitude grows, but less than double"),
    "more than doubles": N_("its magnitude more than doubles"),
}
IT = {
    "stays the same": N_("it stays the same"),
    "doubles": N_("it doubles"),
    "is multiplied by 4": N_("it is multiplied by 4"),
    "shrinks": N_("it shrinks"),
    "grows, but less than double": N_("it grows, but less than double"),
    "more than doubles": N_("it more than doubles"),
}


def change_word(before: float, after: float, offered: Sequence[str] = CHANGES) -> str:
    """How a size (a magnitude) changes, as one of the ``offered`` words of ``CHANGES`` (exact to
    rounding, EXACT; zero before and after is 'stays the same'): a ×4 not offered is 'more than doubles'."""
    a, b = abs(before), abs(after)
    scale = max(a, b)
    exact = {"stays the same": abs(b - a), "doubles": abs(b - 2 * a), "is multiplied by 4": abs(b - 4 * a)}
    for word, gap in exact.items():
        if word in offered and gap <= EXACT * scale + 1e-15:
            return word
    if b < a:
        return "shrinks"
    return "grows, but less than double" if b < 2 * a else "more than doubles"


def newton_metres(value: float) -> str:
    """A torque as the evidence shows it: signed, four significant digits (a zero as +0, never −0)."""
    return f"{value + 0.0:+.4g} N·m"
