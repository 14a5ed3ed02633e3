"""A following student's own answers to the open lesson's exercises, without leaving the lecture.

Only the arm is shared: the lesson's boxes on the hall's GUI are the teacher's (read-only for the
hall), so each follower gets the open lesson's exercises again on their own GUI (``client.gui``),
checked against their own progress, kept in their browser under the same key as the lessons panel's
(an explorer's own view reads and writes the same record). Each verdict goes to the lecture's counts.

The boxes are in the follower's own page's language (``tr``): the open lesson's exercises of that
language's edition (``lessons.catalog(lang)``), the same ids and answers in every language."""

from __future__ import annotations

import json
import logging
import threading
from collections.abc import Callable
from typing import Any

import viser

import lessons
from lessons.i18n import ENGLISH, Translator

from ..panels.course.lessons import STORAGE_KEY, add_exercise, progress_from_text

log = logging.getLogger(__name__)


class Answers:
    """The folder of one follower's own answer boxes for the lesson the lecture has open."""

    def __init__(
        self,
        gui: viser.GuiApi,
        storage: viser.LocalStorageHandle | None,
        on_checked: Callable[[lessons.Result], None],
        order: float,
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.gui, self._storage, self._on_checked, self.tr = gui, storage, on_checked, tr
        self.progress = lessons.Progress()
        self.course = lessons.catalog(tr.language)  # the student's edition: the same exercises, in order
        self.folder = gui.add_folder(tr._("Your answers"), order=order, expand_by_default=True)
        self._handles: list[Any] = []
        self._lock = threading.Lock()  # one refill at a time
        self.index = -1

    def show(self, index: int) -> None:
        """The exercises of lesson ``index`` (the lecture's), each with an empty box of this student's."""
        lesson = self.course[index]
        with self._lock:
            for handle in self._handles:
                handle.remove()
            self._handles.clear()
            self.index = index
            with self.folder:
                add = self._handles.append
                tr = self.tr
                if not lesson.exercises:
                    add(self.gui.add_markdown(tr._("*Lesson {n} has no exercises.*", n=lesson.number)))
                else:
                    add(
                        self.gui.add_markdown(
                            tr._(
                                "Lesson {n}'s exercises: your answers are yours, only the arm is shared.",
                                n=lesson.number,
                            )
                        )
                    )
                for ex in lesson.exercises:
                    self._handles.extend(
                        add_exercise(self.gui, ex, lambda: self.progress, self._answered, tr=self.tr)
                    )

    def _answered(self, result: lessons.Result | None) -> None:
        if result is not None:
            self._on_checked(result)
        if self._storage is not None:
            self._storage.set_item(STORAGE_KEY, json.dumps(self.progress.to_dict()))

    def restore(self) -> None:
        """Read this browser's saved progress, in a thread (the page answers when it can)."""
        if self._storage is not None:
            threading.Thread(target=self._restore, name="lessons-restore", daemon=True).start()

    def _restore(self) -> None:
        try:
            text = self._storage.get_item(STORAGE_KEY, timeout=None) if self._storage else None
        except (RuntimeError, TimeoutError) as exc:  # the tab left
            log.info("no saved progress: %s", exc)
            return
        if text:
            self.progress = progress_from_text(text, [])
            if self.index >= 0:  # the "(solved before)" lines
                self.show(self.index)

    @property
    def visible(self) -> bool:
        return self.folder.visible

    @visible.setter
    def visible(self, shown: bool) -> None:
        self.folder.visible = shown
