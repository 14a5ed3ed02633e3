"""The lessons in French and German: one file per lesson and language beside the English one.

``content/fr/02-potential.md`` is the French edition of ``content/02-potential.md``. The English file's
front matter is the lesson's one front matter: the scene, the exercises' answers, accepted names,
mistakes and settings are shared by every language. An edition holds only the texts, in a front matter
of the same shape, then the lesson's prose::

    +++
    title = "Hauteurs de G1 et G2, et l'énergie potentielle U"
    source = "§2.2, éq. (5)-(6)"
    [scene]
    caption = "…"
    [exercise.zG2]                 # the exercise's id in the English file
    prompt = "…"
    hint = "…"
    hints = { sign = "…" }         # the same keys as the English [exercise.hints]
    wrong = ["…"]                  # the hints of its [[exercise.wrong]], in their order
    [[control]]                    # as many as the English file, in its order
    title = "…"
    caption = "…"
    +++
    The prose, with the same {{eq: …}}, {{exercise: …}}… directives in the same order, and the same numbers.

An edition that misses a text, has one too many, or a body that drops a directive is refused with the
file and the key named (``tests/test_lessons_editions.py`` holds every edition to it).
"""

from __future__ import annotations

import logging
import re
from collections import Counter
from dataclasses import replace
from functools import cache
from importlib import resources

from .content import (
    ContentError,
    ControlSetup,
    Exercise,
    LessonSource,
    WrongAnswer,
    front_matter,
    lesson_sources,
)
from .i18n import CLOSE, DEFAULT, LANGUAGES, OPEN, PSEUDO

log = logging.getLogger(__name__)
DIRECTIVE = re.compile(r"\{\{.*?\}\}", re.S)
NUMBER = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?![\w])")


def directives(text: str) -> list[str]:
    """The ``{{…}}`` directives of a lesson's prose, in order (whitespace inside them normalised)."""
    return [" ".join(d.split()) for d in DIRECTIVE.findall(text)]


def numbers(text: str) -> Counter[str]:
    """The numbers written in a text outside its directives (how many times each)."""
    return Counter(NUMBER.findall(DIRECTIVE.sub(" ", text)))


def _text(table: dict, key: str, where: str, required: bool = True) -> str | None:
    value = table.get(key)
    if value is None:
        if required:
            raise ContentError(f"{where}: {key!r} is missing")
        return None
    if not isinstance(value, str) or not value.strip():
        raise ContentError(f"{where}: {key!r} must be a non-empty text")
    return value


def _only(table: dict, keys: set[str], where: str) -> None:
    extra = set(table) - keys
    if extra:
        raise ContentError(
            f"{where}: keys {sorted(extra)} are not texts of the English lesson; known: {sorted(keys)}"
        )


def _exercise(ex: Exercise, table: object, where: str) -> Exercise:
    if not isinstance(table, dict):
        raise ContentError(f"{where}: must be a table of texts")
    _only(table, {"prompt", "hint", "hints", "wrong"}, where)
    hints = table.get("hints", {})
    if not isinstance(hints, dict) or set(hints) != {k for k, _ in ex.hints}:
        raise ContentError(f"{where}.hints: give exactly the keys {sorted(k for k, _ in ex.hints)}")
    wrong = table.get("wrong", [])
    if (
        not isinstance(wrong, list)
        or len(wrong) != len(ex.wrong)
        or not all(isinstance(w, str) and w.strip() for w in wrong)
    ):
        raise ContentError(
            f"{where}.wrong: give the {len(ex.wrong)} hint(s) of the English [[exercise.wrong]], in order"
        )
    for key in hints:
        _text(hints, key, f"{where}.hints")
    return replace(
        ex,
        prompt=_text(table, "prompt", where) or ex.prompt,
        hint=_text(table, "hint", where) or ex.hint,
        hints=tuple((k, str(hints[k])) for k, _ in ex.hints),
        wrong=tuple(WrongAnswer(w.text, str(h), w.name) for w, h in zip(ex.wrong, wrong, strict=True)),
    )


def _controls(controls: tuple[ControlSetup, ...], tables: object, where: str) -> tuple[ControlSetup, ...]:
    if not isinstance(tables, list) or len(tables) != len(controls):
        raise ContentError(f"{where}: give the {len(controls)} [[control]] of the English lesson, in order")
    out = []
    for i, (control, table) in enumerate(zip(controls, tables, strict=True)):
        here = f"{where} {i + 1}"
        if not isinstance(table, dict):
            raise ContentError(f"{here}: must be a table of texts")
        _only(table, {"title", "caption"}, here)
        changes = {"title": _text(table, "title", here)}
        if control.caption:
            changes["caption"] = _text(table, "caption", here)
        elif "caption" in table:
            raise ContentError(f"{here}: the English [[control]] has no caption")
        out.append(replace(control, **changes))
    return tuple(out)


def parse_edition(english: LessonSource, text: str, filename: str) -> LessonSource:
    """``english`` with the texts of its edition ``text`` (the file ``filename``)."""
    meta, body = front_matter(text, filename)
    _only(meta, {"title", "source", "scene", "exercise", "control"}, filename)
    scene = meta.get("scene", {})
    if not isinstance(scene, dict):
        raise ContentError(f"{filename} [scene]: must be a table")
    _only(scene, {"caption"}, f"{filename} [scene]")
    tables = meta.get("exercise", {})
    if not isinstance(tables, dict):
        raise ContentError(f"{filename}: exercises are tables [exercise.ID] (ID as in the English file)")
    short = {ex.id.split(".", 1)[1]: ex for ex in english.exercises}
    if set(tables) != set(short):
        missing, extra = sorted(set(short) - set(tables)), sorted(set(tables) - set(short))
        raise ContentError(f"{filename}: exercises missing {missing}, unknown {extra}")
    exercises = tuple(_exercise(ex, tables[key], f"{filename} [exercise.{key}]") for key, ex in short.items())
    caption = _text(scene, "caption", f"{filename} [scene]", required=bool(english.scene.caption))
    body = body.strip("\n")
    if directives(body) != directives(english.body):
        why = _first_difference(directives(english.body), directives(body))
        raise ContentError(f"{filename}: its directives differ from the English lesson's: {why}")
    return replace(
        english,
        title=_text(meta, "title", filename) or english.title,
        source=str(meta.get("source", english.source)),
        body=body,
        scene=replace(english.scene, caption=caption) if caption else english.scene,
        exercises=exercises,
        controls=_controls(english.controls, meta.get("control", []), f"{filename} [[control]]")
        if english.controls
        else english.controls,
    )


def _first_difference(english: list[str], edition: list[str]) -> str:
    for i, (a, b) in enumerate(zip(english, edition, strict=False)):
        if a != b:
            return f"directive {i + 1} is {b!r} where the English one is {a!r}"
    return f"{len(edition)} directives where the English lesson has {len(english)}"


def edition_text(language: str, filename: str) -> str | None:
    """The text of the edition file, or None when there is none."""
    entry = resources.files("lessons") / "content" / language / filename
    return entry.read_text(encoding="utf-8") if entry.is_file() else None


def _pseudo(text: str) -> str:
    return f"{OPEN}{text}{CLOSE}" if text.strip() else text


_MARK = re.compile(r"^(\s*(?:#+|[-*+]|\d+\.|>)?\s*)(.*)$")


def _pseudo_line(line: str) -> str:
    if not line.strip() or line.lstrip().startswith("{{"):
        return line
    if line.lstrip().startswith("|"):  # a table row: each cell (a separator row has no words)
        return "|".join(_pseudo(c) if re.search(r"[A-Za-z]", c) else c for c in line.split("|"))
    lead, rest = _MARK.match(line).groups()  # type: ignore[union-attr]
    return lead + _pseudo(rest)


def _pseudo_exercise(ex: Exercise) -> Exercise:
    hints = tuple((k, _pseudo(v)) for k, v in ex.hints)
    wrong = tuple(replace(w, hint=_pseudo(w.hint)) for w in ex.wrong)
    return replace(ex, prompt=_pseudo(ex.prompt), hint=_pseudo(ex.hint), hints=hints, wrong=wrong)


def pseudo_edition(english: LessonSource) -> LessonSource:
    """``english`` with every text as ⟦text⟧ (lessons.i18n.PSEUDO): a test that builds the page in the
    pseudo-language sees the lessons' texts as translated, and the texts the code adds as not."""
    return replace(
        english,
        title=_pseudo(english.title),
        body="\n".join(_pseudo_line(line) for line in english.body.splitlines()),
        scene=replace(english.scene, caption=_pseudo(english.scene.caption)),
        exercises=tuple(_pseudo_exercise(ex) for ex in english.exercises),
        controls=tuple(
            replace(c, title=_pseudo(c.title), caption=_pseudo(c.caption)) for c in english.controls
        ),
    )


def _in_language(lesson: LessonSource, language: str) -> LessonSource:
    """The lesson with its exercises knowing their language (``Exercise.names_help`` is said in it)."""
    return replace(lesson, exercises=tuple(replace(ex, language=language) for ex in lesson.exercises))


@cache
def editions(language: str) -> tuple[LessonSource, ...]:
    """Every lesson in ``language`` (a lesson without an edition stays English, and says so in the log)."""
    if language == PSEUDO:
        return tuple(_in_language(pseudo_edition(src), PSEUDO) for src in lesson_sources())
    if language == DEFAULT or language not in LANGUAGES:
        return lesson_sources()
    out, missing = [], []
    for english in lesson_sources():
        text = edition_text(language, english.file)
        if text is None:
            missing.append(english.file)
            out.append(_in_language(english, language))
        else:
            out.append(_in_language(parse_edition(english, text, f"{language}/{english.file}"), language))
    if missing:
        log.warning("no %s edition of %s: shown in English", language, ", ".join(missing))
    return tuple(out)


@cache
def exercise_in(exercise_id: str, language: str) -> Exercise:
    """The exercise of that id with its texts in ``language``."""
    for lesson in editions(language):
        for ex in lesson.exercises:
            if ex.id == exercise_id:
                return ex
    raise KeyError(f"unknown exercise {exercise_id!r}")
