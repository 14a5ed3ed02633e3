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

from .base import EXACT, SAME, ZERO_TORQUE, ConceptQuestion, HallState, Posed, change_word, posed, sign_word

_ZERO_POWER = 1e-9  # W
_ZERO_ENERGY = 1e-12  # J


def _arrays(state: HallState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return np.array(state.q), np.array(state.qd), np.array(state.qdd)


def _more_less(before: float, after: float, scale: float) -> str:
    """'grows', 'shrinks' or 'stays the same' (to rounding: below ``scale`` or EXACT relative)."""
    if abs(after - before) <= max(EXACT * max(abs(before), abs(after)), scale):
        return "stays the same"
    return "grows" if after > before else "shrinks"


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
            f"Link 2 turns until the links are aligned (θ2 = 0), θ1 and the parameters kept. What does "
            f"{name}, an entry of the inertia matrix H, do?",
            [("grows", wrong_change), ("shrinks", wrong_change), ("stays the same", "inertia_constant")],
            right,
            f"{name} = {before:.5g} kg·m² now, {after:.5g} kg·m² with θ2 = 0",
        )

    return ConceptQuestion(qid, "energies and H", pose, about_state=(i, j) != (1, 1))


def h_theta1_turns() -> ConceptQuestion:
    qid = "h-theta1-turns"

    def pose(state: HallState) -> Posed:
        p = state.params
        H = dynamics.inertia_matrix(np.array(state.q), p)
        turned = dynamics.inertia_matrix(np.array(state.q) + np.array([np.pi / 6, 0.0]), p)
        same = bool(np.allclose(H, turned, rtol=1e-12, atol=1e-15))
        stays, changes = "H stays the same", "H changes with it"
        return posed(
            qid,
            "The whole arm turns 30° about joint 1 (θ1 grows by 30°, θ2 kept). What does the inertia matrix "
            "H do?",
            [(changes, "absolute_for_relative"), (stays, "inertia_constant")],
            stays if same else changes,
            f"H11, H12, H22 = {H[0, 0]:.5g}, {H[0, 1]:.5g}, {H[1, 1]:.5g} kg·m² now; "
            f"{turned[0, 0]:.5g}, {turned[0, 1]:.5g}, {turned[1, 1]:.5g} after",
        )

    return ConceptQuestion(qid, "energies and H", pose, about_state=False)


def h11_or_h22() -> ConceptQuestion:
    qid = "h11-or-h22"

    def pose(state: HallState) -> Posed:
        H = dynamics.inertia_matrix(np.array(state.q), state.params)
        a, b = float(H[0, 0]), float(H[1, 1])
        right = "equal within 1 %" if abs(a - b) <= SAME * max(a, b) else ("H11" if a > b else "H22")
        return posed(
            qid,
            "At this posture, which diagonal entry of H is larger: H11, the inertia joint 1's motor drives, "
            "or H22, joint 2's?",
            [
                ("H11", "proximal_joint_always_heavier"),
                ("H22", "joint_carries_own_link_only"),
                ("equal within 1 %", "joints_alike"),
            ],
            right,
            f"H11 = {a:.5g} kg·m², H22 = {b:.5g} kg·m²",
        )

    return ConceptQuestion(qid, "energies and H", pose)


def kinetic_reverse_qd2() -> ConceptQuestion:
    """E with θ̇2 reversed: E changes by −2 H12 θ̇1 θ̇2, so 'stays the same' is right where θ̇1 θ̇2 = 0."""
    qid = "kinetic-energy-reverse-qd2"

    def pose(state: HallState) -> Posed:
        p, q = state.params, np.array(state.q)
        before = float(dynamics.kinetic_energy(q, np.array(state.qd), p))
        after = float(dynamics.kinetic_energy(q, np.array([state.qd[0], -state.qd[1]]), p))
        right = _more_less(before, after, _ZERO_ENERGY)
        same_wrong = "energy_sums_per_joint"
        change_wrong = "sign" if right != "stays the same" else "energy_sign_of_speed"
        return posed(
            qid,
            "Joint 2's speed θ̇2 reverses (same size, other sign), the posture and θ̇1 kept. What does the "
            "kinetic energy E do?",
            [("grows", change_wrong), ("shrinks", change_wrong), ("stays the same", same_wrong)],
            right,
            f"E = {before:.5g} J now, {after:.5g} J with θ̇2 reversed",
        )

    return ConceptQuestion(qid, "energies and H", pose)


def potential_sign() -> ConceptQuestion:
    qid = "potential-energy-sign"

    def pose(state: HallState) -> Posed:
        U = float(dynamics.potential_energy(np.array(state.q), state.params, state.gravity))
        word = sign_word(U, _ZERO_ENERGY)
        right = {"positive": "higher", "negative": "lower", "zero": "the same"}[word]
        moved = "sign" if word != "zero" else "gravity_in_horizontal_plane"
        return posed(
            qid,
            "U is zero with the arm held out horizontally. Is the arm's potential energy U now higher, "
            "lower or the same?",
            [("higher", moved), ("lower", moved), ("the same", "gravity_ignored")],
            right,
            f"U = {U:.5g} J" + ("" if state.gravity else " (horizontal plane: g does not act in it)"),
        )

    return ConceptQuestion(qid, "energies and H", pose)


def motor_power_sign() -> ConceptQuestion:
    qid = "motor-power-sign"

    def pose(state: HallState) -> Posed:
        q, qd, qdd = _arrays(state)
        Gamma = dynamics.idm(q, qd, qdd, state.params, state.gravity, state.friction)
        power = float(qd @ Gamma)
        word = sign_word(power, _ZERO_POWER)
        texts = {
            "positive": "they give it energy (q̇ᵀΓ > 0)",
            "negative": "they take energy from it (q̇ᵀΓ < 0)",
            "zero": "neither (q̇ᵀΓ = 0)",
        }
        signed = "sign" if word != "zero" else "power_without_motion"
        return posed(
            qid,
            "Right now, do the motors give the arm energy or take it back?",
            [(texts["positive"], signed), (texts["negative"], signed), (texts["zero"], "motors_idle")],
            texts[word],
            f"q̇ᵀΓ = {power:+.4g} W",
        )

    return ConceptQuestion(qid, "energies and H", pose)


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
            "What power do the motors give the Coriolis/centrifugal torques now, q̇ᵀ(C q̇) with C from the "
            "Christoffel symbols?",
            [("positive", signed), ("negative", signed), ("zero", "coriolis_does_no_work")],
            word,
            f"q̇ᵀ C q̇ = {power:+.4g} W (= ½ q̇ᵀ Ḣ q̇)",
        )

    return ConceptQuestion(qid, "Coriolis and centrifugal effects", pose)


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
            "Every inertial and friction parameter (the vector K of Γ = W K) doubles; l1, g, n1, n2 and the "
            "state are kept. What happens to the magnitude of Γ1?",
            [(f"it {w}", m) for w, m in offered.items()],
            f"it {right}",
            f"Γ1 = W K = {before:+.4g} N·m now, W (2K) = {after:+.4g} N·m",
        )

    return ConceptQuestion(qid, "the linear form", pose, about_state=False)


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
            "The arm is identified from motions in a horizontal plane (gravity perpendicular to it). Which "
            "of these can then not be identified, though it can be in the vertical plane?",
            [(text, wrong[name]) for text, name in options.items()],
            right,
            f"rank test on W of eqs. (35)-(36): rank {rank_v} with gravity, {rank_h} with g = 0; the "
            f"column lost: {', '.join(lost)}",
        )

    return ConceptQuestion(qid, "base parameters", pose, about_state=False)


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
            "Which of these parameters has no effect at all on the joint torques Γ, at any state?",
            [(n, m) for n, m in wrong.items()],
            right,
            "norm of each column of W over 40 random states: "
            + ", ".join(f"{n} {v:.3g}" for n, v in norms.items()),
        )

    return ConceptQuestion(qid, "base parameters", pose, about_state=False)


def at_rest_identifies() -> ConceptQuestion:
    """What measurements at rest at this posture tell: the columns of W nonzero at (q, 0, 0)."""
    qid = "at-rest-identifies"

    def pose(state: HallState) -> Posed:
        model = "vertical_friction" if state.gravity else "horizontal_friction"
        p = effective(state.params, state.gravity, True)
        W = dynamics.regressor(np.array(state.q), np.zeros(2), np.zeros(2), p, model)
        names = dynamics.parameter_names(model)
        seen = [n for k, n in enumerate(names) if np.abs(W[:, k]).max() > ZERO_TORQUE]
        right = "only " + ", ".join(seen)
        return posed(
            qid,
            "Γ is measured with the arm held at rest at this posture (θ̇ = θ̈ = 0), in the plane shown. Which "
            "parameters of Γ = W K (the model with friction) do these measurements tell anything about?",
            [
                ("every parameter of K", "static_identifies_all"),
                (right, "static_identifies_all"),  # the right one: its misconception is dropped
                ("only the inertias Ja, zz2 and Ia2", "rest_shows_inertia"),
                ("none: Γ is zero at rest", "gravity_ignored"),
            ],
            right,
            f"W at rest ({dynamics.MODELS[model].title}): nonzero columns {', '.join(seen)}",
        )

    return ConceptQuestion(qid, "identification", pose)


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
    pairs = {"Fs1 and o1": ("Fs1", "o1"), "Fs1 and Fv1": ("Fs1", "Fv1"), "Ja and zz2": ("Ja", "zz2")}
    none = "none: enough samples identify every base parameter"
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
        way = "negative" if sign < 0 else "positive"
        return posed(
            qid,
            f"The arm is identified from motions in which θ̇1 is always {way} (its sign now, or positive when "
            "it is zero), in the vertical plane with friction. Which parameters can then not be told apart?",
            list(wrong.items()),
            right,
            f"rank of W over 60 such samples: {rank} of {len(dynamics.parameter_names('vertical_friction'))}"
            " columns; independent columns of "
            + ", ".join(f"{t}: {n}" for t, n in zip(pairs, columns, strict=True)),
        )

    return ConceptQuestion(qid, "identification", pose, about_state=False)


def pd_static_error() -> ConceptQuestion:
    """What PD alone leaves at rest: Kp e balances Γ at rest (gravity and the friction offsets), with the
    control lab's gains (ω = 100 rad/s, ζ = 1, on H_jj at this posture). 'No error' is right where
    that torque is zero (horizontal plane, friction off)."""
    qid = "pd-static-error"
    none = "no error: the PD brings the arm exactly onto its target"
    steady = "a constant error, whose torque Kp e holds the arm against the load"
    options = [
        (none, "pd_no_static_error"),
        (steady, "pd_always_error"),
        ("an error that keeps growing: a PD cannot hold a load", "pd_cannot_hold_load"),
        ("an error that oscillates for ever", "pd_oscillates"),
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
            "The arm is held at rest at this posture by a PD alone, Γ = Kp e + Kv ė (the control lab's "
            "gains, ω = 100 rad/s, ζ = 1). What tracking error e remains once it has settled?",
            options,
            right,
            f"torque at rest {load[0]:+.4g}, {load[1]:+.4g} N·m; Kp = {gains.Kp[0]:.4g}, {gains.Kp[1]:.4g} "
            f"N·m/rad; e = Γ/Kp = {e[0] * 1e3:+.4g}, {e[1] * 1e3:+.4g} mrad",
        )

    return ConceptQuestion(qid, "control", pose)


def ja_largest_term() -> ConceptQuestion:
    qid = "ja-largest-term"
    tie = "two of them are equal within 1 %"

    def pose(state: HallState) -> Posed:
        p = state.params
        terms = {"zz1": p.zz1, "n1² Ia1": p.n1**2 * p.Ia1, "l1² m2": p.l1**2 * p.m2}
        ranked = sorted(terms.items(), key=lambda t: -t[1])
        right = tie if ranked[0][1] - ranked[1][1] <= SAME * ranked[0][1] else ranked[0][0]
        return posed(
            qid,
            "The base parameter Ja = zz1 + n1² Ia1 + l1² m2 holds link 1, rotor 1 and link 2's mass seen at "
            "O2. With these parameters, which of its three terms is largest?",
            [
                ("zz1", "link_inertia_only"),
                ("n1² Ia1", "rotor_dominates_always"),
                ("l1² m2", "distal_mass_irrelevant"),
                (tie, "no_part_dominates"),
            ],
            right,
            "; ".join(f"{n} = {v:.4g} kg·m²" for n, v in terms.items()),
        )

    return ConceptQuestion(qid, "base parameters", pose)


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
