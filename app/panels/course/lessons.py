"""The lessons panel: read a lesson with its equations, set its scene with one click, do its exercises.

Content, checking and progress all come from the ``lessons`` package; this panel only lays them out.
A lesson's handles live in one folder that is emptied and refilled when the student picks another
lesson. Each tab keeps its own ``lessons.Progress`` (one student each), saved in the browser's
localStorage when the tab has one, so that a student who comes back finds their progress.
"""

from __future__ import annotations

import html
import json
import logging
import threading
from collections.abc import Callable

import viser

import lessons
from dynamics import GLOSSARY
from dynamics.model.printing import mathml
from lessons.i18n import DEFAULT, ENGLISH, Translator
from lessons.speech import speak

from ...readout import Readout
from ...safe_text import Notice, text_html
from ...state import ArmState
from ...theme import PART_COLORS, PART_LABELS, TOTAL_COLOR, torque
from ..arm.joints import JOINT_SLIDERS

log = logging.getLogger(__name__)
STORAGE_KEY = "idm2r-lessons-progress"
MAX_STORED = 100_000  # characters: a progress record is ~2 KB; anything far larger is not ours

_VERDICT_STYLE = {
    "slip": "#fff4e5;border-left:4px solid #e8590c",
    "extraction": "#f1f3f5;border-left:4px solid #868e96",
}
_KIND_COLOR = {"correct": "#2b8a3e", "mistake": "#c92a2a", "wrong": "#c92a2a"}


def control_label(name: str) -> str:
    """The label of the control that sets ``name`` (a joint slider, or a parameter's box), as shown."""
    group, joint = name.rstrip("0123456789"), name[len(name.rstrip("0123456789")) :]
    if group in JOINT_SLIDERS:
        label, unit, *_ = JOINT_SLIDERS[group]
        return f"{label.format(j=joint)} [{unit}]"
    return f"{name} [{GLOSSARY[name].unit}] (Parameters)"


def block_html(block: lessons.Block, language: str = DEFAULT) -> str:
    """A math or remark block as HTML (text blocks go to viser's Markdown), its equations spoken in
    ``language`` (``lessons.speech``)."""
    if block.kind == "math":  # the formula scrolls in its own box, its number in a column beside it
        label = (
            f'<span class="idm-eq-label" style="flex:none;color:#666">{html.escape(block.label)}</span>'
            if block.label
            else ""
        )
        box = 'class="idm-eq-formula" style="flex:1;min-width:0;overflow-x:auto"'
        formula = f"<div {box}>{speak(block.mathml(), language)}</div>"
        return f'<div class="idm-eq" style="display:flex;align-items:center;gap:6px">{formula}{label}</div>'
    style = _VERDICT_STYLE.get(block.verdict, "#f1f3f5;border-left:4px solid #868e96")
    title = {"slip": "The note slips here", "extraction": "Our copy of the note"}.get(block.verdict, "Note")
    printed = derived = ""
    if block.latex:
        formula = speak(block.mathml(), language)
        printed = f'<div>printed in the note:</div><div class="idm-eq">{formula}</div>'
    if block.derived:
        formula = speak(block.derived_mathml(), language)
        derived = f'<div>derived:</div><div class="idm-eq">{formula}</div>'
    where = f" ({html.escape(block.label)})" if block.label else ""
    return (
        f'<div style="background:{style};padding:6px 8px;margin:4px 0;font-size:0.9em">'
        f"<b>{title}{where}.</b> {html.escape(block.text)}{printed}{derived}</div>"
    )


def result_html(r: lessons.Result, language: str = DEFAULT) -> str:
    color = _KIND_COLOR.get(r.kind, "#495057")
    formula = speak(mathml(r.latex, display=False), language) if r.latex else ""
    read = f'<div style="color:#666">read as: {formula}</div>' if r.latex else ""
    return f'<div data-result="{r.kind}" style="color:{color}">{text_html(r.message)}</div>{read}'


def add_exercise(
    gui: viser.GuiApi,
    ex: lessons.Exercise,
    progress: Callable[[], lessons.Progress],
    answered: Callable[[lessons.Result | None], None],
    inline: bool = False,
    language: str = DEFAULT,
) -> list[viser.GuiMarkdownHandle | viser.GuiTextHandle | viser.GuiButtonGroupHandle | viser.GuiHtmlHandle]:
    """One exercise's prompt, answer box, Check / Hint / Solution and verdict, on ``gui``; its handles.

    ``progress()``: the student's progress now (it may be replaced when the browser's record arrives);
    ``answered(result)`` after each click (the checker's verdict, None for a hint or the solution)."""
    prompt = gui.add_markdown(f"**{'Exercise: ' if inline else ''}{ex.prompt}**")
    box = gui.add_text(f"{ex.quantity} =", initial_value="", hint=ex.names_help)
    buttons = gui.add_button_group(f"{ex.quantity}", ("Check", "Hint", "Solution"))
    out = gui.add_html(status_html(progress(), ex.id))

    def on_click(_: viser.GuiEvent) -> None:
        result = None
        if buttons.value == "Check":
            result = progress().check(ex.id, box.value)
            out.content = result_html(result, language)
        elif buttons.value == "Hint":
            out.content = f'<div style="color:#495057">Hint: {html.escape(ex.hint)}</div>'
        else:
            progress().reveal(ex.id)
            sol = lessons.solution(ex.id)
            out.content = (
                f'<div data-result="solution">Solution: {speak(mathml(sol.latex, display=False), language)}'
                f"<br><small>typed: <code>{text_html(sol.text)}</code></small></div>"
            )
        answered(result)

    buttons.on_click(on_click)
    return [prompt, box, buttons, out]


def status_html(progress: lessons.Progress, exercise_id: str) -> str:
    status = progress.status(exercise_id)
    return "" if status == "new" else f'<div style="color:#666">({status} before)</div>'


def progress_from_text(text: object, dropped: list[str]) -> lessons.Progress:
    """The progress a browser kept (``STORAGE_KEY``), untrusted: any type, any size, any depth. What
    cannot be read is left out and said in ``dropped``."""
    if not isinstance(text, str) or len(text) > MAX_STORED:
        dropped.append("the saved record is not text of a sensible size")
        data = None
    else:
        try:
            data = json.loads(text)
        except (ValueError, RecursionError):  # not JSON, or nested too deep to read
            dropped.append("the saved record is not readable JSON")
            data = None
    return lessons.Progress.from_dict(data, dropped)


class LessonPanel:
    """Lesson picker, lesson content, scene button, exercises and progress for one session."""

    def __init__(
        self,
        gui: viser.GuiApi,
        apply: Callable[[ArmState], None],
        storage: viser.LocalStorageHandle | None = None,
        setup_control: Callable[[lessons.ControlSetup], None] | None = None,
        on_checked: Callable[[lessons.Result], None] | None = None,
        *,
        tr: Translator = ENGLISH,
    ) -> None:
        self.gui, self._apply, self._storage = gui, apply, storage
        self.tr = tr
        self._on_checked = on_checked  # e.g. the lecture's anonymous counts
        self._setup_control = setup_control  # a lesson's set-up of the Control tab
        self.progress = lessons.Progress()
        self.course = lessons.catalog()
        self._handles: list = []
        self._lock = threading.Lock()  # two quick picks must not refill the folder at once
        self._watch: str | None = None
        self._current = 0
        self._wanted: int | None = None  # the latest pick not laid out yet
        titles = tuple(f"{lesson.number}. {lesson.title}" for lesson in self.course)
        self.gui_pick = gui.add_dropdown("Lesson", titles, initial_value=titles[0])
        self.gui_progress = gui.add_markdown("")
        self.restore_notice = Notice(gui, style="font-size:0.8em;color:#666")
        with gui.add_folder("Course progress", expand_by_default=False):
            self.gui_course = gui.add_markdown("")
        self.folder = gui.add_folder("Lesson", expand_by_default=True)  # refilled by ``show``
        self.gui_pick.on_update(lambda _: self.show(titles.index(self.gui_pick.value)))
        self.show(0)
        if storage is not None:  # the browser answers later: do not hold up the page for it
            threading.Thread(target=self._restore, name="lessons-restore", daemon=True).start()

    def _restore(self) -> None:
        """Load this browser's saved progress: untrusted (any type, any size, any depth), so checked;
        what cannot be read is left out and the student is told."""
        try:
            # No deadline: the page answers once it has mounted the rest of the view
            # (app.serving.first_paint),
            # which a tab opened in the background does only when first shown; a page that leaves
            # raises at once. Giving up would later save fresh progress over the stored one.
            text = self._storage.get_item(STORAGE_KEY, timeout=None) if self._storage else None
        except (RuntimeError, TimeoutError) as exc:
            log.info("no saved progress: %s", exc)
            return
        if text is None or text == "":
            return
        dropped: list[str] = []
        self.progress = progress_from_text(text, dropped)
        if dropped:
            self.restore_notice.text = (
                "Part of the progress saved in this browser could not be read and was left out ("
                + "; ".join(dropped)
                + ")."
            )
        self._update_progress()

    def _save(self) -> None:
        if self._storage is not None:
            self._storage.set_item(STORAGE_KEY, json.dumps(self.progress.to_dict()))

    def show(self, index: int) -> None:
        """Empty the lesson folder and lay out lesson ``index``.

        Picks that come while a lesson is being laid out are not laid out one after the other: the
        thread laying out goes on with the latest pick, the others return (a burst costs one or two)."""
        self._wanted = index
        while self._lock.acquire(blocking=False):
            try:
                wanted = self._wanted
                if wanted is None:
                    return
                self._wanted = None
                self._show(wanted)
            finally:
                self._lock.release()
            if self._wanted is None:
                return

    def _show(self, index: int) -> None:
        for handle in self._handles:
            handle.remove()
        self._handles.clear()
        self._current, self._watch = index, None
        lesson = self.course[index]
        gui, add = self.gui, self._handles.append
        with self.folder:
            add(gui.add_markdown(f"### {lesson.number}. {lesson.title}\n*{lesson.source} of the note.*"))
            scene = gui.add_button("Set the scene", icon=viser.Icon.ROBOT)
            scene.on_click(lambda _: self.set_scene())
            add(scene)
            self.gui_watch = gui.add_html("")
            add(self.gui_watch)
            for setup in lesson.controls if self._setup_control is not None else ():
                button = gui.add_button(f"Control tab: {setup.title}", icon=viser.Icon.STEERING_WHEEL)
                button.on_click(lambda _, setup=setup: self.set_control(setup))
                add(button)
            for block in lesson.blocks:
                if block.kind == "exercise":  # asked here, before the equations that answer it
                    self._exercise(lessons.exercise(block.text), inline=True)
                elif block.kind == "text":
                    add(gui.add_markdown(block.text))
                else:
                    add(gui.add_html(block_html(block, self.tr.language)))
            if lesson.asked_after:
                add(gui.add_markdown("---\n#### Exercises"))
            for ex in lesson.asked_after:
                self._exercise(ex)
            if index + 1 < len(self.course):
                nxt = gui.add_button(f"Next: {self.course[index + 1].title}", icon=viser.Icon.ARROW_RIGHT)
                nxt.on_click(lambda _: setattr(self.gui_pick, "value", self.gui_pick.options[index + 1]))
                add(nxt)
        self._update_progress()

    def _exercise(self, ex: lessons.Exercise, inline: bool = False) -> None:
        def answered(result: lessons.Result | None) -> None:
            if result is not None and self._on_checked is not None:
                self._on_checked(result)
            self._update_progress()
            self._save()

        self._handles.extend(
            add_exercise(self.gui, ex, lambda: self.progress, answered, inline, language=self.tr.language)
        )

    def _update_progress(self) -> None:
        rows = self.progress.summary()
        solved, total = sum(r["solved"] for r in rows), sum(r["total"] for r in rows)
        here = rows[self._current]
        self.gui_progress.content = (
            f"Solved **{here['solved']} of {here['total']}** here, **{solved} of {total}** in the course."
        )
        mark = lambda r: "✓" if r["solved"] == r["total"] else f"{r['solved']}/{r['total']}"  # noqa: E731
        self.gui_course.content = "\n".join(
            f"- {i + 1}. {r['title']}: **{mark(r)}**" for i, r in enumerate(rows)
        )

    def set_scene(self) -> None:
        """Apply the lesson's scene to the arm and say what to look at, and which controls to move."""
        scene = self.course[self._current].scene
        self._apply(ArmState(**scene.as_si()))
        self._watch = scene.watch
        self.gui_watch.content = self._caption_html(scene)

    @staticmethod
    def _caption_html(scene: lessons.Scene) -> str:
        """The scene's caption and, when it names them, the controls to try (as the page labels them)."""
        caption = f'<div style="font-size:0.9em">{html.escape(scene.caption)}</div>'
        if not scene.sliders:
            return caption
        labels = ", ".join(html.escape(control_label(name)) for name in scene.sliders)
        return caption + f'<div data-controls style="font-size:0.9em"><b>Try:</b> {labels}</div>'

    def set_control(self, setup: lessons.ControlSetup) -> None:
        """Set the Control tab up as the lesson says (it runs there) and say what to look at."""
        self._watch = None
        self.gui_watch.content = (
            f'<div style="font-size:0.9em"><b>{html.escape(setup.title)}</b> (open the Control tab): '
            f"{html.escape(setup.caption)}</div>"
        )
        if self._setup_control is not None:
            self._setup_control(setup)

    def render(self, r: Readout) -> None:
        """While a scene is set, show the part it asks to watch, live."""
        if self._watch is None:
            return
        name = self._watch
        values = r.total if name == "total" else r.parts[name]
        color = TOTAL_COLOR if name == "total" else PART_COLORS[name]
        label = "Γ total" if name == "total" else PART_LABELS[name]
        caption = self._caption_html(self.course[self._current].scene)
        self.gui_watch.content = (
            f'{caption}<div class="idm-values" style="color:{color}">'
            f"watch {label}: joint 1 {torque(float(values[0]))}, joint 2 {torque(float(values[1]))} N·m</div>"
        )
