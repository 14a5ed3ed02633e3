"""Generate the numeric kernels (``dynamics/model/_kernels.py``) from the symbolic derivation.

Why generate: the numbers must be the derivation's, and the import must not wait for sympy. Why not
``lambdify``: speed on 10^6 samples is decided by how many passes over memory the code makes, so the
printer here (1) hoists every product of constants into a scalar computed once per call; (2) gets sin
and cos of θ1 and θ2 from one call each (the half-angle tangent), and cos(θ1+θ2), sin(θ1+θ2) from those
(a cosine costs as much as ~20 multiplications); (3) factors each expression greedily (multivariate
Horner) and computes subexpressions shared by several outputs once, to cut array operations; (4) writes
x² as x*x.

Run ``python -m dynamics.model.codegen`` after changing the derivation; ``--check`` exits non-zero when the
committed file is stale (the test suite runs that check). Besides the kernels it writes the tables the
library reads: where each kernel's outputs go (``LAYOUTS``) and what the regrouped parameters are
(``REGROUPED_TEXT``, ``regrouping_coefficients``). After a merge conflict in ``_kernels.py``, take
either side (``git checkout --ours dynamics/model/_kernels.py``) and run the generator again.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import sympy as sp
from sympy import cos, sign, sin

from . import symbols as s
from .derivation import appendix, derive, state_terms
from .energy_form import energy_regressor, friction_power_regressor
from .glossary import PARTS
from .linear_form import REGROUPED, K_in_standard, regressor, torque
from .linear_models import MODELS
from .params import Params
from .symbols import Sym

TARGET = Path(__file__).with_name("_kernels.py")

# What the kernels read from ``p``: the fields of Params, and the appendix's rotor 2 for the four-solid
# kernels (``dynamics.model.four_solids`` passes both).
PARAM_NAMES = (*Params.__dataclass_fields__, *(sym.name for sym in s.appendix))
PARAM_SYMBOLS = {s.by_name[n] for n in PARAM_NAMES if n in s.by_name}

# Array symbols standing for the trigonometric functions of the joint angles.
s1, c1, s2, c2, s12, c12 = sp.symbols("s1 c1 s2 c2 s12 c12", real=True)
sgn1, sgn2 = sp.symbols("sgn1 sgn2", real=True)
h1, u1, h2, u2 = sp.symbols("h1 u1 h2 u2", real=True)
# Each line: (code, what it needs first). sin and cos of an angle come from one tangent of the half angle,
# t = tan(θ/2), cos θ = (1 - t²)/(1 + t²), sin θ = 2t/(1 + t²): exact to 1 ulp, and numpy's tan is
# vectorised (SIMD) in numpy builds where its sin and cos are not: several times cheaper a sample.
_TRIG_LINES: dict[sp.Symbol, tuple[str, tuple[sp.Symbol, ...]]] = {
    h1: ("h1 = tan(0.5*q1)  # half-angle tangent: sin and cos of q1 from one call", ()),
    u1: ("u1 = 1/(1 + h1*h1)", (h1,)),
    s1: ("s1 = (h1 + h1)*u1  # sin(q1)", (h1, u1)),
    c1: ("c1 = (1 - h1*h1)*u1  # cos(q1)", (h1, u1)),
    h2: ("h2 = tan(0.5*q2)", ()),
    u2: ("u2 = 1/(1 + h2*h2)", (h2,)),
    s2: ("s2 = (h2 + h2)*u2  # sin(q2)", (h2, u2)),
    c2: ("c2 = (1 - h2*h2)*u2  # cos(q2)", (h2, u2)),
    s12: ("s12 = s1*c2 + c1*s2  # sin(q1 + q2), no extra call", (s1, c1, s2, c2)),
    c12: ("c12 = c1*c2 - s1*s2  # cos(q1 + q2), no extra call", (s1, c1, s2, c2)),
    sgn1: ("sgn1 = sign(qd1)  # sgn(0) = 0, as in eq. (24)", ()),
    sgn2: ("sgn2 = sign(qd2)", ()),
}


def _trig_block(used: set[sp.Symbol]) -> list[str]:
    """The trigonometric lines a kernel needs, with what they need, in dependency order."""
    needed: set[sp.Symbol] = set()
    todo = [t for t in _TRIG_LINES if t in used]
    while todo:
        t = todo.pop()
        if t not in needed:
            needed.add(t)
            todo.extend(_TRIG_LINES[t][1])
    return [_TRIG_LINES[t][0] for t in _TRIG_LINES if t in needed]


def _to_arrays(expr: Sym) -> Sym:
    """Replace sin, cos and sign of the joint variables by the array symbols above."""
    table = {
        sin(s.q1): s1, cos(s.q1): c1, sin(s.q2): s2, cos(s.q2): c2,
        sin(s.q1 + s.q2): s12, cos(s.q1 + s.q2): c12, sign(s.qd1): sgn1, sign(s.qd2): sgn2,
    }  # fmt: skip
    out = sp.sympify(expr).xreplace(table)
    stray = out.atoms(sp.sin, sp.cos, sp.sign)
    if stray:
        raise ValueError(f"cannot generate code for {stray}")
    return out


Slots = tuple[tuple[int, ...], ...]  # where one output goes in the result array (several: a symmetric entry)


@dataclass
class Kernel:
    """One generated function: its name, inputs, docstring and its (name, expression) lines, and the
    layout of its result: the shape of one sample's array and, for each output, where it goes."""

    name: str
    inputs: tuple[str, ...]
    doc: str
    lines: list[tuple[str, Sym]]  # intermediate and output assignments, in order
    outputs: tuple[str, ...]
    shape: tuple[int, ...]
    slots: tuple[Slots, ...]


class _Printer:
    """Prints an expression as numpy code, constants first in every product (they are scalars)."""

    def __init__(self, scalars: set[sp.Symbol]) -> None:
        self.scalars = scalars

    def is_scalar(self, e: Sym) -> bool:
        return e.free_symbols <= self.scalars

    def __call__(self, e: Sym) -> str:
        if e.is_Symbol:
            return e.name
        if e.is_Integer:
            return str(int(e))
        if e.is_Number:
            return repr(float(e))
        if e.is_Add:
            return self._add(e)
        if e.is_Mul:
            return self._mul(e)
        if e.is_Pow:
            return self._pow(e)
        raise ValueError(f"no code for {e!r}")

    def _paren(self, e: Sym) -> str:
        text = self(e)
        return f"({text})" if e.is_Add or (e.is_Number and e < 0) else text

    def _add(self, e: Sym) -> str:
        # Array terms first, constants last: fewer temporaries when a constant is added once.
        terms = sorted(e.args, key=lambda t: (self.is_scalar(t), sp.default_sort_key(t)))
        out = ""
        for i, term in enumerate(terms):
            coeff, _ = term.as_coeff_Mul()
            negative = coeff.is_Number and coeff < 0
            text = self(-term) if negative else self(term)
            if i == 0:
                out = f"-{self._paren(-term)}" if negative else text
            else:
                out += f" - {text}" if negative else f" + {text}"
        return out

    def _mul(self, e: Sym) -> str:
        coeff, factors = e.as_coeff_mul()
        sign_ = "-" if coeff < 0 else ""
        coeff = abs(coeff)
        numer = [f for f in factors if not (f.is_Pow and f.exp.is_negative)]
        denom = [1 / f for f in factors if f.is_Pow and f.exp.is_negative]
        scal = [f for f in numer if self.is_scalar(f)]
        arr = [f for f in numer if not self.is_scalar(f)]
        pieces = [] if coeff == 1 else [self(coeff)]
        pieces += [self._paren(f) for f in scal]
        for f in arr:
            if f.is_Pow and f.exp.is_Integer and f.exp > 0:
                pieces += [self._paren(f.base)] * int(f.exp)
            else:
                pieces.append(self._paren(f))
        text = "*".join(pieces) if pieces else "1"
        for d in denom:
            text += f"/{self._paren(d) if not d.is_Mul else '(' + self(d) + ')'}"
        return sign_ + text

    def _pow(self, e: Sym) -> str:
        base, exp = e.args
        if exp.is_Integer and exp > 0:
            return "*".join([self._paren(base)] * int(exp))
        if exp == -1:
            return f"1/{self._paren(base)}"
        return f"{self._paren(base)}**{self(exp)}"


def _horner(terms: list[tuple[Sym, Counter]]) -> Sym:
    """Greedy multivariate Horner form of Σ coeff·monomial: factor out the array variable that
    occurs in the most terms, recurse on both halves."""
    if not terms:
        return sp.Integer(0)
    counts = Counter(v for _, mono in terms for v, n in mono.items() if n > 0)
    if not counts or counts.most_common(1)[0][1] < 2:
        return sp.Add(*(coeff * sp.Mul(*(v**n for v, n in mono.items())) for coeff, mono in terms))
    var = max(counts, key=lambda v: (counts[v], sp.default_sort_key(v)))
    with_v, without = [], []
    for coeff, mono in terms:
        if mono.get(var, 0) > 0:
            reduced = Counter(mono)
            reduced[var] -= 1
            with_v.append((coeff, +reduced))
        else:
            without.append((coeff, mono))
    return var * _horner(with_v) + _horner(without)


def _split(expr: Sym, arrays: set[sp.Symbol]) -> list[tuple[Sym, Counter]]:
    """Σ coeff·monomial with coeff free of array symbols; coefficients of equal monomials summed."""
    grouped: dict[tuple, Sym] = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        coeff, mono = sp.Integer(1), Counter()
        for factor in sp.Mul.make_args(term):
            base, exp = factor.as_base_exp()
            if base in arrays:
                mono[base] += int(exp)
            else:
                coeff *= factor
        key = tuple(sorted(((v.name, n) for v, n in mono.items())))
        grouped[key] = grouped.get(key, sp.Integer(0)) + coeff
    out = []
    for key, coeff in grouped.items():
        mono = Counter({sp.Symbol(name, real=True): n for name, n in key})
        out.append((sp.factor(coeff), mono))
    return out


def _emit(kernel: Kernel) -> str:
    """Source of one kernel function."""
    arrays = {sp.Symbol(n, real=True) for n in kernel.inputs} | set(_TRIG_LINES)
    constant_names: set[sp.Symbol] = set()
    scalars_used: dict[Sym, sp.Symbol] = {}
    body: list[tuple[str, Sym]] = []
    for name, expr in kernel.lines:
        expr = _to_arrays(expr)
        if not (expr.free_symbols & arrays):  # a constant of the arm: stays a scalar
            body.append((name, sp.factor(expr)))
            constant_names.add(sp.Symbol(name, real=True))
            continue
        arrays.add(sp.Symbol(name, real=True))
        if not expr.is_polynomial(*arrays):  # e.g. 1/det: printed as it stands
            body.append((name, expr))
            continue
        terms = []
        for coeff, mono in _split(expr, arrays):
            if coeff.is_Number or coeff.is_Symbol:
                terms.append((coeff, mono))
                continue
            if coeff not in scalars_used:
                scalars_used[coeff] = sp.Symbol(f"k{len(scalars_used)}", real=True)
            terms.append((scalars_used[coeff], mono))
        body.append((name, _horner(terms)))

    scalars = PARAM_SYMBOLS | set(scalars_used.values()) | constant_names
    pr = _Printer(scalars)
    used = set().union(*(e.free_symbols for _, e in body), *(k.free_symbols for k in scalars_used))
    params = [n for n in PARAM_NAMES if s.by_name.get(n) in used]

    lines = [f"def {kernel.name}({', '.join(kernel.inputs)}, p):", f'    """{kernel.doc}"""']
    lines += [f"    {n} = p.{n}" for n in params]
    lines += [f"    {k.name} = {pr(coeff)}" for coeff, k in scalars_used.items()]
    lines += [f"    {line}" for line in _trig_block(used)]
    # Subexpressions shared between outputs (H12 in both torques, g mx2 cos(θ1+θ2)...) computed once.
    shared, reduced = sp.cse([e for _, e in body], symbols=sp.numbered_symbols("x", real=True), order="none")
    pr.scalars |= {t for t, e in shared if e.free_symbols <= pr.scalars}
    lines += [f"    {t.name} = {pr(e)}" for t, e in shared]
    lines += [f"    {name} = {pr(expr)}" for (name, _), expr in zip(body, reduced, strict=True)]
    lines.append(f"    return ({', '.join(kernel.outputs)},)")
    return "\n".join(lines)


def _vector(n: int) -> tuple[Slots, ...]:
    return tuple(((i,),) for i in range(n))


def _kernels() -> list[Kernel]:
    d = derive()
    H, C = d["H"], d["C"]
    state = ("q1", "q2", "qd1", "qd2", "qdd1", "qdd2")
    out = [
        Kernel(
            "inertia_matrix",
            ("q1", "q2"),
            "H(q), eq. (17): H11, H12, H22.",
            [("H11", H[0, 0]), ("H12", H[0, 1]), ("H22", H[1, 1])],
            ("H11", "H12", "H22"),
            (2, 2),
            (((0, 0),), ((0, 1), (1, 0)), ((1, 1),)),  # H is symmetric: H12 goes to both places
        ),
        Kernel(
            "coriolis_matrix",
            ("q1", "q2", "qd1", "qd2"),
            "C(q, q̇) of Christoffel symbols: C11, C12, C21, C22.",
            [(f"C{i + 1}{j + 1}", C[i, j]) for i in range(2) for j in range(2)],
            ("C11", "C12", "C21", "C22"),
            (2, 2),
            tuple(((i, j),) for i in range(2) for j in range(2)),
        ),
        Kernel(
            "breakdown",
            state,
            "Γ's four parts, eq. (24): " + ", ".join(PARTS) + ".",
            [(f"{part}{j + 1}", d[part][j]) for part in PARTS for j in range(2)],
            tuple(f"{part}{j + 1}" for part in PARTS for j in range(2)),
            (len(PARTS), 2),
            tuple(((i, j),) for i in range(len(PARTS)) for j in range(2)),
        ),
        Kernel(
            "idm",
            state,
            "Γ of eq. (24) (g = 0 for the horizontal plane, zero friction for eq. (23)).",
            [("Gamma1", d["Gamma"][0]), ("Gamma2", d["Gamma"][1])],
            ("Gamma1", "Gamma2"),
            (2,),
            _vector(2),
        ),
    ]
    # Direct dynamic model, eq. (2): q̈ = H⁻¹ (Γ - C q̇ - G - F).
    n = [d["coriolis"][j] + d["gravity"][j] + d["friction"][j] for j in range(2)]
    out.append(_ddm("ddm", H, n, "q̈ of the direct dynamic model, eq. (2), for joint torques Γ."))
    out.append(
        Kernel(
            "energies",
            ("q1", "q2", "qd1", "qd2"),
            "Kinetic energy E, eq. (15), and potential energy U, eq. (6).",
            [("E", d["E"]), ("U", d["U"])],
            ("E", "U"),
            (2,),
            _vector(2),
        )
    )
    out += _four_solid_kernels() + _property_kernels() + _energy_kernels()
    for name, model in MODELS.items():
        W = regressor(name)
        entries = [(i, j) for i in range(2) for j in range(W.shape[1]) if W[i, j] != 0]
        out.append(
            Kernel(
                f"regressor_{name}",
                state,
                f"Non-zero entries of W for the '{name}' model, eq. {model.eq}, row by row.",
                [(f"W{i + 1}_{j + 1}", W[i, j]) for i, j in entries],
                tuple(f"W{i + 1}_{j + 1}" for i, j in entries),
                tuple(W.shape),
                tuple((e,) for e in entries),
            )
        )
    return out


def _property_kernels() -> list[Kernel]:
    """Ḣ, the second C and the power balance's terms (``dynamics.model.properties_form``)."""
    from .properties_form import properties

    d = properties()
    speeds = ("q1", "q2", "qd1", "qd2")
    Hd, Ca = d["Hdot"], d["C_alt"]
    return [
        Kernel(
            "inertia_rate",
            speeds,
            "Ḣ(q, q̇): Hdot11, Hdot12, Hdot22.",
            [(f"Hdot{i + 1}{j + 1}", Hd[i, j]) for i, j in ((0, 0), (0, 1), (1, 1))],
            ("Hdot11", "Hdot12", "Hdot22"),
            (2, 2),
            (((0, 0),), ((0, 1), (1, 0)), ((1, 1),)),  # Ḣ is symmetric, as H is
        ),
        Kernel(
            "coriolis_matrix_alt",
            speeds,
            "A second C with the same C q̇ (not Christoffel's): C11, C12, C21, C22.",
            [(f"C{i + 1}{j + 1}", Ca[i, j]) for i in range(2) for j in range(2)],
            ("C11", "C12", "C21", "C22"),
            (2, 2),
            tuple(((i, j),) for i in range(2) for j in range(2)),
        ),
        Kernel(
            "power_terms",
            (*speeds, "qdd1", "qdd2"),
            "dE/dt, dU/dt and the friction power q̇ᵀF.",
            [("dE_dt", d["dE_dt"]), ("dU_dt", d["dU_dt"]), ("P_friction", d["P_friction"])],
            ("dE_dt", "dU_dt", "P_friction"),
            (3,),
            _vector(3),
        ),
    ]


def _energy_kernels() -> list[Kernel]:
    """h with E + U = h K, and π with q̇ᵀF = π K, for each model: their non-zero entries (a model
    without friction has no π kernel)."""
    out = []
    for name in MODELS:
        for kind, prefix, row, inputs in (
            ("energy_regressor", "h", energy_regressor(name), ("q1", "q2", "qd1", "qd2")),
            ("friction_power", "pi", friction_power_regressor(name), ("qd1", "qd2")),
        ):
            entries = [j for j in range(row.shape[1]) if row[0, j] != 0]
            if entries:
                out.append(
                    Kernel(
                        f"{kind}_{name}",
                        inputs,
                        f"Non-zero entries of {prefix} for the '{name}' model.",
                        [(f"{prefix}_{j + 1}", row[0, j]) for j in entries],
                        tuple(f"{prefix}_{j + 1}" for j in entries),
                        (row.shape[1],),
                        tuple(((j,),) for j in entries),
                    )
                )
    return out


def _ddm(name: str, H: sp.Matrix, rest: list[sp.Expr], doc: str) -> Kernel:
    """q̈ = H⁻¹ (Γ - rest) by Cramer's rule on the 2 x 2 H (rest: what Γ holds besides H q̈)."""
    H11, H12, H22, inv_det = sp.symbols("H11 H12 H22 inv_det", real=True)
    res1, res2, G1, G2 = sp.symbols("res1 res2 Gamma1 Gamma2", real=True)
    return Kernel(
        name,
        ("q1", "q2", "qd1", "qd2", "Gamma1", "Gamma2"),
        doc,
        [
            ("H11", H[0, 0]),
            ("H12", H[0, 1]),
            ("H22", H[1, 1]),
            ("inv_det", 1 / (H11 * H22 - H12**2)),
            ("res1", G1 - rest[0]),
            ("res2", G2 - rest[1]),
            ("qdd1", inv_det * (H22 * res1 - H12 * res2)),
            ("qdd2", inv_det * (H11 * res2 - H12 * res1)),
        ],
        ("qdd1", "qdd2"),
        (2,),
        _vector(2),
    )


def _four_solid_kernels() -> list[Kernel]:
    """The appendix's arm, rotor 2 a solid of its own (§4): its IDM and DDM, from its own Lagrangian."""
    a = appendix()
    H, Gamma = a["H_prime"], a["Gamma_prime"]
    qdd = sp.Matrix(s.qdd)
    rest = [sp.expand(Gamma[j] - (H * qdd)[j]) for j in range(2)]
    return [
        Kernel(
            "four_solids_idm",
            ("q1", "q2", "qd1", "qd2", "qdd1", "qdd2"),
            "Γ of the four solids of the appendix (rotor 2 of mass mr2 at r1 on link 1), with friction.",
            [("Gamma1", Gamma[0]), ("Gamma2", Gamma[1])],
            ("Gamma1", "Gamma2"),
            (2,),
            _vector(2),
        ),
        _ddm("four_solids_ddm", H, rest, "q̈ of the four solids of the appendix, for joint torques Γ."),
    ]


def _primed_values() -> str:
    """The appendix's reinterpreted parameters, as the numbers the note's model needs (one function)."""
    regroup = {eq.lhs: eq.rhs for eq in appendix()["regroup"]}
    pr = _Printer(set())
    needed = sorted({str(v) for e in regroup.values() for v in e.free_symbols})
    body = ", ".join(pr(regroup[p]) for p in s.primed)
    return (
        "def four_solids_primed(p):\n"
        f'    """{", ".join(p.name for p in s.primed)} of eq. (45) and the weight of rotor 2 (§4)."""\n'
        + "".join(f"    {v} = p.{v}\n" for v in needed)
        + f"    return ({body},)"
    )


def _layouts(kernels: list[Kernel]) -> str:
    rows = [f"    {k.name!r}: ({k.shape!r}, {k.slots!r})," for k in kernels]
    return (
        "# Where each kernel's outputs go: (shape of one sample's result, for each output its places).\n"
        "LAYOUTS = {\n" + "\n".join(rows) + "\n}"
    )


_SUPERSCRIPTS = {2: "²", 3: "³"}


def _unicode_monomial(e: Sym) -> str:
    """n1**2*l1 -> 'n1²·l1': constants as a student reads them."""
    factors = []
    for base, exp in sorted(e.as_powers_dict().items(), key=lambda be: sp.default_sort_key(be[0])):
        factors.append(base.name + (_SUPERSCRIPTS.get(int(exp), f"^{exp}") if exp != 1 else ""))
    return "·".join(factors)


def _regroupings() -> str:
    """What each regrouped parameter is, from ``linear_form.REGROUPED``: its coefficients as numbers
    for given constants (a function of ``p``) and as text, standard parameters in the note's order."""
    pr = _Printer(set())
    texts, funcs = [], []
    for K, expr in REGROUPED.items():
        poly = sp.Poly(expr, *s.standard)
        terms = [(sym, poly.coeff_monomial(sym)) for sym in s.standard if poly.coeff_monomial(sym) != 0]
        text = " + ".join(sym.name if c == 1 else f"{_unicode_monomial(c)}·{sym.name}" for sym, c in terms)
        texts.append(f"    {K.name!r}: {text!r},")
        needed = sorted({v.name for _, c in terms for v in sp.sympify(c).free_symbols})
        body = ", ".join(f"{sym.name!r}: {pr(sp.sympify(c))}" for sym, c in terms)
        funcs.append((K.name, needed, body))
    out = [
        "# The regrouped parameters of eqs. (28) and (34) in standard parameters, as text.",
        "REGROUPED_TEXT = {\n" + "\n".join(texts) + "\n}",
        "",
        "",
    ]
    out.append("def regrouping_coefficients(p):")
    out.append(
        '    """Each regrouped parameter as {standard parameter: coefficient} for the constants of ``p``."""'
    )
    needed = sorted({v for _, vs, _ in funcs for v in vs})
    out += [f"    {v} = p.{v}" for v in needed]
    out.append("    return {")
    out += [f"        {name!r}: {{{body}}}," for name, _, body in funcs]
    out.append("    }")
    return "\n".join(out)


# The known constants the coefficients of W are monomials of, in the order of their exponents below.
STRUCTURE_CONSTANTS = (s.l1, s.n1, s.n2, s.g)


def _monomial(coeff: sp.Expr) -> tuple[tuple[int, int], tuple[int, ...]]:
    """c l1^a n1^b n2^c g^d as ((numerator, denominator) of c, (a, b, c, d)); ValueError otherwise."""
    c, rest = sp.expand(coeff).as_coeff_Mul()
    powers = rest.as_powers_dict() if rest != 1 else {}
    if not c.is_Rational or not set(powers) <= set(STRUCTURE_CONSTANTS):
        raise ValueError(f"{coeff} is not a rational times a product of powers of l1, n1, n2, g")
    exps = tuple(int(powers.get(k, 0)) for k in STRUCTURE_CONSTANTS)
    if any(powers.get(k, 0) != e for k, e in zip(STRUCTURE_CONSTANTS, exps, strict=True)):
        raise ValueError(f"{coeff}: exponents must be whole numbers")
    return (int(c.p), int(c.q)), exps


def _structure_tables() -> str:
    """W of each model as Σ (monomial of l1, n1, n2, g) × (function of the state), entry by entry, and
    what Ja and MXa stand for in the same terms: the exact structure the rank test's labels come from."""
    lines = [
        "# W of each model, exactly: (row, exponents of the function of the state (see",
        "# dynamics.model.derivation.state_terms), column, (num, den) of the rational coefficient,"
        " exponents of",
        "# (l1, n1, n2, g)).",
        "W_STRUCTURE = {",
    ]
    for name in MODELS:
        W = regressor(name)
        entries = []
        for i in range(W.shape[0]):
            for j in range(W.shape[1]):
                for monomial, coeff in state_terms(W[i, j]):
                    if coeff != 0:
                        entries.append((i, monomial, j, *_monomial(coeff)))
        lines.append(f"    {name!r}: (")
        lines += [f"        {e!r}," for e in entries]
        lines.append("    ),")
    lines += ["}", "", "# Ja and MXa, eqs. (28), (34): {standard parameter: ((num, den), exponents)}."]
    lines.append("REGROUPED_STRUCTURE = {")
    for k, expr in REGROUPED.items():
        parts = sp.Poly(expr, *s.standard).terms()
        items = ", ".join(f"{s.standard[m.index(1)].name!r}: {_monomial(c)!r}" for m, c in parts)
        lines.append(f"    {k.name!r}: {{{items}}},")
    lines.append("}")
    return "\n".join(lines)


def _parameter_vectors() -> str:
    pr = _Printer(set())
    out = []
    for name, model in MODELS.items():
        body = ", ".join(pr(e) for e in K_in_standard(name))
        needed = sorted({str(v) for e in K_in_standard(name) for v in e.free_symbols})
        out.append(
            f"def parameter_vector_{name}(p):\n"
            f'    """K of eq. {model.eq}, in the note\'s order."""\n'
            + "".join(f"    {v} = p.{v}\n" for v in needed)
            + f"    return ({body},)"
        )
    return "\n\n\n".join(out)


def generate() -> str:
    """The whole source of ``_kernels.py``."""
    torque()  # the derivation runs once here; the kernels below read its cached results
    header = (
        "# Generated by `python -m dynamics.model.codegen` from dynamics/model/derivation.py -- do not"
        " edit by hand.\n"
        '"""Numeric kernels of the 2R model, generated from the symbolic derivation.\n\n'
        "Each takes arrays of one shape (or scalars) and the parameters ``p``; constant outputs come\n"
        "back as Python floats for the caller to broadcast. The public, checked API is in\n"
        '``dynamics.model.numeric``."""\n\n'
        "from numpy import sign, tan\n"
    )
    kernels = _kernels()
    body = "\n\n\n".join(_emit(k) for k in kernels)
    tables = f"{_layouts(kernels)}\n\n{_regroupings()}\n\n{_structure_tables()}"
    return f"{header}\n{tables}\n\n\n{body}\n\n\n{_parameter_vectors()}\n\n\n{_primed_values()}\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if dynamics/model/_kernels.py is stale")
    args = parser.parse_args(argv)
    source = generate()
    if args.check:
        if not TARGET.exists() or TARGET.read_text() != source:
            print(f"{TARGET} is stale: run python -m dynamics.model.codegen", file=sys.stderr)
            return 1
        print(f"{TARGET} is up to date")
        return 0
    TARGET.write_text(source)
    print(f"wrote {TARGET}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
