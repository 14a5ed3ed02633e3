"""References into ``dynamics``: how lessons name an equation or an answer without retyping it.

A reference is ``kind:target[index]``; indices are 1-based, as in the note (H12 is ``derive:H[1,2]``).

==================================  ====================================================================
``derive:KEY``, ``derive:H[1,2]``   a step of ``dynamics.model.derivation.derive()`` (an entry of a matrix)
``appendix:KEY[...]``               a step of ``appendix()`` (§4); for ``regroup[3]``, the right-hand side
``regressor:MODEL[row,PARAM]``      the entry of W of that model in row ``row``, column of ``PARAM``
``linear:MODEL[row]``               row ``row`` of W K (the torque written with the model's parameters)
``regrouped:Ja``                    what a regrouped parameter stands for (``linear_form.REGROUPED``)
``relation:mx2``                    a parameter in other words: mx2 = m2 c2, c2 = mx2 / m2, Ja, MXa
``symbol:NAME``                     the symbol itself
``rank:MODEL``, ``count:MODEL``     rank of the stacked W of eq. (29) (from the numbers), size of K
``samples:MODEL``                   the fewest random states whose stacked W reaches that rank
``params:MODEL``                    K of that model as a column (for display)
``vector:chi``                      χ of eq. (3) (for display)
``newton:KEY[...]``                 a step of ``dynamics.model.newton_euler.derive()`` (``newton:moment2[3]``)
``property:KEY[...]``               a step of ``dynamics.model.properties_form.properties()`` (``N[1,2]``)
``energy:MODEL[PARAM]``             the entry of h (E + U = h K) of that model under ``PARAM``
``power:MODEL[PARAM]``              the entry of the power model's row ḣ + π (q̇ᵀΓ = (ḣ + π) K)
``control:KEY[...]``                a step of ``dynamics.control.derivation.closed_loop()`` (the control
                                    lab: ``error[1]``, ``Kp``, ``Kv``, ``computed_torque[2]``, ``pd_share``)
==================================  ====================================================================

An exercise's answer is a formula in the students' syntax whose names may be references in braces:
``"{derive:E1} - {derive:E1_link}"`` (the rotor's energy), ``"mx2*{derive:vO2_x_omega2[1]}"``.
"""

from __future__ import annotations

import re
from functools import cache

import sympy as sp

from dynamics import Params, base_parameters, minimum_samples, parameter_names
from dynamics.control.derivation import closed_loop
from dynamics.model import symbols as s
from dynamics.model.derivation import appendix, derive
from dynamics.model.linear_form import REGROUPED, K_symbols, regressor
from dynamics.model.linear_models import MODELS
from dynamics.model.symbols import Sym

from .build import symbol, symbol_table, to_sympy
from .parse import LIMITS, Limits, parse

_REF = re.compile(r"^(?P<kind>[a-z]+):(?P<target>[A-Za-z0-9_]+)(?:\[(?P<index>[^\]]*)\])?$")
_BRACED = re.compile(r"\{([^{}]+)\}")

KINDS = (
    "derive",
    "appendix",
    "regressor",
    "linear",
    "regrouped",
    "relation",
    "symbol",
    "rank",
    "count",
    "samples",
    "params",
    "vector",
    "newton",
    "property",
    "energy",
    "power",
    "control",
)


class ReferenceError_(ValueError):
    """A reference that does not resolve (a teacher's typo): the message says what is known."""


def _indices(text: str | None) -> tuple[str, ...]:
    if text is None:
        return ()
    return tuple(part.strip() for part in text.split(","))


def _pick(obj: Sym, index: tuple[str, ...], ref: str) -> Sym:
    if not index:
        return obj
    try:
        numbers = [int(i) - 1 for i in index]
    except ValueError:
        raise ReferenceError_(f"{ref}: indices must be numbers from 1") from None
    if any(n < 0 for n in numbers):
        raise ReferenceError_(f"{ref}: indices start at 1")
    try:
        if isinstance(obj, sp.MatrixBase):
            if len(numbers) == 1:
                if obj.shape[1] == 1:
                    return obj[numbers[0], 0]
                if obj.shape[0] == 1:
                    return obj[0, numbers[0]]
                raise ReferenceError_(f"{ref}: a matrix needs two indices")
            return obj[numbers[0], numbers[1]]
        if isinstance(obj, sp.Tuple) and len(numbers) == 1:
            item = obj[numbers[0]]
            return item.rhs if isinstance(item, sp.Eq) else item
    except IndexError:
        raise ReferenceError_(f"{ref}: index out of range for a {getattr(obj, 'shape', len(obj))}") from None
    raise ReferenceError_(f"{ref}: cannot index a {type(obj).__name__}")


@cache
def resolve(ref: str) -> Sym:
    """The sympy object a reference names (an expression, or a matrix for display references)."""
    m = _REF.match(ref.strip())
    if not m:
        raise ReferenceError_(f"{ref!r} is not a reference (kind:target[index]); kinds: {', '.join(KINDS)}")
    kind, target, index = m["kind"], m["target"], _indices(m["index"])
    if kind in ("derive", "appendix", "control"):
        steps = {"derive": derive, "appendix": appendix, "control": closed_loop}[kind]()
        if target not in steps:
            raise ReferenceError_(f"{ref}: no step {target!r}; steps: {', '.join(steps)}")
        return _pick(steps[target], index, ref)
    if kind in ("newton", "property"):
        steps = route_steps(kind)
        if target not in steps:
            raise ReferenceError_(f"{ref}: no step {target!r}; steps: {', '.join(steps)}")
        return _pick(steps[target], index, ref)
    if kind in ("energy", "power"):
        return _energy_ref(kind, target, index, ref)
    if kind in ("regressor", "linear", "rank", "count", "samples", "params"):
        if target not in MODELS:
            raise ReferenceError_(f"{ref}: no model {target!r}; models: {', '.join(MODELS)}")
        return _model_ref(kind, target, index, ref)
    if kind == "regrouped":
        sym = s.by_name.get(target)
        if sym is None or sym not in REGROUPED:
            raise ReferenceError_(f"{ref}: regrouped parameters are {', '.join(str(k) for k in REGROUPED)}")
        return REGROUPED[sym]
    if kind == "relation":
        table = _relations()
        if target not in table:
            raise ReferenceError_(f"{ref}: relations are known for {', '.join(table)}")
        return table[target]
    if kind == "symbol":
        try:
            return symbol(target)
        except KeyError:
            raise ReferenceError_(f"{ref}: no symbol {target!r}") from None
    if kind == "vector":
        groups = {"chi": s.chi, "standard": s.standard, "friction": s.friction, "q": s.q, "qd": s.qd}
        if target not in groups:
            raise ReferenceError_(f"{ref}: vectors are {', '.join(groups)}")
        return sp.Matrix(groups[target])
    raise ReferenceError_(f"{ref}: unknown kind {kind!r}; kinds: {', '.join(KINDS)}")


def _model_ref(kind: str, model: str, index: tuple[str, ...], ref: str) -> Sym:
    if kind == "regressor":
        if len(index) != 2:
            raise ReferenceError_(f"{ref}: write regressor:MODEL[row, PARAM]")
        names = parameter_names(model)
        col = index[1]
        if col not in names:
            raise ReferenceError_(f"{ref}: {model} has parameters {', '.join(names)}")
        return _pick(regressor(model), (index[0], str(names.index(col) + 1)), ref)
    if kind == "linear":
        WK = (regressor(model) * sp.Matrix(K_symbols(model))).applyfunc(sp.expand)
        return _pick(WK, index, ref)
    if kind == "params":
        return sp.Matrix(K_symbols(model))
    if kind == "count":
        return sp.Integer(len(parameter_names(model)))
    if kind == "rank":
        return sp.Integer(base_parameters(Params(), model).rank)
    return sp.Integer(minimum_samples(Params(), model))


def route_steps(kind: str):
    """The Newton–Euler derivation ('newton') or the properties of the model ('property')."""
    if kind == "newton":
        from dynamics.model.newton_euler import derive

        return derive()
    from dynamics.model.properties_form import properties

    return properties()


def _energy_ref(kind: str, model: str, index: tuple[str, ...], ref: str) -> sp.Basic:
    from dynamics.model.energy_form import energy_regressor, power_regressor
    from dynamics.model.linear_models import MODELS, parameter_names

    if model not in MODELS:
        raise ReferenceError_(f"{ref}: no model {model!r}; models: {', '.join(MODELS)}")
    names = parameter_names(model)
    if len(index) != 1 or index[0] not in names:
        raise ReferenceError_(f"{ref}: write {kind}:{model}[PARAM], PARAM one of {', '.join(names)}")
    row = energy_regressor(model) if kind == "energy" else power_regressor(model)
    return row[0, names.index(index[0])]


@cache
def _relations() -> dict[str, Sym]:
    return {
        "mx1": s.m1 * s.c1,
        "mx2": s.m2 * s.c2,
        "c1": s.mx1 / s.m1,
        "c2": s.mx2 / s.m2,
        "Ja": REGROUPED[s.Ja],
        "MXa": REGROUPED[s.MXa],
    }


@cache
def relations() -> dict[Sym, Sym]:
    """The names defined by others, written with the parameters they are defined by: c_j = mx_j / m_j,
    Ja, MXa (eqs. (28), (34)) and the appendix's zz1', mx1', zz2', Ia2' (for symbolic checks, and for
    the random states of ``lessons.sampling``, where each takes the value of its definition)."""
    table = _relations()
    primed = {eq.lhs: eq.rhs for eq in appendix()["regroup"]}
    return {s.c1: table["c1"], s.c2: table["c2"], s.Ja: table["Ja"], s.MXa: table["MXa"], **primed}


def references_in(answer: str) -> list[str]:
    """The references of an answer formula, in order."""
    return _BRACED.findall(answer)


def regroup(expr: Sym, names: tuple[str, ...]) -> Sym:
    """``expr`` written with the regrouped parameters ``names`` (Ja, MXa) in place of those they absorb.

    The note's choice (``dynamics.model.linear_form``): Ja takes the place of zz1, MXa that of mx1.
    """
    absorbed = {"Ja": s.zz1, "MXa": s.mx1}
    for name in names:
        k = s.by_name[name]
        old = absorbed[name]
        expr = sp.expand(expr.subs(old, k - (REGROUPED[k] - old)))  # Ja = zz1 + rest: zz1 = Ja - rest
    return expr


@cache
def answer_expr(
    answer: str, settings: tuple[tuple[str, float], ...] = (), regrouped: tuple[str, ...] = ()
) -> Sym:
    """The expression of an exercise's answer: a formula whose ``{references}`` are resolved.

    ``settings``: names set to numbers afterwards (``(("g", 0),)`` for the horizontal plane);
    ``regrouped``: regrouped parameters to write it with (``("MXa",)``: mx1 + l1 m2 becomes MXa).

    >>> answer_expr("{derive:H[1,2]}")
    l1*mx2*cos(q2) + zz2
    >>> answer_expr("{derive:E1} - {derive:E1_link}")
    Ia1*n1**2*qd1**2/2
    """
    refs = references_in(answer)
    extra = {f"REF{i}": f"REF{i}" for i in range(len(refs))}
    counter = iter(range(len(refs)))
    text = _BRACED.sub(lambda _: f"REF{next(counter)}", answer)
    table: dict[str, Sym] = dict(symbol_table())
    for i, ref in enumerate(refs):
        value = resolve(ref)
        if isinstance(value, sp.MatrixBase):
            raise ReferenceError_(f"{ref} is a matrix: an answer needs one entry, e.g. {ref}[1,2]")
        table[f"REF{i}"] = value
    roomy = Limits(max_length=10 * LIMITS.max_length, max_nodes=10 * LIMITS.max_nodes)
    expr = to_sympy(parse(text, None, extra=extra, limits=roomy), table)
    if settings:
        expr = expr.subs({symbol(name): sp.nsimplify(value) for name, value in settings})
    if regrouped:
        expr = regroup(expr, regrouped)
    return sp.expand(expr) if expr.is_Add or expr.is_Mul else expr
