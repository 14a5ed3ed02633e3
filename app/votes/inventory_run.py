"""The concept inventory taken in the hall: the teacher opens the pre-test or the post-test, each tab
answers the items alone, one after the other; the answers are ``lessons.inventory``'s own rows (the
CSV ``student,phase,item,choice``, the student a random per-tab id), which it scores.

No viser here: the hall's module (``app.votes.hall``) shows the items and takes the clicks.

>>> from lessons import inventory
>>> run = InventoryRun(inventory.items()[:2])
>>> run.open("pre")
>>> first = run.items[0].id
>>> run.answer("s1", first, 1), run.answer("s1", run.items[1].id, 9), run.next_item("s1")
(None, "that choice is not one of this item's", 1)
>>> [(r.student, r.phase, r.item == first, r.choice) for r in run.rows()]
[('s1', 'pre', True, 1)]
"""

from __future__ import annotations

import threading
from collections.abc import Sequence

from lessons import inventory
from lessons.i18n import N_

PHASES = ("pre", "post")
# Each phase's name as the pages show it (the phases themselves are the CSV's data: never translated).
PHASE_NAMES = {"pre": N_("pre-test"), "post": N_("post-test")}


class InventoryRun:
    """Answers per (student, phase, item), kept in memory; one phase open at a time, or none."""

    def __init__(self, items: Sequence[inventory.Item]) -> None:
        self.items = tuple(items)
        self._index = {item.id: i for i, item in enumerate(self.items)}
        self._lock = threading.Lock()
        self._phase: str | None = None
        self._answers: dict[tuple[str, str, str], int] = {}

    @property
    def phase(self) -> str | None:
        """The phase open now ("pre" or "post"), or None."""
        with self._lock:
            return self._phase

    def open(self, phase: str) -> None:
        if phase not in PHASES:
            raise ValueError(f"an inventory phase is one of {PHASES}, not {phase!r}")
        with self._lock:
            self._phase = phase

    def close(self) -> None:
        with self._lock:
            self._phase = None

    def reset(self) -> None:
        """Forget every answer (a new class)."""
        with self._lock:
            self._phase = None
            self._answers.clear()

    def answer(self, student: str, item_id: str, choice: int) -> str | None:
        """Record ``student``'s answer to an item of the open phase; why not, in English for the student's
        page to translate (None: recorded)."""
        with self._lock:
            if self._phase is None:
                return N_("the inventory is closed")
            i = self._index.get(item_id)
            if i is None:
                return N_("no such item")
            if not 0 <= choice < len(self.items[i].choices):
                return N_("that choice is not one of this item's")
            self._answers[student, self._phase, item_id] = choice
            return None

    def next_item(self, student: str) -> int | None:
        """The index of the first item ``student`` has not answered in the open phase (None: done)."""
        with self._lock:
            phase = self._phase
            if phase is None:
                return None
            for i, item in enumerate(self.items):
                if (student, phase, item.id) not in self._answers:
                    return i
            return None

    def students(self) -> dict[str, int]:
        """Phase -> how many tabs answered at least one item."""
        with self._lock:
            keys = list(self._answers)
        return {phase: len({s for s, p, _ in keys if p == phase}) for phase in PHASES}

    def rows(self) -> list[inventory.Row]:
        """The answers as the inventory's rows: pre first, then post; by student, then item."""
        with self._lock:
            answers = list(self._answers.items())
        order = self._index
        answers.sort(key=lambda kv: (kv[0][1] != "pre", kv[0][0], order[kv[0][2]]))
        return [inventory.Row(s, "pre" if p == "pre" else "post", item, c) for (s, p, item), c in answers]
