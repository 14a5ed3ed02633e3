"""The lessons as a teacher writes them: one Markdown file each, ``content/NN-slug.md``, TOML front matter.

A lesson file looks like this (the order of the files is the order of the course)::

    +++
    id = "potential"
    title = "Heights of G1 and G2, and the potential energy U"
    source = "§2.2, eqs. (5)-(6)"

    [scene]                      # what the app sets with one click
    q = [30, 45]                 # degrees
    qd = [0, 0]                  # rad/s, as the app's slider
    qdd = [0, 0]                 # rad/s², as the app's slider
    gravity = true               # vertical plane
    friction = false
    watch = "gravity"            # the torque part to look at: inertial, coriolis, gravity, friction, total
    sliders = ["q1", "q2", "m2"] # the controls that matter here
    params = { m2 = 0.5 }        # overrides of dynamics.Params (SI units)
    caption = "Raise link 2 ..."

    [[exercise]]
    id = "zG2"
    prompt = "Height of G2 above O1 ..."
    quantity = "z_G2"                        # how the answer is named in messages
    answer = "{derive:zG2}"                  # a reference into dynamics (see lessons.refs), never retyped
    accept = ["q", "l1", "c2"]               # the names the student may type (q = θ1, θ2)
    hint = "Go up link 1 first ..."          # shown on request
    mistakes = ["sin_cos_swapped", "c2_from_wrong_point"]   # rules of lessons.mistakes
    equivalent = ["l1*sin(th1) + c2*sin(th1+th2)"]          # typed forms that must pass (tested)
    [exercise.hints]                         # this exercise's wording of a mistake's hint
    sin_cos_swapped = "..."
    [[exercise.wrong]]                       # a wrong answer written out, with its hint (tested)
    text = "c2*sin(theta2)"
    hint = "..."

    [[control]]                              # a set-up of the Control tab (the control lab), one button
    title = "PD alone"                       # each; every key but title is optional (the lab's default)
    controller = "pd"                        # pd, pd_gravity, pd_feedforward, computed_torque
    model = "true"                           # true, perturbed, identified
    omega = 100.0                            # rad/s, and zeta: the gains' natural frequency and damping
    percent = 20.0                           # perturbed: by how much; parameter = "all" or "Ja"...
    caption = "..."
    +++

    The explanation, in Markdown. A line holding only {{eq: derive:zG2 | z_{G_2}}} becomes a displayed
    equation; {{note: (36)}} the note's remark on that equation; {{exercise: zG2}} asks that exercise
    there (before the equation that answers it); see lessons.render for the others.

Loading reads only text (no sympy): the checker can refuse a hostile answer before any maths is loaded.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, field, fields
from functools import cache
from importlib import resources
from typing import Any, Literal

import numpy as np

from dynamics import PARTS
from dynamics.model.arrays import Array
from dynamics.model.params import Params

from .i18n import DEFAULT, translator
from .names import STATE_NAMES, SYMBOL_NAMES, Name, describe, expand_accept

WATCH: tuple[str, ...] = (*PARTS, "total")
_PARAM_FIELDS: tuple[str, ...] = tuple(f.name for f in fields(Params))
_ID = re.compile(r"^[a-z0-9][a-z0-9_-]*$")
_EX_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]*$")
_FILE = re.compile(r"^(\d\d)-([a-z0-9-]+)\.md$")


BlockKind = Literal["text", "math", "remark", "exercise"]


@dataclass(frozen=True)
class Block:
    """One block of a lesson.

    - ``text``: ``text`` is Markdown without math.
    - ``math``: ``latex`` is a displayed equation, ``label`` its number in the note ("(17)", "§2.2").
    - ``remark``: where the printed note differs from the derivation. ``text`` says what and why,
      ``label`` the equation ("(36)") or section, ``verdict`` is "slip" (the note is wrong), "extraction"
      (our copy lost a superscript or a dot) or "prose"; ``latex`` the note's printed form and
      ``derived`` the derivation's, both LaTeX (empty for prose).
    - ``exercise``: the lesson asks its exercise ``text`` (the full id) here; ``label`` is its prompt.
    """

    kind: BlockKind
    text: str = ""
    latex: str = ""
    label: str = ""
    verdict: str = ""
    derived: str = ""

    def mathml(self) -> str:
        """MathML of ``latex`` (display), for the browser."""
        return _mathml(self.latex)

    def derived_mathml(self) -> str:
        return _mathml(self.derived)


def _mathml(latex: str) -> str:
    # Here, not at the top: the printer needs sympy, and loading content must not (see the docstring).
    from dynamics.model.printing import mathml

    return mathml(latex) if latex else ""


class ContentError(ValueError):
    """A lesson file that does not follow the format; the message names the file and the field."""


@dataclass(frozen=True)
class Scene:
    """A set-up of the app that illustrates a lesson, in the units of the app's sliders: angles in
    degrees, speeds in rad/s, accelerations in rad/s².

    The app applies it as: sliders q, qd, qdd to these values; every Params field to its default, then
    ``params`` over it; the gravity (vertical plane) and friction switches; shows ``caption``, the
    controls ``sliders`` to try and the torque part ``watch`` live.
    """

    q: tuple[float, float] = (0.0, 0.0)
    qd: tuple[float, float] = (0.0, 0.0)
    qdd: tuple[float, float] = (0.0, 0.0)
    params: tuple[tuple[str, float], ...] = ()
    gravity: bool = True
    friction: bool = False
    watch: str = "total"
    sliders: tuple[str, ...] = ()
    caption: str = ""

    def to_dict(self) -> dict[str, Any]:
        """The set-up as plain JSON-ready data (the sliders' units, SI parameter overrides)."""
        return {
            "q": list(self.q),
            "qd": list(self.qd),
            "qdd": list(self.qdd),
            "params": dict(self.params),
            "gravity": self.gravity,
            "friction": self.friction,
            "watch": self.watch,
            "sliders": list(self.sliders),
            "caption": self.caption,
        }

    def parameters(self) -> Params:
        """The ``dynamics.Params`` of this scene (defaults with the overrides)."""
        return Params().replace(**dict(self.params))

    def state(self) -> tuple[Array, Array, Array]:
        """(q, qd, qdd) in SI units (rad, rad/s, rad/s²), as numpy arrays for ``dynamics``."""
        return np.radians(np.array(self.q, dtype=float)), np.array(self.qd, float), np.array(self.qdd, float)

    def as_si(self) -> dict[str, Any]:
        """The arm this scene sets, in SI units: q, qd, qdd (tuples of rad, rad/s, rad/s²), params
        (a ``dynamics.Params``), gravity, friction. What the app's arm state is made of."""

        def rad(pair: tuple[float, float]) -> tuple[float, float]:
            return (math.radians(pair[0]), math.radians(pair[1]))

        return {
            "q": rad(self.q),
            "qd": (float(self.qd[0]), float(self.qd[1])),
            "qdd": (float(self.qdd[0]), float(self.qdd[1])),
            "params": self.parameters(),
            "gravity": self.gravity,
            "friction": self.friction,
        }


@dataclass(frozen=True)
class ControlSetup:
    """A set-up of the app's Control tab that a lesson offers with one button: the control lab's knobs
    (``dynamics.lab.control.LabSettings``); what is not given keeps the lab's default."""

    title: str
    caption: str = ""
    controller: str = "computed_torque"
    model: str = "true"
    omega: float = 100.0
    zeta: float = 1.0
    friction_compensation: bool = True
    zoh_feedforward: bool = True
    percent: float = 20.0
    parameter: str = "all"
    reference: str = "fourier"
    delay: bool = False
    saturation: tuple[float, float] | None = None

    def settings(self):
        """The ``dynamics.lab.control.LabSettings`` of this set-up (raises ValueError when invalid)."""
        from dynamics.control import Controller, Hardware
        from dynamics.lab.control import LabSettings

        controller = Controller(
            self.controller,
            omega=self.omega,
            zeta=self.zeta,
            friction_compensation=self.friction_compensation,
            zoh_feedforward=self.zoh_feedforward,
        )
        hardware = Hardware(delay=self.delay, saturation=self.saturation)
        return LabSettings(
            controller=controller,
            model=self.model,
            percent=self.percent,
            parameter=self.parameter,
            reference=self.reference,
            hardware=hardware,
        )


@dataclass(frozen=True)
class WrongAnswer:
    """A wrong answer a teacher has seen, written out, and what to tell the student who types it."""

    text: str
    hint: str
    name: str = "typed"


@dataclass(frozen=True)
class Exercise:
    """One self-checked exercise: what is asked, which names the student may type, and the answer key."""

    id: str  # "lesson.exercise", unique in the course
    lesson: str
    prompt: str
    quantity: str
    answer: str
    accept: tuple[str, ...]
    hint: str
    quantity_latex: str = ""
    settings: tuple[tuple[str, float], ...] = ()
    regrouped: tuple[str, ...] = ()  # write the answer with these regrouped parameters (Ja, MXa)
    mistakes: tuple[str, ...] = ()
    hints: tuple[tuple[str, str], ...] = ()
    wrong: tuple[WrongAnswer, ...] = ()
    equivalent: tuple[str, ...] = ()
    file: str = field(default="", compare=False)
    language: str = field(default=DEFAULT, compare=False)  # of its texts (``lessons.editions``)

    @property
    def names(self) -> tuple[Name, ...]:
        """The accepted names as :class:`lessons.names.Name` records (what to type, how the note reads)."""
        return tuple(describe(n) for n in self.accept)

    @property
    def names_help(self) -> str:
        """A line to show beside the box: the names, functions and operators accepted (in the
        exercise's language; the names and functions are typed the same in every language)."""
        tr = translator(self.language)
        if not self.accept:
            return tr._("Type a number (e.g. 4).")
        names = ", ".join(n.label() for n in self.names)
        return tr._(
            "Names: {names}. Functions: sin cos tan sqrt abs sgn, pi. Powers: ^ (or **).", names=names
        )

    def hint_for(self, mistake: str, default: str) -> str:
        return dict(self.hints).get(mistake, default)


@dataclass(frozen=True)
class LessonSource:
    """A lesson as read from its file, before its equations are rendered."""

    id: str
    number: int
    title: str
    source: str
    body: str
    scene: Scene
    exercises: tuple[Exercise, ...]
    file: str
    controls: tuple[ControlSetup, ...] = ()


def _need(table: dict, key: str, kind: type | tuple, where: str, default: Any = ...) -> Any:
    if key not in table:
        if default is ...:
            raise ContentError(f"{where}: '{key}' is missing")
        return default
    value = table[key]
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
        raise ContentError(f"{where}: '{key}' must be {getattr(kind, '__name__', kind)}, got {value!r}")
    return value


def _pair(table: dict, key: str, where: str) -> tuple[float, float]:
    value = table.get(key, [0, 0])
    if (
        not isinstance(value, list)
        or len(value) != 2
        or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
    ):
        raise ContentError(f"{where}: '{key}' must be two numbers, got {value!r}")
    return (float(value[0]), float(value[1]))


def scene_from_table(table: dict, where: str) -> Scene:
    """A ``Scene`` from its TOML table (a lesson's [scene], a preset's): every key checked, by name."""
    known = {"q", "qd", "qdd", "params", "gravity", "friction", "watch", "sliders", "caption"}
    unknown = set(table) - known
    if unknown:
        raise ContentError(f"{where}: unknown scene keys {sorted(unknown)}; known: {sorted(known)}")
    params = _need(table, "params", dict, where, {})
    fields_ = _PARAM_FIELDS
    for name, value in params.items():
        if name not in fields_:
            raise ContentError(f"{where}: params.{name} is not a parameter; known: {', '.join(fields_)}")
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise ContentError(f"{where}: params.{name} must be a number")
    watch = _need(table, "watch", str, where, "total")
    if watch not in WATCH:
        raise ContentError(f"{where}: watch must be one of {', '.join(WATCH)}, got {watch!r}")
    sliders = tuple(_need(table, "sliders", list, where, []))
    for s in sliders:
        if s not in STATE_NAMES and s not in fields_:
            raise ContentError(f"{where}: slider {s!r} is neither a joint variable nor a parameter")
    scene = Scene(
        q=_pair(table, "q", where),
        qd=_pair(table, "qd", where),
        qdd=_pair(table, "qdd", where),
        params=tuple((k, float(v)) for k, v in params.items()),
        gravity=_need(table, "gravity", bool, where, True),
        friction=_need(table, "friction", bool, where, False),
        watch=watch,
        sliders=sliders,
        caption=_need(table, "caption", str, where, ""),
    )
    try:
        scene.parameters()
    except ValueError as err:
        raise ContentError(f"{where}: {err}") from None
    return scene


def _control(table: dict, where: str) -> ControlSetup:
    kinds = {f.name: f.type for f in fields(ControlSetup)}
    unknown = set(table) - set(kinds)
    if unknown:
        raise ContentError(f"{where}: unknown control keys {sorted(unknown)}; known: {sorted(kinds)}")
    values: dict[str, Any] = {"title": _need(table, "title", str, where)}
    for name in ("caption", "controller", "model", "parameter", "reference"):
        if name in table:
            values[name] = _need(table, name, str, where)
    for name in ("omega", "zeta", "percent"):
        if name in table:
            values[name] = _need(table, name, float, where)
    for name in ("friction_compensation", "zoh_feedforward", "delay"):
        if name in table:
            values[name] = _need(table, name, bool, where)
    if "saturation" in table:
        values["saturation"] = _pair(table, "saturation", where)
    setup = ControlSetup(**values)
    try:
        setup.settings()
    except ValueError as err:
        raise ContentError(f"{where}: {err}") from None
    return setup


def _exercise(table: dict, lesson: str, where: str) -> Exercise:
    known = {
        "id", "prompt", "quantity", "quantity_latex", "answer", "set", "regrouped", "accept", "hint",
        "mistakes", "hints", "wrong", "equivalent",
    }  # fmt: skip
    unknown = set(table) - known
    if unknown:
        raise ContentError(f"{where}: unknown exercise keys {sorted(unknown)}; known: {sorted(known)}")
    ex_id = _need(table, "id", str, where)
    if not _EX_ID.match(ex_id):
        raise ContentError(f"{where}: exercise id {ex_id!r} must be letters, digits, - or _")
    where = f"{where} exercise {ex_id!r}"
    try:
        accept = expand_accept(_need(table, "accept", list, where))
    except ValueError as err:
        raise ContentError(f"{where}: {err}") from None
    settings = _need(table, "set", dict, where, {})
    for name, value in settings.items():
        if name not in SYMBOL_NAMES or not isinstance(value, int | float) or isinstance(value, bool):
            raise ContentError(f"{where}: set.{name} must name a symbol and give a number")
    wrong = []
    for i, w in enumerate(_need(table, "wrong", list, where, [])):
        at = f"{where} wrong[{i}]"
        if not isinstance(w, dict):
            raise ContentError(f"{at}: must be a table with text and hint")
        wrong.append(
            WrongAnswer(
                _need(w, "text", str, at), _need(w, "hint", str, at), _need(w, "name", str, at, "typed")
            )
        )
    hints = _need(table, "hints", dict, where, {})
    for name, text in hints.items():
        if not isinstance(text, str):
            raise ContentError(f"{where}: hints.{name} must be text")
    equivalent = _need(table, "equivalent", list, where, [])
    if not all(isinstance(e, str) for e in equivalent):
        raise ContentError(f"{where}: equivalent must be a list of typed answers")
    mistakes = _need(table, "mistakes", list, where, [])
    regrouped = tuple(_need(table, "regrouped", list, where, []))
    if not set(regrouped) <= {"Ja", "MXa"}:
        raise ContentError(f"{where}: regrouped may list Ja and MXa only")
    return Exercise(
        id=f"{lesson}.{ex_id}",
        lesson=lesson,
        prompt=_need(table, "prompt", str, where).strip(),
        quantity=_need(table, "quantity", str, where),
        quantity_latex=_need(table, "quantity_latex", str, where, ""),
        answer=_need(table, "answer", str, where),
        accept=accept,
        hint=_need(table, "hint", str, where).strip(),
        settings=tuple((k, float(v)) for k, v in settings.items()),
        regrouped=regrouped,
        mistakes=tuple(mistakes),
        hints=tuple(hints.items()),
        wrong=tuple(wrong),
        equivalent=tuple(equivalent),
        file=where.split(":")[0],
    )


def front_matter(text: str, filename: str) -> tuple[dict, str]:
    """A content file's TOML front matter (between ``+++`` lines, first in the file) and the text after it."""
    parts = re.split(r"^\+\+\+[ \t]*$", text, maxsplit=2, flags=re.M)
    if len(parts) != 3 or parts[0].strip():
        raise ContentError(f"{filename}: the file must start with TOML front matter between '+++' lines")
    try:
        meta = tomllib.loads(parts[1])
    except tomllib.TOMLDecodeError as err:
        raise ContentError(f"{filename}: front matter is not valid TOML: {err}") from None
    return meta, parts[2]


def parse_lesson(text: str, filename: str) -> LessonSource:
    """One lesson file (front matter between ``+++`` lines, then Markdown)."""
    m = _FILE.match(filename)
    if not m:
        raise ContentError(f"{filename}: lesson files are named NN-slug.md (two digits, a dash, a slug)")
    meta, body = front_matter(text, filename)
    known = {"id", "title", "source", "scene", "exercise", "control"}
    unknown = set(meta) - known
    if unknown:
        raise ContentError(f"{filename}: unknown keys {sorted(unknown)}; known: {sorted(known)}")
    lesson_id = _need(meta, "id", str, filename)
    if not _ID.match(lesson_id):
        raise ContentError(f"{filename}: id {lesson_id!r} must be lower-case letters, digits, - or _")
    exercises = tuple(
        _exercise(t, lesson_id, f"{filename}") for t in _need(meta, "exercise", list, filename, [])
    )
    return LessonSource(
        id=lesson_id,
        number=int(m.group(1)),
        title=_need(meta, "title", str, filename),
        source=_need(meta, "source", str, filename, ""),
        body=body.strip("\n"),
        scene=scene_from_table(_need(meta, "scene", dict, filename, {}), f"{filename} [scene]"),
        exercises=exercises,
        file=filename,
        controls=tuple(
            _control(t, f"{filename} [[control]] {i + 1}")
            for i, t in enumerate(_need(meta, "control", list, filename, []))
        ),
    )


@cache
def lesson_sources() -> tuple[LessonSource, ...]:
    """Every lesson file of ``lessons/content``, in the order of their numbers."""
    folder = resources.files("lessons") / "content"
    found = sorted((entry for entry in folder.iterdir() if entry.name.endswith(".md")), key=lambda e: e.name)
    out = tuple(parse_lesson(entry.read_text(encoding="utf-8"), entry.name) for entry in found)
    ids = [lesson.id for lesson in out]
    dupes = {i for i in ids if ids.count(i) > 1}
    if dupes:
        raise ContentError(f"lesson ids used twice: {sorted(dupes)}")
    ex_ids = [e.id for lesson in out for e in lesson.exercises]
    dupes = {i for i in ex_ids if ex_ids.count(i) > 1}
    if dupes:
        raise ContentError(f"exercise ids used twice: {sorted(dupes)}")
    return out


@cache
def exercises() -> dict[str, Exercise]:
    """Every exercise of the course by id, in the course's order."""
    return {e.id: e for lesson in lesson_sources() for e in lesson.exercises}


def exercise(exercise_id: str) -> Exercise:
    """The exercise of that id ("lesson.exercise"), or a KeyError that lists the known ids."""
    try:
        return exercises()[exercise_id]
    except KeyError:
        raise KeyError(f"unknown exercise {exercise_id!r}; known: {', '.join(exercises())}") from None


@cache
def mistake_hints() -> dict[str, str]:
    """The default hint of each mistake (``content/mistakes.toml``)."""
    text = (resources.files("lessons") / "content" / "mistakes.toml").read_text(encoding="utf-8")
    table = tomllib.loads(text)
    return {name: entry["hint"].strip() for name, entry in table.items()}
