"""The concept questions: at random states of the arm (and at the states that make a question
ill-posed) each template gives exactly one right choice, names a known misconception for every other,
shows plain text; and its right choice agrees with the course note's closed forms, written out here
independently of dynamics (eqs. (17), (24): Coriolis, gravity, friction, E, the PD's static error;
the rotors as the course note takes them, rotor 2 turning at n2 θ̇2)."""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from dynamics import Params
from lessons import concepts
from lessons.concepts import MISCONCEPTIONS, HallState
from lessons.content import mistake_hints

KNOWN = set(mistake_hints()) | set(MISCONCEPTIONS)
# What would be markup if a page did not escape it: HTML tags and entities, Markdown's code, emphasis
# and links, LaTeX's $ and backslash (a plain "q̇ᵀΓ > 0" is text).
_MARKUP = re.compile(r"<[A-Za-z/!]|&[a-z#]|`|\*|_|\]\(|\$|\\")


def random_states(n: int, seed: int) -> list[HallState]:
    """States a hall may see: random posture, speeds, accelerations, link 2 and friction scaled, both
    switches; a quarter of them with speeds or accelerations exactly zero, or the links aligned."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, 2), rng.uniform(-3, 3, 2), rng.uniform(-8, 8, 2)
        special = k % 8
        if special == 1:
            qd[:] = 0.0
        elif special == 2:
            qdd[:] = 0.0
        elif special == 3:
            q[1] = 0.0
        elif special == 4:
            qd[rng.integers(2)] = 0.0
        d, f = Params(), rng.uniform(0.2, 3.0, 2)
        p = replace(d, m2=d.m2 * f[0], mx2=d.mx2 * f[0], zz2=d.zz2 * f[0], Fs1=d.Fs1 * f[1], Fv2=d.Fv2 * f[1])
        gravity, friction = bool(rng.integers(2)), bool(rng.integers(2))
        out.append(HallState(tuple(q), tuple(qd), tuple(qdd), p, gravity, friction))
    return out


STATES = random_states(24, seed=23)


def test_the_bank_holds_thirty_questions_with_unique_ids():
    ids = [q.id for q in concepts.bank()]
    assert len(ids) >= 30 and len(ids) == len(set(ids))
    assert concepts.question(ids[3]).id == ids[3]
    with pytest.raises(KeyError, match="nowhere"):
        concepts.question("nowhere")


def test_every_misconception_entry_is_named_by_some_choice():
    """misconceptions.toml holds no dead entry: each id is named in the questions' code or the inventory."""
    root = Path(concepts.__file__).parent
    text = " ".join(f.read_text(encoding="utf-8") for f in root.glob("*.py"))
    text += (root.parent / "content" / "inventory.toml").read_text(encoding="utf-8")
    assert [m for m in MISCONCEPTIONS if f'"{m}"' not in text] == []


@pytest.mark.parametrize("question", concepts.bank(), ids=lambda q: q.id)
def test_one_right_choice_and_a_named_misconception_for_every_other_at_random_states(question):
    for state in STATES:
        posed = question.pose(state)
        assert posed.question_id == question.id
        right = [k for k, c in enumerate(posed.choices) if c.misconception is None]
        assert right == [posed.answer], (state, posed)
        wrong = {c.misconception for c in posed.choices} - {None}
        assert wrong <= KNOWN, wrong - KNOWN
        texts = [c.text for c in posed.choices]
        assert len(set(texts)) == len(texts) >= 2
        for text in (*texts, posed.prompt, posed.evidence):
            assert text.strip() and not _MARKUP.search(text), text


def _right(question_id: str, state: HallState) -> str:
    posed = concepts.question(question_id).pose(state)
    return posed.choices[posed.answer].text


def _sign(x: float) -> str:
    return "zero" if abs(x) <= 1e-9 else ("positive" if x > 0 else "negative")


def note_parts(s: HallState) -> dict[str, np.ndarray]:
    """Γ's parts by the course note's closed forms (eq. (24) written out), not by dynamics."""
    p, (q1, q2), (qd1, qd2), (qdd1, qdd2) = s.params, s.q, s.qd, s.qdd
    g = p.g if s.gravity else 0.0
    H11 = p.zz1 + p.n1**2 * p.Ia1 + p.zz2 + 2 * p.l1 * p.mx2 * np.cos(q2) + p.l1**2 * p.m2
    H12 = p.zz2 + p.l1 * p.mx2 * np.cos(q2)
    H22 = p.zz2 + p.n2**2 * p.Ia2
    h = p.l1 * p.mx2 * np.sin(q2)
    fr = (p.Fs1, p.o1, p.Fv1, p.Fs2, p.o2, p.Fv2) if s.friction else (0.0,) * 6
    return {
        "inertial": np.array([H11 * qdd1 + H12 * qdd2, H12 * qdd1 + H22 * qdd2]),
        "coriolis": np.array([-h * (2 * qd1 * qd2 + qd2**2), h * qd1**2]),
        "gravity": g
        * np.array([(p.mx1 + p.l1 * p.m2) * np.cos(q1) + p.mx2 * np.cos(q1 + q2), p.mx2 * np.cos(q1 + q2)]),
        "friction": np.array(
            [fr[0] * np.sign(qd1) + fr[1] + fr[2] * qd1, fr[3] * np.sign(qd2) + fr[4] + fr[5] * qd2]
        ),
    }


def test_the_closed_forms_here_are_the_models():
    from dynamics import breakdown

    for s in STATES[:6]:
        ours = note_parts(s)
        theirs = breakdown(np.array(s.q), np.array(s.qd), np.array(s.qdd), s.params, s.gravity, s.friction)
        for name in ours:
            np.testing.assert_allclose(ours[name], theirs[name], rtol=1e-12, atol=1e-12, err_msg=name)


@pytest.mark.parametrize("part", ["coriolis", "gravity", "friction"])
def test_each_direction_is_the_closed_forms_sign(part):
    for s in STATES:
        for j in (0, 1):
            assert _right(f"{part}-direction-joint{j + 1}", s) == _sign(note_parts(s)[part][j]), (s, j)


def test_the_dominant_part_is_the_closed_forms_largest():
    text = {"inertial": "H q̈", "coriolis": "C q̇", "gravity": "gravity", "friction": "friction"}
    for s in STATES:
        parts = note_parts(s)
        for j in (0, 1):
            sizes = sorted(((abs(v[j]), n) for n, v in parts.items()), reverse=True)
            right = _right(f"dominant-part-gamma{j + 1}", s)
            if sizes[0][0] - sizes[1][0] <= 0.01 * max(sizes[0][0], 1e-12):
                assert right.startswith("no single part"), (s, j, sizes)
            else:
                assert text[sizes[0][1]] in right, (s, j, sizes)


def test_reversing_qd2_changes_e_by_the_cross_term_of_h12():
    for s in STATES:
        p, q2, (qd1, qd2) = s.params, s.q[1], s.qd
        H12 = p.zz2 + p.l1 * p.mx2 * np.cos(q2)
        change = -2 * H12 * qd1 * qd2  # E(−θ̇2) − E(θ̇2)
        expected = "stays the same" if change == 0 else ("grows" if change > 0 else "shrinks")
        assert _right("kinetic-energy-reverse-qd2", s) == expected, s


def test_the_pd_leaves_the_static_error_of_gravity_and_offsets():
    for s in STATES:
        p, q2 = s.params, s.q[1]
        parts = note_parts(replace(s, qd=(0.0, 0.0), qdd=(0.0, 0.0)))
        load = parts["gravity"] + parts["friction"]  # at rest: g terms and the offsets o
        right = _right("pd-static-error", s)
        assert right.startswith("no error" if np.abs(load).max() <= 1e-9 else "a constant error"), s
        shown = concepts.question("pd-static-error").pose(s).evidence
        H11 = p.zz1 + p.n1**2 * p.Ia1 + p.zz2 + 2 * p.l1 * p.mx2 * np.cos(q2) + p.l1**2 * p.m2
        assert f"{load[0] / (H11 * 100.0**2) * 1e3:+.4g}" in shown  # e1 in mrad, Kp1 = H11 ω²


@pytest.mark.parametrize(
    "question_id, state, right",
    [
        ("coriolis-direction-joint1", HallState(q=(0.4, 0.7)), "zero"),
        (
            "coriolis-speeds-double-joint2",
            HallState(q=(0.4, 0.7), qd=(0.0, 2.0)),
            "its magnitude stays the same",
        ),
        (
            "coriolis-speeds-double-joint1",
            HallState(q=(0.4, 0.7), qd=(0.0, 2.0)),
            "its magnitude is multiplied by 4",
        ),
        ("gravity-direction-joint2", HallState(q=(0.4, 0.7), gravity=False), "zero"),
        ("friction-direction-joint1", HallState(friction=False, qd=(1.0, 1.0)), "zero"),
        ("potential-energy-sign", HallState(q=(0.4, 0.7), gravity=False), "the same"),
        (
            "pd-static-error",
            HallState(gravity=False, friction=False),
            "no error: the PD brings the arm exactly onto its target",
        ),
        (
            "dominant-part-gamma1",
            HallState(gravity=False, friction=False),
            "no single part: the largest two are equal within 1 %",
        ),
        ("h11-links-aligned", HallState(q=(0.4, 0.0)), "stays the same"),
        ("h11-links-aligned", HallState(q=(0.4, 2.0)), "grows"),
        ("h22-links-aligned", HallState(q=(0.4, 2.0)), "stays the same"),
        ("inertial-coupling-joint1", HallState(qdd=(3.0, 0.0)), "yes, it vanishes"),
        ("motor-power-sign", HallState(q=(0.4, 0.7)), "neither (q̇ᵀΓ = 0)"),
        ("coriolis-power", HallState(q=(0.4, 0.7), qd=(2.0, 0.0)), "zero"),
        ("linear-form-k-doubles", HallState(q=(0.4, 0.7), qd=(1.0, -1.0)), "it doubles"),
        ("one-sign-speed", HallState(), "Fs1 and o1"),
        ("horizontal-unidentifiable", HallState(), "MXa = mx1 + l1 m2"),
        ("no-effect-parameter", HallState(), "m1"),
        ("at-rest-identifies", HallState(q=(0.4, 0.7)), "only mx2, MXa, o1, o2"),
        ("at-rest-identifies", HallState(q=(0.4, 0.7), gravity=False), "only o1, o2"),
    ],
)
def test_an_ill_posed_or_telling_state_still_has_its_one_right_choice(question_id, state, right):
    assert _right(question_id, state) == right


def test_what_is_shown_leaves_out_what_the_state_makes_degenerate():
    """'Ask about what is shown': at rest no speed question is offered, nor one whose answer is a zero or
    a tie; moving, the Coriolis ones are; the structural questions (rank tests, W K) never are."""
    at_rest = {p.question_id for p in concepts.shown(HallState(q=(0.5, 1.0)))}
    moving = {p.question_id for p in concepts.shown(HallState(q=(0.5, 1.0), qd=(1.0, -1.5), qdd=(2.0, 1.0)))}
    assert not any(i.startswith("coriolis") for i in at_rest) and "gravity-direction-joint1" in at_rest
    assert {"coriolis-direction-joint1", "coriolis-direction-joint2", "coriolis-power"} <= moving
    structural = {q.id for q in concepts.bank() if not q.about_state}
    assert {"horizontal-unidentifiable", "linear-form-k-doubles", "h22-links-aligned"} <= structural
    assert not structural & (at_rest | moving)
    for state in STATES:
        for posed in concepts.shown(state):
            assert posed.telling and posed.choices[posed.answer].text not in ("zero", "stays the same")


def _texts(posed: concepts.Posed) -> list[str]:
    return [posed.prompt, posed.evidence, *(c.text for c in posed.choices)]


@pytest.mark.parametrize("language", ["fr", "de"])
def test_a_question_in_french_or_german_has_the_same_right_choice_and_every_text_translated(language):
    """Posed once (the model decides the right choice), shown in each page's language: the translated
    choices stay distinct, the right one is still the one the model chose, and every text with words in
    it reads in the page's language (the catalogue ``concepts`` has it), its numbers the English ones'."""
    import app.i18n  # noqa: F401  (the app's catalogues too: a voter's page has both)
    from lessons.i18n import translator
    from tests.support.shown_text import leftover

    tr = translator(language)
    number = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")
    for state in (HallState(), HallState(gravity=False), *STATES[:4]):
        for question in concepts.bank():
            posed = question.pose(state)
            shown = [tr.text(c.text) for c in posed.choices]
            assert len(set(shown)) == len(shown), (question.id, shown)
            assert shown.index(tr.text(posed.choices[posed.answer].text)) == posed.answer
            assert posed.choices[posed.answer].misconception is None
            for text in _texts(posed):
                said = tr.text(text)
                if leftover(str(text)):  # English words in it: the page's language shows others
                    assert said != str(text), (question.id, language, str(text))
                assert sorted(number.findall(said)) == sorted(number.findall(str(text))), (question.id, said)


def test_every_concept_text_goes_through_a_translator():
    """In the pseudo-language every prompt, choice, evidence and misconception is wholly ⟦…⟧: nothing of
    a question reaches a page in English whatever its language (no fragment glued outside a template)."""
    from lessons.i18n import PSEUDO, translator
    from tests.support.shown_text import leftover

    tr = translator(PSEUDO)
    for state in (HallState(), *STATES[:3]):
        for question in concepts.bank():
            posed = question.pose(state)
            for text in (
                *_texts(posed),
                *(concepts.misconception_text(c.misconception) for c in posed.choices),
            ):
                assert leftover(tr.text(text)) == "", (question.id, str(text))
            assert leftover(tr._(question.topic)) == ""
