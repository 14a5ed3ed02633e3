"""Concept questions for peer instruction, each bound to the state of the arm the hall sees.

A question is a template: ``pose(state)`` computes, from the model at that state, the prompt, the choices
and which one is right, so a question asked about the live arm is always true of it. Every wrong choice
names the misconception it stands for (a typical mistake of ``lessons.mistakes`` or one of
``MISCONCEPTIONS``), so that a histogram of votes says which misconception the hall holds.

The rounds, the votes and their relay are the app's (they live beside the lecture); this package holds
the teaching content only and imports nothing of the app.

>>> from lessons import concepts
>>> posed = concepts.question("dominant-part-gamma2").pose(concepts.HallState(q=(0.3, 0.2)))
>>> posed.choices[posed.answer].misconception is None
True
>>> [c.text for c in posed.choices][posed.answer]
'gravity'
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

import dynamics
from dynamics import Params


@dataclass(frozen=True)
class HallState:
    """The arm as the hall sees it (SI units, radians): what a question is posed about."""

    q: tuple[float, float] = (0.0, 0.0)  # rad
    qd: tuple[float, float] = (0.0, 0.0)  # rad/s
    qdd: tuple[float, float] = (0.0, 0.0)  # rad/s²
    params: Params = field(default_factory=Params)
    gravity: bool = True  # vertical plane
    friction: bool = True


@dataclass(frozen=True)
class Choice:
    """One choice, as plain text (never markup); ``misconception`` is None for the right one."""

    text: str
    misconception: str | None = None


@dataclass(frozen=True)
class Posed:
    """A question asked at one state: the right choice is ``choices[answer]``.

    ``evidence`` is the arm's answer: the model's numbers that decide it, in plain text, for the teacher
    to show after the vote.
    """

    question_id: str
    prompt: str
    choices: tuple[Choice, ...]
    answer: int
    evidence: str


@dataclass(frozen=True)
class ConceptQuestion:
    """A template: ``pose`` computes the prompt, the choices and the right one from the model."""

    id: str
    topic: str
    pose: Callable[[HallState], Posed]


def _misconceptions() -> dict[str, str]:
    text = (resources.files("lessons") / "content" / "misconceptions.toml").read_text(encoding="utf-8")
    return {name: entry["holds"].strip() for name, entry in tomllib.loads(text).items()}


# Misconceptions that are not a typed-formula mistake of lessons.mistakes: id -> what the student holds
# (lessons/content/misconceptions.toml).
MISCONCEPTIONS: dict[str, str] = _misconceptions()

_PARTS_SHOWN = {
    "inertial": ("inertial (H q̈)", "inertia_dominates_always"),
    "coriolis": ("Coriolis/centrifugal (C q̇)", "coriolis_dominates_always"),
    "gravity": ("gravity", "gravity_ignored"),
    "friction": ("friction", "friction_negligible"),
}


def _dominant_part(joint: int) -> Callable[[HallState], Posed]:
    def pose(state: HallState) -> Posed:
        parts = dynamics.breakdown(
            np.array(state.q),
            np.array(state.qd),
            np.array(state.qdd),
            state.params,
            state.gravity,
            state.friction,
        )
        sizes = {name: abs(float(v[joint])) for name, v in parts.items()}
        right = max(sizes, key=lambda name: sizes[name])
        names = list(_PARTS_SHOWN)
        choices = tuple(
            Choice(
                "gravity" if name == "gravity" else _PARTS_SHOWN[name][0],
                None if name == right else _PARTS_SHOWN[name][1],
            )
            for name in names
        )
        evidence = ", ".join(f"{_PARTS_SHOWN[n][0]}: {v[joint]:+.3g} N·m" for n, v in parts.items())
        return Posed(
            question_id=f"dominant-part-gamma{joint + 1}",
            prompt=f"At the arm's state now, which part of Γ{joint + 1} is the largest in magnitude?",
            choices=choices,
            answer=names.index(right),
            evidence=f"Γ{joint + 1}: {evidence}",
        )

    return pose


_BANK: tuple[ConceptQuestion, ...] = (
    ConceptQuestion("dominant-part-gamma2", "the torque parts", _dominant_part(1)),
)


def bank() -> tuple[ConceptQuestion, ...]:
    """Every concept question, in the order the teacher's panel lists them."""
    return _BANK


def question(question_id: str) -> ConceptQuestion:
    """The question of that id (KeyError names the unknown id)."""
    for q in _BANK:
        if q.id == question_id:
            return q
    raise KeyError(f"no concept question {question_id!r}")
