"""The four solids of the appendix, in numbers: the generated kernels against the derivation, the note's
IDM with the primed parameters, and the identification lab on data of that arm.

The appendix's claim is that an identification with the note's regressor finds the primed parameters.
With data generated from the four solids (no noise, exact derivatives), the base parameters identified
must be the note's combinations (Ja, MXa...) of zz1', mx1', zz2', Ia2', computed here from the
symbolic derivation, and must differ from the unprimed ones by far more than the estimate's error.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from dynamics import Params, idm, parameter_names, regressor
from dynamics.identification import LabConfig, MeasurementConfig, run
from dynamics.identification.base_set import true_base_vector
from dynamics.model import symbols as s
from dynamics.model.derivation import appendix
from dynamics.model.four_solids import Rotor2, four_solids_ddm, four_solids_idm, note_parameter_vector, primed
from dynamics.model.linear_form import K_in_standard


def _states(n: int, seed: int):
    rng = np.random.default_rng(seed)
    return rng.uniform(-3, 3, (n, 2)), rng.uniform(-2, 2, (n, 2)), rng.uniform(-5, 5, (n, 2))


def _numbers(p: Params, rotor: Rotor2) -> dict[sp.Symbol, float]:
    return {**{s.by_name[k]: v for k, v in p.as_dict().items()}, s.mr2: rotor.mr2, s.r1: rotor.r1}


@pytest.mark.parametrize("gravity", [True, False])
def test_the_kernels_are_the_derivations_four_solids(gravity):
    """four_solids_idm against the appendix's Γ' evaluated by sympy, state by state."""
    p, rotor = Params(), Rotor2(mr2=0.05, r1=0.2)
    q, qd, qdd = _states(20, 1)
    Gamma = appendix()["Gamma_prime"].subs(_numbers(p, rotor) | ({} if gravity else {s.g: 0}))
    f = sp.lambdify((*s.q, *s.qd, *s.qdd), Gamma, "numpy")
    expected = np.array([np.ravel(f(*a, *b, *c)) for a, b, c in zip(q, qd, qdd, strict=True)])
    np.testing.assert_allclose(
        four_solids_idm(q, qd, qdd, p, rotor, gravity), expected, rtol=1e-12, atol=1e-14
    )


def test_the_direct_model_of_the_four_solids_inverts_their_idm():
    p, rotor = Params(), Rotor2()
    q, qd, qdd = _states(50, 2)
    np.testing.assert_allclose(four_solids_ddm(q, qd, four_solids_idm(q, qd, qdd, p, rotor), p, rotor), qdd)


def test_the_notes_idm_with_the_primed_parameters_gives_the_four_solids_torques():
    p, rotor = Params(), Rotor2()
    q, qd, qdd = _states(50, 3)
    W = regressor(q, qd, qdd, p, "standard")
    np.testing.assert_allclose(
        W @ note_parameter_vector(p, rotor, "standard"), four_solids_idm(q, qd, qdd, p, rotor), rtol=1e-12
    )
    extra = four_solids_idm(q, qd, qdd, p, rotor) - idm(q, qd, qdd, p)  # the note's unprimed model is off
    assert np.abs(extra).max() > 1e-3


def _primed_expected(p: Params, rotor: Rotor2, model: str) -> np.ndarray:
    """The note's K of ``model`` with the primed parameters, from the symbolic derivation."""
    regroup = {eq.lhs: eq.rhs for eq in appendix()["regroup"]}
    to_primed = {u: regroup[pr] for pr, u in s.unprimed.items()}
    numbers = _numbers(p, rotor)
    return np.array([float(k.subs(to_primed).subs(numbers)) for k in K_in_standard(model)])


@pytest.mark.parametrize("model", ["vertical_friction", "horizontal_friction"])
def test_identified_on_four_solid_data_the_base_parameters_are_the_primed_combinations(model):
    config = LabConfig(
        model=model,
        seed=4,
        true_model="appendix",
        trajectory="random",
        measurement=MeasurementConfig.with_noise("none", duration=4.0),
        derivatives="exact",
    )
    r = run(config)
    assert r.names == parameter_names(model)
    expected = _primed_expected(r.truth, config.rotor, model)
    np.testing.assert_allclose(r.true_K, expected, rtol=1e-12)
    np.testing.assert_allclose(r.estimate.K, expected, rtol=1e-7, atol=1e-12)
    unprimed = true_base_vector(r.truth, model)
    moved = np.abs(expected - unprimed) / np.abs(unprimed)
    for name in ("Ja", "zz2", "Ia2", *(("MXa",) if model.startswith("vertical") else ())):
        assert moved[r.names.index(name)] > 1e-3, name  # the appendix matters, far beyond rounding


def test_closed_loop_data_of_the_four_solids_also_give_the_primed_parameters():
    config = LabConfig(
        seed=2,
        true_model="appendix",
        trajectory="random",
        measurement=MeasurementConfig.with_noise("none", duration=3.0, source="closed_loop"),
        derivatives="exact",
    )
    r = run(config)
    np.testing.assert_allclose(r.estimate.K, _primed_expected(r.truth, config.rotor, config.model), rtol=1e-6)


def test_the_note_model_stays_the_default_and_a_bad_true_model_is_refused():
    assert LabConfig().true_model == "note"
    with pytest.raises(ValueError, match="true_model must be one of note, appendix"):
        LabConfig(true_model="pinocchio")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"mr2 = -1\.0 kg"):
        Rotor2(mr2=-1.0)


def test_primed_values_are_the_appendix_regrouping():
    p, rotor = Params(), Rotor2()
    regroup = {eq.lhs: eq.rhs for eq in appendix()["regroup"]}
    numbers = _numbers(p, rotor)
    for pr, u in s.unprimed.items():
        assert primed(p, rotor)[u.name] == pytest.approx(float(regroup[pr].subs(numbers)), rel=1e-14)
