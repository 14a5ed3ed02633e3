"""The concept inventory for self-study: a student takes it alone, as a pre-test and a post-test, sees
their score per topic before and after, and downloads their answers as the CSV ``lessons.inventory``
scores (``student,phase,item,choice``, one anonymous id per tab).

Items, topics and scoring come from ``lessons.inventory``; this panel only lays them out. The answers
are kept in this browser's localStorage (like the lessons' progress) so that a post-test weeks later
finds the pre-test; what is read back is checked, as is every click: an answer counts only for the
item on the page, of the test under way, with a letter that item has.
"""

from __future__ import annotations

import json
import logging
import re
import secrets
import threading
from typing import Any

import viser

from lessons import inventory
from lessons.i18n import ENGLISH, Translator
from lessons.inventory import PHASES, Row

from ...safe_text import Notice, text_html

log = logging.getLogger(__name__)
STORAGE_KEY = "idm2r-inventory"
MAX_STORED = 20_000  # characters: a record of both tests is ~1 KB
TITLE = f"Concept inventory ({inventory.VERSION})"
TESTS = {"pre-test": "pre", "post-test": "post"}  # the start buttons' labels -> the CSV's phase
SKIP = "Skip"
_STUDENT = re.compile(r"^s-[0-9a-f]{8}$")


def new_student() -> str:
    """An anonymous id: random, the same for both tests of one tab (and browser, once saved)."""
    return f"s-{secrets.token_hex(4)}"


def item_html(item: inventory.Item, number: int, total: int) -> str:
    """One item as the page shows it: the prompt and the lettered choices, all escaped text."""
    rows = "".join(
        f'<div style="margin:2px 0 2px 8px"><b>{inventory.letter(k)}.</b> {text_html(c.text)}</div>'
        for k, c in enumerate(item.choices)
    )
    return (
        f'<div data-inventory-item="{text_html(item.id)}" style="font-size:0.95em">'
        f'<div style="color:#666">Item {number} of {total} · {text_html(item.topic)}</div>'
        f'<div style="margin:4px 0">{text_html(item.prompt)}</div>{rows}</div>'
    )


def results_html(answers: dict[str, dict[str, int]]) -> str:
    """The student's share right per topic, pre and post (a dash for a test not taken)."""
    taken = {phase: inventory.by_topic(answers[phase]) for phase in PHASES if answers[phase]}
    if not taken:
        return ""

    def cell(phase: str, topic: str | None) -> str:
        if phase not in taken:
            return "—"
        pairs = taken[phase].values() if topic is None else [taken[phase][topic]]
        right, total = sum(r for r, _ in pairs), sum(t for _, t in pairs)
        return f"{right}/{total} ({100 * right / total:.0f} %)"

    topics = list(inventory.by_topic({}))
    body = "".join(
        f"<tr><td>{text_html(t)}</td><td>{cell('pre', t)}</td><td>{cell('post', t)}</td></tr>" for t in topics
    )
    total = f"<tr><td><b>all items</b></td><td>{cell('pre', None)}</td><td>{cell('post', None)}</td></tr>"
    return (
        '<table data-inventory-results style="font-size:0.9em;border-collapse:collapse">'
        "<tr><th align=left>topic</th><th>pre-test</th><th>post-test</th></tr>"
        f"{body}{total}</table>"
        f'<div style="font-size:0.8em;color:#666">{text_html(inventory.VERSION)}: the items have not been '
        "validated on a class yet.</div>"
    )


def answers_from(data: Any, dropped: list[str]) -> tuple[str | None, dict[str, dict[str, int]]]:
    """The student id and answers of a saved record (untrusted: anything), what cannot be read dropped
    and said in ``dropped``."""
    answers: dict[str, dict[str, int]] = {phase: {} for phase in PHASES}
    if not isinstance(data, dict):
        dropped.append("the saved record is not a table")
        return None, answers
    student = data.get("student")
    if not (isinstance(student, str) and _STUDENT.match(student)):
        dropped.append("the saved id is not one of ours")
        student = None
    saved = data.get("answers")
    saved = saved if isinstance(saved, dict) else {}
    items = inventory.by_id()
    for phase in PHASES:
        given = saved.get(phase)
        for item_id, letter in given.items() if isinstance(given, dict) else ():
            item = items.get(item_id) if isinstance(item_id, str) else None
            letters = [inventory.letter(k) for k in range(len(item.choices))] if item else []
            if letter in letters:
                answers[phase][item_id] = letters.index(letter)
            else:
                dropped.append(f"an answer of the {phase}-test")
    return student, answers


class InventoryPanel:
    """The self-study inventory of one tab: start a test, answer item by item, see and download."""

    def __init__(
        self, gui: viser.GuiApi, storage: viser.LocalStorageHandle | None = None, *, tr: Translator = ENGLISH
    ) -> None:
        self.tr = tr
        self.gui, self._storage = gui, storage
        self.items = inventory.items()
        self.student = new_student()
        self.answers: dict[str, dict[str, int]] = {phase: {} for phase in PHASES}
        self.phase: str | None = None  # the test under way
        self.index = 0  # the item on the page
        self._lock = threading.Lock()  # clicks arrive on viser's thread pool, possibly together
        self._handles: list = []
        with gui.add_folder(TITLE, expand_by_default=False):
            gui.add_markdown(
                f"{len(self.items)} multiple-choice items on the whole course. Take the **pre-test** "
                "before the course and the **post-test** after it, alone; at the end you see your score "
                "per topic. Your answers stay in this browser; download them to give them to your teacher."
            )
            self.gui_start = gui.add_button_group("Take the", tuple(TESTS))
            self.notice = Notice(gui, style="font-size:0.85em;color:#c92a2a")
            self.folder = gui.add_folder("Item", expand_by_default=True)
            self.gui_results = gui.add_html("")
            self.gui_download = gui.add_button("Download my answers (CSV)", icon=viser.Icon.DOWNLOAD)
        self.gui_start.on_click(lambda _: self.start(self.gui_start.value))
        self.gui_download.on_click(self._download)
        if storage is not None:  # the browser answers later: do not hold up the page for it
            threading.Thread(target=self._restore, name="inventory-restore", daemon=True).start()

    def start(self, label: str) -> None:
        """Begin the pre-test or the post-test from its first item (a retake replaces its answers)."""
        with self._lock:
            if label not in TESTS:  # the page offers only these two
                self.notice.text = "There is no such test: pick the pre-test or the post-test."
                return
            self.phase, self.index = TESTS[label], 0
            self.answers[self.phase] = {}
            self.notice.text = ""
            self._show_item()

    def answer(self, phase: str, index: int, value: str) -> None:
        """The student's click on item ``index`` of ``phase``: recorded, then the next item."""
        with self._lock:
            if phase != self.phase or index != self.index:
                self.notice.text = "That answer was for an item no longer on the page: it was not counted."
                return
            item = self.items[index]
            letters = [inventory.letter(k) for k in range(len(item.choices))]
            if value != SKIP and value not in letters:
                self.notice.text = f"Item {index + 1} has the choices {', '.join(letters)}: pick one of them."
                return
            if value != SKIP:
                self.answers[phase][item.id] = letters.index(value)
            self.notice.text = ""
            self.index += 1
            if self.index < len(self.items):
                self._show_item()
            else:
                self._finish()
        self._save()

    def _clear(self) -> None:
        for handle in self._handles:
            handle.remove()
        self._handles.clear()

    def _show_item(self) -> None:
        self._clear()
        item, index, phase = self.items[self.index], self.index, self.phase
        assert phase is not None
        with self.folder:
            self._handles.append(self.gui.add_html(item_html(item, index + 1, len(self.items))))
            letters = tuple(inventory.letter(k) for k in range(len(item.choices)))
            buttons = self.gui.add_button_group("Your answer", (*letters, SKIP))
            buttons.on_click(lambda _: self.answer(phase, index, buttons.value))
            self._handles.append(buttons)

    def _finish(self) -> None:
        self._clear()
        done = self.phase
        self.phase = None
        with self.folder:
            self._handles.append(self.gui.add_markdown(f"The {done}-test is done. Your scores are below."))
        self.gui_results.content = results_html(self.answers)

    def rows(self) -> list[Row]:
        """The student's answers as the CSV's rows (an item skipped has no row)."""
        return [
            Row(self.student, "pre" if phase == "pre" else "post", item_id, choice)
            for phase in PHASES
            for item_id, choice in self.answers[phase].items()
        ]

    def _download(self, event: viser.GuiEvent) -> None:
        rows = self.rows()
        if not rows:
            self.notice.text = "Nothing to download yet: take the pre-test first."
            return
        if event.client is not None:
            name = f"concept-inventory-{self.student}.csv"
            event.client.send_file_download(name, inventory.write_csv(rows).encode())

    def _save(self) -> None:
        if self._storage is None:
            return
        letters = {
            phase: {i: inventory.letter(c) for i, c in self.answers[phase].items()} for phase in PHASES
        }
        self._storage.set_item(STORAGE_KEY, json.dumps({"student": self.student, "answers": letters}))

    def _restore(self) -> None:
        """Load this browser's saved answers, checked; a test begun meanwhile is kept, not overwritten."""
        try:
            text = self._storage.get_item(STORAGE_KEY, timeout=None) if self._storage else None
        except (RuntimeError, TimeoutError) as exc:
            log.info("no saved inventory: %s", exc)
            return
        if not text:
            return
        dropped: list[str] = []
        data = None
        if isinstance(text, str) and len(text) <= MAX_STORED:
            try:
                data = json.loads(text)
            except (ValueError, RecursionError):
                dropped.append("the saved record is not readable JSON")
        else:
            dropped.append("the saved record is not text of a sensible size")
        student, saved = answers_from(data, dropped) if data is not None else (None, None)
        with self._lock:
            if student is not None:
                self.student = student
            for phase in PHASES:
                if saved and phase != self.phase and not self.answers[phase]:
                    self.answers[phase] = saved[phase]
            self.gui_results.content = results_html(self.answers)
            if dropped:
                self.notice.text = (
                    "Part of the answers saved in this browser could not be read and was left out."
                )
