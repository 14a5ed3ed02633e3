"""Γ = W K for the four models of §3, W against the Jacobian of the derivation, and the rank test."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from dynamics import MODELS, Params, base_parameters, idm, parameter_names, parameter_vector, regressor, stack
from dynamics.model import symbols as s
from dynamics.model.base_params import numerical_rank, random_states, stacked_regressor
from dynamics.model.linear_form import regressor as symbolic_regressor


@pytest.mark.parametrize("model", list(MODELS))
def test_W_times_K_is_the_idm(model, rng):
    p = Params()
    spec = MODELS[model]
    q, qd, qdd = random_states(300, rng)
    W = regressor(q, qd, qdd, p, model)
    assert W.shape == (300, 2, len(parameter_names(model)))
    np.testing.assert_allclose(
        W @ parameter_vector(p, model),
        idm(q, qd, qdd, p, spec.gravity, spec.friction),
        rtol=1e-12,
        atol=1e-12,
    )


@pytest.mark.parametrize("model", list(MODELS))
def test_numeric_W_is_the_lambdified_jacobian(model, rng):
    p = Params()
    consts = {s.l1: p.l1, s.g: p.g, s.n1: p.n1, s.n2: p.n2}
    f = sp.lambdify([*s.q, *s.qd, *s.qdd], symbolic_regressor(model).subs(consts), modules="numpy")
    q, qd, qdd = random_states(20, rng)
    W = regressor(q, qd, qdd, p, model)
    for i in range(20):
        np.testing.assert_allclose(
            W[i], np.array(f(*q[i], *qd[i], *qdd[i]), dtype=float), rtol=1e-13, atol=1e-14
        )


@pytest.mark.parametrize("model", list(MODELS))
def test_rank_is_the_one_the_note_announces(model):
    """Ranks 4, 10, 11 and 11 (the standard model has 14 columns: m1 has no effect, Ia1 and m2 merge)."""
    b = base_parameters(Params(), model)
    assert b.rank == MODELS[model].rank
    assert (
        len(b.names)
        == {"horizontal": 4, "horizontal_friction": 10, "vertical_friction": 11, "standard": 14}[model]
    )


def test_the_numbers_find_Ja_and_MXa():
    p = Params()
    b = base_parameters(p, "standard", order="note")
    assert b.dependent == tuple(parameter_names("standard").index(n) for n in ("m1", "Ia1", "m2"))
    K = parameter_vector(p, "standard")
    base = dict(zip(b.base_names, b.base_vector(K), strict=True))
    Ja, MXa = parameter_vector(p, "vertical_friction")[[0, 3]]
    assert base["zz1"] == pytest.approx(Ja, rel=1e-10)  # zz1 + n1² Ia1 + l1² m2
    assert base["mx1"] == pytest.approx(MXa, rel=1e-10)  # mx1 + l1 m2
    assert "n1²" in b.describe(p)[0] and "l1²" in b.describe(p)[0]


def test_generated_regroupings_are_what_the_numbers_find():
    """The coefficients that codegen writes from linear_form.REGROUPED (and the glossary shows) are the
    ones the QR of random regressors recovers, for constants other than the defaults."""
    from dynamics import GLOSSARY
    from dynamics.model._kernels import REGROUPED_TEXT, regrouping_coefficients

    p = Params(l1=0.37, n1=13.0, n2=7.0)
    b = base_parameters(p, "standard", order="note")
    names = parameter_names("standard")
    for kept, regrouped in (("zz1", "Ja"), ("mx1", "MXa")):
        row = b.combination[b.base_names.index(kept)]
        found = {n: c for n, c in zip(names, row, strict=True) if abs(c) > 1e-12}
        expected = regrouping_coefficients(p)[regrouped]
        assert found.keys() == expected.keys()
        for name, c in expected.items():
            assert found[name] == pytest.approx(c, rel=1e-9), (regrouped, name)
        assert REGROUPED_TEXT[regrouped] in GLOSSARY[regrouped].meaning
    assert REGROUPED_TEXT == {"Ja": "zz1 + n1²·Ia1 + l1²·m2", "MXa": "mx1 + l1·m2"}  # eqs. (28), (34)


def test_pivoted_qr_keeps_Ia1_and_reports_Ja_over_n1_squared():
    p = Params()
    b = base_parameters(p, "standard", order="pivoted")
    assert "Ia1" in b.base_names and "zz1" not in b.base_names
    K = parameter_vector(p, "standard")
    value = dict(zip(b.base_names, b.base_vector(K), strict=True))["Ia1"]
    assert value == pytest.approx(parameter_vector(p, "vertical_friction")[0] / p.n1**2, rel=1e-10)


def test_base_parameters_predict_the_torque_like_the_full_vector(rng):
    p = Params()
    b = base_parameters(p, "standard", order="pivoted")
    q, qd, qdd = random_states(50, rng)
    W = stacked_regressor(q, qd, qdd, p, "standard")
    K = parameter_vector(p, "standard")
    np.testing.assert_allclose(W[:, list(b.independent)] @ b.base_vector(K), W @ K, rtol=1e-10, atol=1e-12)


def test_friction_needs_speeds_of_both_signs(rng):
    """With every θ̇i > 0, sgn(θ̇i) is the column of ones: Fs_i and o_i merge, one rank lost per joint."""
    p = Params()
    q, qd, qdd = random_states(100, rng)
    rank_one_sign = numerical_rank(stacked_regressor(q, np.abs(qd) + 0.1, qdd, p, "vertical_friction"))[0]
    assert rank_one_sign == MODELS["vertical_friction"].rank - 2


def test_rank_tolerance_is_relative_to_units(rng):
    """The same rank whether torques are in N·m or in mN·m (an absolute tolerance would change it)."""
    q, qd, qdd = random_states(100, rng)
    W = stacked_regressor(q, qd, qdd, Params(), "standard")
    assert numerical_rank(W)[0] == numerical_rank(W * 1e-6)[0] == numerical_rank(W * 1e6)[0] == 11


def test_stack_puts_all_joint1_rows_first():
    W = np.arange(12.0).reshape(3, 2, 2)
    np.testing.assert_array_equal(stack(W), np.concatenate([W[:, 0], W[:, 1]]))
    with pytest.raises(ValueError, match="expected shape"):
        stack(np.zeros((3, 3)))


def test_unknown_model_lists_the_known_ones():
    with pytest.raises(ValueError, match="choose one of horizontal, horizontal_friction"):
        parameter_names("vertical")


def test_base_parameters_are_named_after_the_notes_regroupings():
    p = Params()
    note = base_parameters(p, "standard", order="note").describe(p)
    pivoted = base_parameters(p, "standard", order="pivoted").describe(p)
    assert note[0].endswith("= Ja") and note[1].endswith("= MXa")
    assert any(line.startswith("Ia1 ->") and line.endswith("= Ja/n1²") for line in pivoted)
    # with other gear ratios and lengths the numbers change, the names do not
    q = Params(n1=120.0, l1=0.4, mx1=0.15, zz1=0.06)
    assert base_parameters(q, "standard", order="note").describe(q)[:2][0].endswith("= Ja")


def test_note_order_agrees_with_the_rank_on_a_motion_that_loses_it(rng):
    """Joint 2 still: its columns vanish or merge. The note-order choice keeps exactly rank columns."""
    from dynamics.model.base_params import base_parameters_of

    p = Params()
    q, qd, qdd = random_states(200, rng)
    q[:, 1], qd[:, 1], qdd[:, 1] = 0.3, 0.0, 0.0
    W = stacked_regressor(q, qd, qdd, p, "standard")
    for order in ("note", "pivoted"):
        b = base_parameters_of(W, parameter_names("standard"), order)
        assert len(b.independent) == b.rank == numerical_rank(W)[0] < 11


@pytest.mark.parametrize("order", ["note", "pivoted"])
def test_labels_come_from_the_structure_not_from_coinciding_numbers(order, rng):
    """With l1 = 1 m, l1² and l1 are the same number (and with n1 = n2, n1² and n2²): the labels still
    say which constant each coefficient is, as an arm with other constants shows. Each label, evaluated
    for those other constants, is the coefficient the numbers give there for the same columns."""
    import re

    p = Params(l1=1.0, n1=50.0, n2=50.0)
    b = base_parameters(p, "standard", order=order)
    lines = b.describe(p)
    if order == "note":
        assert lines[0] == "zz1 -> zz1 + 2500 Ia1 (n1²) + 1 m2 (l1²) = Ja"
        assert lines[1] == "mx1 -> mx1 + 1 m2 (l1) = MXa"
    other = Params(l1=0.37, n1=7.0, n2=11.0)
    q, qd, qdd = random_states(100, rng)
    W = stacked_regressor(q, qd, qdd, other, "standard")
    ind, dep = list(b.independent), list(b.dependent)
    beta, *_ = np.linalg.lstsq(W[:, ind], W[:, dep], rcond=None)
    values = {"l1": other.l1, "n1": other.n1, "n2": other.n2, "g": other.g}
    labelled = 0
    for i, line in enumerate(lines):
        for sign, name, label in re.findall(r"([+-]) [\d.e+-]+ (\w+) \(([^)]*)\)", line):
            top, _, bottom = label.partition("/")

            def product(text: str) -> float:
                out = 1.0
                for factor in text.split():
                    if re.fullmatch(r"[\d.]+", factor):
                        out *= float(factor)
                        continue
                    base, power = re.fullmatch(r"([a-z]+\d?)(²?)", factor).groups()
                    out *= values[base] ** (2 if power else 1)
                return out

            expected = (-1 if sign == "-" else 1) * product(top) / (product(bottom) if bottom else 1.0)
            got = beta[i, dep.index(b.names.index(name))]
            assert got == pytest.approx(expected, rel=1e-8), (line, name, label)
            labelled += 1
    assert labelled >= 2
    assert "n2" not in " ".join(lines)  # no coefficient of this arm's W holds n2


def test_a_motion_that_excites_less_than_the_structure_gets_no_labels(rng):
    """Joint 2 still: its dependencies are the motion's, not the model's; no constant is named for them."""
    from dynamics.model.base_params import base_parameters_of

    p = Params()
    q, qd, qdd = random_states(200, rng)
    q[:, 1], qd[:, 1], qdd[:, 1] = 0.3, 0.0, 0.0
    b = base_parameters_of(
        stacked_regressor(q, qd, qdd, p, "standard"), parameter_names("standard"), "note", "standard"
    )
    assert b.exact(p) is None
    assert not any("(" in line or "=" in line for line in b.describe(p))
