"""A student's variant: the arm's parameters and state drawn from the set's key, and its right numbers.

Every value is drawn by ``keys.uniform`` from (set key, student, draw, attempt, name), in a physically
sensible range (``RANGES``, a set's ``[draw]`` overrides it), and rounded to the digits shown, so that the
numbers a student computes with are exactly those the right answer is computed from. The inertial
parameters are drawn as a real link is made: a mass m, its centre at c·l from the joint and a radius of
gyration k·l about it, so mx = m c l and zz = m (c² + k²) l² ≥ mx²/m: every variant passes the
physical-consistency test (``dynamics.model.consistency``). The right numbers come from ``dynamics`` (``idm``,
``breakdown``, ``inertia_matrix``...), never from a formula typed here. A draw whose asked number is
small beside what it usually is for that arm (a torque that nearly cancels, where a relative tolerance
means nothing) is drawn again (the attempt counter), the same way for everyone who draws it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cache

import numpy as np

from dynamics import PARTS, Params, breakdown, inertia_matrix, kinetic_energy, potential_energy

from . import keys
from .sets import QUANTITY, HomeworkSet, SetExercise

# Where each value is drawn (SI; c, k: fractions of the link's length). Speeds: their magnitude, the
# sign drawn apart, so that no joint is at rest (where sgn(θ̇) = 0 makes Coulomb friction vanish).
RANGES: dict[str, tuple[float, float]] = {
    "q1": (-math.pi, math.pi),
    "q2": (-math.pi, math.pi),
    "qd1": (0.5, 3.0),
    "qd2": (0.5, 3.0),
    "qdd1": (-5.0, 5.0),
    "qdd2": (-5.0, 5.0),
    "l1": (0.2, 0.5),
    "l2": (0.15, 0.45),
    "m1": (0.3, 2.0),
    "m2": (0.2, 1.5),
    "c1": (0.3, 0.7),
    "c2": (0.3, 0.7),
    "k1": (0.15, 0.4),
    "k2": (0.15, 0.4),
    "n1": (10, 100),
    "n2": (10, 100),
    "Ia1": (5e-7, 5e-6),
    "Ia2": (5e-7, 5e-6),
    "Fs1": (0.02, 0.2),
    "Fs2": (0.02, 0.2),
    "o1": (-0.02, 0.02),
    "o2": (-0.02, 0.02),
    "Fv1": (0.01, 0.08),
    "Fv2": (0.01, 0.08),
}
G = 9.81  # m/s², not drawn
DIGITS = 3  # significant digits of every value shown
STATE = ("q1", "q2", "qd1", "qd2", "qdd1", "qdd2")
# Every name a variant has a value for, in the glossary's order: the state, then dynamics.Params' fields.
PARAM_NAMES: tuple[str, ...] = tuple(f.name for f in fields(Params))
VALUE_NAMES: tuple[str, ...] = STATE + PARAM_NAMES
SMALL = 0.05  # a number below this share of its RMS over the arm's states is drawn again
ATTEMPTS = 20


def shown(x: float) -> float:
    """``x`` rounded to the digits a sheet shows."""
    return float(f"{x:.{DIGITS}g}")


@dataclass(frozen=True)
class Arm:
    """One drawn arm and state: every value by dynamics' name (SI), and the ``Params`` made of them."""

    values: tuple[tuple[str, float], ...]
    params: Params

    def value(self, name: str) -> float:
        return dict(self.values)[name]

    @property
    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        v = dict(self.values)
        return tuple(np.array([v[f"{n}1"], v[f"{n}2"]]) for n in ("q", "qd", "qdd"))  # type: ignore[return-value]


def draw_arm(
    key: bytes, student: str, draw: str, attempt: int, ranges: dict[str, tuple[float, float]]
) -> Arm:
    """The arm of (key, student, draw, attempt): deterministic, rounded as shown."""

    def u(name: str) -> float:
        lo, hi = ranges[name]
        return lo + (hi - lo) * keys.uniform(key, student, draw, attempt, name)

    v: dict[str, float] = {}
    for j in ("1", "2"):
        v["q" + j] = round(u("q" + j), 3)
        sign = 1.0 if keys.uniform(key, student, draw, attempt, "sign qd" + j) < 0.5 else -1.0
        v["qd" + j] = sign * shown(u("qd" + j))
        v["qdd" + j] = shown(u("qdd" + j))
    l1, l2 = shown(u("l1")), shown(u("l2"))
    p: dict[str, float] = {"l1": l1, "l2": l2, "g": G}
    for j, length in (("1", l1), ("2", l2)):
        m, c, k = shown(u("m" + j)), u("c" + j) * length, u("k" + j) * length
        p |= {"m" + j: m, "mx" + j: shown(m * c), "zz" + j: shown(m * (c * c + k * k))}
        p |= {"n" + j: float(round(u("n" + j))), "Ia" + j: shown(u("Ia" + j))}
        p |= {f + j: shown(u(f + j)) for f in ("Fs", "o", "Fv")}
    params = Params(**p)  # validated: a drawn arm that could not exist raises here, never silently
    v |= {n: getattr(params, n) for n in PARAM_NAMES}  # (as_dict would deep-copy)
    return Arm(tuple((n, v[n]) for n in VALUE_NAMES), params)


def quantity(hs: HomeworkSet, arm_or_states: Arm | tuple, quantity_text: str, joint: int = 1) -> np.ndarray:
    """The number (or numbers, over many states) that ``quantity_text`` names, from dynamics."""
    m = QUANTITY.match(quantity_text)
    if m is None:
        raise ValueError(f"unknown quantity {quantity_text!r}")
    name = m["name"]
    index = [joint if i == "j" else int(i) for i in (m["index"] or "").split(",") if i]
    if isinstance(arm_or_states, Arm):
        (q, qd, qdd), p = arm_or_states.state, arm_or_states.params
    else:
        q, qd, qdd, p = arm_or_states
    if name == "U":
        return np.asarray(potential_energy(q, p, gravity=hs.gravity))
    if name == "E":
        return np.asarray(kinetic_energy(q, qd, p))
    if name == "H":
        return inertia_matrix(q, p)[..., index[0] - 1, index[1] - 1]
    parts = breakdown(q, qd, qdd, p, gravity=hs.gravity, friction=hs.friction)
    out = np.sum([parts[k] for k in PARTS], axis=0) if name == "Gamma" else parts[name]
    return out[..., index[0] - 1]


def numbers(hs: HomeworkSet, states: tuple, asked: list[tuple[str, int]]) -> list[np.ndarray]:
    """The numbers of several quantities at the same states and parameters, with one call of each
    dynamics function they need (the breakdown once for Γ and its parts, H once)."""
    q, qd, qdd, p = states
    found: dict[str, np.ndarray] = {}
    out = []
    for text, joint in asked:
        m = QUANTITY.match(text)
        name = m["name"] if m else ""
        if name in ("U", "E") or not m:
            out.append(quantity(hs, states, text, joint))
            continue
        if name == "H" and "H" not in found:
            found["H"] = inertia_matrix(q, p)
        elif name != "H" and "parts" not in found:
            parts = breakdown(q, qd, qdd, p, gravity=hs.gravity, friction=hs.friction)
            found["parts"] = np.stack(
                [np.sum([parts[k] for k in PARTS], axis=0), *(parts[k] for k in PARTS)], axis=-2
            )
        index = [joint if i == "j" else int(i) for i in (m["index"] or "").split(",") if i]
        if name == "H":
            out.append(found["H"][..., index[0] - 1, index[1] - 1])
        else:
            row = 0 if name == "Gamma" else 1 + PARTS.index(name)
            out.append(found["parts"][..., row, index[0] - 1])
    return out


@cache
def _grid(n: int = 64) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fixed states spread over the ranges, to know what a number usually is for an arm."""
    t = (np.arange(n)[:, None] * np.array([0.618034, 0.414214, 0.732051, 0.236068, 0.302776, 0.645751])) % 1
    q = -math.pi + 2 * math.pi * t[:, :2]
    qd = (0.5 + 2.5 * t[:, 2:4]) * np.where(np.arange(n)[:, None] % 2, 1.0, -1.0)
    qdd = -5.0 + 10.0 * t[:, 4:]
    return q, qd, qdd


def _well_posed(hs: HomeworkSet, arm: Arm, asked: list[tuple[SetExercise, int]]) -> bool:
    what = [(ex.quantity, joint) for ex, joint in asked]
    here = numbers(hs, (*arm.state, arm.params), what)
    over = numbers(hs, (*_grid(), arm.params), what)
    return all(abs(float(x)) >= SMALL * np.sqrt(np.mean(y**2)) for x, y in zip(here, over, strict=True))


@dataclass(frozen=True)
class Asked:
    """One exercise as one student gets it."""

    exercise: SetExercise
    prompt: str
    values: tuple[tuple[str, float], ...]  # the values it uses, by name (SI); empty for a formula
    arm: Arm | None
    joint: int = 1
    lesson: str = ""  # a formula: the lesson exercise drawn
    answer: float = math.nan  # a number: the right one

    def to_dict(self) -> dict:
        return {"id": self.exercise.id, "prompt": self.prompt, "values": dict(self.values)}


@dataclass(frozen=True)
class Variant:
    set: str
    student: str
    asked: tuple[Asked, ...]

    def get(self, exercise_id: str) -> Asked:
        for a in self.asked:
            if a.exercise.id == exercise_id:
                return a
        raise KeyError(exercise_id)

    def to_dict(self) -> dict:
        return {"student": self.student, "set": self.set, "exercises": [a.to_dict() for a in self.asked]}


def _joint(key: bytes, student: str, ex: SetExercise) -> int:
    return 1 + int(keys.uniform(key, student, ex.id, 0, "joint") * 2)


def variant(hs: HomeworkSet, key: bytes, student: str) -> Variant:
    """The variant of ``student`` (an id, checked) for the set ``hs`` drawn with the set's key."""
    student = keys.check_student(student)
    ranges = RANGES | dict(hs.ranges)
    groups: dict[str, list[tuple[SetExercise, int]]] = {}
    for ex in hs.exercises:
        if ex.numeric:
            groups.setdefault(ex.draw, []).append((ex, _joint(key, student, ex)))
    arms: dict[str, Arm] = {}
    for draw, asked in groups.items():
        arm = draw_arm(key, student, draw, 0, ranges)
        for attempt in range(1, ATTEMPTS):
            if _well_posed(hs, arm, asked):
                break
            arm = draw_arm(key, student, draw, attempt, ranges)
        arms[draw] = arm
    answers: dict[str, float] = {}
    for draw, asked in groups.items():
        arm = arms[draw]
        got = numbers(hs, (*arm.state, arm.params), [(ex.quantity, joint) for ex, joint in asked])
        answers |= {ex.id: float(x) for (ex, _), x in zip(asked, got, strict=True)}
    out = []
    for ex in hs.exercises:
        joint = _joint(key, student, ex)
        if not ex.numeric:
            pick = ex.lessons[int(keys.uniform(key, student, ex.id, 0, "lesson") * len(ex.lessons))]
            out.append(Asked(ex, ex.prompt.replace("{j}", str(joint)), (), None, joint, pick))
            continue
        arm = arms[ex.draw]
        names = _names(ex.values, joint)
        values = tuple((n, x) for n, x in arm.values if n in names)
        out.append(Asked(ex, ex.prompt.replace("{j}", str(joint)), values, arm, joint, "", answers[ex.id]))
    return Variant(hs.name, student, tuple(out))


def _names(values: tuple[str, ...], joint: int) -> set[str]:
    return {n.replace("j", str(joint)) if n.endswith("j") else n for n in values}


def depends(hs: HomeworkSet, quantity_text: str, joint: int = 1) -> set[str]:
    """The names ``quantity_text`` changes with, found numerically on a drawn arm: what ``values`` must
    list (``lessons.homework.validate`` holds each exercise's list to it)."""
    arm = draw_arm(b"depends", "check", "check", 0, RANGES | dict(hs.ranges))
    base = float(quantity(hs, arm, quantity_text, joint))
    found = set()
    for name in VALUE_NAMES:
        values = dict(arm.values)
        values[name] = values[name] * 1.001 + 1e-3
        p = Params(**{n: values[n] for n in PARAM_NAMES})
        moved = Arm(tuple(values.items()), p)
        if abs(float(quantity(hs, moved, quantity_text, joint)) - base) > 1e-9 * max(abs(base), 1e-12):
            found.add(name)
    return found
