"""The Homework tab: a student's own variant of a homework set, checked as the lessons check, handed in
as a file.

The student types the code the teacher gave the class and their id (or opens the teacher's link,
``/homework/<code>/<id>``, which carries both in its path: a page's query string never reaches the
server). The code carries the set's name and key (``lessons.homework.keys``), so the variant is drawn
here, by this app, with no server of the teacher's and no account. The answers are checked with the
homework's marking (numbers within the set's tolerance, formulas by the lessons' checker, follow-through
from the student's own earlier answers) and kept in this browser's local storage only; "Download my
submission" sends the file ``{"set", "student", "answers"}`` that the teacher grades with
``python -m lessons.homework grade``. The server keeps nothing: the grade is the teacher's.

Every value a client sends is checked (the code, the id, each answer's length); what a student typed is
shown back only as text (``app.safe_text``). The page's texts, the set's prompts and hints and the
marking's messages are in the page's language (``tr``); the variant, what is graded and the file handed
in are the same in every language.
"""

from __future__ import annotations

import html
import json
import logging
import threading
from collections.abc import Callable
from urllib.parse import unquote

import viser

from dynamics import GLOSSARY
from lessons.editions import exercise_in
from lessons.homework import HomeworkError, HomeworkSet, Variant, load, mark, read_code
from lessons.homework.keys import check_student
from lessons.homework.marking import MAX_ANSWER
from lessons.homework.sets import builtin_names
from lessons.i18n import ENGLISH, N_, Translator
from lessons.names import unicode_of

from ...safe_text import Notice, text_html
from ...serving.http_headers import HOMEWORK_PATH
from .lessons import CHECK, HINT, names_help

log = logging.getLogger(__name__)
STORAGE_KEY = "idm2r-homework"
MAX_STORED = 50_000  # characters: a record is a few KB
_COLORS = {"right": "#2b8a3e", "follow-through": "#e67700", "mistake": "#c92a2a", "wrong": "#c92a2a"}
STORES = N_(
    "This tab keeps your code, your id and your answers in this browser only (its local storage); the "
    "server keeps nothing. Your grade is your teacher's: they grade the file you hand in, from your "
    "answers, against your own variant."
)


def link_parts(path: str | None) -> tuple[str, str] | None:
    """(code, student) of a page opened at the teacher's link, or None.

    >>> link_parts("/homework/torques.ABC/s1234")
    ('torques.ABC', 's1234')
    >>> link_parts("/") is None
    True
    """
    if not path or not path.startswith(HOMEWORK_PATH):
        return None
    parts = unquote(path.partition("?")[0][len(HOMEWORK_PATH) :]).strip("/").split("/")
    return (parts[0], parts[1]) if len(parts) == 2 else None


def _value(name: str, x: float) -> str:
    unit = GLOSSARY[name].unit if name in GLOSSARY else ""
    unit = "" if unit in ("1", "-") else unit  # a gear ratio has none
    return f"{html.escape(unicode_of(name))} = {x:g} {html.escape(unit)}".rstrip()


def sentence(text: str) -> str:
    """A message as a sentence on the page: its first letter a capital (the parser's start in lower case)."""
    return text[:1].upper() + text[1:]


class HomeworkPanel:
    """The code and id form, the variant's exercises, checking, progress and the submission file."""

    def __init__(
        self,
        gui: viser.GuiApi,
        storage: viser.LocalStorageHandle | None = None,
        download: Callable[[str, bytes], None] | None = None,
        link: str | None = None,
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.tr = tr
        self.gui, self._storage, self._download = gui, storage, download
        self.set: HomeworkSet | None = None
        self.variant: Variant | None = None
        self.code = ""
        self.answers: dict[str, str] = {}
        self._handles: list = []
        self._boxes: dict[str, viser.GuiInputHandle[str]] = {}
        self._lock = threading.Lock()
        gui.add_markdown(
            tr._("Homework: type the code your teacher gave the class and your student id.")
            + " "
            + tr._(STORES)
        )
        self.gui_code = gui.add_text(
            tr._("Code"), initial_value="", hint=tr._("e.g. torques.ABCD… as your teacher wrote it")
        )
        self.gui_student = gui.add_text(
            tr._("Student id"), initial_value="", hint=tr._("your ID number, as in the LMS")
        )
        self.gui_open = gui.add_button(tr._("Open my homework"), icon=viser.Icon.SCHOOL)
        self.notice = Notice(gui)
        self.folder = gui.add_folder(tr._("My exercises"), expand_by_default=True)
        self.gui_open.on_click(lambda _: self._open_typed())
        self.restoring: threading.Thread | None = None  # reading what this browser kept
        parts = link_parts(link)
        if parts is not None:
            self.gui_code.value, self.gui_student.value = parts
            self.open(*parts, restore=True)
        elif storage is not None:  # the browser answers later: do not hold up the page for it
            self._start_restore()

    def _start_restore(self) -> None:
        self.restoring = threading.Thread(target=self._restore, name="homework-restore", daemon=True)
        self.restoring.start()

    def _open_typed(self) -> None:
        self.open(self.gui_code.value, self.gui_student.value)

    # -- opening a variant --------------------------------------------------------------------------
    def open(self, code: object, student: object, restore: bool = False, save: bool = True) -> bool:
        """Draw the student's variant and lay its exercises out; False (and a message) when the code or
        the id cannot be used. ``restore``: then read what this browser kept of it; ``save``: keep the
        (empty) answers of a homework opened afresh."""
        tr = self.tr
        try:
            name, key = read_code(code)
            student_id = check_student(student)
            if name not in builtin_names():
                self.notice.text = tr._(
                    "This app does not know the set {name} (it knows {known}): ask your teacher for the "
                    "app that has it.",
                    name=repr(name),
                    known=", ".join(builtin_names()),
                )
                return False
            hs = load(name)
        except HomeworkError as err:
            self.notice.text = sentence(tr.text(err.message)) + "."
            return False
        with self._lock:
            from lessons.homework import variant

            self.set, self.code = hs, str(code).strip()
            self.variant = variant(hs, key, student_id)
            self.answers = {}
            self._layout()
        self.notice.text = tr._(
            "{title}: the variant of {student}.", title=tr._(hs.title), student=student_id
        )
        if restore and self._storage is not None:
            self._start_restore()
        elif save:
            self._save()
        return True

    def _layout(self) -> None:
        for handle in self._handles:
            handle.remove()
        self._handles.clear()
        self._boxes.clear()
        hs, v = self.set, self.variant
        assert hs is not None and v is not None
        gui, add, tr = self.gui, self._handles.append, self.tr
        with self.folder:
            said = []
            if any(a.exercise.numeric for a in v.asked):
                said.append(
                    tr._(
                        "Numbers are accepted within a relative {tolerance:g} ({share:.1%}); "
                        "angles in radians.",
                        tolerance=hs.tolerance,
                        share=hs.tolerance,
                    )
                )
            said.append(
                tr._(
                    "An answer right with your own earlier slip in it counts {credit:g} (follow-through).",
                    credit=hs.follow_through,
                )
            )
            add(gui.add_html(
                f'<div style="font-size:0.9em"><b>{html.escape(tr._(hs.title))}</b>. '
                f"{html.escape(' '.join(said))}</div>"
            ))  # fmt: skip
            for asked in v.asked:
                self._exercise(asked)
            button = gui.add_button(tr._("Download my submission"), icon=viser.Icon.DOWNLOAD)
            button.on_click(lambda _: self.download())
            add(button)

    def _exercise(self, asked) -> None:
        gui, add, tr = self.gui, self._handles.append, self.tr
        ex = asked.exercise
        values = ", ".join(_value(n, x) for n, x in asked.values)
        prompt = tr._(ex.prompt).replace("{j}", str(asked.joint))  # as the variant asks it (variants.py)
        add(gui.add_html(
            f'<div data-exercise="{html.escape(ex.id)}"><b>{html.escape(prompt)}</b>'
            + (f'<div class="idm-values" style="font-size:0.9em">{values}</div>' if values else "")
            + "</div>"
        ))  # fmt: skip
        if ex.numeric:
            label, hint = ex.id.partition(".")[2], tr._("A number: 0.0123, 1.2e-3, 2*pi/3.")
        else:
            lesson_ex = exercise_in(asked.lesson, tr.language)
            label, hint = lesson_ex.quantity, names_help(lesson_ex, tr)
        box = gui.add_text(f"{label} =", initial_value="", hint=hint)
        shown = {tr._(CHECK): CHECK, tr._(HINT): HINT}  # the label on the page -> what it does
        buttons = gui.add_button_group(label, tuple(shown))
        out = gui.add_html("")
        for handle in (box, buttons, out):
            add(handle)
        self._boxes[ex.id] = box

        def on_click(_: viser.GuiEvent) -> None:
            action = shown.get(buttons.value)  # a client may send any value: only the page's buttons act
            if action == HINT:
                hint = tr._("Hint: {hint}", hint=self.hint(ex.id))
                out.content = f'<div style="color:#495057">{text_html(hint)}</div>'
            elif action == CHECK:
                out.content = self.check_html(ex.id, box.value)

        buttons.on_click(on_click)

    # -- checking -----------------------------------------------------------------------------------
    def check(self, exercise_id: str, text: object):
        """Record the typed answer and mark the student's answers so far; the mark of this one."""
        hs, v = self.set, self.variant
        assert hs is not None and v is not None
        if not isinstance(text, str) or len(text) > MAX_ANSWER:
            text = "" if not isinstance(text, str) else text[: MAX_ANSWER + 1]
        with self._lock:
            self.answers[exercise_id] = text
            answers = dict(self.answers)
        marks = mark(hs, v, answers)
        self._save()
        return marks.marks[exercise_id]

    def check_html(self, exercise_id: str, text: object) -> str:
        """The mark of the typed answer, as the page shows it: its message in the page's language."""
        m = self.check(exercise_id, text)
        color = _COLORS.get(m.status, "#495057")
        said = sentence(self.tr.text(m.message))
        return f'<div data-result="{m.status}" style="color:{color}">{text_html(said)}</div>'

    def hint(self, exercise_id: str) -> str:
        """The exercise's hint in the page's language (the set's own, or its lesson's)."""
        assert self.variant is not None
        asked = self.variant.get(exercise_id)
        if asked.exercise.numeric:
            if asked.exercise.hint:
                return self.tr._(asked.exercise.hint)
            return self.tr._("Compute it from the values given, with the formula of the lessons.")
        return exercise_in(asked.lesson, self.tr.language).hint

    # -- what the browser keeps, and the file handed in ------------------------------------------------
    def submission(self) -> dict:
        assert self.variant is not None
        return {"set": self.variant.set, "student": self.variant.student, "answers": dict(self.answers)}

    def download(self) -> None:
        if self.variant is None:
            return
        data = json.dumps(self.submission(), ensure_ascii=False, indent=1).encode()
        name = f"{self.variant.set}-{self.variant.student}.json"
        if self._download is not None:
            self._download(name, data)
        self.notice.text = self.tr._(
            "Sent {name}: hand it in through your school's LMS, as your teacher asks.", name=name
        )

    def _save(self) -> None:
        if self._storage is not None and self.variant is not None:
            record = {"code": self.code, "student": self.variant.student, "answers": self.answers}
            self._storage.set_item(STORAGE_KEY, json.dumps(record))

    def _restore(self) -> None:
        """This browser's saved homework, untrusted: checked, and what cannot be used is said."""
        try:
            text = self._storage.get_item(STORAGE_KEY, timeout=None) if self._storage else None
        except (RuntimeError, TimeoutError) as exc:
            log.info("no saved homework: %s", exc)
            return
        if not text:
            return
        try:
            data = json.loads(text) if isinstance(text, str) and len(text) <= MAX_STORED else None
        except (ValueError, RecursionError):
            data = None
        if not isinstance(data, dict) or not isinstance(data.get("answers"), dict):
            self.notice.text = self.tr._(
                "The homework saved in this browser could not be read and was left out."
            )
            return
        code, student = data.get("code"), data.get("student")
        if self.variant is None:  # nothing open yet: reopen what was saved
            if not self.open(code, student, save=False):
                return
            self.gui_code.value, self.gui_student.value = str(code), str(student)
        elif (code, student) != (self.code, self.variant.student):
            return  # the link opened another homework: the saved one stays in the browser for later
        kept = {
            k: t
            for k, t in data["answers"].items()
            if k in self._boxes and isinstance(t, str) and len(t) <= MAX_ANSWER
        }
        with self._lock:
            self.answers |= kept
        for k, t in kept.items():
            self._boxes[k].value = t
        self._save()
        self.notice.text = self.tr.n_(
            "Restored {n} answer saved in this browser.",
            "Restored {n} answers saved in this browser.",
            len(kept),
        )
