"""What the checker says about one answer: plain data, shared by the checker and its judge."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Kind = Literal["correct", "mistake", "wrong", "syntax", "name", "refused"]


@dataclass(frozen=True)
class Result:
    """What the checker says about one answer.

    ``ok`` is True only for a correct answer; ``kind`` is "correct", "mistake" (a typical mistake was
    recognised: ``mistake`` names it and ``message`` is its hint), "wrong", or, when the text was not
    read as a formula, "syntax", "name" (a name not accepted here) or "refused" (beyond the limits).
    ``message`` is in the language the check was asked in (``lessons.check(..., language=)``); ``kind``
    and ``mistake`` are the same in every language.
    ``latex`` and ``read_as`` show how the text was read (empty when it was not). ``seconds`` is the
    wall time of the whole check (an exercise's one-time loading included); ``cpu``, what the budget
    was charged: this thread's CPU seconds spent on the text itself (``lessons.judge``).
    """

    exercise: str
    ok: bool
    kind: Kind
    message: str
    mistake: str = ""
    latex: str = ""
    read_as: str = ""
    how: str = ""  # for a correct answer: "symbolic" or "numeric"
    seconds: float = 0.0
    cpu: float = 0.0

    @property
    def counts(self) -> bool:
        """Whether this was an attempt at the exercise (a formula was read), not a typo of the syntax."""
        return self.kind not in ("syntax", "name", "refused")
