"""The course as it is shown: each lesson rendered (``Lesson``), and the check of the whole content.

``catalog()`` renders every lesson file of ``lessons/content`` (its equations resolved from
``dynamics``); ``validate()`` is what ``python -m lessons`` runs after a teacher edits a lesson.
"""

from __future__ import annotations

from dataclasses import dataclass

from dynamics.model.cache import stored

from .checker import check
from .content import Block, ContentError, ControlSetup, Exercise, Scene, lesson_sources, mistake_hints
from .editions import edition_text, editions, numbers, parse_edition
from .i18n import DEFAULT, LANGUAGES
from .judge import answer_key, prepared, solution
from .mistakes import GENERIC, rules
from .render import render, to_markdown
from .spoilers import spoilers


@dataclass(frozen=True)
class Lesson:
    """One lesson: its text and equations as blocks, the scene that illustrates it, its exercises."""

    id: str
    number: int
    title: str
    source: str  # where in the note: "§2.2, eqs. (5)-(6)"
    blocks: tuple[Block, ...]
    scene: Scene
    exercises: tuple[Exercise, ...]
    controls: tuple[ControlSetup, ...] = ()  # set-ups of the Control tab, one button each
    language: str = DEFAULT  # of its texts (lessons.i18n)

    @property
    def asked_after(self) -> tuple[Exercise, ...]:
        """The exercises no ``{{exercise: ...}}`` places in the text: asked after the whole lesson."""
        placed = {b.text for b in self.blocks if b.kind == "exercise"}
        return tuple(e for e in self.exercises if e.id not in placed)

    def markdown(self) -> str:
        """The lesson as Markdown with $$ math $$ (a notebook shows it with IPython.display.Markdown)."""
        return to_markdown(f"{self.number}. {self.title}", self.blocks, self.language)


@stored("lessons.catalog", ("lessons", "dynamics"))
def catalog(language: str = DEFAULT) -> tuple[Lesson, ...]:
    """The lessons in the course's order, equations rendered (about a second the first time; cached),
    in ``language`` (``lessons.editions``; pass it positionally: ``catalog("fr")``)."""
    return tuple(
        Lesson(
            src.id,
            src.number,
            src.title,
            src.source,
            render(src, language),
            src.scene,
            src.exercises,
            src.controls,
            language,
        )
        for src in editions(language)
    )


def lesson(lesson_id: str, language: str = DEFAULT) -> Lesson:
    """The lesson of that id (in ``language``)."""
    for item in catalog(language):
        if item.id == lesson_id:
            return item
    raise KeyError(f"unknown lesson {lesson_id!r}; known: {', '.join(x.id for x in catalog())}")


def warm() -> None:
    """Render every lesson and prepare every exercise's checks now (answer key, solution: a few
    seconds), e.g. when the server starts, so that no student waits for the first check of an exercise."""
    for item in catalog():
        for ex in item.exercises:
            prepared(ex.id)


def validate() -> list[str]:
    """Every problem of the content, for a teacher who edited it (empty when all is well).

    Each lesson renders and shows no exercise's answer before asking it (``lessons.spoilers``); each
    exercise's answer resolves, its solution and its ``equivalent`` forms
    are accepted, every mistake it lists changes the answer, every written-out wrong answer is wrong
    and gets its own hint.
    """
    problems: list[str] = []
    try:
        sources = lesson_sources()
    except ContentError as err:
        return [str(err)]
    from .lecture_presets import presets  # they render like lessons: checked with them

    try:
        presets()
    except ContentError as err:
        problems.append(str(err))
    from .teaching import problems as teaching_problems  # the sections for the teacher, beside the lessons

    problems += teaching_problems()
    problems += edition_problems()
    hints = mistake_hints()
    for name in rules():
        if name not in hints:
            problems.append(f"mistakes.toml: no hint for mistake {name!r}")
    for src in sources:
        try:
            render(src)
        except ContentError as err:
            problems.append(str(err))
        if len(src.exercises) < 2:
            problems.append(f"{src.file}: a lesson needs at least two exercises")
        for ex in src.exercises:
            problems += _exercise_problems(ex, f"{src.file} {ex.id}")
        try:
            problems += [spoiler.message(src.file) for spoiler in spoilers(src)]
        except Exception as err:  # an answer that does not resolve: reported with its exercise above
            problems.append(f"{src.file}: answers not compared with the equations: {err}")
    return problems


def edition_problems() -> list[str]:
    """Each French or German lesson file that is missing or does not fit its English lesson
    (``lessons.editions``: the same texts, directives and numbers); each renders."""
    problems: list[str] = []
    for language in LANGUAGES[1:]:
        for english in lesson_sources():
            where = f"{language}/{english.file}"
            text = edition_text(language, english.file)
            if text is None:
                problems.append(f"{where}: missing (the lesson is shown in English on {language} pages)")
                continue
            try:
                edition = parse_edition(english, text, where)
                render(edition)
            except ContentError as err:
                problems.append(str(err))
                continue
            if numbers(edition.body) != numbers(english.body):
                problems.append(f"{where}: its numbers differ from the English lesson's")
    return problems


def _exercise_problems(ex: Exercise, where: str) -> list[str]:
    unknown = [m for m in ex.mistakes if m not in rules()]
    if unknown:
        return [f"{where}: unknown mistakes {unknown}; known: {', '.join(rules())}"]
    problems: list[str] = []
    overridable = set(ex.mistakes) | set(GENERIC) | {w.name for w in ex.wrong}
    for name, _ in ex.hints:
        if name not in overridable:
            problems.append(f"{where}: hints.{name} is for a mistake the exercise does not list")
    try:
        key = answer_key(ex.id)
    except Exception as err:  # a teacher's typo in an answer: report it, go on with the rest
        return [*problems, f"{where}: the answer does not resolve: {err}"]
    for name in key.skipped:
        if name.startswith("wrong answer"):
            problems.append(f"{where}: {name}")
        else:
            problems.append(f"{where}: mistake {name!r} does not change this answer: remove it")
    for text in (solution(ex.id).text, *ex.equivalent):
        r = check(ex.id, text)
        if not r.ok:
            problems.append(f"{where}: {text!r} should be accepted, got {r.kind}: {r.message}")
    if not ex.equivalent:
        problems.append(f"{where}: give at least one equivalent form a student might type")
    for w in ex.wrong:
        r = check(ex.id, w.text)
        if r.ok or r.message != w.hint:
            problems.append(f"{where}: wrong answer {w.text!r} gets {r.kind}: {r.message!r}")
    return problems
