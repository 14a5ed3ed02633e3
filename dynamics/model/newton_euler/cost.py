"""What each route costs: multiplications and additions to compute Γ, for planar arms of n joints.

Both routes are built for the planar nR arm in the note's form (links with zz_j, mx_j, m_j about O_j,
rotor j turning at n_j θ̇_j, friction Fs_j sgn(θ̇_j) + o_j + Fv_j θ̇_j, gravity), and counted the same way
after common-subexpression elimination (``sympy.cse``):

- **Lagrange, closed form**: H(q) as the Hessian of E in q̇ (E written with the cosines of the relative
  angles, as the note's H holds cos θ2), C from its Christoffel symbols, G = ∂U/∂q, then
  Γ = H q̈ + C q̇ + G + F expanded, as the note writes eq. (24).
- **Newton–Euler, recursive**: the recursion of ``dynamics.model.newton_euler.recursion`` as a straight-line
  program, each non-zero component of each vector a new variable (zeros and ones vanish as sympy
  builds it: the "customised" Newton–Euler of Khalil and Kleinfinger).

Counting: an addition or subtraction per binary +/-; a multiplication per binary product, per division,
and e - 1 per power x^e; a negation is free (it folds into the next addition). sin and cos are counted
apart: Newton–Euler needs those of each θ_j (2n), the closed form those of every sum of angles it
holds. For n = 2 both programs are checked to give the project's Γ (tests/test_newton_euler.py).

``python -m tests.benchmarks.routes`` prints the table.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from functools import cache

import sympy as sp
from sympy import Matrix

from ..cache import stored
from ..symbols import Sym


@dataclass(frozen=True)
class Chain:
    """The symbols of a planar arm of n joints (named as the 2R's when n = 2)."""

    n: int

    def _vec(self, prefix: str, **assumptions: bool) -> tuple[sp.Symbol, ...]:
        return tuple(sp.Symbol(f"{prefix}{j}", **assumptions) for j in range(1, self.n + 1))

    @property
    def q(self):
        return self._vec("q", real=True)

    @property
    def qd(self):
        return self._vec("qd", real=True)

    @property
    def qdd(self):
        return self._vec("qdd", real=True)

    @property
    def lengths(self):  # l_j = O_jO_{j+1}, j < n
        return self._vec("l", positive=True)[: self.n - 1]

    def params(self, name: str, **assumptions: bool) -> tuple[sp.Symbol, ...]:
        return self._vec(name, **(assumptions or {"real": True}))

    @property
    def g(self) -> sp.Symbol:
        return sp.Symbol("g", positive=True)

    def friction(self, j: int) -> Sym:
        Fs, o, Fv = (self.params(name)[j] for name in ("Fs", "o", "Fv"))
        return Fs * sp.sign(self.qd[j]) + o + Fv * self.qd[j]

    def rotor(self, j: int) -> Sym:
        return self.params("n", positive=True)[j] ** 2 * self.params("Ia")[j] * self.qdd[j]


def _ddt(c: Chain, e: Sym) -> Sym:
    return sum(
        (sp.diff(e, a) * b + sp.diff(e, b) * d for a, b, d in zip(c.q, c.qd, c.qdd, strict=True)),
        sp.Integer(0),
    )


@cache
def lagrange_closed_form(n: int) -> Sym:
    """Γ of the planar nR arm by Lagrange, expanded as the note writes it: a column of n expressions.

    Eq. (8) for link j in R0, with φ_j = θ1 + ... + θj its absolute angle and ω_j = φ̇_j:
    E_j = ½ zz_j ω_j² + ½ m_j v_Oj² + mx_j ω_j (x_j⊥ · v_Oj), v_Oj = Σ_{i<j} l_i ω_i x_i⊥, where the
    products of unit vectors are x_i⊥ · x_k⊥ = cos(φ_k - φ_i): the relative angles appear as they do
    in the note's H (cos θ2), with no trigonometric simplification to run.
    """
    c = Chain(n)
    zz, mx, m = c.params("zz"), c.params("mx"), c.params("m")
    phi = [sum(c.q[: j + 1], sp.Integer(0)) for j in range(n)]
    w = [sum(c.qd[: j + 1], sp.Integer(0)) for j in range(n)]

    def dot(i: int, k: int) -> Sym:  # x_i⊥ · x_k⊥
        return sp.cos(sum(c.q[min(i, k) + 1 : max(i, k) + 1], sp.Integer(0)))

    E, U = sp.Integer(0), sp.Integer(0)
    for j in range(n):
        v2 = sum(
            (c.lengths[i] * c.lengths[k] * w[i] * w[k] * dot(i, k) for i in range(j) for k in range(j)), 0
        )
        cross = sum((c.lengths[i] * w[i] * dot(i, j) for i in range(j)), sp.Integer(0))
        E += sp.Rational(1, 2) * zz[j] * w[j] ** 2 + sp.Rational(1, 2) * m[j] * v2 + mx[j] * w[j] * cross
        height = sum((c.lengths[i] * sp.sin(phi[i]) for i in range(j)), sp.Integer(0))
        U += c.g * (m[j] * height + mx[j] * sp.sin(phi[j]))
    H = sp.hessian(sp.expand(E), c.qd).applyfunc(sp.expand)
    qd, qdd = Matrix(c.qd), Matrix(c.qdd)
    C = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            C[i, j] = sum(
                sp.Rational(1, 2)
                * (sp.diff(H[i, j], c.q[k]) + sp.diff(H[i, k], c.q[j]) - sp.diff(H[j, k], c.q[i]))
                * c.qd[k]
                for k in range(n)
            )
    G = Matrix([sp.diff(U, qi) for qi in c.q])
    Gamma = H * qdd + C * qd + G
    return Matrix([sp.expand(Gamma[j] + c.rotor(j) + c.friction(j)) for j in range(n)])


@cache
def newton_euler_program(n: int) -> tuple[tuple[tuple[sp.Symbol, Sym], ...], Sym]:
    """The recursion for the planar nR arm as assignments (variable, expression), and Γ in those
    variables. sin θ_j, cos θ_j are inputs ``s_j``, ``c_j`` (their cost is counted apart)."""
    ch = Chain(n)
    zz, mx, m = ch.params("zz"), ch.params("mx"), ch.params("m")
    program: list[tuple[sp.Symbol, sp.Expr]] = []
    counter = iter(range(10**6))

    def let(v: Sym) -> Sym:
        """A new variable for each component that is neither a symbol nor a number."""
        out = []
        for e in v:
            e = sp.expand(e)
            if e.is_Symbol or e.is_Number or (e.is_Mul and len(e.args) == 2 and e.args[0] == -1):
                out.append(e)
                continue
            t = sp.Symbol(f"t{next(counter)}", real=True)
            program.append((t, e))
            out.append(t)
        return Matrix(out)

    def back(j: int, v: Sym) -> Sym:  # ʲA_{j-1} v
        s, c = sp.Symbol(f"s{j + 1}", real=True), sp.Symbol(f"c{j + 1}", real=True)
        return Matrix([c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]])

    def forth(j: int, v: Sym) -> Sym:  # ʲ⁻¹A_j v
        s, c = sp.Symbol(f"s{j + 1}", real=True), sp.Symbol(f"c{j + 1}", real=True)
        return Matrix([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])

    Z, zero = Matrix([0, 0, 1]), Matrix([0, 0, 0])
    omega, omegad, vd, gj = zero, zero, zero, Matrix([0, -ch.g, 0])
    P = zero
    F, N, grav, MS = [], [], [], []
    for j in range(n):
        vd_prev = let(vd + omegad.cross(P) + omega.cross(omega.cross(P)))
        w_prev = let(back(j, omega))
        zd = ch.qd[j] * Z
        omega = let(w_prev + zd)
        omegad = let(back(j, omegad) + ch.qdd[j] * Z + w_prev.cross(zd))
        vd = let(back(j, vd_prev))
        gj = let(back(j, gj))
        MSj, J = Matrix([mx[j], 0, 0]), sp.diag(0, 0, zz[j])
        F.append(let(m[j] * vd + omegad.cross(MSj) + omega.cross(omega.cross(MSj))))
        N.append(let(J * omegad + omega.cross(J * omega) + MSj.cross(vd)))
        grav.append(gj)
        MS.append(MSj)
        P = Matrix([ch.lengths[j], 0, 0]) if j < n - 1 else zero
    f_next, n_next = zero, zero
    Gamma = [sp.Integer(0)] * n
    for j in reversed(range(n)):
        if j < n - 1:
            f_in, n_in = let(forth(j + 1, f_next)), let(forth(j + 1, n_next))
            P_next = Matrix([ch.lengths[j], 0, 0])
        else:
            f_in, n_in, P_next = zero, zero, zero
        f = let(F[j] - m[j] * grav[j] + f_in)
        nm = let(N[j] - MS[j].cross(grav[j]) + n_in + P_next.cross(f_in))
        Gamma[j] = nm[2] + ch.rotor(j) + ch.friction(j)
        f_next, n_next = f, nm
    return tuple(program), Matrix(Gamma)


def inline(program: tuple[tuple[sp.Symbol, Sym], ...], exprs: Sym, n: int) -> Sym:
    """The program's outputs written with the joint variables (s_j, c_j back to sin θ_j, cos θ_j)."""
    values: dict[sp.Symbol, sp.Expr] = {}
    for t, e in program:
        values[t] = e.xreplace(values)
    trig = {sp.Symbol(f"s{j}", real=True): sp.sin(sp.Symbol(f"q{j}", real=True)) for j in range(1, n + 1)}
    trig |= {sp.Symbol(f"c{j}", real=True): sp.cos(sp.Symbol(f"q{j}", real=True)) for j in range(1, n + 1)}
    return exprs.applyfunc(lambda e: sp.expand(e.xreplace(values).xreplace(trig)))


@dataclass(frozen=True)
class Cost:
    """Operations to compute Γ once."""

    multiplications: int
    additions: int
    trig: int  # sin and cos evaluations

    def __str__(self) -> str:
        return f"{self.multiplications} ×, {self.additions} +, {self.trig} sin/cos"


def count(exprs: list[Sym]) -> Counter:
    """Multiplications, additions and trigonometric calls of a list of expressions (no sharing)."""
    out: Counter = Counter()

    def walk(e: Sym) -> None:
        if e.is_Atom:
            return
        if e.is_Add:
            out["add"] += len(e.args) - 1
        elif e.is_Mul:
            factors = [a for a in e.args if a != -1]
            out["mul"] += len(factors) - 1
        elif e.is_Pow:
            exp = e.args[1]
            if exp.is_Integer and exp > 0:
                out["mul"] += int(exp) - 1
            else:
                out["mul"] += 1  # 1/x, x^(1/2): one operation
        elif isinstance(e, sp.sin | sp.cos):
            out["trig"] += 1
        for a in e.args:
            walk(a)

    for e in exprs:
        walk(e)
    return out


def cost_after_cse(exprs: list[Sym], extra_trig: int = 0) -> Cost:
    """The cost of computing ``exprs`` together once common subexpressions are shared."""
    shared, reduced = sp.cse(exprs, optimizations="basic")
    c = count([e for _, e in shared] + list(reduced))
    return Cost(c["mul"], c["add"], c["trig"] + extra_trig)


@cache
def newton_euler_cost(n: int) -> Cost:
    """The recursion's cost for the planar arm of ``n`` joints (fast: linear in n)."""
    program, Gamma = newton_euler_program(n)
    return cost_after_cse([e for _, e in program] + list(Gamma), extra_trig=2 * n)


@stored("dynamics.lagrange_cost")
def lagrange_cost(n: int) -> Cost:
    """The closed form's cost for ``n`` joints (its derivation and CSE take longer with every joint)."""
    return cost_after_cse(list(lagrange_closed_form(n)))
