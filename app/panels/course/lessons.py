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
from lessons.editions import exercise_in
from lessons.i18n import ENGLISH, N_, Translator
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
_REMARK_TITLE = {"slip": N_("The note slips here"), "extraction": N_("Our copy of the note")}
_NOTE = N_("Note")
# What the student did with an exercise before, as the box says it (lessons.Progress.status).
_STATUS = {
    "solved": N_("(solved before)"),
    "revealed": N_("(solution seen before)"),
    "tried": N_("(tried before)"),
}
CHECK, HINT, SOLUTION = N_("Check"), N_("Hint"), N_("Solution")  # an exercise's buttons


def control_label(name: str, tr: Translator = ENGLISH) -> str:
    """The label of the control that sets ``name`` (a joint slider, or a parameter's box), as shown."""
    group, joint = name.rstrip("0123456789"), name[len(name.rstrip("0123456789")) :]
    if group in JOINT_SLIDERS:
        label, unit, *_ = JOINT_SLIDERS[group]
        return f"{label.format(j=joint)} [{unit}]"
    return tr._("{name} [{unit}] (Parameters)", name=name, unit=GLOSSARY[name].unit)


def names_help(ex: lessons.Exercise, tr: Translator = ENGLISH) -> str:
    """The line beside an answer box: the names, functions and operators accepted (names are symbols)."""
    if not ex.accept:
        return tr._("Type a number (e.g. 4).")
    names = ", ".join(n.label() for n in ex.names)
    return tr._("Names: {names}. Functions: sin cos tan sqrt abs sgn, pi. Powers: ^ (or **).", names=names)


def block_html(block: lessons.Block, tr: Translator = ENGLISH) -> str:
    """A math or remark block as HTML (text blocks go to viser's Markdown), in ``tr``'s language, its
    equations spoken (``lessons.speech``)."""
    language = tr.language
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
    title = html.escape(tr._(_REMARK_TITLE.get(block.verdict, _NOTE)))
    printed = derived = ""
    if block.latex:
        said = html.escape(tr._("printed in the note:"))
        printed = f'<div>{said}</div><div class="idm-eq">{speak(block.mathml(), language)}</div>'
    if block.derived:
        said = html.escape(tr._("derived:"))
        derived = f'<div>{said}</div><div class="idm-eq">{speak(block.derived_mathml(), language)}</div>'
    where = f" ({html.escape(block.label)})" if block.label else ""
    return (
        f'<div style="background:{style};padding:6px 8px;margin:4px 0;font-size:0.9em">'
        f"<b>{title}{where}.</b> {html.escape(tr.text(block.text))}{printed}{derived}</div>"
    )


def result_html(r: lessons.Result, tr: Translator = ENGLISH) -> str:
    color = _KIND_COLOR.get(r.kind, "#495057")
    said = html.escape(tr._("read as:"))
    formula = speak(mathml(r.latex, display=False), tr.language) if r.latex else ""
    read = f'<div style="color:#666">{said} {formula}</div>' if r.latex else ""
    return f'<div data-result="{r.kind}" style="color:{color}">{text_html(r.message)}</div>{read}'


def add_exercise(
    gui: viser.GuiApi,
    ex: lessons.Exercise,
    progress: Callable[[], lessons.Progress],
    answered: Callable[[lessons.Result | None], None],
    inline: bool = False,
    tr: Translator = ENGLISH,
) -> list[viser.GuiMarkdownHandle | viser.GuiTextHandle | viser.GuiButtonGroupHandle | viser.GuiHtmlHandle]:
    """One exercise's prompt, answer box, Check / Hint / Solution and verdict, on ``gui``; its handles.

    ``progress()``: the student's progress now (it may be replaced when the browser's record arrives);
    ``answered(result)`` after each click (the checker's verdict, None for a hint or the solution).
    The texts are in ``tr``'s language; ``ex`` is the exercise of the lessons in that language."""
    asked = tr._("Exercise: {prompt}", prompt=ex.prompt) if inline else ex.prompt
    prompt = gui.add_markdown(f"**{asked}**")
    box = gui.add_text(f"{ex.quantity} =", initial_value="", hint=names_help(ex, tr))
    shown = {tr._(CHECK): CHECK, tr._(HINT): HINT, tr._(SOLUTION): SOLUTION}  # label on the page -> action
    buttons = gui.add_button_group(f"{ex.quantity}", tuple(shown))
    out = gui.add_html(status_html(progress(), ex.id, tr))

    def on_click(_: viser.GuiEvent) -> None:
        result = None
        action = shown.get(buttons.value)  # a client may send any value: only the page's buttons act
        if action == CHECK:
            result = progress().check(ex.id, box.value, ex.language)  # the page's: ex is from its catalog
            out.content = result_html(result, tr)
        elif action == HINT:
            hint = html.escape(tr._("Hint: {hint}", hint=ex.hint))
            out.content = f'<div style="color:#495057">{hint}</div>'
        elif action == SOLUTION:
            progress().reveal(ex.id)
            sol = lessons.solution(ex.id)
            said, typed = html.escape(tr._("Solution:")), html.escape(tr._("typed:"))
            out.content = (
                f'<div data-result="solution">{said} {speak(mathml(sol.latex, display=False), tr.language)}'
                f"<br><small>{typed} <code>{text_html(sol.text)}</code></small></div>"
            )
        else:
            return
        answered(result)

    buttons.on_click(on_click)
    return [prompt, box, buttons, out]


def status_html(progress: lessons.Progress, exercise_id: str, tr: Translator = ENGLISH) -> str:
    status = progress.status(exercise_id)
    said = _STATUS.get(status)
    return "" if said is None else f'<div style="color:#666">{html.escape(tr._(said))}</div>'


NOT_TEXT = N_("the saved record is not text of a sensible size")
NOT_JSON = N_("the saved record is not readable JSON")


def progress_from_text(text: object, dropped: list[str]) -> lessons.Progress:
    """The progress a browser kept (``STORAGE_KEY``), untrusted: any type, any size, any depth. What
    cannot be read is left out and said in ``dropped`` (in English; a page shows each with ``tr.text``)."""
    if not isinstance(text, str) or len(text) > MAX_STORED:
        dropped.append(NOT_TEXT)
        data = None
    else:
        try:
            data = json.loads(text)
        except (ValueError, RecursionError):  # not JSON, or nested too deep to read
            dropped.append(NOT_JSON)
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
        self.tr = tr
        self.gui, self._apply, self._storage = gui, apply, storage
        self._on_checked = on_checked  # e.g. the lecture's anonymous counts
        self._setup_control = setup_control  # a lesson's set-up of the Control tab
        self.progress = lessons.Progress()
        self.course = lessons.catalog(tr.language)  # the lessons in the page's language
        self._handles: list = []
        self._lock = threading.Lock()  # two quick picks must not refill the folder at once
        self._watch: str | None = None
        self._current = 0
        self._wanted: int | None = None  # the latest pick not laid out yet
        titles = tuple(f"{lesson.number}. {lesson.title}" for lesson in self.course)
        self.gui_pick = gui.add_dropdown(tr.p_("lesson picker", "Lesson"), titles, initial_value=titles[0])
        self.gui_progress = gui.add_markdown("")
        self.restore_notice = Notice(gui, style="font-size:0.8em;color:#666")
        with gui.add_folder(tr._("Course progress"), expand_by_default=False):
            self.gui_course = gui.add_markdown("")
        self.folder = gui.add_folder(tr.p_("lesson folder", "Lesson"), expand_by_default=True)  # see ``show``
        self.gui_pick.on_update(lambda _: self.show(titles.index(self.gui_pick.value)))
        self.show(0)
        if storage is not None:  # the browser answers later: do not hold up the page for it
            threading.Thread(target=self._restore, name="lessons-restore", daemon=True).start()

    @property
    def current(self) -> int:
        """The index of the lesson shown."""
        return self._current

    def open(self, index: int) -> None:
        """Show the lesson of that index (as the student's pick would)."""
        self.gui_pick.value = self.gui_pick.options[max(0, min(index, len(self.gui_pick.options) - 1))]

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
            self.restore_notice.text = self.tr._(
                "Part of the progress saved in this browser could not be read and was left out ({why}).",
                why="; ".join(self.tr.text(d) for d in dropped),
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
        gui, add, tr = self.gui, self._handles.append, self.tr
        with self.folder:
            where = tr._("{source} of the note.", source=lesson.source)
            add(gui.add_markdown(f"### {lesson.number}. {lesson.title}\n*{where}*"))
            scene = gui.add_button(tr._("Set the scene"), icon=viser.Icon.ROBOT)
            scene.on_click(lambda _: self.set_scene())
            add(scene)
            self.gui_watch = gui.add_html("")
            add(self.gui_watch)
            for setup in lesson.controls if self._setup_control is not None else ():
                label = tr._("Control tab: {title}", title=setup.title)
                button = gui.add_button(label, icon=viser.Icon.STEERING_WHEEL)
                button.on_click(lambda _, setup=setup: self.set_control(setup))
                add(button)
            for block in lesson.blocks:
                if block.kind == "exercise":  # asked here, before the equations that answer it
                    self._exercise(exercise_in(block.text, self.tr.language), inline=True)
                elif block.kind == "text":
                    add(gui.add_markdown(block.text))
                else:
                    add(gui.add_html(block_html(block, tr)))
            if lesson.asked_after:
                add(gui.add_markdown("---\n#### " + tr._("Exercises")))
            for ex in lesson.asked_after:
                self._exercise(ex)
            if index + 1 < len(self.course):
                label = tr._("Next: {title}", title=self.course[index + 1].title)
                nxt = gui.add_button(label, icon=viser.Icon.ARROW_RIGHT)
                nxt.on_click(lambda _: setattr(self.gui_pick, "value", self.gui_pick.options[index + 1]))
                add(nxt)
        self._update_progress()

    def _exercise(self, ex: lessons.Exercise, inline: bool = False) -> None:
        def answered(result: lessons.Result | None) -> None:
            if result is not None and self._on_checked is not None:
                self._on_checked(result)
            self._update_progress()
            self._save()

        self._handles.extend(add_exercise(self.gui, ex, lambda: self.progress, answered, inline, self.tr))

    def _update_progress(self) -> None:
        rows = self.progress.summary()
        solved, total = sum(r["solved"] for r in rows), sum(r["total"] for r in rows)
        here = rows[self._current]
        self.gui_progress.content = self.tr._(
            "Solved **{here} of {here_total}** here, **{solved} of {total}** in the course.",
            here=here["solved"],
            here_total=here["total"],
            solved=solved,
            total=total,
        )
        mark = lambda r: "✓" if r["solved"] == r["total"] else f"{r['solved']}/{r['total']}"  # noqa: E731
        self.gui_course.content = "\n".join(  # the titles in the page's language, in the course's order
            f"- {i + 1}. {lesson.title}: **{mark(r)}**"
            for i, (r, lesson) in enumerate(zip(rows, self.course, strict=True))
        )

    def set_scene(self) -> None:
        """Apply the lesson's scene to the arm and say what to look at, and which controls to move."""
        scene = self.course[self._current].scene
        self._apply(ArmState(**scene.as_si()))
        self._watch = scene.watch
        self.gui_watch.content = self._caption_html(scene)

    def _caption_html(self, scene: lessons.Scene) -> str:
        """The scene's caption and, when it names them, the controls to try (as the page labels them)."""
        caption = f'<div style="font-size:0.9em">{html.escape(scene.caption)}</div>'
        if not scene.sliders:
            return caption
        labels = ", ".join(html.escape(control_label(name, self.tr)) for name in scene.sliders)
        try_ = html.escape(self.tr._("Try:"))
        return caption + f'<div data-controls style="font-size:0.9em"><b>{try_}</b> {labels}</div>'

    def set_control(self, setup: lessons.ControlSetup) -> None:
        """Set the Control tab up as the lesson says (it runs there) and say what to look at."""
        self._watch = None
        said = self.tr._(
            "<b>{title}</b> (open the Control tab): {caption}",
            title=html.escape(setup.title),
            caption=html.escape(setup.caption),
        )
        self.gui_watch.content = f'<div style="font-size:0.9em">{said}</div>'
        if self._setup_control is not None:
            self._setup_control(setup)

    def render(self, r: Readout) -> None:
        """While a scene is set, show the part it asks to watch, live."""
        if self._watch is None:
            return
        name = self._watch
        values = r.total if name == "total" else r.parts[name]
        color = TOTAL_COLOR if name == "total" else PART_COLORS[name]
        label = self.tr._("Γ total") if name == "total" else self.tr._(PART_LABELS[name])
        caption = self._caption_html(self.course[self._current].scene)
        watch = self.tr._(
            "watch {part}: joint 1 {torque1}, joint 2 {torque2} N·m",
            part=label,
            torque1=torque(float(values[0])),
            torque2=torque(float(values[1])),
        )
        self.gui_watch.content = (
            f'{caption}<div class="idm-values" style="color:{color}">{html.escape(watch)}</div>'
        )
