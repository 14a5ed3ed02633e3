"""Questions on the torque's parts at the arm's state: which part is largest, which way each acts, and
how a part changes when a speed or a mass does. Each right choice is the numeric model's
(``dynamics.breakdown``) at the state, or at it with the one change the prompt names."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

from dynamics.model.text import N_, Text

from .base import (
    MAGNITUDE,
    SAME,
    ZERO_TORQUE,
    ConceptQuestion,
    HallState,
    Posed,
    change_word,
    newton_metres,
    posed,
    sign_word,
)

_PART_TEXT = {
    "inertial": N_("the inertial part H q̈"),
    "coriolis": N_("the Coriolis/centrifugal part C q̇"),
    "gravity": N_("the gravity part"),
    "friction": N_("the friction part"),
}
_PART_MISCONCEPTION = {
    "inertial": "inertia_dominates_always",
    "coriolis": "coriolis_dominates_always",
    "gravity": "gravity_dominates_always",
    "friction": "friction_negligible",
}
_TIE = N_("no single part: the largest two are equal within 1 %")


def _evidence(parts: dict, joint: int) -> Text:
    return Text(
        "Γ{j}: the inertial part H q̈ {inertial}, the Coriolis/centrifugal part C q̇ {coriolis}, the gravity "
        "part {gravity}, the friction part {friction}",
        j=joint + 1,
        **{n: newton_metres(parts[n][joint]) for n in _PART_TEXT},
    )


# "… of Γj: {value}" for each part, one sentence each.
_PART_OF = {
    "inertial": N_("the inertial part H q̈ of Γ{j}: {value}"),
    "coriolis": N_("the Coriolis/centrifugal part C q̇ of Γ{j}: {value}"),
    "gravity": N_("the gravity part of Γ{j}: {value}"),
    "friction": N_("the friction part of Γ{j}: {value}"),
}
_PART_CHANGE = {
    "coriolis": N_("the Coriolis/centrifugal part C q̇ of Γ{j}: {before} now, {after} after"),
    "gravity": N_("the gravity part of Γ{j}: {before} now, {after} after"),
    "friction": N_("the friction part of Γ{j}: {before} now, {after} after"),
}


def dominant_part(joint: int) -> ConceptQuestion:
    """Which part of Γj is largest. Ill-posed when the two largest are equal within 1 % (all zero
    included): then the choice 'no single part' is the right one, and otherwise it stands for
    ``no_part_dominates``."""

    def pose(state: HallState) -> Posed:
        parts = state.parts()
        sizes = sorted(((abs(float(v[joint])), n) for n, v in parts.items()), reverse=True)
        (first, name), (second, _) = sizes[0], sizes[1]
        tie = first - second <= SAME * max(first, 1e-12)
        options = [(_PART_TEXT[n], _PART_MISCONCEPTION[n]) for n in _PART_TEXT] + [
            (_TIE, "no_part_dominates")
        ]
        return posed(
            f"dominant-part-gamma{joint + 1}",
            Text("At the arm's state now, which part of Γ{j} is the largest in magnitude?", j=joint + 1),
            options,
            _TIE if tie else _PART_TEXT[name],
            _evidence(parts, joint),
        )

    return ConceptQuestion(f"dominant-part-gamma{joint + 1}", N_("the torque parts"), pose)


_SIGN_MISCONCEPTION_ZERO = {
    "coriolis": "coriolis_vanishes_for_still_joint",
    "gravity": "gravity_ignored",
    "friction": "friction_negligible",
}
_SIGN_MISCONCEPTION_NONZERO = {
    "coriolis": "coriolis_whenever_moving",
    "gravity": "gravity_in_horizontal_plane",
    "friction": "friction_at_rest_zero",
}
_SIGN_PROMPT = {
    "coriolis": N_(
        "What is the sign of the Coriolis/centrifugal part of Γ{j} now (C q̇, the torque motor {j} supplies "
        "for it)? Positive: in the direction of increasing θ{j}."
    ),
    "gravity": N_(
        "What is the sign of the gravity part of Γ{j} now (the torque motor {j} supplies to hold against "
        "gravity)? Positive: in the direction of increasing θ{j}."
    ),
    "friction": N_(
        "What is the sign of the friction part of Γ{j} now (the torque motor {j} supplies to overcome "
        "friction)? Positive: in the direction of increasing θ{j}."
    ),
}
_DIRECTION_TOPIC = {
    "coriolis": N_("coriolis direction"),
    "gravity": N_("gravity direction"),
    "friction": N_("friction direction"),
}


def direction(part: str, joint: int) -> ConceptQuestion:
    """The sign of one part of Γj: of the torque the motor supplies for it (gravity's own torque on the
    link is the opposite, which the prompt avoids by naming Γ's part). Ill-posed when that part is zero
    (a joint at rest, the horizontal plane, friction off): 'zero' is a choice, the right one there."""
    qid = f"{part}-direction-joint{joint + 1}"

    def pose(state: HallState) -> Posed:
        value = float(state.parts()[part][joint])
        right = sign_word(value)
        options = [
            (N_("positive"), "sign"),
            (N_("negative"), "sign"),
            (N_("zero"), _SIGN_MISCONCEPTION_ZERO[part]),
        ]
        if right == "zero":  # the signs then stand for believing the part acts here
            options = [(k, _SIGN_MISCONCEPTION_NONZERO[part] if k != "zero" else m) for k, m in options]
        return posed(
            qid,
            Text(_SIGN_PROMPT[part], j=joint + 1),
            options,
            right,
            Text(_PART_OF[part], j=joint + 1, value=newton_metres(value)),
        )

    return ConceptQuestion(qid, _DIRECTION_TOPIC[part], pose)


def _change_question(
    qid: str,
    topic: str,
    prompt: str,
    part: str,
    joint: int,
    changed: Callable[[HallState], HallState],
    misconception: dict[str, str],
) -> ConceptQuestion:
    """How the magnitude of one part of Γj changes under one change of the state; the choices are the
    change words of ``misconception``, which hold every outcome the change can have (so a state where
    the part is zero before and after, 'stays the same', is decided too)."""

    def pose(state: HallState) -> Posed:
        before = float(state.parts()[part][joint])
        after_state = changed(state)
        after = float(after_state.parts()[part][joint])
        right = change_word(before, after, tuple(misconception))
        return posed(
            qid,
            Text(prompt, j=joint + 1),
            [(MAGNITUDE[w], m) for w, m in misconception.items()],
            MAGNITUDE[right],
            Text(_PART_CHANGE[part], j=joint + 1, before=newton_metres(before), after=newton_metres(after)),
        )

    return ConceptQuestion(qid, topic, pose)


def _speeds_doubled(state: HallState) -> HallState:
    return replace(state, qd=(2 * state.qd[0], 2 * state.qd[1]))


def _link2_doubled(state: HallState) -> HallState:
    p = state.params
    return replace(state, params=replace(p, m2=2 * p.m2, mx2=2 * p.mx2, zz2=2 * p.zz2))


def coriolis_speeds_double(joint: int) -> ConceptQuestion:
    return _change_question(
        f"coriolis-speeds-double-joint{joint + 1}",
        N_("Coriolis and centrifugal effects"),
        N_(
            "Both joint speeds double (posture and accelerations kept). What happens to the Coriolis/"
            "centrifugal torque on joint {j}?"
        ),
        "coriolis",
        joint,
        _speeds_doubled,
        {
            "stays the same": "coriolis_needs_acceleration",
            "doubles": "coriolis_linear_in_speed",
            "is multiplied by 4": "coriolis_whenever_moving",  # wrong only where it is zero
        },
    )


def friction_speeds_double(joint: int) -> ConceptQuestion:
    return _change_question(
        f"friction-speeds-double-joint{joint + 1}",
        N_("friction"),
        N_(
            "Both joint speeds double (posture and accelerations kept). What happens to the friction torque "
            "on joint {j}?"
        ),
        "friction",
        joint,
        _speeds_doubled,
        {
            "stays the same": "friction_all_coulomb",
            "doubles": "friction_all_viscous",
            "grows, but less than double": "friction_all_coulomb",
            "more than doubles": "friction_all_viscous",
            "shrinks": "coulomb_without_sign",
        },
    )


def gravity_link2_doubles(joint: int) -> ConceptQuestion:
    return _change_question(
        f"gravity-link2-doubles-joint{joint + 1}",
        N_("gravity"),
        N_(
            "Link 2 becomes twice as heavy, its mass spread the same way (m2, mx2 and zz2 all double). What "
            "happens to the gravity torque on joint {j} at this posture?"
        ),
        "gravity",
        joint,
        _link2_doubled,
        {
            "stays the same": "distal_mass_irrelevant",
            "doubles": "torque_proportional_to_mass",
            "grows, but less than double": "distal_mass_irrelevant",
            "more than doubles": "torque_proportional_to_mass",
            "shrinks": "heavier_always_more_torque",
        },
    )


def inertial_coupling() -> ConceptQuestion:
    """With θ̈1 = 0 and θ̈2 as now, does the inertial part of Γ1 vanish? It is H12 θ̈2: decided at every
    state ('yes' where θ̈2 = 0 or H12 = 0)."""
    qid = "inertial-coupling-joint1"

    def pose(state: HallState) -> Posed:
        still = replace(state, qdd=(0.0, state.qdd[1]))
        value = float(still.parts()["inertial"][0])
        yes, no = N_("yes, it vanishes"), N_("no, joint 1 still needs an inertial torque")
        return posed(
            qid,
            N_(
                "Joint 1 stops accelerating (θ̈1 = 0) while joint 2 keeps its acceleration θ̈2 and the arm "
                "its posture. Does the inertial part of Γ1 vanish?"
            ),
            [(yes, "joints_decoupled"), (no, "speed_for_acceleration")],
            yes if abs(value) <= ZERO_TORQUE else no,
            Text("the inertial part of Γ1 with θ̈1 = 0: H12 θ̈2 = {value}", value=newton_metres(value)),
        )

    return ConceptQuestion(qid, N_("the torque parts"), pose)


def questions() -> tuple[ConceptQuestion, ...]:
    return (
        dominant_part(0),
        dominant_part(1),
        direction("coriolis", 0),
        direction("coriolis", 1),
        direction("gravity", 0),
        direction("gravity", 1),
        direction("friction", 0),
        direction("friction", 1),
        coriolis_speeds_double(0),
        coriolis_speeds_double(1),
        friction_speeds_double(0),
        friction_speeds_double(1),
        gravity_link2_doubles(0),
        gravity_link2_doubles(1),
        inertial_coupling(),
    )
