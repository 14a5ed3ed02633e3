"""The concept inventory for self-study: a student takes it alone, as a pre-test and a post-test, sees
their score per topic before and after, and downloads their answers as the CSV ``lessons.inventory``
scores (``student,phase,item,choice``, one anonymous id per tab).

Items, topics and scoring come from ``lessons.inventory``; this panel only lays them out. The answers
are kept in this browser's localStorage (like the lessons' progress) so that a post-test weeks later
finds the pre-test; what is read back is checked, as is every click: an answer counts only for the
item on the page, of the test under way, with a letter that item has. The items and the page's texts
are shown in the page's language (``tr``); the ids, the letters and the CSV are the same in every one.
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
from lessons.i18n import ENGLISH, N_, Translator
from lessons.inventory import PHASES, Row

from ...safe_text import Notice, text_html

log = logging.getLogger(__name__)
STORAGE_KEY = "idm2r-inventory"
MAX_STORED = 20_000  # characters: a record of both tests is ~1 KB
TITLE = f"Concept inventory ({inventory.VERSION})"  # as the English page shows it
TESTS = {N_("pre-test"): "pre", N_("post-test"): "post"}  # the start buttons' labels -> the CSV's phase
SKIP = N_("Skip")  # the button that passes an item (``answer`` takes it in English)
_STUDENT = re.compile(r"^s-[0-9a-f]{8}$")


def new_student() -> str:
    """An anonymous id: random, the same for both tests of one tab (and browser, once saved)."""
    return f"s-{secrets.token_hex(4)}"


def title(tr: Translator = ENGLISH) -> str:
    """The inventory's folder title, with its version, in ``tr``'s language."""
    return tr._("Concept inventory ({version})", version=tr._(inventory.VERSION))


def item_html(item: inventory.Item, number: int, total: int, tr: Translator = ENGLISH) -> str:
    """One item as the page shows it: the prompt and the lettered choices, all escaped text, in ``tr``'s
    language (the letters and the order of the choices are the same in every language)."""
    item = inventory.in_language(item, tr)
    where = tr._("Item {number} of {total} · {topic}", number=number, total=total, topic=item.topic)
    rows = "".join(
        f'<div style="margin:2px 0 2px 8px"><b>{inventory.letter(k)}.</b> {text_html(c.text)}</div>'
        for k, c in enumerate(item.choices)
    )
    return (
        f'<div data-inventory-item="{text_html(item.id)}" style="font-size:0.95em">'
        f'<div style="color:#666">{text_html(where)}</div>'
        f'<div style="margin:4px 0">{text_html(item.prompt)}</div>{rows}</div>'
    )


def results_html(answers: dict[str, dict[str, int]], tr: Translator = ENGLISH) -> str:
    """The student's share right per topic, pre and post (a dash for a test not taken), in ``tr``'s
    language."""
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
        f"<tr><td>{text_html(tr._(t))}</td><td>{cell('pre', t)}</td><td>{cell('post', t)}</td></tr>"
        for t in topics
    )
    everything, topic = text_html(tr._("all items")), text_html(tr._("topic"))
    total = f"<tr><td><b>{everything}</b></td><td>{cell('pre', None)}</td><td>{cell('post', None)}</td></tr>"
    head = "".join(f"<th>{text_html(tr._(label))}</th>" for label in TESTS)
    note = tr._(
        "{version}: the items have not been validated on a class yet.", version=tr._(inventory.VERSION)
    )
    return (
        '<table data-inventory-results style="font-size:0.9em;border-collapse:collapse">'
        f"<tr><th align=left>{topic}</th>{head}</tr>"
        f"{body}{total}</table>"
        f'<div style="font-size:0.8em;color:#666">{text_html(note)}</div>'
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
        self._tests = {tr._(label): phase for label, phase in TESTS.items()}  # shown label -> phase
        self._skip = tr._(SKIP)
        with gui.add_folder(title(tr), expand_by_default=False):
            gui.add_markdown(
                tr._(
                    "{n} multiple-choice items on the whole course. Take the **pre-test** before the "
                    "course and the **post-test** after it, alone; at the end you see your score per "
                    "topic. Your answers stay in this browser; download them to give them to your teacher.",
                    n=len(self.items),
                )
            )
            self.gui_start = gui.add_button_group(tr._("Take the"), tuple(self._tests))
            self.notice = Notice(gui, style="font-size:0.85em;color:#c92a2a")
            self.folder = gui.add_folder(tr.p_("inventory", "Item"), expand_by_default=True)
            self.gui_results = gui.add_html("")
            self.gui_download = gui.add_button(tr._("Download my answers (CSV)"), icon=viser.Icon.DOWNLOAD)
        self.gui_start.on_click(lambda _: self.start(self.gui_start.value))
        self.gui_download.on_click(self._download)
        if storage is not None:  # the browser answers later: do not hold up the page for it
            threading.Thread(target=self._restore, name="inventory-restore", daemon=True).start()

    def start(self, label: str) -> None:
        """Begin the pre-test or the post-test from its first item (a retake replaces its answers);
        ``label`` is a start button's, as the page shows it."""
        with self._lock:
            if label not in self._tests:  # the page offers only these two
                self.notice.text = self.tr._("There is no such test: pick the pre-test or the post-test.")
                return
            self.phase, self.index = self._tests[label], 0
            self.answers[self.phase] = {}
            self.notice.text = ""
            self._show_item()

    def answer(self, phase: str, index: int, value: str) -> None:
        """The student's click on item ``index`` of ``phase``: recorded, then the next item."""
        with self._lock:
            if phase != self.phase or index != self.index:
                self.notice.text = self.tr._(
                    "That answer was for an item no longer on the page: it was not counted."
                )
                return
            item = self.items[index]
            letters = [inventory.letter(k) for k in range(len(item.choices))]
            if value != SKIP and value not in letters:
                self.notice.text = self.tr._(
                    "Item {number} has the choices {letters}: pick one of them.",
                    number=index + 1,
                    letters=", ".join(letters),
                )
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
            self._handles.append(self.gui.add_html(item_html(item, index + 1, len(self.items), self.tr)))
            letters = tuple(inventory.letter(k) for k in range(len(item.choices)))
            buttons = self.gui.add_button_group(self.tr._("Your answer"), (*letters, self._skip))
            buttons.on_click(lambda _: self.answer(phase, index, self._value(buttons.value)))
            self._handles.append(buttons)

    def _value(self, shown: str) -> str:
        """A clicked answer button's value: a letter, or SKIP for the page's "Skip" in its language."""
        if shown == self._skip:
            return SKIP
        return "" if shown == SKIP else shown  # "Skip" is not on a page in another language: refused

    def _finish(self) -> None:
        self._clear()
        done = self.phase
        self.phase = None
        with self.folder:
            said = {"pre": N_("The pre-test is done. Your scores are below."),
                    "post": N_("The post-test is done. Your scores are below.")}  # fmt: skip
            self._handles.append(self.gui.add_markdown(self.tr._(said[done or "pre"])))
        self.gui_results.content = results_html(self.answers, self.tr)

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
            self.notice.text = self.tr._("Nothing to download yet: take the pre-test first.")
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
            self.gui_results.content = results_html(self.answers, self.tr)
            if dropped:
                self.notice.text = self.tr._(
                    "Part of the answers saved in this browser could not be read and was left out."
                )
