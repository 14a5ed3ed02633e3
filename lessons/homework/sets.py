"""A homework set as a teacher writes it: a TOML file listing exercises (``sets/torques.toml`` is one).

::

    name = "torques"                  # what the code and the submissions name the set by
    title = "..."
    tolerance = 1e-3                  # numbers: accepted within this relative error (said on the page)
    follow_through = 0.5              # the credit of an answer right given the student's own earlier slip
    gravity = true                    # vertical plane; friction = true: eq. (24)'s friction
    [draw]                            # optional: a range per drawn value (SI), over the defaults of
    m2 = [0.2, 1.0]                   # lessons.homework.variant.RANGES
    [[exercise]]
    id = "torques.gamma1"
    quantity = "Gamma[1]"             # what dynamics computes: Gamma, inertial, coriolis, gravity,
    prompt = "..."                    # friction [joint], H[i,j], U, E; a "j" in place of the joint
    values = ["q1", "q2", ...]        # draws the joint; every value it uses, by dynamics' names
    hint = "..."                      # shown on request
    draw = "arm"                      # exercises with the same draw share one arm (default: their id)
    follows = ["torques.H11"]         # earlier answers a follow-through may put in place of the right
    [[exercise]]                      # a formula: a lesson's exercise (or one drawn of several),
    id = "derivation.U"               # checked as the lesson checks it
    lesson = "potential.U"            # or lessons = ["idm.gravity1", ...] to draw one per student
    follows = "U_of_zG2"              # a follow-through rule of lessons.homework.follow

Loading reads text only (no sympy); every mistake is reported with the file and the field.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

from .keys import SET_NAME, HomeworkError

QUANTITY = re.compile(
    r"^(?P<name>Gamma|inertial|coriolis|gravity|friction|H|U|E)(?:\[(?P<index>[12j](?:,[12j])?)\])?$"
)
_EX_ID = re.compile(r"^[a-z0-9][a-z0-9_-]*\.[A-Za-z0-9][A-Za-z0-9_-]*$")
_VECTORS = ("Gamma", "inertial", "coriolis", "gravity", "friction")


@dataclass(frozen=True)
class SetExercise:
    """One exercise of a set: a number of the variant's arm (``quantity``) or a lesson's formula."""

    id: str
    prompt: str
    quantity: str = ""  # numeric exercises
    values: tuple[str, ...] = ()
    draw: str = ""
    lessons: tuple[str, ...] = ()  # formula exercises: the lesson exercise, or those one is drawn from
    follows: tuple[str, ...] = ()  # numeric: earlier exercises' ids; formula: one rule's name
    points: float = 1.0
    hint: str = ""

    @property
    def numeric(self) -> bool:
        return bool(self.quantity)


@dataclass(frozen=True)
class HomeworkSet:
    name: str
    title: str
    exercises: tuple[SetExercise, ...]
    tolerance: float = 1e-3
    follow_through: float = 0.5
    gravity: bool = True
    friction: bool = True
    ranges: tuple[tuple[str, tuple[float, float]], ...] = ()
    source: str = ""

    def exercise(self, exercise_id: str) -> SetExercise:
        for ex in self.exercises:
            if ex.id == exercise_id:
                return ex
        raise KeyError(exercise_id)

    @property
    def ids(self) -> tuple[str, ...]:
        return tuple(ex.id for ex in self.exercises)


def builtin_names() -> tuple[str, ...]:
    folder = resources.files(__name__.rpartition(".")[0]) / "sets"
    return tuple(sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml")))


def load(name_or_path: str) -> HomeworkSet:
    """A built-in set by name (``torques``), or a teacher's set from its file."""
    if SET_NAME.match(name_or_path) and name_or_path in builtin_names():
        text = (resources.files(__name__.rpartition(".")[0]) / "sets" / f"{name_or_path}.toml").read_text(
            encoding="utf-8"
        )
        return parse_set(text, f"lessons/homework/sets/{name_or_path}.toml")
    path = Path(name_or_path)
    if not path.is_file():
        known = ", ".join(builtin_names())
        raise HomeworkError(f"no homework set {name_or_path!r}: give a built-in one ({known}) or a TOML file")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise HomeworkError(f"cannot read the set {path}: {err}") from None
    return parse_set(text, str(path))


def parse_set(text: str, source: str = "<set>") -> HomeworkSet:
    """A set from its TOML text; HomeworkError naming the file and the field for every problem."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise HomeworkError(f"{source}: not valid TOML: {err}") from None
    problems: list[str] = []
    name = data.get("name")
    if not isinstance(name, str) or not SET_NAME.match(name):
        problems.append("name: 1 to 40 lower-case letters, digits, - and _")
        name = "set"
    tolerance = _number(data, "tolerance", 1e-3, problems, 1e-9, 0.5)
    credit = _number(data, "follow_through", 0.5, problems, 0.0, 1.0)
    ranges = []
    for key, pair in dict(data.get("draw", {})).items():
        if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(v, int | float) for v in pair)):
            problems.append(f"draw.{key}: a range [low, high]")
        elif not pair[0] <= pair[1]:
            problems.append(f"draw.{key}: low must not exceed high")
        else:
            ranges.append((str(key), (float(pair[0]), float(pair[1]))))
    exercises: list[SetExercise] = []
    for i, raw in enumerate(data.get("exercise", [])):
        where = f"exercise {i + 1}"
        try:
            exercises.append(_exercise(raw, where))
        except HomeworkError as err:
            problems.append(str(err))
    if not exercises:
        problems.append("no [[exercise]]")
    ids = [ex.id for ex in exercises]
    for ex in exercises:
        if ids.count(ex.id) > 1:
            problems.append(f"{ex.id}: the id is used twice")
        if ex.numeric:
            later = ids[ids.index(ex.id) :]
            problems += [
                f"{ex.id}: follows {f!r}, not an earlier exercise"
                for f in ex.follows
                if f not in ids or f in later
            ]
    if problems:
        raise HomeworkError(f"{source}: " + "; ".join(dict.fromkeys(problems)))
    known = {"name", "title", "tolerance", "follow_through", "gravity", "friction", "draw", "exercise"}
    if set(data) - known:
        raise HomeworkError(f"{source}: unknown key(s) {', '.join(sorted(set(data) - known))}")
    return HomeworkSet(
        name,
        str(data.get("title", name)),
        tuple(exercises),
        tolerance,
        credit,
        bool(data.get("gravity", True)),
        bool(data.get("friction", True)),
        tuple(ranges),
        source,
    )


def _number(
    data: dict[str, Any], key: str, default: float, problems: list[str], lo: float, hi: float
) -> float:
    value = data.get(key, default)
    if not isinstance(value, int | float) or isinstance(value, bool) or not lo <= value <= hi:
        problems.append(f"{key}: a number from {lo:g} to {hi:g}")
        return default
    return float(value)


def _exercise(raw: Any, where: str) -> SetExercise:
    if not isinstance(raw, dict):
        raise HomeworkError(f"{where}: a table")
    ex_id = raw.get("id")
    if not isinstance(ex_id, str) or not _EX_ID.match(ex_id):
        raise HomeworkError(f"{where}: id like 'torques.gamma1' (the set, a dot, the exercise)")
    prompt = raw.get("prompt", "")
    if not isinstance(prompt, str):
        raise HomeworkError(f"{ex_id}: prompt must be text")
    points = raw.get("points", 1.0)
    if not isinstance(points, int | float) or not 0 < points <= 100:
        raise HomeworkError(f"{ex_id}: points, a number above 0 and at most 100")
    quantity, lesson = raw.get("quantity"), raw.get("lesson")
    chosen = raw.get("lessons", [lesson] if lesson else [])
    if (quantity is None) == (not chosen):
        raise HomeworkError(f"{ex_id}: either quantity (a number) or lesson (a formula)")
    follows = raw.get("follows", [] if quantity is not None else "")
    if quantity is not None:
        if not isinstance(quantity, str) or not QUANTITY.match(quantity):
            raise HomeworkError(f"{ex_id}: quantity like Gamma[1], H[1,2], gravity[2], U")
        values = raw.get("values")
        if not isinstance(values, list) or not all(isinstance(v, str) for v in values):
            raise HomeworkError(f"{ex_id}: values, the list of the names of every value it uses")
        if not isinstance(follows, list) or not all(isinstance(f, str) for f in follows):
            raise HomeworkError(f"{ex_id}: follows, a list of earlier exercises' ids")
        draw, hint = raw.get("draw", ex_id), raw.get("hint", "")
        if not isinstance(hint, str):
            raise HomeworkError(f"{ex_id}: hint must be text")
        ex = SetExercise(ex_id, prompt, quantity, tuple(values), str(draw), (), tuple(follows), float(points))
        return replace(ex, hint=hint)
    if not isinstance(chosen, list) or not chosen or not all(isinstance(c, str) for c in chosen):
        raise HomeworkError(f"{ex_id}: lessons, a list of lesson exercises' ids")
    if not isinstance(follows, str):
        raise HomeworkError(f"{ex_id}: follows, the name of a follow-through rule (lessons.homework.follow)")
    from ..content import exercises as lesson_exercises  # text only, no sympy

    unknown = [c for c in chosen if c not in lesson_exercises()]
    if unknown:
        raise HomeworkError(f"{ex_id}: unknown lesson exercise(s) {', '.join(unknown)}")
    from .follow import RULES  # names only: the rules' maths is loaded when one is applied

    if follows and follows not in RULES:
        raise HomeworkError(f"{ex_id}: unknown follow-through rule {follows!r}; known: {', '.join(RULES)}")
    return SetExercise(ex_id, prompt, "", (), "", tuple(chosen), (follows,) if follows else (), float(points))
