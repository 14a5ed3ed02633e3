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
'the gravity part'
>>> len(concepts.bank()) >= 30
True

Modules: ``base`` (the types, ``MISCONCEPTIONS`` from ``content/misconceptions.toml``, and how a number
becomes a choice: a sign, a change, the largest), ``torques`` (the parts of Γ: the largest, their
directions, how they change with the speeds or link 2's mass), ``structure`` (H and the energies, the
linear form, the base parameters, identification's limits, the PD). Where a state makes a question
ill-posed (two parts equal, a part zero, a speed zero), a choice says so and is then the right one
("no single part...", "zero", "stays the same"), or the prompt poses it about a decided state (each
template's docstring says which).

The texts are English and remember their templates (``dynamics.model.text.Text`` or ``N_``): a page
shows them in its language (``tr.text``, catalogue ``concepts``); which choice is right is computed
once, from the model, whatever the language of the pages that show it.
"""

from __future__ import annotations

from . import structure, torques
from .base import MISCONCEPTIONS, MISTAKES_HELD, Choice, ConceptQuestion, HallState, Posed, misconception_text

__all__ = [
    "MISCONCEPTIONS",
    "MISTAKES_HELD",
    "Choice",
    "ConceptQuestion",
    "HallState",
    "Posed",
    "bank",
    "misconception_text",
    "question",
    "shown",
    "warm",
]

_BANK: tuple[ConceptQuestion, ...] = (*torques.questions(), *structure.questions())


def bank() -> tuple[ConceptQuestion, ...]:
    """Every concept question, in the order the teacher's panel lists them."""
    return _BANK


def question(question_id: str) -> ConceptQuestion:
    """The question of that id (KeyError names the unknown id)."""
    for q in _BANK:
        if q.id == question_id:
            return q
    raise KeyError(f"no concept question {question_id!r}")


def shown(state: HallState) -> tuple[Posed, ...]:
    """ "Ask about what is shown": the questions about the arm's state that it makes telling (none of
    zero, a tie, or no change), posed at it, in the bank's order."""
    posed = (q.pose(state) for q in _BANK if q.about_state)
    return tuple(p for p in posed if p.telling)


def warm() -> None:
    """Pose every question once, at the default state and in both planes: the first pose of the rank
    tests' questions imports scipy and runs them (most of a second); a server calls this at its start
    so that the teacher's first question does not wait for it (python -m tests.benchmarks.concepts)."""
    for q in _BANK:
        q.pose(HallState())
        q.pose(HallState(gravity=False))
