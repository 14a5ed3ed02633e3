"""A peer-instruction round, as a state machine with no viser in it: what the teacher may do when, and
what the votes say.

Mazur's round: the hall votes alone, the teacher sees the counts (the hall does not), reveals the
histogram, lets neighbours discuss, the hall votes again; the switch matrix then says who a discussion
convinced. A voter is a random per-tab id (``app.votes.hall``), never a name or a connection; a vote
names a round's number, so a click meant for a round that has ended counts for none. Every method is
safe to call from viser's callback threads at once.

>>> from lessons.concepts import Choice, Posed
>>> posed = Posed("q", "Which?", (Choice("right"), Choice("wrong", "m")), answer=0, evidence="")
>>> r = Rounds()
>>> n = r.open(posed)
>>> r.vote("ab12", n, 1), r.vote("cd34", n, 0), r.vote("ab12", n, 0)  # a revote replaces the vote
(None, None, None)
>>> r.counts()
(2, 0)
>>> r.vote("ab12", n, 7)
"that choice is not one of this question's"
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field, replace
from enum import Enum

from lessons.concepts import Posed
from lessons.i18n import N_

LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"


class Phase(Enum):
    """Where a round is. The first vote and the revote are each open, then closed."""

    NONE = "no round"
    VOTING = "voting"  # the first vote is open
    CLOSED = "closed"  # the first vote is closed: the teacher sees its histogram, the hall does not yet
    REVOTING = "revoting"  # after "discuss with your neighbour": the second vote is open
    DONE = "done"  # the revote is closed: the switch matrix


@dataclass(frozen=True)
class Switches:
    """Who switched between the first vote and the revote, among the tabs that voted in both."""

    right_right: int
    wrong_right: int
    right_wrong: int
    wrong_wrong: int

    @property
    def both(self) -> int:
        return self.right_right + self.wrong_right + self.right_wrong + self.wrong_wrong


@dataclass
class Round:
    """One question posed at one state, and its two votes (voter id -> choice index)."""

    number: int
    posed: Posed
    phase: Phase = Phase.VOTING
    first: dict[str, int] = field(default_factory=dict)
    second: dict[str, int] = field(default_factory=dict)
    revealed: bool = False  # the hall sees the histogram of the last vote closed
    answer_shown: bool = False  # the hall sees the right choice and the arm's numbers

    def votes(self, second: bool | None = None) -> dict[str, int]:
        """The votes of the first vote or of the revote (None: the one of the phase now)."""
        if second is None:
            second = self.phase in (Phase.REVOTING, Phase.DONE)
        return self.second if second else self.first

    def histogram(self, second: bool | None = None) -> list[int]:
        """Votes per choice, in the choices' order."""
        counts = [0] * len(self.posed.choices)
        for choice in self.votes(second).values():
            counts[choice] += 1
        return counts

    def share_right(self, second: bool) -> float:
        """Share of that vote's voters who chose the right answer, in [0, 1] (nan: nobody voted)."""
        votes = self.votes(second)
        if not votes:
            return float("nan")
        return sum(c == self.posed.answer for c in votes.values()) / len(votes)

    def switches(self) -> Switches:
        """The switch matrix over the tabs that voted both times."""
        right = self.posed.answer
        cells = {(a, b): 0 for a in (True, False) for b in (True, False)}
        for voter, before in self.first.items():
            after = self.second.get(voter)
            if after is not None:
                cells[before == right, after == right] += 1
        return Switches(cells[True, True], cells[False, True], cells[True, False], cells[False, False])

    def csv_rows(self) -> list[tuple[str, ...]]:
        """The round's votes, anonymous: (round, question, vote, voter, choice, right, misconception)."""
        rows = []
        for stage, votes in (("first", self.first), ("revote", self.second)):
            for voter, choice in sorted(votes.items()):
                picked = self.posed.choices[choice]
                rows.append(
                    (
                        str(self.number),
                        self.posed.question_id,
                        stage,
                        voter,
                        LETTERS[choice],
                        "1" if choice == self.posed.answer else "0",
                        picked.misconception or "",
                    )
                )
        return rows


CSV_HEADER = ("round", "question", "vote", "voter", "choice", "right", "misconception")


class Refused(ValueError):
    """A teacher's action that the round's phase does not allow (the panel shows no such button)."""


class Rounds:
    """The hall's rounds, one at a time; the last one kept until the next opens or a reset."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._round: Round | None = None
        self._numbers = 0

    @property
    def current(self) -> Round | None:
        with self._lock:
            return self._round

    @property
    def phase(self) -> Phase:
        with self._lock:
            return self._round.phase if self._round is not None else Phase.NONE

    def open(self, posed: Posed) -> int:
        """A new round on ``posed`` (whatever the last one's phase): its number."""
        if not 2 <= len(posed.choices) <= len(LETTERS) or not 0 <= posed.answer < len(posed.choices):
            raise ValueError(f"question {posed.question_id!r} needs 2 to 26 choices and a right one")
        with self._lock:
            self._numbers += 1
            self._round = Round(self._numbers, posed)
            return self._numbers

    def close(self) -> Phase:
        """Close the vote that is open (the first or the revote)."""
        return self._move({Phase.VOTING: Phase.CLOSED, Phase.REVOTING: Phase.DONE}, N_("no vote is open"))

    def revote(self) -> Phase:
        """After "discuss with your neighbour": the second vote opens (the hall's histogram hides again)."""
        phase = self._move({Phase.CLOSED: Phase.REVOTING}, N_("close the first vote before the revote"))
        with self._lock:
            assert self._round is not None
            self._round.revealed = False
        return phase

    def reveal(self) -> None:
        """The hall sees the histogram of the vote just closed."""
        self._flag("revealed", N_("close the vote before showing its histogram"))

    def show_answer(self) -> None:
        """The hall sees the right choice and the arm's numbers that decide it."""
        self._flag("answer_shown", N_("close the vote before showing the answer"))

    def reset(self) -> None:
        """No round: the hall's voting box goes away, its votes are forgotten."""
        with self._lock:
            self._round = None

    def vote(self, voter: str, number: int, choice: int) -> str | None:
        """Count ``voter``'s choice in round ``number``; why not, in a student's words (None: counted),
        in English: the voter's page translates it (``tr.text``)."""
        with self._lock:
            r = self._round
            if r is None or r.number != number:
                return N_("this vote has ended: vote in the one open now")
            if r.phase not in (Phase.VOTING, Phase.REVOTING):
                return N_("the vote is closed")
            if not 0 <= choice < len(r.posed.choices):
                return N_("that choice is not one of this question's")
            r.votes()[voter] = choice
            return None

    def counts(self) -> tuple[int, int]:
        """(tabs that voted in the first vote, in the revote)."""
        with self._lock:
            r = self._round
            return (len(r.first), len(r.second)) if r is not None else (0, 0)

    def snapshot(self) -> Round | None:
        """A copy of the round that no vote changes while a panel reads it."""
        with self._lock:
            r = self._round
            if r is None:
                return None
            return replace(r, first=dict(r.first), second=dict(r.second))

    def _move(self, moves: dict[Phase, Phase], why: str) -> Phase:
        with self._lock:
            r = self._round
            if r is None or r.phase not in moves:
                raise Refused(why)
            r.phase = moves[r.phase]
            return r.phase

    def _flag(self, name: str, why: str) -> None:
        with self._lock:
            r = self._round
            if r is None or r.phase not in (Phase.CLOSED, Phase.DONE):
                raise Refused(why)
            setattr(r, name, True)
