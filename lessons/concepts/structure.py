"""Questions on the model's structure at the arm's state: the inertia matrix H and the energies, the
linear form Γ = W K and its base parameters, identification's limits, and what a PD leaves undone.
Each right choice is computed from ``dynamics`` (H, E, U, W, the rank test, the control lab's gains)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

import dynamics
from dynamics.control import Gains
from dynamics.model.base_params import base_parameters_of, random_states, stacked_regressor
from dynamics.model.numeric import effective
from dynamics.model.text import N_, Text

from .base import (
    EXACT,
    IT,
    SAME,
    ZERO_TORQUE,
    ConceptQuestion,
    HallState,
    Posed,
    change_word,
    posed,
    sign_word,
)

_ZERO_POWER = 1e-9  # W
_ZERO_ENERGY = 1e-12  # J
_GROWS, _SHRINKS, _STAYS = N_("grows"), N_("shrinks"), N_("stays the same")
_ENERGIES, _BASE = N_("energies and H"), N_("base parameters")  # topics


def _arrays(state: HallState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return np.array(state.q), np.array(state.qd), np.array(state.qdd)


def _more_less(before: float, after: float, scale: float) -> str:
    """'grows', 'shrinks' or 'stays the same' (to rounding: below ``scale`` or EXACT relative)."""
    if abs(after - before) <= max(EXACT * max(abs(before), abs(after)), scale):
        return _STAYS
    return _GROWS if after > before else _SHRINKS


def h_entry_links_aligned(i: int, j: int) -> ConceptQuestion:
    """H_ij if θ2 became 0 (links aligned): decided at θ2 = 0 too ('stays the same')."""
    name = f"H{i + 1}{j + 1}"
    qid = f"{name.lower()}-links-aligned"

    def pose(state: HallState) -> Posed:
        p = state.params
        before = float(dynamics.inertia_matrix(np.array(state.q), p)[i, j])
        after = float(dynamics.inertia_matrix(np.array([state.q[0], 0.0]), p)[i, j])
        right = _more_less(before, after, 1e-12)
        constant = abs(after - before) <= 1e-15
        wrong_change = "every_entry_varies" if constant else "sin_cos_swapped"
        return posed(
            qid,
            Text(
                "Link 2 turns until the links are aligned (θ2 = 0), θ1 and the parameters kept. What does "
                "{name}, an entry of the inertia matrix H, do?",
                name=name,
            ),
            [(_GROWS, wrong_change), (_SHRINKS, wrong_change), (_STAYS, "inertia_constant")],
            right,
            Text(
                "{name} = {before:.5g} kg·m² now, {after:.5g} kg·m² with θ2 = 0",
                name=name,
                before=before,
                after=after,
            ),
        )

    return ConceptQuestion(qid, _ENERGIES, pose, about_state=(i, j) != (1, 1))


def h_theta1_turns() -> ConceptQuestion:
    qid = "h-theta1-turns"

    def pose(state: HallState) -> Posed:
        p = state.params
        H = dynamics.inertia_matrix(np.array(state.q), p)
        turned = dynamics.inertia_matrix(np.array(state.q) + np.array([np.pi / 6, 0.0]), p)
        same = bool(np.allclose(H, turned, rtol=1e-12, atol=1e-15))
        stays, changes = N_("H stays the same"), N_("H changes with it")
        return posed(
            qid,
            N_(
                "The whole arm turns 30° about joint 1 (θ1 grows by 30°, θ2 kept). What does the inertia "
                "matrix H do?"
            ),
            [(changes, "absolute_for_relative"), (stays, "inertia_constant")],
            stays if same else changes,
            Text(
                "H11, H12, H22 = {a:.5g}, {b:.5g}, {c:.5g} kg·m² now; {d:.5g}, {e:.5g}, {f:.5g} after",
                a=H[0, 0],
                b=H[0, 1],
                c=H[1, 1],
                d=turned[0, 0],
                e=turned[0, 1],
                f=turned[1, 1],
            ),
        )

    return ConceptQuestion(qid, _ENERGIES, pose, about_state=False)


def h11_or_h22() -> ConceptQuestion:
    qid = "h11-or-h22"

    def pose(state: HallState) -> Posed:
        H = dynamics.inertia_matrix(np.array(state.q), state.params)
        a, b = float(H[0, 0]), float(H[1, 1])
        equal = N_("equal within 1 %")
        right = equal if abs(a - b) <= SAME * max(a, b) else ("H11" if a > b else "H22")
        return posed(
            qid,
            N_(
                "At this posture, which diagonal entry of H is larger: H11, the inertia joint 1's motor "
                "drives, or H22, joint 2's?"
            ),
            [
                ("H11", "proximal_joint_always_heavier"),
                ("H22", "joint_carries_own_link_only"),
                (equal, "joints_alike"),
            ],
            right,
            Text("H11 = {a:.5g} kg·m², H22 = {b:.5g} kg·m²", a=a, b=b),
        )

    return ConceptQuestion(qid, _ENERGIES, pose)


def kinetic_reverse_qd2() -> ConceptQuestion:
    """E with θ̇2 reversed: E changes by −2 H12 θ̇1 θ̇2, so 'stays the same' is right where θ̇1 θ̇2 = 0."""
    qid = "kinetic-energy-reverse-qd2"

    def pose(state: HallState) -> Posed:
        p, q = state.params, np.array(state.q)
        before = float(dynamics.kinetic_energy(q, np.array(state.qd), p))
        after = float(dynamics.kinetic_energy(q, np.array([state.qd[0], -state.qd[1]]), p))
        right = _more_less(before, after, _ZERO_ENERGY)
        same_wrong = "energy_sums_per_joint"
        change_wrong = "sign" if right != _STAYS else "energy_sign_of_speed"
        return posed(
            qid,
            N_(
                "Joint 2's speed θ̇2 reverses (same size, other sign), the posture and θ̇1 kept. What does the "
                "kinetic energy E do?"
            ),
            [(_GROWS, change_wrong), (_SHRINKS, change_wrong), (_STAYS, same_wrong)],
            right,
            Text("E = {before:.5g} J now, {after:.5g} J with θ̇2 reversed", before=before, after=after),
        )

    return ConceptQuestion(qid, _ENERGIES, pose)


def potential_sign() -> ConceptQuestion:
    qid = "potential-energy-sign"

    def pose(state: HallState) -> Posed:
        U = float(dynamics.potential_energy(np.array(state.q), state.params, state.gravity))
        word = sign_word(U, _ZERO_ENERGY)
        higher, lower, same = N_("higher"), N_("lower"), N_("the same")
        right = {"positive": higher, "negative": lower, "zero": same}[word]
        moved = "sign" if word != "zero" else "gravity_in_horizontal_plane"
        return posed(
            qid,
            N_(
                "U is zero with the arm held out horizontally. Is the arm's potential energy U now higher, "
                "lower or the same?"
            ),
            [(higher, moved), (lower, moved), (same, "gravity_ignored")],
            right,
            Text("U = {U:.5g} J", U=U)
            if state.gravity
            else Text("U = {U:.5g} J (horizontal plane: g does not act in it)", U=U),
        )

    return ConceptQuestion(qid, _ENERGIES, pose)


def motor_power_sign() -> ConceptQuestion:
    qid = "motor-power-sign"

    def pose(state: HallState) -> Posed:
        q, qd, qdd = _arrays(state)
        Gamma = dynamics.idm(q, qd, qdd, state.params, state.gravity, state.friction)
        power = float(qd @ Gamma)
        word = sign_word(power, _ZERO_POWER)
        texts = {
            "positive": N_("they give it energy (q̇ᵀΓ > 0)"),
            "negative": N_("they take energy from it (q̇ᵀΓ < 0)"),
            "zero": N_("neither (q̇ᵀΓ = 0)"),
        }
        signed = "sign" if word != "zero" else "power_without_motion"
        return posed(
            qid,
            N_("Right now, do the motors give the arm energy or take it back?"),
            [(texts["positive"], signed), (texts["negative"], signed), (texts["zero"], "motors_idle")],
            texts[word],
            f"q̇ᵀΓ = {power:+.4g} W",
        )

    return ConceptQuestion(qid, _ENERGIES, pose)


def coriolis_power() -> ConceptQuestion:
    qid = "coriolis-power"

    def pose(state: HallState) -> Posed:
        power = float(
            dynamics.coriolis_powers(np.array(state.q), np.array(state.qd), state.params)["coriolis"]
        )
        word = sign_word(power, _ZERO_POWER)
        signed = "sign" if word != "zero" else "coriolis_always_works"
        return posed(
            qid,
            N_(
                "What power do the motors give the Coriolis/centrifugal torques now, q̇ᵀ(C q̇) with C from "
                "the Christoffel symbols?"
            ),
            [(N_("positive"), signed), (N_("negative"), signed), (N_("zero"), "coriolis_does_no_work")],
            word,
            f"q̇ᵀ C q̇ = {power:+.4g} W (= ½ q̇ᵀ Ḣ q̇)",
        )

    return ConceptQuestion(qid, N_("Coriolis and centrifugal effects"), pose)


def linear_k_doubles() -> ConceptQuestion:
    """Γ1 when every parameter of K doubles: Γ = W K is linear in K, so it doubles (stays zero at zero)."""
    qid = "linear-form-k-doubles"
    offered = {
        "stays the same": "params_cancel",
        "doubles": "nonlinear_in_params",
        "grows, but less than double": "nonlinear_in_params",
        "is multiplied by 4": "quadratic_in_params",
    }

    def pose(state: HallState) -> Posed:
        q, qd, qdd = _arrays(state)
        p = effective(state.params, state.gravity, state.friction)
        W = dynamics.regressor(q, qd, qdd, p, "standard")
        K = dynamics.parameter_vector(p, "standard")
        before, after = float((W @ K)[0]), float((W @ (2 * K))[0])
        right = change_word(before, after, tuple(offered))
        return posed(
            qid,
            N_(
                "Every inertial and friction parameter (the vector K of Γ = W K) doubles; l1, g, n1, n2 and "
                "the state are kept. What happens to the magnitude of Γ1?"
            ),
            [(IT[w], m) for w, m in offered.items()],
            IT[right],
            Text("Γ1 = W K = {before:+.4g} N·m now, W (2K) = {after:+.4g} N·m", before=before, after=after),
        )

    return ConceptQuestion(qid, N_("the linear form"), pose, about_state=False)


def _constants(p: dynamics.Params, gravity: bool) -> dynamics.Params:
    """The default arm with ``p``'s known constants: W depends on l1, n1, n2 and g alone (the other
    parameters are in K), so the rank tests below are cached on these."""
    return dynamics.Params(l1=p.l1, n1=p.n1, n2=p.n2, g=p.g if gravity else 0.0)


@lru_cache(maxsize=32)
def _rank_test(constants: dynamics.Params) -> tuple[int, tuple[str, ...]]:
    """The rank of the vertical-plane model's W, eqs. (35)-(36), for those constants, and the columns it
    finds dependent (cached: a hall asks again and again)."""
    names = dynamics.parameter_names("vertical_friction")
    q, qd, qdd = random_states(60, np.random.default_rng(0))
    b = base_parameters_of(stacked_regressor(q, qd, qdd, constants, "vertical_friction"), names)
    return b.rank, tuple(names[j] for j in b.dependent)


def horizontal_unidentifiable() -> ConceptQuestion:
    """Which parameter of the vertical plane's model the rank test loses when g = 0 (the state's l1,
    n1, n2 kept)."""
    qid = "horizontal-unidentifiable"
    options = {
        "MXa = mx1 + l1 m2": "MXa",
        "Ja = zz1 + n1² Ia1 + l1² m2": "Ja",
        "mx2": "mx2",
        "Fv1": "Fv1",
    }
    wrong = {
        "MXa": "horizontal_loses_masses",
        "Ja": "horizontal_loses_masses",
        "mx2": "first_moments_only_gravity",
        "Fv1": "friction_needs_gravity",
    }

    def pose(state: HallState) -> Posed:
        p = state.params
        (rank_v, _), (rank_h, lost) = _rank_test(_constants(p, True)), _rank_test(_constants(p, False))
        right = next(text for text, name in options.items() if name in lost)
        return posed(
            qid,
            N_(
                "The arm is identified from motions in a horizontal plane (gravity perpendicular to it). "
                "Which of these can then not be identified, though it can be in the vertical plane?"
            ),
            [(text, wrong[name]) for text, name in options.items()],
            right,
            Text(
                "rank test on W of eqs. (35)-(36): rank {rank_v} with gravity, {rank_h} with g = 0; the "
                "column lost: {lost}",
                rank_v=rank_v,
                rank_h=rank_h,
                lost=", ".join(lost),
            ),
        )

    return ConceptQuestion(qid, _BASE, pose, about_state=False)


def no_effect_parameter() -> ConceptQuestion:
    """The standard parameter whose column of W is zero at every state (m1)."""
    qid = "no-effect-parameter"
    wrong = {
        "m1": "mass_always_matters",
        "m2": "distal_mass_irrelevant",
        "Ia1": "n1_missing",
        "Ia2": "n2_missing",
    }

    def pose(state: HallState) -> Posed:
        q, qd, qdd = random_states(40, np.random.default_rng(0))
        W = stacked_regressor(q, qd, qdd, effective(state.params, True, True), "standard")
        names = dynamics.parameter_names("standard")
        norms = {n: float(np.linalg.norm(W[:, names.index(n)])) for n in wrong}
        right = next(n for n, v in norms.items() if v == 0.0)
        return posed(
            qid,
            N_("Which of these parameters has no effect at all on the joint torques Γ, at any state?"),
            [(n, m) for n, m in wrong.items()],
            right,
            Text(
                "norm of each column of W over 40 random states: {norms}",
                norms=", ".join(f"{n} {v:.3g}" for n, v in norms.items()),
            ),
        )

    return ConceptQuestion(qid, _BASE, pose, about_state=False)


# The evidence of at_rest_identifies, per plane: one sentence each (the model's title is dynamics').
_AT_REST = {
    "vertical_friction": N_("W at rest (vertical plane with friction): nonzero columns {names}"),
    "horizontal_friction": N_("W at rest (horizontal plane with friction): nonzero columns {names}"),
}


def at_rest_identifies() -> ConceptQuestion:
    """What measurements at rest at this posture tell: the columns of W nonzero at (q, 0, 0)."""
    qid = "at-rest-identifies"

    def pose(state: HallState) -> Posed:
        model = "vertical_friction" if state.gravity else "horizontal_friction"
        p = effective(state.params, state.gravity, True)
        W = dynamics.regressor(np.array(state.q), np.zeros(2), np.zeros(2), p, model)
        names = dynamics.parameter_names(model)
        seen = [n for k, n in enumerate(names) if np.abs(W[:, k]).max() > ZERO_TORQUE]
        right = Text("only {names}", names=", ".join(seen))
        return posed(
            qid,
            N_(
                "Γ is measured with the arm held at rest at this posture (θ̇ = θ̈ = 0), in the plane shown. "
                "Which parameters of Γ = W K (the model with friction) do these measurements tell anything "
                "about?"
            ),
            [
                (N_("every parameter of K"), "static_identifies_all"),
                (right, "static_identifies_all"),  # the right one: its misconception is dropped
                (N_("only the inertias Ja, zz2 and Ia2"), "rest_shows_inertia"),
                (N_("none: Γ is zero at rest"), "gravity_ignored"),
            ],
            right,
            Text(_AT_REST[model], names=", ".join(seen)),
        )

    return ConceptQuestion(qid, N_("identification"), pose)


@lru_cache(maxsize=32)
def _one_sign_ranks(
    p: dynamics.Params, sign: float, pairs: tuple[tuple[str, str], ...]
) -> tuple[int, tuple[int, ...]]:
    """The rank of W over 60 random states whose θ̇1 all have ``sign``, and that of each pair's columns."""
    q, qd, qdd = random_states(60, np.random.default_rng(1))
    qd[:, 0] = sign * np.abs(qd[:, 0])
    names = dynamics.parameter_names("vertical_friction")
    W = stacked_regressor(q, qd, qdd, p, "vertical_friction")
    ranks = tuple(base_parameters_of(W[:, [names.index(a), names.index(b)]], (a, b)).rank for a, b in pairs)
    return base_parameters_of(W, names, "note", "vertical_friction").rank, ranks


def one_sign_speed() -> ConceptQuestion:
    """If every sample had θ̇1 of the sign it has now, Fs1 sgn(θ̇1) and o1 make the same column of W.
    Ill-posed when θ̇1 = 0: it is then posed about θ̇1 > 0 (the prompt says so)."""
    qid = "one-sign-speed"
    pairs = {
        Text("Fs1 and o1"): ("Fs1", "o1"),
        Text("Fs1 and Fv1"): ("Fs1", "Fv1"),
        Text("Ja and zz2"): ("Ja", "zz2"),
    }
    none = N_("none: enough samples identify every base parameter")
    wrong = {
        "Fs1 and o1": "coulomb_without_sign",
        "Fs1 and Fv1": "friction_all_viscous",
        "Ja and zz2": "joints_decoupled",
        none: "more_samples_fix_rank",
    }

    def pose(state: HallState) -> Posed:
        sign = -1.0 if state.qd[0] < 0 else 1.0
        rank, columns = _one_sign_ranks(_constants(state.params, True), sign, tuple(pairs.values()))
        right = next((text for text, n in zip(pairs, columns, strict=True) if n < 2), none)
        prompt = _ALWAYS_NEGATIVE if sign < 0 else _ALWAYS_POSITIVE
        (a, b, c), (na, nb, nc) = tuple(pairs), columns
        return posed(
            qid,
            prompt,
            list(wrong.items()),
            right,
            Text(
                "rank of W over 60 such samples: {rank} of {n} columns; independent columns of {a}: {na}, "
                "{b}: {nb}, {c}: {nc}",
                rank=rank,
                n=len(dynamics.parameter_names("vertical_friction")),
                a=a,
                na=na,
                b=b,
                nb=nb,
                c=c,
                nc=nc,
            ),
        )

    return ConceptQuestion(qid, N_("identification"), pose, about_state=False)


_ALWAYS_POSITIVE = N_(
    "The arm is identified from motions in which θ̇1 is always positive (its sign now, or positive when it "
    "is zero), in the vertical plane with friction. Which parameters can then not be told apart?"
)
_ALWAYS_NEGATIVE = N_(
    "The arm is identified from motions in which θ̇1 is always negative (its sign now, or positive when it "
    "is zero), in the vertical plane with friction. Which parameters can then not be told apart?"
)


def pd_static_error() -> ConceptQuestion:
    """What PD alone leaves at rest: Kp e balances Γ at rest (gravity and the friction offsets), with the
    control lab's gains (ω = 100 rad/s, ζ = 1, on H_jj at this posture). 'No error' is right where
    that torque is zero (horizontal plane, friction off)."""
    qid = "pd-static-error"
    none = N_("no error: the PD brings the arm exactly onto its target")
    steady = N_("a constant error, whose torque Kp e holds the arm against the load")
    options = [
        (none, "pd_no_static_error"),
        (steady, "pd_always_error"),
        (N_("an error that keeps growing: a PD cannot hold a load"), "pd_cannot_hold_load"),
        (N_("an error that oscillates for ever"), "pd_oscillates"),
    ]

    def pose(state: HallState) -> Posed:
        q = np.array(state.q)
        H = dynamics.inertia_matrix(q, state.params)
        gains = Gains.from_natural_frequency(100.0, 1.0, inertia=(float(H[0, 0]), float(H[1, 1])))
        load = dynamics.idm(q, np.zeros(2), np.zeros(2), state.params, state.gravity, state.friction)
        e = load / np.array(gains.Kp)
        right = none if np.abs(load).max() <= ZERO_TORQUE else steady
        return posed(
            qid,
            N_(
                "The arm is held at rest at this posture by a PD alone, Γ = Kp e + Kv ė (the control lab's "
                "gains, ω = 100 rad/s, ζ = 1). What tracking error e remains once it has settled?"
            ),
            options,
            right,
            Text(
                "torque at rest {g1:+.4g}, {g2:+.4g} N·m; Kp = {k1:.4g}, {k2:.4g} N·m/rad; e = Γ/Kp = "
                "{e1:+.4g}, {e2:+.4g} mrad",
                g1=load[0],
                g2=load[1],
                k1=gains.Kp[0],
                k2=gains.Kp[1],
                e1=e[0] * 1e3,
                e2=e[1] * 1e3,
            ),
        )

    return ConceptQuestion(qid, N_("control"), pose)


def ja_largest_term() -> ConceptQuestion:
    qid = "ja-largest-term"
    tie = N_("two of them are equal within 1 %")

    def pose(state: HallState) -> Posed:
        p = state.params
        terms = {"zz1": p.zz1, "n1² Ia1": p.n1**2 * p.Ia1, "l1² m2": p.l1**2 * p.m2}
        ranked = sorted(terms.items(), key=lambda t: -t[1])
        right = tie if ranked[0][1] - ranked[1][1] <= SAME * ranked[0][1] else ranked[0][0]
        return posed(
            qid,
            N_(
                "The base parameter Ja = zz1 + n1² Ia1 + l1² m2 holds link 1, rotor 1 and link 2's mass seen "
                "at O2. With these parameters, which of its three terms is largest?"
            ),
            [
                ("zz1", "link_inertia_only"),
                ("n1² Ia1", "rotor_dominates_always"),
                ("l1² m2", "distal_mass_irrelevant"),
                (tie, "no_part_dominates"),
            ],
            right,
            "; ".join(f"{n} = {v:.4g} kg·m²" for n, v in terms.items()),
        )

    return ConceptQuestion(qid, _BASE, pose)


def questions() -> tuple[ConceptQuestion, ...]:
    return (
        h_entry_links_aligned(0, 0),
        h_entry_links_aligned(0, 1),
        h_entry_links_aligned(1, 1),
        h_theta1_turns(),
        h11_or_h22(),
        kinetic_reverse_qd2(),
        potential_sign(),
        motor_power_sign(),
        coriolis_power(),
        linear_k_doubles(),
        horizontal_unidentifiable(),
        no_effect_parameter(),
        at_rest_identifies(),
        one_sign_speed(),
        pd_static_error(),
        ja_largest_term(),
    )
