"""Parameters: defaults that describe a real arm, validation with clear messages, the glossary complete."""

from __future__ import annotations

import dataclasses
import math

import pytest

from dynamics import GLOSSARY, MODELS, PARAM_GROUPS, Params, problems


def test_defaults_are_physical():
    p = Params()
    assert problems(p) == []
    for j in (1, 2):  # inertia about the centre of mass is positive, the centre lies on the link
        zz, mx, m = (getattr(p, f"{n}{j}") for n in ("zz", "mx", "m"))
        assert zz - mx**2 / m > 0
    assert 0 < p.mx1 / p.m1 <= p.l1 and 0 < p.mx2 / p.m2 <= p.l2


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"m2": -1.0}, "m2 = -1.0 kg: a mass must be positive"),
        ({"m1": 0.0}, "m1 = 0.0 kg: a mass must be positive"),
        ({"zz1": math.nan}, "zz1 = nan is not a finite number"),
        ({"Fv2": math.inf}, "Fv2 = inf is not a finite number"),
        ({"zz2": 0.001}, "zz2 = 0.001 kg·m² is below mx2²/m2"),
        ({"Ia1": -1e-6}, "Ia1 = -1e-06 kg·m²: inertia of the rotor of motor 1"),
        ({"Fs1": -0.1}, "Fs1 = -0.1 N·m: Coulomb friction of joint 1 cannot be negative"),
        ({"l1": 0.0}, "l1 = 0.0 m: a length must be positive"),
        ({"n2": 0.0}, "n2 = 0.0: a gear ratio must be positive"),
        ({"g": -9.81}, "gravity cannot be negative"),
    ],
)
def test_impossible_values_are_refused_with_a_clear_message(change, message):
    with pytest.raises(ValueError, match="invalid parameters") as info:
        Params(**change)
    assert message in str(info.value)


def test_every_problem_is_listed_at_once():
    found = problems({**Params().as_dict(), "m1": -1.0, "m2": -2.0})
    assert len(found) == 2


def test_offsets_may_be_negative():
    assert Params(o1=-0.05, o2=0.05).o1 == -0.05


def test_from_mapping_reports_unknown_names_and_non_numbers():
    assert Params.from_mapping({"m2": "1.5"}).m2 == 1.5
    with pytest.raises(ValueError, match="unknown parameter"):
        Params.from_mapping({"mass2": 1.0})
    with pytest.raises(ValueError, match="m2 must be a number"):
        Params.from_mapping({"m2": "heavy"})


def test_params_are_frozen_and_hashable():
    p = Params()
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.m2 = 3.0  # type: ignore[misc]
    assert hash(p) == hash(Params())
    assert p.replace(m2=0.3).m2 == 0.3


def test_glossary_covers_every_parameter_and_model_name():
    fields = {f.name for f in dataclasses.fields(Params)}
    assert fields <= set(GLOSSARY)
    for model in MODELS.values():
        assert set(model.names) <= set(GLOSSARY)
    for group in PARAM_GROUPS.values():
        assert set(group) <= fields
    assert sorted(n for g in PARAM_GROUPS.values() for n in g) == sorted(fields)
    for entry in GLOSSARY.values():
        assert entry.unit and entry.meaning and entry.latex and entry.note


def test_numpy_scalars_are_taken_as_floats():
    import numpy as np

    p = Params(m2=np.float32(0.5), n1=np.int64(30), zz1=np.float64(0.03), l1=2)
    assert (p.m2, p.n1, p.zz1, p.l1) == (0.5, 30.0, 0.03, 2.0)
    assert all(type(v) is float for v in p.as_dict().values())
    assert problems({**Params().as_dict(), "m2": np.float32(1.0)}) == []
    with pytest.raises(ValueError, match="m2 = nan is not a finite number"):
        Params(m2=np.float32("nan"))
    with pytest.raises(ValueError, match=r"m2 must be a number, got np\.True_"):
        Params(m2=np.bool_(True))
    with pytest.raises(ValueError, match=r"m2 = 10000000… \(401 digits\) is not a finite number"):
        Params(m2=10**400)


def test_every_symbol_of_the_derivation_is_a_glossary_entry_and_back():
    """The glossary is the list of names: each entry that is not a derived quantity has its sympy symbol."""
    from dynamics.model import symbols as s

    assert set(s.by_name) == {n for n, e in GLOSSARY.items() if e.kind != "derived"}
